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

# The driver streaming to the simulated arm (not in the TSan build: it has no driver).
if(TARGET arm_driver)
  add_executable(driver_realtime_tests test_driver_realtime.cpp)
  target_include_directories(driver_realtime_tests PRIVATE ${CMAKE_SOURCE_DIR}/test/safety
    ${CMAKE_SOURCE_DIR}/test/component)
  target_link_libraries(driver_realtime_tests PRIVATE star_realtime_harness star_interfaces
    star_trajectory star_probes GTest::gmock GTest::gtest_main)
  target_compile_definitions(driver_realtime_tests PRIVATE
    STAR_BUILD_LIB_DIR="${CMAKE_BINARY_DIR}/lib"
    STAR_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
  add_dependencies(driver_realtime_tests arm_driver arm_prob3_kinematics arm_simulated
    fcl_collision)
  gtest_discover_tests(driver_realtime_tests
    PROPERTIES LABELS realtime
               ENVIRONMENT "STAR_CFG_PATH=${CMAKE_SOURCE_DIR}/cfg:${CMAKE_SOURCE_DIR}/urdf"
    DISCOVERY_TIMEOUT 60)
endif()

# The jog controller's step on the real kinematics and collision plugins.
if(TARGET star_jogging)
  add_executable(jog_realtime_tests test_jog_realtime.cpp)
  target_include_directories(jog_realtime_tests PRIVATE ${CMAKE_SOURCE_DIR}/test/kinematics
    ${CMAKE_SOURCE_DIR}/test/collision)
  target_link_libraries(jog_realtime_tests PRIVATE star_realtime_harness star_jogging
    star_eigen_frames GTest::gmock GTest::gtest_main)
  target_compile_definitions(jog_realtime_tests PRIVATE
    STAR_BUILD_LIB_DIR="${CMAKE_BINARY_DIR}/lib"
    STAR_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
  add_dependencies(jog_realtime_tests arm_prob3_kinematics fcl_collision)
  gtest_discover_tests(jog_realtime_tests
    PROPERTIES LABELS realtime
               ENVIRONMENT "STAR_CFG_PATH=${CMAKE_SOURCE_DIR}/cfg:${CMAKE_SOURCE_DIR}/urdf"
    DISCOVERY_TIMEOUT 60)
endif()
