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

# scripts/slurm/submit.sh on a single-node Slurm cluster the test starts (issue 22): a 4-shard run with
# one task cancelled midway and finished by --resume equals a one-process run. Skipped (exit 77) when
# not root or without Debian's slurm-wlm and munge. About 25 s.
add_test(NAME scripts_slurm_submit
         COMMAND bash "${CMAKE_CURRENT_SOURCE_DIR}/slurm_submit_test.sh" "${PROJECT_SOURCE_DIR}" "$<TARGET_FILE:vfsd>")
set_tests_properties(scripts_slurm_submit PROPERTIES LABELS scripts TIMEOUT 180 SKIP_RETURN_CODE 77)

# Progress lines on a terminal only (issue 22): piped `vfsd experiment` / `vfsd deform` write none,
# the same experiment on a pseudo-terminal does. A few seconds.
add_test(NAME scripts_progress_pipe
         COMMAND bash "${CMAKE_CURRENT_SOURCE_DIR}/progress_pipe_test.sh" "${PROJECT_SOURCE_DIR}" "$<TARGET_FILE:vfsd>")
set_tests_properties(scripts_progress_pipe PROPERTIES LABELS scripts TIMEOUT 120)
