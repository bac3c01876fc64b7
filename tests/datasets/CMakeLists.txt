# datasets_gen: procedural shapes, plane sections, boundary placement, scenario generation, bad input.
# Fixtures are generated on the fly; the CGAL demo meshes are used only when libcgal-demo is installed.
if(TARGET vfsd_datasets OR EXISTS ${PROJECT_SOURCE_DIR}/datasets_gen/CMakeLists.txt)
  vfsd_test(vfsd_datasets_test
    SOURCES shapes_test.cpp slicing_test.cpp boundary_placement_test.cpp scenario_generator_test.cpp
            real_meshes_test.cpp tube_fatness_test.cpp refine_to_size_test.cpp comb_claim_test.cpp
    DEPS vfsd_datasets vfsd_problem vfsd_methods vfsd_metrics)
  # The bad-input tests also run the tool for its exit code.
  add_dependencies(vfsd_datasets_test vfsd_datasets_tool)
  target_compile_definitions(vfsd_datasets_test PRIVATE VFSD_DATASETS_TOOL="$<TARGET_FILE:vfsd_datasets_tool>")
endif()
