# The repository's scripts (issue 19): scripts/run.sh then scripts/test.sh, in the README's order,
# still configure and run the tests (real CMake and ctest on a stand-in project; a few seconds).
add_test(NAME scripts_run_then_test_order
         COMMAND bash "${CMAKE_CURRENT_SOURCE_DIR}/script_order_test.sh" "${PROJECT_SOURCE_DIR}")
set_tests_properties(scripts_run_then_test_order PROPERTIES LABELS scripts TIMEOUT 120)

# experiments/analysis/html_report.py (issue 22): the page of a tiny experiment is well-formed,
# self-contained and holds every cell (about 10 s; skipped without matplotlib for /usr/bin/python3).
if(TARGET vfsd AND EXISTS /usr/bin/python3)
  add_test(NAME scripts_html_report
           COMMAND /usr/bin/python3 "${CMAKE_CURRENT_SOURCE_DIR}/html_report_test.py" "$<TARGET_FILE:vfsd>"
                   "${PROJECT_SOURCE_DIR}")
  set_tests_properties(scripts_html_report PROPERTIES LABELS scripts TIMEOUT 300 SKIP_RETURN_CODE 77)
endif()
