# The set-up check (scripts/check-packages.py): a package missing from setup.sh's list fails it.
# test-all.sh runs the check itself over every build folder once they all exist.
add_test(NAME setup.check_names_a_package_missing_from_setup
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/check_catches_missing_package.sh ${CMAKE_SOURCE_DIR}
          ${CMAKE_BINARY_DIR})
set_tests_properties(setup.check_names_a_package_missing_from_setup PROPERTIES LABELS setup
  TIMEOUT 600)

# The function-length check (scripts/check-function-length.py) reads C++ as it should: literals,
# comments and preprocessor lines do not count, constructors, operators and lambdas do.
# test-all.sh runs the check itself over the tree, first.
add_test(NAME setup.function_length_check_reads_cpp
  COMMAND python3 ${CMAKE_CURRENT_SOURCE_DIR}/check_function_length_reads_cpp.py
          ${CMAKE_SOURCE_DIR})
set_tests_properties(setup.function_length_check_reads_cpp PROPERTIES LABELS setup TIMEOUT 60)
