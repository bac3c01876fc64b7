vfsd_test(vfsd_metrics_test
  SOURCES volume_test.cpp self_intersections_test.cpp region_checks_test.cpp surface_distortion_test.cpp
          field_distortion_test.cpp vfsd_space_map_test.cpp metric_registry_test.cpp hausdorff_metric_test.cpp
          static_contact_test.cpp fold_attribution_test.cpp mesh_quantities_test.cpp
          refined_folds_test.cpp
  DEPS vfsd_metrics vfsd_problem CGAL::CGAL)
target_include_directories(vfsd_metrics_test PRIVATE ${PROJECT_SOURCE_DIR}/tests)
