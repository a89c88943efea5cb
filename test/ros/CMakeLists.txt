add_executable(ros_msgs_tests test_fp_core_msgs.cpp)
target_link_libraries(ros_msgs_tests PRIVATE fp_core_msgs GTest::gtest_main)

# Against a real ROS master: ROS_MASTER_URI must point at one (scripts/test-all.sh starts it).
add_executable(ros_bridge_tests test_ros_bridge.cpp)
target_include_directories(ros_bridge_tests PRIVATE ${CMAKE_SOURCE_DIR}/test/common)
target_link_libraries(ros_bridge_tests PRIVATE star_interfaces fp_core_msgs
  nlohmann_json::nlohmann_json GTest::gmock GTest::gtest_main)
target_compile_definitions(ros_bridge_tests PRIVATE
  STAR_BUILD_LIB_DIR="${CMAKE_BINARY_DIR}/lib" STAR_BIN_DIR="${CMAKE_BINARY_DIR}/bin"
  STAR_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
add_dependencies(ros_bridge_tests myp-sim-node arm_prob3_ros star_transport_ros star-deploy
  arm_driver tool_input
  arm_prob3_kinematics arm_simulated)

# Jogging from a rospy process of its own (test/ros/publish_jog.py) through the driver in star-deploy.
add_executable(ros_jog_tests test_ros_jog.cpp)
target_include_directories(ros_jog_tests PRIVATE ${CMAKE_SOURCE_DIR}/test/common)
target_link_libraries(ros_jog_tests PRIVATE star_interfaces star_manipulation_msgs GTest::gmock
  GTest::gtest_main)
target_compile_definitions(ros_jog_tests PRIVATE
  STAR_BUILD_LIB_DIR="${CMAKE_BINARY_DIR}/lib" STAR_BIN_DIR="${CMAKE_BINARY_DIR}/bin"
  STAR_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
add_dependencies(ros_jog_tests myp-sim-node arm_prob3_ros star_transport_ros star-deploy arm_driver
  arm_prob3_kinematics)

include(GoogleTest)
gtest_discover_tests(ros_msgs_tests PROPERTIES LABELS ros DISCOVERY_TIMEOUT 60)
gtest_discover_tests(ros_jog_tests
  PROPERTIES LABELS ros RUN_SERIAL TRUE
             ENVIRONMENT "STAR_CFG_PATH=${CMAKE_SOURCE_DIR}/cfg:${CMAKE_SOURCE_DIR}/urdf;STAR_PLUGIN_PATH=${CMAKE_BINARY_DIR}/lib"
  DISCOVERY_TIMEOUT 60)
gtest_discover_tests(ros_bridge_tests
  PROPERTIES LABELS ros RUN_SERIAL TRUE
             ENVIRONMENT "STAR_CFG_PATH=${CMAKE_SOURCE_DIR}/cfg:${CMAKE_SOURCE_DIR}/urdf;STAR_PLUGIN_PATH=${CMAKE_BINARY_DIR}/lib"
  DISCOVERY_TIMEOUT 60)
