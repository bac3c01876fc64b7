vfsd_test(vfsd_baselines_test
  SOURCES laplacian_operators_test.cpp polyharmonic_deformer_test.cpp lse_deformer_test.cpp cgal_arap_test.cpp
          constraint_split_test.cpp rigid_handle_deformer_test.cpp kelvinlet_test.cpp
          sparse_cholesky_test.cpp
  DEPS vfsd_baselines vfsd_problem)
target_include_directories(vfsd_baselines_test PRIVATE ${PROJECT_SOURCE_DIR}/tests)
