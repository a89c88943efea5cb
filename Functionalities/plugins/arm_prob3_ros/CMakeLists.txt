# The ArmInterface bridge to the P-Rob 3's onboard ROS node, and a simulated onboard node.
pkg_check_modules(SENSOR_MSGS REQUIRED IMPORTED_TARGET sensor_msgs)
add_library(arm_prob3_ros MODULE PluginArmProb3Ros.cpp RosSession.cpp)
target_link_libraries(arm_prob3_ros PRIVATE star_interfaces star_ros_common fp_core_msgs PkgConfig::SENSOR_MSGS)

add_executable(myp-sim-node myp_sim_node.cpp)
target_link_libraries(myp-sim-node PRIVATE star_interfaces star_ros_common fp_core_msgs PkgConfig::SENSOR_MSGS)
add_dependencies(myp-sim-node arm_simulated arm_prob3_kinematics)
