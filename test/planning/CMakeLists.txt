# JOINT motions around obstacles (label planning): the planning functionality with the OMPL
# plugin, the driver taking JOINT goals around a post, star-kinematics plan. The judge of every
# result is the independent collision reference of test/collision.
add_executable(planning_tests test_motion_planning.cpp test_plan_driver.cpp test_plan_cli.cpp
  test_blended_path.cpp)
target_include_directories(planning_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}
  ${CMAKE_SOURCE_DIR}/test/kinematics ${CMAKE_SOURCE_DIR}/test/collision
  ${CMAKE_SOURCE_DIR}/test/component ${CMAKE_SOURCE_DIR}/test/robustness)
target_link_libraries(planning_tests PRIVATE star_interfaces star_planning star_trajectory
  star_eigen_frames nlohmann_json::nlohmann_json GTest::gmock GTest::gtest_main)
target_compile_definitions(planning_tests PRIVATE
  STAR_BUILD_LIB_DIR="${CMAKE_BINARY_DIR}/lib"
  STAR_KINEMATICS_BIN="$<TARGET_FILE:star-kinematics>"
  STAR_DEPLOY_BIN="$<TARGET_FILE:star-deploy>"
  STAR_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
add_dependencies(planning_tests ompl_planning fcl_collision arm_prob3_kinematics
  arm_prob3_analytic_kinematics arm_driver arm_simulated tool_input joint_recorder star-kinematics
  star-deploy)
include(GoogleTest)
gtest_discover_tests(planning_tests
  PROPERTIES LABELS planning
             ENVIRONMENT "STAR_CFG_PATH=${CMAKE_SOURCE_DIR}/cfg:${CMAKE_SOURCE_DIR}/urdf"
  DISCOVERY_TIMEOUT 60)
