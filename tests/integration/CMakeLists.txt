# Integration tests: real binaries, real inputs.

# The `parapath` CLI in embedded mode and, with --server, against a
# parapath_server subprocess.
parapath_test(cli_test.cc LIBS parapath_convert)
target_compile_definitions(cli_test PRIVATE PARAPATH_CLI="$<TARGET_FILE:parapath>"
                           PARAPATH_SERVER="$<TARGET_FILE:parapath_server>")
add_dependencies(cli_test parapath parapath_server)

# PlannerClient against PlannerServers in-process on port 0.
parapath_test(client_test.cc LIBS parapath_client_lib parapath_server_lib)

# OMPL's planar worlds from ../shared/scenes/ompl (skipped when absent).
parapath_test(ompl_worlds_test.cc LIBS parapath_convert parapath_core)
