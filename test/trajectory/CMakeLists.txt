# Label trajectory: the time profiles and trajectory sampling (Functionalities/trajectory).
add_executable(trajectory_tests test_jerk_limited_profile.cpp test_path_brake.cpp
  test_path_timing.cpp)
# star_planning for the JOINT motions that PathBrake's tests stop.
target_link_libraries(trajectory_tests PRIVATE star_trajectory star_planning GTest::gmock
  GTest::gtest_main)
include(GoogleTest)
gtest_discover_tests(trajectory_tests PROPERTIES LABELS trajectory DISCOVERY_TIMEOUT 60)
