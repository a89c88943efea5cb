# Real plugins for the loader tests, kept out of build/lib so that users never see them.
set(STAR_TEST_PLUGIN_DIR ${CMAKE_BINARY_DIR}/test-plugins)
foreach(plugin greeter_plugin bad_abi_plugin other_interface_plugin no_export_plugin
               behaviour_component)
  add_library(startest_${plugin} MODULE plugins/${plugin}.cpp)
  target_link_libraries(startest_${plugin} PRIVATE star_framework)
  set_target_properties(startest_${plugin} PROPERTIES
    LIBRARY_OUTPUT_DIRECTORY ${STAR_TEST_PLUGIN_DIR})
endforeach()

add_executable(framework_tests
  test_clock_timing.cpp
  test_config.cpp
  test_configurator.cpp
  test_lifecycle.cpp
  test_plugins.cpp
  test_public_headers.cpp
  test_star_deploy.cpp
  test_status.cpp
  test_topics.cpp
  test_wait_slot.cpp)
# Framework/src: the configurator's unit tests reach its internal header.
target_include_directories(framework_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}
                           ${CMAKE_SOURCE_DIR}/test/common ${CMAKE_SOURCE_DIR}/Framework/src)
target_link_libraries(framework_tests PRIVATE star_framework GTest::gmock GTest::gtest_main)
target_compile_definitions(framework_tests PRIVATE
  STAR_TEST_PLUGIN_DIR="${STAR_TEST_PLUGIN_DIR}"
  STAR_BUILD_LIB_DIR="${CMAKE_BINARY_DIR}/lib"
  STAR_SOURCE_DIR="${CMAKE_SOURCE_DIR}"
  STAR_DEPLOY_BIN="$<TARGET_FILE:star-deploy>")
add_dependencies(framework_tests star-deploy example_ticker example_printer
  startest_greeter_plugin startest_bad_abi_plugin startest_other_interface_plugin
  startest_no_export_plugin startest_behaviour_component)

include(GoogleTest)
gtest_discover_tests(framework_tests
  PROPERTIES LABELS framework
  DISCOVERY_TIMEOUT 60)
