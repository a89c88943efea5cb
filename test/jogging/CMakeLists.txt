# Label jogging: the JogController (Functionalities/jogging) on the real kinematics and collision
# plugins.
add_executable(jogging_tests test_jog_controller.cpp test_jog_self_clearance.cpp)
target_include_directories(jogging_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}
  ${CMAKE_SOURCE_DIR}/test/kinematics ${CMAKE_SOURCE_DIR}/test/collision)
target_link_libraries(jogging_tests PRIVATE star_jogging star_eigen_frames GTest::gmock
  GTest::gtest_main)
target_compile_definitions(jogging_tests PRIVATE
  STAR_BUILD_LIB_DIR="${CMAKE_BINARY_DIR}/lib"
  STAR_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
add_dependencies(jogging_tests arm_prob3_kinematics fcl_collision)
include(GoogleTest)
gtest_discover_tests(jogging_tests
  PROPERTIES LABELS jogging
             ENVIRONMENT "STAR_CFG_PATH=${CMAKE_SOURCE_DIR}/cfg:${CMAKE_SOURCE_DIR}/urdf"
  DISCOVERY_TIMEOUT 60)
