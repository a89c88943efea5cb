# The set-up check (scripts/check-packages.py): a package missing from setup.sh's list fails it.
# test-all.sh runs the check itself over every build folder once they all exist.
add_test(NAME setup.check_names_a_package_missing_from_setup
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/check_catches_missing_package.sh ${CMAKE_SOURCE_DIR}
          ${CMAKE_BINARY_DIR})
set_tests_properties(setup.check_names_a_package_missing_from_setup PROPERTIES LABELS setup
  TIMEOUT 600)
