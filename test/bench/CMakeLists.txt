# Benchmarks (Google Benchmark); results and the commands in docs/performance.md.
add_executable(bench_kinematics bench_kinematics.cpp)
target_include_directories(bench_kinematics PRIVATE ${CMAKE_SOURCE_DIR}/test/kinematics
  ${KDL_PARSER_INCLUDE_DIR})
target_link_libraries(bench_kinematics PRIVATE star_interfaces star_eigen_frames PkgConfig::KDL
  ${KDL_PARSER_LIBRARY} GTest::gmock benchmark::benchmark)
target_compile_definitions(bench_kinematics PRIVATE STAR_BUILD_LIB_DIR="${CMAKE_BINARY_DIR}/lib"
  STAR_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
add_dependencies(bench_kinematics arm_prob3_kinematics arm_prob3_analytic_kinematics)

add_executable(bench_topics bench_topics.cpp)
target_link_libraries(bench_topics PRIVATE star_framework star_interfaces PkgConfig::ROSCPP
  benchmark::benchmark)
# The DDS rows load the transport plugin from this build and Cyclone's loopback configuration.
target_compile_definitions(bench_topics PRIVATE STAR_BUILD_LIB_DIR="${CMAKE_BINARY_DIR}/lib"
  STAR_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
add_dependencies(bench_topics star_transport_dds)

add_executable(bench_ros_bridge bench_ros_bridge.cpp)
target_link_libraries(bench_ros_bridge PRIVATE star_interfaces benchmark::benchmark)
target_compile_definitions(bench_ros_bridge PRIVATE STAR_BIN_DIR="${CMAKE_BINARY_DIR}/bin")
add_dependencies(bench_ros_bridge myp-sim-node arm_prob3_ros arm_prob3_kinematics arm_simulated)

add_executable(bench_collision bench_collision.cpp)
target_include_directories(bench_collision PRIVATE ${CMAKE_SOURCE_DIR}/test/kinematics)
target_link_libraries(bench_collision PRIVATE star_interfaces star_eigen_frames GTest::gmock
  benchmark::benchmark)
target_compile_definitions(bench_collision PRIVATE STAR_BUILD_LIB_DIR="${CMAKE_BINARY_DIR}/lib"
  STAR_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
add_dependencies(bench_collision fcl_collision arm_prob3_kinematics arm_prob3_analytic_kinematics)

# roscpp's allocations per message on each side of a topic (a measurement, docs/performance.md).
add_executable(ros_allocations ros_allocations.cpp)
target_link_libraries(ros_allocations PRIVATE star_realtime_harness PkgConfig::ROSCPP)

# The web view beside the driver: periodic lateness with and without streaming pages.
pkg_check_modules(CPP_HTTPLIB REQUIRED IMPORTED_TARGET cpp-httplib)
add_executable(bench_webview bench_webview.cpp)
target_link_libraries(bench_webview PRIVATE star_framework PkgConfig::CPP_HTTPLIB
  benchmark::benchmark)
target_compile_definitions(bench_webview PRIVATE STAR_BUILD_LIB_DIR="${CMAKE_BINARY_DIR}/lib"
  STAR_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
add_dependencies(bench_webview web_view arm_driver arm_prob3_kinematics arm_simulated fcl_collision)

add_executable(bench_trajectory bench_trajectory.cpp)
target_link_libraries(bench_trajectory PRIVATE star_trajectory benchmark::benchmark)

# JOINT motions around obstacles on the fixed scene set of test/bench/planning_scenes.
add_executable(bench_planning bench_planning.cpp)
target_link_libraries(bench_planning PRIVATE star_interfaces star_planning benchmark::benchmark)
target_compile_definitions(bench_planning PRIVATE STAR_BUILD_LIB_DIR="${CMAKE_BINARY_DIR}/lib"
  STAR_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
add_dependencies(bench_planning ompl_planning fcl_collision arm_prob3_kinematics)

# The jog controller's step against one clearance query and one Jacobian.
add_executable(bench_jogging bench_jogging.cpp)
target_include_directories(bench_jogging PRIVATE ${CMAKE_SOURCE_DIR}/test/kinematics
  ${CMAKE_SOURCE_DIR}/test/collision)
target_link_libraries(bench_jogging PRIVATE star_jogging star_eigen_frames GTest::gmock
  GTest::gtest benchmark::benchmark)
target_compile_definitions(bench_jogging PRIVATE STAR_BUILD_LIB_DIR="${CMAKE_BINARY_DIR}/lib"
  STAR_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
add_dependencies(bench_jogging fcl_collision arm_prob3_kinematics)
