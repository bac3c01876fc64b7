# The `vfsd` tool: thin, parses arguments, calls the libraries, writes results. Its commands need the
# method and metric registries and the experiment runner (deformation reports, the failure policy);
# the renderer is optional and contributes `vfsd render` with VFSD_HAVE_RENDER.
set(app_sources command.cpp cmd_deform.cpp cmd_regions.cpp cmd_info.cpp cmd_metrics.cpp cmd_compare.cpp
                cmd_experiment.cpp cmd_regress.cpp extra_commands.cpp stop_signal.cpp)
set(app_deps vfsd_problem vfsd_deform vfsd_mesh_io vfsd_metrics vfsd_methods vfsd_sweep
             CLI11::CLI11 nlohmann_json::nlohmann_json)
set(app_defs "")
if(TARGET vfsd_render)
  list(APPEND app_sources cmd_render.cpp)
  list(APPEND app_deps vfsd_render)
  list(APPEND app_defs VFSD_HAVE_RENDER)
endif()

# vfsd deform --central auto places a central boundary by the scenario generator's plane slicing.
if(EXISTS ${PROJECT_SOURCE_DIR}/datasets_gen/CMakeLists.txt)
  list(APPEND app_deps vfsd_datasets)
  list(APPEND app_defs VFSD_HAVE_DATASETS)
endif()

add_library(vfsd_app_lib STATIC ${app_sources})
target_include_directories(vfsd_app_lib PUBLIC ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(vfsd_app_lib PUBLIC ${app_deps})
target_compile_definitions(vfsd_app_lib PUBLIC ${app_defs})
vfsd_target_settings(vfsd_app_lib)

add_executable(vfsd main.cpp)
target_link_libraries(vfsd PRIVATE vfsd_app_lib)
# bin/vfsd of this project's build folder (scripts and docs use build/bin/vfsd), set on the target so a
# parent project's output folders stay its own.
set_target_properties(vfsd PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
vfsd_target_settings(vfsd)
