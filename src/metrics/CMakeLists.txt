# Metrics (docs/design.md "Report (JSON) keys", docs/extending.md "Adding a metric"): the computations
# (CGAL volume, self-intersections and Hausdorff distance: volume.cpp, self_intersections.cpp,
# hausdorff_metric.cpp and static_contact.cpp, the only CGAL translation units; OpenVDB field distortion
# and the .vdb export of vdb_export.h: field_distortion.cpp, the only OpenVDB one; Eigen-only region
# checks and surface distortion), one *_metric.cpp per metric
# declaring its keys, columns and summary, and the registry that lists them.
set(metrics_sources
  volume.cpp self_intersections.cpp region_checks.cpp surface_distortion.cpp vfsd_space_map.cpp
  metric_registry.cpp volume_metric.cpp self_intersections_metric.cpp surface_distortion_metric.cpp
  field_distortion_metric.cpp region_checks_metric.cpp reference_error_metric.cpp hausdorff_metric.cpp
  static_contact.cpp static_contact_metric.cpp fold_attribution.cpp attribution_metric.cpp
  mesh_quantities.cpp vdb_export.cpp)
set(metrics_private_deps CGAL::CGAL)
if(TARGET OpenVDB::openvdb)
  list(APPEND metrics_sources field_distortion.cpp)
  list(APPEND metrics_private_deps OpenVDB::openvdb)
else()
  message(STATUS "vfsd: OpenVDB not found; field distortion and level-set volumes are reported as null")
  list(APPEND metrics_sources field_distortion_unavailable.cpp)
endif()

vfsd_library(vfsd_metrics
  SOURCES ${metrics_sources}
  PUBLIC_DEPS vfsd_mesh vfsd_deform nlohmann_json::nlohmann_json
  PRIVATE_DEPS ${metrics_private_deps} TBB::tbb)

if(VFSD_SANITIZE AND TARGET OpenVDB::openvdb)
  # The sanitizer subset (scripts/test.sh --sanitize-subset, run by CI) compiles this OpenVDB translation
  # unit uninstrumented: under ASan it was the subset's longest compile (171 s at -O1, against 86 s without
  # sanitizers at -O2), and its own code is a thin layer over OpenVDB's voxel loops. The metric still runs
  # in the subset's tests; its inputs are checked by the instrumented code that calls it.
  set_source_files_properties(field_distortion.cpp PROPERTIES COMPILE_OPTIONS "-fno-sanitize=all")
endif()
