# Collision checking: the fcl_collision plugin against an independent reference, the driver,
# the tools (label collision).
add_executable(collision_tests test_collision_plugin.cpp test_collision_driver.cpp)
target_include_directories(collision_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}
  ${CMAKE_SOURCE_DIR}/test/kinematics ${CMAKE_SOURCE_DIR}/test/component)
target_link_libraries(collision_tests PRIVATE star_interfaces star_eigen_frames
  nlohmann_json::nlohmann_json GTest::gmock GTest::gtest_main)
target_compile_definitions(collision_tests PRIVATE
  STAR_BUILD_LIB_DIR="${CMAKE_BINARY_DIR}/lib"
  STAR_BIN_DIR="${CMAKE_BINARY_DIR}/bin"
  STAR_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
add_dependencies(collision_tests fcl_collision arm_driver tool_input arm_prob3_kinematics
  arm_prob3_analytic_kinematics arm_simulated star-deploy star-kinematics)

# It replaces malloc for the whole process, which a sanitizer's runtime does too: plain builds
# only.
set(STAR_COLLISION_TESTS collision_tests)
if(NOT STAR_SANITIZE AND NOT STAR_FUZZ)
list(APPEND STAR_COLLISION_TESTS collision_alloc_test)
add_executable(collision_alloc_test test_collision_alloc.cpp)
target_include_directories(collision_alloc_test PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}
  ${CMAKE_SOURCE_DIR}/test/kinematics)
target_link_libraries(collision_alloc_test PRIVATE star_interfaces star_eigen_frames GTest::gmock
  GTest::gtest_main)
target_compile_definitions(collision_alloc_test PRIVATE
  STAR_BUILD_LIB_DIR="${CMAKE_BINARY_DIR}/lib"
  STAR_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
add_dependencies(collision_alloc_test fcl_collision)
endif()

include(GoogleTest)
foreach(t ${STAR_COLLISION_TESTS})
  gtest_discover_tests(${t}
    PROPERTIES LABELS collision
               ENVIRONMENT "STAR_CFG_PATH=${CMAKE_SOURCE_DIR}/cfg:${CMAKE_SOURCE_DIR}/urdf"
    DISCOVERY_TIMEOUT 60)
endforeach()
