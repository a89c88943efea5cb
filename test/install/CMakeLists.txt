# The installed framework as a user of another repository meets it (label install): the
# example project built against a temporary prefix and its deployment run, the Debian package
# built and checked, and the docs showing the example's files as they are.
add_test(NAME install.example_builds_and_runs_against_the_prefix
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/example_against_prefix.sh ${CMAKE_BINARY_DIR}
          ${CMAKE_SOURCE_DIR})
add_test(NAME install.deb_package_checked_not_installed
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/deb_package.sh ${CMAKE_BINARY_DIR} ${PROJECT_VERSION})
add_test(NAME install.framework_md_shows_the_example_verbatim
  COMMAND ${STAR_DEBIAN_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/check_doc_examples.py ${CMAKE_SOURCE_DIR})
set_tests_properties(install.example_builds_and_runs_against_the_prefix
  install.deb_package_checked_not_installed install.framework_md_shows_the_example_verbatim
  PROPERTIES LABELS install TIMEOUT 600)
