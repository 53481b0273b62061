# Benchmark programs (they print numbers; nothing here asserts a time).
find_package(benchmark CONFIG REQUIRED)

add_executable(kernel_benchmark kernel_benchmark.cc)
target_link_libraries(kernel_benchmark PRIVATE parapath_core parapath_convert
                      benchmark::benchmark parapath_warnings)
target_compile_definitions(kernel_benchmark PRIVATE
  PARAPATH_SHARED_SCENES="${PARAPATH_SHARED_SCENES}")
set_target_properties(kernel_benchmark PROPERTIES
  RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/tests)

# SHORTEST mapped lazily against the full CPS: scaling with the scene's size
# for a local query, and OMPL's planar worlds.
add_executable(shortest_benchmark shortest_benchmark.cc)
target_link_libraries(shortest_benchmark PRIVATE parapath_core parapath_convert
                      benchmark::benchmark parapath_warnings)
target_compile_definitions(shortest_benchmark PRIVATE
  PARAPATH_SHARED_SCENES="${PARAPATH_SHARED_SCENES}")
set_target_properties(shortest_benchmark PROPERTIES
  RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/tests)

# Mapping time against edges x slices (CSV for scripts/bench_charts.py).
add_executable(cost_model cost_model.cc)
target_link_libraries(cost_model PRIVATE parapath_core parapath_warnings)
set_target_properties(cost_model PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/tests)

# Geometry Mapping against CPS sampling, on the shared OMPL worlds.
add_executable(brute_force_comparison brute_force_comparison.cc)
target_link_libraries(brute_force_comparison PRIVATE parapath_core parapath_convert
                      parapath_warnings)
target_compile_definitions(brute_force_comparison PRIVATE
  PARAPATH_SHARED_SCENES="${PARAPATH_SHARED_SCENES}")
set_target_properties(brute_force_comparison PROPERTIES
  RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/tests)

# Parapath against OMPL's RRT-Connect on the same worlds and queries; only when
# OMPL is installed (Debian libompl-dev; scripts/install-deps.sh).
find_package(ompl CONFIG QUIET)
if(ompl_FOUND OR OMPL_FOUND)
  # Link libompl alone: Debian's omplConfig.cmake also lists the Boost -dev
  # .so links and ODE, which libompl-dev does not pull in; libompl.so names
  # its runtime Boost libraries itself.
  list(GET OMPL_LIBRARIES 0 PARAPATH_OMPL_LIBRARY)
  add_executable(ompl_comparison ompl_comparison.cc)
  target_include_directories(ompl_comparison SYSTEM PRIVATE ${OMPL_INCLUDE_DIRS})
  target_link_libraries(ompl_comparison PRIVATE parapath_core parapath_convert
                        ${PARAPATH_OMPL_LIBRARY} parapath_warnings)
  target_compile_definitions(ompl_comparison PRIVATE
    PARAPATH_SHARED_SCENES="${PARAPATH_SHARED_SCENES}")
  set_target_properties(ompl_comparison PROPERTIES
    RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/tests)
  # G1 chains against RRT-Connect, with and without its simplifier.
  add_executable(chain_vs_ompl chain_vs_ompl.cc)
  target_include_directories(chain_vs_ompl SYSTEM PRIVATE ${OMPL_INCLUDE_DIRS})
  target_link_libraries(chain_vs_ompl PRIVATE parapath_core parapath_convert
                        ${PARAPATH_OMPL_LIBRARY} parapath_warnings)
  target_compile_definitions(chain_vs_ompl PRIVATE
    PARAPATH_SHARED_SCENES="${PARAPATH_SHARED_SCENES}")
  set_target_properties(chain_vs_ompl PROPERTIES
    RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/tests)
else()
  message(STATUS "OMPL not found (apt-get install libompl-dev): "
                 "ompl_comparison and chain_vs_ompl are not built")
endif()

# parapath_loadgen: closed-loop PlanPath load against parapath_server (which it
# starts itself unless given --target).
find_package(gRPC CONFIG REQUIRED)
find_package(CLI11 CONFIG REQUIRED)
add_executable(parapath_loadgen load_generator.cc)
target_link_libraries(parapath_loadgen PRIVATE parapath_grpc parapath_convert
                      gRPC::grpc++ CLI11::CLI11 absl::status absl::strings
                      parapath_warnings)
