# A kinematics plugin and a component of one's own, in a repository of one's own: all of STAR
# comes from find_package(star) (CMAKE_PREFIX_PATH=PREFIX for an installation in PREFIX).
cmake_minimum_required(VERSION 3.16)
project(my_star_project LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
# Both libraries in one folder, the one to put on STAR_PLUGIN_PATH.
set(CMAKE_LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/lib)

find_package(star 0.13 REQUIRED)

# A plugin links what its interface and helpers live in: star::planning (the straight-line
# rules; no KDL in its headers) brings star::interfaces and star::framework (and spdlog);
# star::kdl_chain (the chain from a URDF) brings KDL and urdfdom, which this plugin is built on.
add_library(my_kinematics MODULE my_kinematics/MyKinematics.cpp)
target_link_libraries(my_kinematics PRIVATE star::kdl_chain star::planning)

# A component links star::framework, and star::interfaces for the arm's messages.
add_library(joint_speed_watch MODULE joint_speed_watch/JointSpeedWatch.cpp)
target_link_libraries(joint_speed_watch PRIVATE star::interfaces)
