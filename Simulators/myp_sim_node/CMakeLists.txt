# myp-sim-node: a stand-in for the P-Rob 3's onboard ROS node, for the tests and for users
# without a robot. It serves fp_core_msgs as the robot does, with the simulated arm (plugin
# arm_simulated, limits from arm_prob3_kinematics, both loaded at run time) behind them.
pkg_check_modules(SENSOR_MSGS REQUIRED IMPORTED_TARGET sensor_msgs)
add_executable(myp-sim-node myp_sim_node.cpp)
target_link_libraries(myp-sim-node PRIVATE star_interfaces star_ros_common fp_core_msgs PkgConfig::SENSOR_MSGS)
add_dependencies(myp-sim-node arm_simulated arm_prob3_kinematics)
