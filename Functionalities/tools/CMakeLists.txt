add_executable(star-kinematics star_kinematics.cpp)
target_link_libraries(star-kinematics PRIVATE star_interfaces CLI11::CLI11 nlohmann_json::nlohmann_json)
