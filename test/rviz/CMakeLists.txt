# What RViz gets and shows (label rviz). Both need a ROS master (ROS_MASTER_URI; test-all.sh
# starts one) and run alone: the ROS tests of test/ros use the same global topic names.
pkg_check_modules(TF2_ROS REQUIRED IMPORTED_TARGET tf2_ros)
pkg_check_modules(NAV_MSGS_TEST REQUIRED IMPORTED_TARGET nav_msgs)
pkg_check_modules(VISUALIZATION_MSGS_TEST REQUIRED IMPORTED_TARGET visualization_msgs)
add_executable(rviz_view_tests test_rviz_view.cpp)
target_include_directories(rviz_view_tests PRIVATE ${CMAKE_SOURCE_DIR}/test/common)
target_link_libraries(rviz_view_tests PRIVATE star_interfaces star_manipulation_msgs
  PkgConfig::TF2_ROS PkgConfig::NAV_MSGS_TEST PkgConfig::VISUALIZATION_MSGS_TEST
  GTest::gmock GTest::gtest_main)
target_compile_definitions(rviz_view_tests PRIVATE
  STAR_BUILD_LIB_DIR="${CMAKE_BINARY_DIR}/lib" STAR_BIN_DIR="${CMAKE_BINARY_DIR}/bin"
  STAR_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
set(star_rviz_deps star-deploy tcp_view arm_driver tool_input star_transport_ros
  arm_prob3_kinematics arm_simulated fcl_collision)
add_dependencies(rviz_view_tests ${star_rviz_deps})
set(star_rviz_env
  "STAR_CFG_PATH=${CMAKE_SOURCE_DIR}/cfg:${CMAKE_SOURCE_DIR}/urdf;STAR_PLUGIN_PATH=${CMAKE_BINARY_DIR}/lib")
include(GoogleTest)
gtest_discover_tests(rviz_view_tests
  PROPERTIES LABELS rviz RUN_SERIAL TRUE ENVIRONMENT "${star_rviz_env}"
  DISCOVERY_TIMEOUT 60)

# RViz itself, as a user starts it: scripts/rviz-view.sh under xvfb-run (software OpenGL),
# with the shipped config and, for comparison, the same config without the robot.
add_test(NAME RvizView.ShowsTheArmWithTheShippedConfig
  COMMAND /usr/bin/xvfb-run -a -s "-screen 0 1280x900x24"
          /bin/bash ${CMAKE_CURRENT_SOURCE_DIR}/rviz_screenshot_test.sh ${CMAKE_CURRENT_BINARY_DIR}/screen)
set_tests_properties(RvizView.ShowsTheArmWithTheShippedConfig PROPERTIES
  LABELS rviz RUN_SERIAL TRUE TIMEOUT 300 ENVIRONMENT "${star_rviz_env}")
