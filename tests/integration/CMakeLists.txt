# Integration tests: real binaries, real inputs.

# The `parapath` CLI in embedded mode.
parapath_test(cli_test.cc LIBS parapath_convert)
target_compile_definitions(cli_test PRIVATE PARAPATH_CLI="$<TARGET_FILE:parapath>")
add_dependencies(cli_test parapath)

# OMPL's planar worlds from ../shared/scenes/ompl (skipped when absent).
parapath_test(ompl_worlds_test.cc LIBS parapath_convert parapath_core)
