# The motion-planning plugin over OMPL (Debian's libompl-dev 1.5), library ompl_planning. OMPL's
# headers are a system include (their own warnings are not ours) and stay in this plugin: no
# installed header names an OMPL type.
find_package(ompl REQUIRED CONFIG)
add_library(ompl_planning MODULE PluginOmplPlanning.cpp)
target_include_directories(ompl_planning SYSTEM PRIVATE ${OMPL_INCLUDE_DIRS})
target_link_libraries(ompl_planning PRIVATE star_interfaces ${OMPL_LIBRARIES})
