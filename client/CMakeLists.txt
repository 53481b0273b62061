# parapath_client_lib: the C++ client of the parapath.v1.PlannerService service
# (client/planner_client.h), with its scene-id cache.
find_package(gRPC CONFIG REQUIRED)
find_package(CLI11 CONFIG REQUIRED)

add_library(parapath_client_lib
  credentials.cc
  planner_client.cc
  scene_id_cache.cc
  server_target.cc
)
target_include_directories(parapath_client_lib PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(parapath_client_lib
  PUBLIC parapath_grpc parapath_convert gRPC::grpc++ absl::status absl::statusor
         absl::flat_hash_map
  PRIVATE absl::strings parapath_warnings)

# parapath_render: draws a query's scene, path and CPS as SVG
# (client/render/svg_render.h), from the parapath.v1 messages alone.
# The map drawing (render/map_render.h) embeds the cells as a PNG that
# GraphicsMagick encodes (render/png_image.h; PkgConfig::GraphicsMagickPP is
# core/io's global import).
add_library(parapath_render render/svg_render.cc render/svg_render3.cc render/viewer3d.cc
            render/map_render.cc render/png_image.cc)
target_include_directories(parapath_render PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(parapath_render PUBLIC parapath_proto absl::strings absl::statusor
                      PRIVATE PkgConfig::GraphicsMagickPP parapath_warnings)

# The `parapath` CLI (docs/design.md section 3). Subcommands run over a
# PlannerBackend (client/cli/planner_backend.h): the embedded backend plans
# in-process, the server backend (--server) calls a parapath_server through
# parapath_client_lib.
add_library(parapath_cli_lib
  cli/commands.cc
  cli/commands3.cc
  cli/embedded_backend.cc
  cli/map_backend.cc
  cli/map_commands.cc
  cli/planner3_backend.cc
  ${CMAKE_CURRENT_BINARY_DIR}/three_js.cc
  cli/planner_backend.cc
  cli/server_backend.cc
)
target_include_directories(parapath_cli_lib PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(parapath_cli_lib
  PUBLIC parapath_client_lib parapath_convert parapath_convert_map parapath_core
         parapath_proto
  PRIVATE parapath_render parapath_warnings)

# three.js (tools/viewer, npm) inlined into the CLI for `plan --html`: the
# file's text becomes a string constant at configure time, so the viewer page
# needs no network. Without it (no npm), --html reports how to get it.
set(PARAPATH_THREE_JS "${PROJECT_SOURCE_DIR}/tools/viewer/node_modules/three/build/three.min.js")
set(three_cc "${CMAKE_CURRENT_BINARY_DIR}/three_js.cc")
set(three_text "")
if(EXISTS "${PARAPATH_THREE_JS}")
  file(READ "${PARAPATH_THREE_JS}" three_text)
  set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS "${PARAPATH_THREE_JS}")
else()
  message(STATUS "three.js not found (${PARAPATH_THREE_JS}); parapath plan --html disabled")
endif()
string(LENGTH "${three_text}" three_length)
set(three_body "")
set(offset 0)
while(offset LESS three_length)
  string(SUBSTRING "${three_text}" ${offset} 16000 piece)
  string(APPEND three_body "    R\"PPTHREE(${piece})PPTHREE\"\n")
  math(EXPR offset "${offset} + 16000")
endwhile()
file(WRITE "${three_cc}.tmp"
  "// Generated from ${PARAPATH_THREE_JS} by client/CMakeLists.txt.\n"
  "#include <string>\n#include \"client/cli/commands3.h\"\n"
  "namespace parapath::cli {\nconst std::string& ThreeJsSource() {\n"
  "  static const std::string* const kText = new std::string(\"\"\n${three_body}  );\n"
  "  return *kText;\n}\n}  // namespace parapath::cli\n")
file(COPY_FILE "${three_cc}.tmp" "${three_cc}" ONLY_IF_DIFFERENT)

add_executable(parapath cli/main.cc)
target_link_libraries(parapath PRIVATE parapath_cli_lib CLI11::CLI11 parapath_build_info
                      parapath_warnings)

add_subdirectory(python)  # parapath_python_stubs: build/python/ for client/python/
