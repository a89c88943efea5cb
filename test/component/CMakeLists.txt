add_executable(component_tests test_arm_driver.cpp test_deployment.cpp test_plan_execute.cpp)
target_include_directories(component_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}
  ${CMAKE_SOURCE_DIR}/test/kinematics ${CMAKE_SOURCE_DIR}/test/collision)
target_link_libraries(component_tests PRIVATE star_interfaces star_eigen_frames
  nlohmann_json::nlohmann_json GTest::gmock GTest::gtest_main)
target_compile_definitions(component_tests PRIVATE
  STAR_BUILD_LIB_DIR="${CMAKE_BINARY_DIR}/lib"
  STAR_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
add_dependencies(component_tests arm_driver tool_input arm_prob3_kinematics fcl_collision
  arm_prob3_analytic_kinematics arm_simulated)
include(GoogleTest)
gtest_discover_tests(component_tests
  PROPERTIES LABELS component
             ENVIRONMENT "STAR_CFG_PATH=${CMAKE_SOURCE_DIR}/cfg:${CMAKE_SOURCE_DIR}/urdf"
  DISCOVERY_TIMEOUT 60)

# Faults and the runtime's answers (issue 11): result lines, timeouts, late cycles; in process
# and through star-deploy.
add_executable(fault_tests test_faults.cpp)
target_include_directories(fault_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}
  ${CMAKE_SOURCE_DIR}/test/kinematics ${CMAKE_SOURCE_DIR}/test/common)
target_link_libraries(fault_tests PRIVATE star_interfaces star_eigen_frames
  nlohmann_json::nlohmann_json GTest::gmock GTest::gtest_main)
target_compile_definitions(fault_tests PRIVATE
  STAR_BUILD_LIB_DIR="${CMAKE_BINARY_DIR}/lib"
  STAR_SOURCE_DIR="${CMAKE_SOURCE_DIR}"
  STAR_DEPLOY_BIN="$<TARGET_FILE:star-deploy>")
add_dependencies(fault_tests star-deploy arm_driver tool_input arm_prob3_kinematics
  arm_simulated joint_recorder)
# Two labels: gtest_discover_tests cannot pass a list property, so the tests are found in the
# source (plain TEST() cases) and labelled here.
gtest_add_tests(TARGET fault_tests SOURCES test_faults.cpp TEST_LIST fault_test_names)
set_tests_properties(${fault_test_names} PROPERTIES
  LABELS "component;robustness"
  ENVIRONMENT "STAR_CFG_PATH=${CMAKE_SOURCE_DIR}/cfg:${CMAKE_SOURCE_DIR}/urdf")

# Jogging through the driver (issue 28): the jog commands, every setpoint guard, the deadman,
# the table, one motion at a time, Stop.
add_executable(jog_driver_tests test_jog_driver.cpp)
target_include_directories(jog_driver_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}
  ${CMAKE_SOURCE_DIR}/test/kinematics ${CMAKE_SOURCE_DIR}/test/collision)
target_link_libraries(jog_driver_tests PRIVATE star_interfaces star_trajectory star_eigen_frames
  GTest::gmock GTest::gtest_main)
target_compile_definitions(jog_driver_tests PRIVATE
  STAR_BUILD_LIB_DIR="${CMAKE_BINARY_DIR}/lib"
  STAR_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
add_dependencies(jog_driver_tests arm_driver arm_prob3_kinematics fcl_collision arm_simulated)
gtest_discover_tests(jog_driver_tests
  PROPERTIES LABELS component
             ENVIRONMENT "STAR_CFG_PATH=${CMAKE_SOURCE_DIR}/cfg:${CMAKE_SOURCE_DIR}/urdf"
  DISCOVERY_TIMEOUT 60)
