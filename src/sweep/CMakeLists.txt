# Experiments (issue 6): experiment files, cells and shards, the resumable runner, its Markdown reports,
# and the deformation report with the one failure policy every command applies. Reports and CSV columns
# come from the metric registry (vfsd_metrics); methods from the caller's factory, which the tool takes
# from the method registry (vfsd_methods, for the space-deformation kind of a method).
vfsd_library(vfsd_sweep
  SOURCES experiment_spec.cpp known_metric_names.cpp cells.cpp runner.cpp reports.cpp deformation_report.cpp
          regression_suite.cpp regression.cpp
  PUBLIC_DEPS vfsd_problem vfsd_metrics vfsd_methods nlohmann_json::nlohmann_json)
# Timings from a Debug build are meaningless: the build type is compiled in and recorded.
set_source_files_properties(runner.cpp PROPERTIES COMPILE_DEFINITIONS "VFSD_BUILD_TYPE=\"${CMAKE_BUILD_TYPE}\"")
