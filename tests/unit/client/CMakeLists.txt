# Tests of the C++ client library and the CLI's server backend, against an
# in-process fake of the PlannerService service (no real server needed).
add_library(parapath_fake_planner STATIC fake_planner.cc)
target_link_libraries(parapath_fake_planner
  PUBLIC parapath_grpc absl::synchronization absl::flat_hash_map absl::time
  PRIVATE absl::strings parapath_warnings)
target_include_directories(parapath_fake_planner PUBLIC ${PROJECT_SOURCE_DIR})

parapath_test(scene_id_cache_test.cc LIBS parapath_client_lib parapath_convert)
parapath_test(planner_client_test.cc LIBS parapath_client_lib parapath_fake_planner)
parapath_test(server_backend_test.cc LIBS parapath_cli_lib parapath_fake_planner)
parapath_test(server_target_test.cc LIBS parapath_client_lib)
parapath_test(server_options_test.cc LIBS parapath_cli_lib)
