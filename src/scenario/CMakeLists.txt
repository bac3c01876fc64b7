# JSON scenario files (docs/design.md "Scenario file") and the shared paper-style cylinder scenario;
# nlohmann-json stays private.
vfsd_library(vfsd_scenario
  SOURCES scenario.cpp paper_cylinder.cpp
  PUBLIC_DEPS vfsd_core Eigen3::Eigen
  PRIVATE_DEPS nlohmann_json::nlohmann_json)

# Scenario -> Problem (mesh loading, controls, classification).
vfsd_library(vfsd_problem
  SOURCES problem_builder.cpp
  PUBLIC_DEPS vfsd_scenario vfsd_deform vfsd_mesh_io)
