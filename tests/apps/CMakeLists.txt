# End-to-end tests of the `vfsd` tool: exit codes, messages, outputs.
vfsd_test(vfsd_cli_test SOURCES cli_test.cpp DEPS vfsd_core vfsd_scenario)
target_compile_definitions(vfsd_cli_test PRIVATE VFSD_BINARY="$<TARGET_FILE:vfsd>")
add_dependencies(vfsd_cli_test vfsd)

# `vfsd regress` (issue 19): golden records, verdicts and exit codes through the binary.
vfsd_test(vfsd_regress_cli_test SOURCES regress_cli_test.cpp DEPS vfsd_core)
target_compile_definitions(vfsd_regress_cli_test PRIVATE VFSD_BINARY="$<TARGET_FILE:vfsd>")
add_dependencies(vfsd_regress_cli_test vfsd)

# `vfsd render` through the binary (only where the renderer is built).
if(TARGET vfsd_render)
  vfsd_test(vfsd_render_cli_test SOURCES render_cli_test.cpp DEPS vfsd_core LABELS render)
  target_compile_definitions(vfsd_render_cli_test PRIVATE VFSD_BINARY="$<TARGET_FILE:vfsd>")
  add_dependencies(vfsd_render_cli_test vfsd)
endif()
