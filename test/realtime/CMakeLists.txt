# Zero heap allocations in the steady state (label realtime). The harness, a library any test
# of a real-time loop links (its operator new and delete replace the global ones):
#   target_link_libraries(my_test PRIVATE star_realtime_harness)
#   #include "AllocationCounter.hpp"
add_library(star_realtime_harness STATIC AllocationCounter.cpp)
target_include_directories(star_realtime_harness PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})

add_executable(framework_realtime_tests test_framework_realtime.cpp)
target_link_libraries(framework_realtime_tests PRIVATE star_realtime_harness star_framework
  GTest::gmock GTest::gtest_main)
include(GoogleTest)
gtest_discover_tests(framework_realtime_tests
  PROPERTIES LABELS realtime
  DISCOVERY_TIMEOUT 60)
