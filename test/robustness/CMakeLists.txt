# Bad input and faults through the real programs (issue 11), label robustness.
add_executable(robustness_tests test_bad_input.cpp test_star_kinematics_cfg.cpp test_goals.cpp
  test_files.cpp test_cli_answers.cpp
  test_plugin_author.cpp)
target_include_directories(robustness_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}
  ${CMAKE_SOURCE_DIR}/test/common)
target_link_libraries(robustness_tests PRIVATE nlohmann_json::nlohmann_json GTest::gmock
  GTest::gtest_main)
target_compile_definitions(robustness_tests PRIVATE
  STAR_BUILD_LIB_DIR="${CMAKE_BINARY_DIR}/lib"
  STAR_SOURCE_DIR="${CMAKE_SOURCE_DIR}"
  STAR_DEPLOY_BIN="$<TARGET_FILE:star-deploy>"
  STAR_KINEMATICS_BIN="$<TARGET_FILE:star-kinematics>"
  MYP_SIM_NODE_BIN="$<TARGET_FILE:myp-sim-node>")
add_dependencies(robustness_tests star-deploy star-kinematics myp-sim-node arm_driver tool_input
  arm_prob3_kinematics arm_prob3_analytic_kinematics arm_simulated arm_prob3_ros
  star_transport_ros fcl_collision)
include(GoogleTest)
gtest_discover_tests(robustness_tests
  PROPERTIES LABELS robustness TIMEOUT 300
  DISCOVERY_TIMEOUT 60)
