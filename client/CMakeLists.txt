# The `parapath` CLI (design.md section 3). Subcommands run over a
# PlannerBackend (client/cli/planner_backend.h); the embedded backend plans
# in-process, and a server-backed one can slot in behind the same commands.
find_package(CLI11 CONFIG REQUIRED)

add_library(parapath_cli_lib
  cli/commands.cc
  cli/embedded_backend.cc
)
target_include_directories(parapath_cli_lib PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(parapath_cli_lib
  PUBLIC parapath_convert parapath_core parapath_proto
  PRIVATE parapath_warnings)

add_executable(parapath cli/main.cc)
target_link_libraries(parapath PRIVATE parapath_cli_lib CLI11::CLI11 parapath_warnings)
