# For kinematics plugins built on KDL: the chain and its limits read from a URDF (urdfdom,
# kdl_parser), the properties that name it, and Transform3D <-> KDL::Frame. KDL and urdfdom are
# in its headers on purpose: a plugin that links it is a KDL plugin. Installed as
# star::kdl_chain.
add_library(star_kdl_chain SHARED src/UrdfChain.cpp)
target_include_directories(star_kdl_chain PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  PRIVATE ${KDL_PARSER_INCLUDE_DIR})
target_link_libraries(star_kdl_chain PUBLIC star_interfaces PkgConfig::KDL
  PkgConfig::URDFDOM PRIVATE ${KDL_PARSER_LIBRARY} PkgConfig::TINYXML2
  $<BUILD_INTERFACE:star_framework_xml>)
# star_framework_xml: a URDF is read as every file STAR opens by name (readRegularFile: no FIFO).

# The header-only part (KdlFrames.hpp), for the planner's implementation, which needs no URDF.
add_library(star_kdl_chain_headers INTERFACE)
target_include_directories(star_kdl_chain_headers INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/include)
