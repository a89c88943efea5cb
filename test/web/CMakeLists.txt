# Label web: the web view in Debian's chromium (headless, software WebGL) driven by puppeteer-core
# against real deployments (star-deploy in a child process). puppeteer-core and the page's
# libraries come from scripts/setup.sh's npm ci in build/web. One browser at a time: on two
# cores a second one would make the timings of the first meaningless.
find_program(STAR_NODE node PATHS /usr/bin NO_DEFAULT_PATH REQUIRED)
foreach(suite page motion layout security reconnect ros stop jog planning)
  add_test(NAME web.${suite}
    COMMAND ${STAR_NODE} --test --test-reporter=spec ${CMAKE_CURRENT_SOURCE_DIR}/${suite}.test.mjs)
  set_tests_properties(web.${suite} PROPERTIES
    LABELS web RUN_SERIAL TRUE TIMEOUT 600
    ENVIRONMENT "STAR_SOURCE_DIR=${CMAKE_SOURCE_DIR};STAR_BUILD_DIR=${CMAKE_BINARY_DIR};STAR_CFG_PATH=${CMAKE_SOURCE_DIR}/cfg:${CMAKE_SOURCE_DIR}/urdf;STAR_PLUGIN_PATH=${CMAKE_BINARY_DIR}/lib")
endforeach()
# The view over ROS also needs the master that test-all starts.
set_tests_properties(web.ros PROPERTIES LABELS "web;ros")
# Stop under races and load is a safety property as much as a page's.
set_tests_properties(web.stop PROPERTIES LABELS "web;safety")
