# The shipped cfg files against the components and plugins they configure: each sets only what
# differs from the code's defaults.
add_executable(shipped_cfg_tests test_shipped_cfg.cpp)
target_link_libraries(shipped_cfg_tests PRIVATE star_framework GTest::gtest_main)
target_compile_definitions(shipped_cfg_tests PRIVATE
  STAR_BUILD_LIB_DIR="${CMAKE_BINARY_DIR}/lib"
  STAR_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
add_dependencies(shipped_cfg_tests arm_driver tool_input tcp_view web_view joint_recorder
  example_ticker example_printer arm_prob3_kinematics arm_prob3_analytic_kinematics
  fcl_collision ompl_planning arm_simulated arm_prob3_ros)
include(GoogleTest)
gtest_discover_tests(shipped_cfg_tests
  PROPERTIES LABELS component
             ENVIRONMENT "STAR_CFG_PATH=${CMAKE_SOURCE_DIR}/cfg:${CMAKE_SOURCE_DIR}/urdf"
  DISCOVERY_TIMEOUT 60)
