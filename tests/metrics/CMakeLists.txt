set(metrics_test_sources
  volume_test.cpp self_intersections_test.cpp region_checks_test.cpp surface_distortion_test.cpp
  field_distortion_test.cpp vfsd_space_map_test.cpp metric_registry_test.cpp hausdorff_metric_test.cpp
  static_contact_test.cpp fold_attribution_test.cpp mesh_quantities_test.cpp
  refined_folds_test.cpp)
set(metrics_test_deps vfsd_metrics vfsd_problem CGAL::CGAL)
if(TARGET OpenVDB::openvdb)
  # Reads the .vdb export back with OpenVDB: the tests' only OpenVDB translation unit (~40 s to compile).
  list(APPEND metrics_test_sources vdb_export_test.cpp)
  list(APPEND metrics_test_deps OpenVDB::openvdb)
endif()
vfsd_test(vfsd_metrics_test SOURCES ${metrics_test_sources} DEPS ${metrics_test_deps})
target_include_directories(vfsd_metrics_test PRIVATE ${PROJECT_SOURCE_DIR}/tests)
