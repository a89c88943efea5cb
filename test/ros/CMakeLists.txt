add_executable(ros_msgs_tests test_fp_core_msgs.cpp)
target_link_libraries(ros_msgs_tests PRIVATE fp_core_msgs GTest::gtest_main)
include(GoogleTest)
gtest_discover_tests(ros_msgs_tests PROPERTIES LABELS ros DISCOVERY_TIMEOUT 60)
