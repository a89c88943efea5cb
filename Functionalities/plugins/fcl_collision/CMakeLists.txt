# The collision plugin over FCL (Debian's libfcl-dev), library fcl_collision. FCL's CMake package,
# not its pkg-config file (which adds -std=c++11).
find_package(fcl REQUIRED)
add_library(fcl_collision MODULE PluginFclCollision.cpp Scene.cpp)
target_link_libraries(fcl_collision PRIVATE star_kdl_chain star_eigen_frames star_framework_xml
  fcl PkgConfig::URDFDOM)
