add_library(arm_driver MODULE ArmDriver.cpp JointControlActivity.cpp ToolControlActivity.cpp)
target_link_libraries(arm_driver PRIVATE star_interfaces star_planning star_trajectory star_jogging)
# The plugins its slots name by default are loaded at run time, not linked: built with it, so that
# whatever builds the driver can run it (the MotionPlanner slot's ompl_planning).
add_dependencies(arm_driver ompl_planning)
