# JSON scenario files (DESIGN.md, "Scenario file"); nlohmann-json stays private.
vfsd_library(vfsd_scenario
  SOURCES scenario.cpp
  PUBLIC_DEPS vfsd_core Eigen3::Eigen
  PRIVATE_DEPS nlohmann_json::nlohmann_json)

# Scenario -> Problem (mesh loading, controls, classification).
vfsd_library(vfsd_problem
  SOURCES problem_builder.cpp
  PUBLIC_DEPS vfsd_scenario vfsd_deform vfsd_mesh_io)
