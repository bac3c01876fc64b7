# GLSL backend: context factory, program errors, GPU-vs-CPU parity, chunking (issue 5); Jacobian normals (issue 18).
if(NOT TARGET vfsd_gpu)
  return()
endif()
vfsd_test(vfsd_gpu_test
  SOURCES glsl_deformer_test.cpp glsl_jacobian_normals_test.cpp path_line_status_test.cpp
  DEPS vfsd_gpu vfsd_problem
  LABELS gpu)
target_include_directories(vfsd_gpu_test PRIVATE ${PROJECT_SOURCE_DIR}/tests)
