# The repository's scripts (issue 19): scripts/run.sh then scripts/test.sh, in the README's order,
# still configure and run the tests (real CMake and ctest on a stand-in project; a few seconds).
add_test(NAME scripts_run_then_test_order
         COMMAND bash "${CMAKE_CURRENT_SOURCE_DIR}/script_order_test.sh" "${PROJECT_SOURCE_DIR}")
set_tests_properties(scripts_run_then_test_order PROPERTIES LABELS scripts TIMEOUT 120)
