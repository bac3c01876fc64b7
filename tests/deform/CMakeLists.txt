vfsd_test(vfsd_deform_test
  SOURCES regions_test.cpp controls_test.cpp integrator_test.cpp preflight_test.cpp vfsd_deformer_test.cpp
          lane_driver_test.cpp reference_error_test.cpp problem_field_test.cpp vfsd_front_test.cpp
          refinement_test.cpp jacobian_normals_test.cpp central_boundary_test.cpp
  DEPS vfsd_problem vfsd_metrics)
target_include_directories(vfsd_deform_test PRIVATE ${PROJECT_SOURCE_DIR}/tests)
