# Experiment files, cells and shards, the resumable runner, a killed `vfsd experiment` run, and the
# regression suites' golden records and verdicts.
vfsd_test(vfsd_sweep_test
  SOURCES experiment_spec_test.cpp cells_test.cpp runner_test.cpp interrupt_test.cpp reports_test.cpp
          regression_test.cpp
  DEPS vfsd_sweep vfsd_problem)
target_include_directories(vfsd_sweep_test PRIVATE ${PROJECT_SOURCE_DIR}/tests)
if(TARGET vfsd)
  target_compile_definitions(vfsd_sweep_test PRIVATE VFSD_BINARY="$<TARGET_FILE:vfsd>")
  add_dependencies(vfsd_sweep_test vfsd)
endif()
