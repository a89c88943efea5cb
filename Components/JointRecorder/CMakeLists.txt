# JointRecorder: joint_state and arm_status into a CSV file (star-deploy --record).
add_library(joint_recorder MODULE JointRecorder.cpp)
target_link_libraries(joint_recorder PRIVATE star_interfaces nlohmann_json::nlohmann_json)
