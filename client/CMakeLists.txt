# parapath_client_lib: the C++ client of the parapath.v1.Planner service
# (client/planner_client.h), with its scene-id cache.
find_package(gRPC CONFIG REQUIRED)
find_package(OpenSSL REQUIRED)  # SHA-256 of scenes for the scene-id cache.
find_package(CLI11 CONFIG REQUIRED)

add_library(parapath_client_lib
  credentials.cc
  planner_client.cc
  scene_id_cache.cc
)
target_include_directories(parapath_client_lib PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(parapath_client_lib
  PUBLIC parapath_grpc parapath_convert gRPC::grpc++ absl::status absl::statusor
         absl::synchronization absl::flat_hash_map
  PRIVATE OpenSSL::Crypto absl::strings parapath_warnings)

# parapath_render: draws a query's scene, path and CPS as SVG
# (client/render/svg_render.h), from the parapath.v1 messages alone.
add_library(parapath_render render/svg_render.cc)
target_include_directories(parapath_render PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(parapath_render PUBLIC parapath_proto PRIVATE parapath_warnings)

# The `parapath` CLI (design.md section 3). Subcommands run over a
# PlannerBackend (client/cli/planner_backend.h): the embedded backend plans
# in-process, the server backend (--server) calls a parapath_server through
# parapath_client_lib.
add_library(parapath_cli_lib
  cli/commands.cc
  cli/embedded_backend.cc
  cli/planner_backend.cc
  cli/server_backend.cc
)
target_include_directories(parapath_cli_lib PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(parapath_cli_lib
  PUBLIC parapath_client_lib parapath_convert parapath_core parapath_proto
  PRIVATE parapath_render parapath_warnings)

add_executable(parapath cli/main.cc)
target_link_libraries(parapath PRIVATE parapath_cli_lib CLI11::CLI11 parapath_warnings)

add_subdirectory(python)  # parapath_python_stubs: build/python/ for client/python/
