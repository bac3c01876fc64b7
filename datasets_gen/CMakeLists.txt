# datasets_gen: the paper's procedural shapes, CGAL's data meshes, a subdivision size series and the
# scenario generator (plane sections → boundary polygons on the surface). CGAL stays in two TUs:
# mesh_checks.cpp and slicing.cpp.
vfsd_library(vfsd_datasets
  SOURCES shapes.cpp mesh_checks.cpp slicing.cpp boundary_placement.cpp generator_spec.cpp
          scenario_generator.cpp real_meshes.cpp scaling_series.cpp refine_to_size.cpp central_placement.cpp
  PUBLIC_DEPS vfsd_problem vfsd_mesh_io
  PRIVATE_DEPS CGAL::CGAL nlohmann_json::nlohmann_json)
# Headers are included as "datasets_gen/...".
target_include_directories(vfsd_datasets PUBLIC ${PROJECT_SOURCE_DIR})

add_executable(vfsd_datasets_tool main.cpp)
target_link_libraries(vfsd_datasets_tool PRIVATE vfsd_datasets CLI11::CLI11 nlohmann_json::nlohmann_json)
vfsd_target_settings(vfsd_datasets_tool)
set_target_properties(vfsd_datasets_tool PROPERTIES OUTPUT_NAME vfsd_datasets
                      RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
