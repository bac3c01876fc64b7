# The experiment runner (issue 6): experiment files, cells and shards, the resumable runner and its
# Markdown reports. It knows no method or metric (the `vfsd` tool passes factories), so it does not
# depend on vfsd_app_lib, vfsd_baselines or vfsd_metrics.
vfsd_library(vfsd_experiments
  SOURCES experiment_spec.cpp cells.cpp runner.cpp reports.cpp
  PUBLIC_DEPS vfsd_problem nlohmann_json::nlohmann_json)
# Timings from a Debug build are meaningless: the build type is compiled in and recorded.
set_source_files_properties(runner.cpp PROPERTIES COMPILE_DEFINITIONS "VFSD_BUILD_TYPE=\"${CMAKE_BUILD_TYPE}\"")
