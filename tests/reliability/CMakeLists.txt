# Issue 9: reliability under hostile inputs and numerical extremes, no hidden global state, the fuzz
# corpora and findings replayed, and the bad-input catalogue of tests/data/bad/ through the built `vfsd`.
if(NOT TARGET vfsd)
  message(STATUS "vfsd: apps module skipped; vfsd_reliability_test not built")
  return()
endif()
set(reliability_sources extremes_test.cpp concurrency_test.cpp finite_output_test.cpp bad_inputs_test.cpp
                        fuzz_replay_test.cpp)
# The libraries only (methods from the registry, require_finite_json from the experiments module); the
# tool itself is run as a binary.
set(reliability_deps vfsd_problem vfsd_methods vfsd_sweep)
vfsd_test(vfsd_reliability_test SOURCES ${reliability_sources} DEPS ${reliability_deps} LABELS reliability)
target_include_directories(vfsd_reliability_test PRIVATE ${PROJECT_SOURCE_DIR}/tests ${PROJECT_SOURCE_DIR}/tests/fuzz)
target_compile_definitions(vfsd_reliability_test PRIVATE VFSD_BINARY="$<TARGET_FILE:vfsd>")
add_dependencies(vfsd_reliability_test vfsd)
