# Google Benchmark suites (docs/design.md "Code conventions" R11). One executable; add a suite's source to
# bench_sources.
# (Issue-5 session note: the uncommitted baselines lines were accidentally overwritten and restored
# from build-baselines/experiments/bench: baselines_bench.cpp with vfsd_baselines + vfsd_problem.)
set(bench_sources main.cpp vfsd_bench.cpp)  # VFSD field, path line, whole deformation (issue 6)
list(APPEND bench_sources kernel_bench.cpp)  # issue 8: FMA peak, kernel GFLOP/s, 50k bend, scaling
list(APPEND bench_sources fma_peak.cpp)  # issue 21: the FMA loops over Highway, once per SIMD target
set_source_files_properties(kernel_bench.cpp PROPERTIES COMPILE_OPTIONS "-fopenmp-simd;-fno-trapping-math")
if(TARGET vfsd_metrics)
  list(APPEND bench_sources metrics_bench.cpp)
endif()
if(TARGET vfsd_baselines)
  list(APPEND bench_sources baselines_bench.cpp)
endif()
if(TARGET vfsd_gpu)
  list(APPEND bench_sources gpu_bench.cpp)
endif()
if(bench_sources)
  add_executable(vfsd_bench ${bench_sources})
  target_link_libraries(vfsd_bench PRIVATE benchmark::benchmark vfsd_core hwy::hwy)
  # fma_peak.cpp names itself to Highway's foreach_target.h by its file name.
  target_include_directories(vfsd_bench PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  if(TARGET vfsd_metrics)
    target_link_libraries(vfsd_bench PRIVATE vfsd_metrics)
  endif()
  if(TARGET vfsd_baselines)
    target_link_libraries(vfsd_bench PRIVATE vfsd_baselines vfsd_methods vfsd_problem)
  endif()
  if(TARGET vfsd_gpu)
    # GLSL backend next to the CPU backend (issue 5).
    target_link_libraries(vfsd_bench PRIVATE vfsd_gpu vfsd_problem)
    set_source_files_properties(gpu_bench.cpp PROPERTIES COMPILE_DEFINITIONS
      "VFSD_SOURCE_DIR=\"${PROJECT_SOURCE_DIR}\";VFSD_BUILD_TYPE=\"${CMAKE_BUILD_TYPE}\"")
  endif()
  target_link_libraries(vfsd_bench PRIVATE vfsd_problem)
  # Context recorded in every JSON output: build type and git SHA (docs/design.md "Code conventions" R11).
  get_filename_component(vfsd_bench_real_root ${PROJECT_SOURCE_DIR}/CMakeLists.txt REALPATH)
  get_filename_component(vfsd_bench_real_root ${vfsd_bench_real_root} DIRECTORY)
  execute_process(COMMAND git -C ${vfsd_bench_real_root} rev-parse --short HEAD OUTPUT_VARIABLE vfsd_bench_sha
                  OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
  if(NOT vfsd_bench_sha)
    set(vfsd_bench_sha unknown)
  endif()
  target_compile_definitions(vfsd_bench PRIVATE VFSD_BENCH_BUILD_TYPE="${CMAKE_BUILD_TYPE}"
                             VFSD_BENCH_GIT_SHA="${vfsd_bench_sha}" VFSD_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  vfsd_target_settings(vfsd_bench)
  set_target_properties(vfsd_bench PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
endif()
