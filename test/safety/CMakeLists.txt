# Label safety: every guard of ArmDriver and of the line planner triggered on purpose and its effect on the arm checked
# (docs/testing.md). scripts/mutation-test.sh builds these targets in a copy of the tree.
add_executable(safety_tests test_driver_guards.cpp test_planner_guards.cpp test_stop_recover.cpp
  test_jog_guards.cpp)
target_include_directories(safety_tests PRIVATE ${CMAKE_SOURCE_DIR}/test/component
  ${CMAKE_SOURCE_DIR}/test/kinematics ${CMAKE_SOURCE_DIR}/test/collision)
target_link_libraries(safety_tests PRIVATE star_interfaces star_probes star_eigen_frames star_trajectory GTest::gmock
  GTest::gtest_main)
target_compile_definitions(safety_tests PRIVATE
  STAR_BUILD_LIB_DIR="${CMAKE_BINARY_DIR}/lib"
  STAR_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
add_dependencies(safety_tests arm_driver arm_prob3_kinematics arm_simulated fcl_collision)
include(GoogleTest)
gtest_discover_tests(safety_tests
  PROPERTIES LABELS safety
             ENVIRONMENT "STAR_CFG_PATH=${CMAKE_SOURCE_DIR}/cfg:${CMAKE_SOURCE_DIR}/urdf"
  DISCOVERY_TIMEOUT 60)

# The same over ROS, through star-deploy and myp-sim-node in child processes: labels safety and
# ros (they need ROS_MASTER_URI, as the ros tests do).
add_executable(safety_ros_tests test_ros_guards.cpp)
target_include_directories(safety_ros_tests PRIVATE ${CMAKE_SOURCE_DIR}/test/common)
target_link_libraries(safety_ros_tests PRIVATE GTest::gmock GTest::gtest_main)
target_compile_definitions(safety_ros_tests PRIVATE
  STAR_BIN_DIR="${CMAKE_BINARY_DIR}/bin" STAR_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
add_dependencies(safety_ros_tests myp-sim-node star-deploy arm_prob3_ros arm_driver tool_input
  arm_prob3_kinematics arm_simulated fcl_collision)
gtest_discover_tests(safety_ros_tests
  PROPERTIES LABELS "safety;ros" RUN_SERIAL TRUE
             ENVIRONMENT "STAR_CFG_PATH=${CMAKE_SOURCE_DIR}/cfg:${CMAKE_SOURCE_DIR}/urdf;STAR_PLUGIN_PATH=${CMAKE_BINARY_DIR}/lib"
  DISCOVERY_TIMEOUT 60)