target_compile_definitions(parapath_loadgen PRIVATE
  PARAPATH_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  PARAPATH_SERVER_BINARY="$<TARGET_FILE:parapath_server>")
add_dependencies(parapath_loadgen parapath_server)
set_target_properties(parapath_loadgen PROPERTIES
  RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/tests)

# ompl3d_worlds: 3D planning on every shared 3D world, FOUND counts checked by
# the brute-force 3D reference, and mapping time per query.
add_executable(ompl3d_worlds worlds3d_benchmark.cc)
target_link_libraries(ompl3d_worlds PRIVATE parapath_reference3 parapath_core
                      parapath_convert parapath_warnings)
target_compile_definitions(ompl3d_worlds PRIVATE
  PARAPATH_SHARED_SCENES="${PARAPATH_SHARED_SCENES}")
set_target_properties(ompl3d_worlds PROPERTIES
  RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/tests)
# A short soak in the test suite: 20,000 PlanPath calls at concurrency 64
# against a parapath_server child process. It asserts only that every call
# succeeds with the first call's answer and that the server's RSS stays within
# 20% + 32 MiB of its value after warm-up (docs/reliability.md, "Load and
# soak"); nothing about time. The long run is a command in that document.
add_test(NAME loadgen_soak_short
         COMMAND parapath_loadgen --concurrency 64 --calls 20000 --warmup 2000
                 --max-rss-growth-percent 20 --max-rss-growth-mib 32)
set_tests_properties(loadgen_soak_short PROPERTIES LABELS soak TIMEOUT 600)

# map_queries: the shared maps' random queries (../shared/maps), imported and
# planned as `parapath plan --map` does, every path checked against the raw
# cells by the independent checker (tests/reference/grid_path_check.h). The
# test runs all 40 queries of each map, and fails when a path touches a cell
# that is not free or a connected query has no path (docs/maps.md).
add_executable(map_queries map_queries.cc)
target_link_libraries(map_queries PRIVATE parapath_cli_lib parapath_reference_map
                      parapath_warnings)
target_compile_definitions(map_queries PRIVATE
  PARAPATH_SHARED_MAPS="${PARAPATH_SHARED_MAPS}")
set_target_properties(map_queries PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/tests)
add_test(NAME map_queries_shared_maps COMMAND map_queries --require-answers)
set_tests_properties(map_queries_shared_maps PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 300)

# The map import: DecodeMapImage, GridToPolygons and the whole LoadMapFile +
# GridToPolygons + Scene::Build, on a synthetic 2000 x 2000 grid and the
# shared maps (../shared/maps, when present).
add_executable(map_import_benchmark map_import_benchmark.cc)
target_link_libraries(map_import_benchmark PRIVATE parapath_io parapath_map parapath_core
                      benchmark::benchmark parapath_warnings)
target_compile_definitions(map_import_benchmark PRIVATE
  PARAPATH_SHARED_MAPS="${PARAPATH_SHARED_MAPS}")
set_target_properties(map_import_benchmark PROPERTIES
  RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/tests)

# A fixed local query in scenes of 1k to 1M edges, and the robot radius on a
# map-like scene (tests/big_scenes.h).
add_executable(scaling_benchmark scaling_benchmark.cc)
target_link_libraries(scaling_benchmark PRIVATE parapath_core benchmark::benchmark
                      parapath_warnings)
set_target_properties(scaling_benchmark PROPERTIES
  RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/tests)

# Chain planning time per query on big synthetic scenes and the OMPL worlds.
add_executable(chain_timing chain_timing.cc)
target_link_libraries(chain_timing PRIVATE parapath_core parapath_convert
                      parapath_warnings)
target_compile_definitions(chain_timing PRIVATE
  PARAPATH_SHARED_SCENES="${PARAPATH_SHARED_SCENES}")
set_target_properties(chain_timing PROPERTIES
  RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/tests)
