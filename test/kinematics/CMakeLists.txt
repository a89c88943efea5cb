add_executable(kinematics_tests test_kdl_plugin.cpp test_analytic_plugin.cpp
  test_star_kinematics_tool.cpp test_line_planner.cpp test_motion_profiles.cpp
  test_jacobian.cpp)
target_include_directories(kinematics_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(kinematics_tests PRIVATE star_interfaces star_kdl_chain star_planning star_trajectory
  star_eigen_frames
  nlohmann_json::nlohmann_json GTest::gmock
  GTest::gtest_main)
target_compile_definitions(kinematics_tests PRIVATE
  STAR_BUILD_LIB_DIR="${CMAKE_BINARY_DIR}/lib"
  STAR_BIN_DIR="${CMAKE_BINARY_DIR}/bin"
  STAR_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
add_dependencies(kinematics_tests arm_prob3_kinematics arm_prob3_analytic_kinematics fcl_collision
  star-kinematics)
include(GoogleTest)
gtest_discover_tests(kinematics_tests
  PROPERTIES LABELS kinematics
             ENVIRONMENT "STAR_CFG_PATH=${CMAKE_SOURCE_DIR}/cfg:${CMAKE_SOURCE_DIR}/urdf"
  DISCOVERY_TIMEOUT 60)
