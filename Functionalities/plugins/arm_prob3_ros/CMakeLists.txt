# The ArmInterface bridge to the P-Rob 3's onboard ROS node (a stand-in for the node:
# Simulators/myp_sim_node).
pkg_check_modules(SENSOR_MSGS REQUIRED IMPORTED_TARGET sensor_msgs)
add_library(arm_prob3_ros MODULE PluginArmProb3Ros.cpp RosSession.cpp)
target_link_libraries(arm_prob3_ros PRIVATE star_interfaces star_ros_common fp_core_msgs PkgConfig::SENSOR_MSGS)
