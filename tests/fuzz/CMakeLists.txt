# libFuzzer targets (issue 9): a standalone CMake project built with clang-14 by scripts/fuzz.sh, so the
# main (GCC) build is untouched. Each target links only the project sources it exercises, instrumented
# with -fsanitize=fuzzer-no-link + ASan + UBSan.
#
#   CC=clang-14 CXX=clang++-14 cmake -S tests/fuzz -B build-fuzz && cmake --build build-fuzz
#
# Targets: fuzz_mesh_reader (OFF/OBJ/PLY/STL through vfsd::read_mesh), fuzz_scenario
# (vfsd::parse_scenario), fuzz_experiment (vfsd::sweep::parse_experiment, when src/sweep exists).
cmake_minimum_required(VERSION 3.20)
project(vfsd_fuzz LANGUAGES C CXX)

if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "vfsd_fuzz: libFuzzer needs clang (configure with CXX=clang++-14); got ${CMAKE_CXX_COMPILER_ID}")
endif()
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE RelWithDebInfo CACHE STRING "Build type" FORCE)
endif()

get_filename_component(VFSD_ROOT ${CMAKE_CURRENT_SOURCE_DIR}/../.. ABSOLUTE)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(nlohmann_json 3 REQUIRED)
set(CGAL_DO_NOT_WARN_ABOUT_CMAKE_BUILD_TYPE TRUE)
find_package(CGAL REQUIRED)

set(VFSD_FUZZ_SAN -fsanitize=address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer)

# Project code under test: instrumented for coverage (fuzzer-no-link) and sanitizers.
function(vfsd_fuzz_library name)
  add_library(${name} STATIC ${ARGN})
  target_include_directories(${name} PUBLIC ${VFSD_ROOT}/src)
  target_compile_features(${name} PUBLIC cxx_std_20)
  target_compile_options(${name} PRIVATE -fsanitize=fuzzer-no-link ${VFSD_FUZZ_SAN})
  target_link_libraries(${name} PUBLIC Eigen3::Eigen nlohmann_json::nlohmann_json)
endfunction()

vfsd_fuzz_library(vfsd_fuzz_mesh
  ${VFSD_ROOT}/src/core/atomic_file.cpp ${VFSD_ROOT}/src/mesh/mesh.cpp ${VFSD_ROOT}/src/mesh/validate.cpp
  ${VFSD_ROOT}/src/mesh/builtin.cpp ${VFSD_ROOT}/src/mesh/io.cpp)  # io.cpp's load_mesh takes builtin: specs
target_link_libraries(vfsd_fuzz_mesh PRIVATE CGAL::CGAL)
vfsd_fuzz_library(vfsd_fuzz_scenario ${VFSD_ROOT}/src/scenario/scenario.cpp)

function(vfsd_fuzzer name)
  add_executable(${name} ${name}.cpp)
  target_compile_options(${name} PRIVATE -fsanitize=fuzzer ${VFSD_FUZZ_SAN})
  target_link_options(${name} PRIVATE -fsanitize=fuzzer ${VFSD_FUZZ_SAN})
  target_link_libraries(${name} PRIVATE ${ARGN})
  set_target_properties(${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
endfunction()

vfsd_fuzzer(fuzz_mesh_reader vfsd_fuzz_mesh)
vfsd_fuzzer(fuzz_scenario vfsd_fuzz_scenario)

# The experiment parser belongs to src/sweep (issue 6); the target is built when that exists.
if(EXISTS ${VFSD_ROOT}/src/sweep/experiment_spec.cpp)
  # The metric names come from the metric registry in the main build (src/sweep/known_metric_names.cpp);
  # here from fuzz_metric_names.cpp, so the parser is fuzzed without compiling the metrics.
  vfsd_fuzz_library(vfsd_fuzz_experiment ${VFSD_ROOT}/src/sweep/experiment_spec.cpp
                    ${CMAKE_CURRENT_SOURCE_DIR}/fuzz_metric_names.cpp)
  vfsd_fuzzer(fuzz_experiment vfsd_fuzz_experiment)
else()
  message(STATUS "vfsd_fuzz: src/sweep/experiment_spec.cpp not found; fuzz_experiment not built")
endif()
