# Rules shared by the kinematics plugins (line sampling, continuity, limits, timing). Shared, and
# installed as star::kinematics_common for plugins of other repositories.
add_library(star_kinematics_common SHARED src/LinePlanner.cpp src/UrdfChain.cpp)
target_include_directories(star_kinematics_common PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  PRIVATE ${KDL_PARSER_INCLUDE_DIR})
target_link_libraries(star_kinematics_common PUBLIC star_interfaces PkgConfig::KDL
  PkgConfig::URDFDOM PRIVATE ${KDL_PARSER_LIBRARY} PkgConfig::TINYXML2
  $<BUILD_INTERFACE:star_framework_xml>)
# star_framework_xml: a URDF is read as every file STAR opens by name (readRegularFile: no FIFO).
