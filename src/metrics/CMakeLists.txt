# Metrics (DESIGN.md "Report keys"): CGAL volume and self-intersections (volume.cpp,
# self_intersections.cpp: the only CGAL translation units), OpenVDB field distortion
# (field_distortion.cpp: the only OpenVDB translation unit), Eigen-only region checks and
# surface distortion, and the report that ties them together.
set(metrics_sources
  volume.cpp self_intersections.cpp region_checks.cpp surface_distortion.cpp vfsd_space_map.cpp report.cpp)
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
