# star-kinematics' request handling is a library: the program and fuzz_kinematics_cli share it.
add_library(star_kinematics_cli STATIC KinematicsCli.cpp)
target_include_directories(star_kinematics_cli PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(star_kinematics_cli PRIVATE star_interfaces star_planning star_trajectory CLI11::CLI11
  nlohmann_json::nlohmann_json)
add_executable(star-kinematics star_kinematics.cpp)
target_link_libraries(star-kinematics PRIVATE star_kinematics_cli)
