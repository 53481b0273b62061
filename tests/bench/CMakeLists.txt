# Benchmark programs (they print numbers; nothing here asserts a time).
find_package(benchmark CONFIG REQUIRED)

add_executable(kernel_benchmark kernel_benchmark.cc)
target_link_libraries(kernel_benchmark PRIVATE parapath_core parapath_convert
                      benchmark::benchmark parapath_warnings)
target_compile_definitions(kernel_benchmark PRIVATE
  PARAPATH_SHARED_SCENES="${PARAPATH_SHARED_SCENES}")
set_target_properties(kernel_benchmark PROPERTIES
  RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/tests)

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

# A short soak in the test suite: 20,000 PlanPath calls at concurrency 64
# against a parapath_server child process. It asserts only that every call
# succeeds with the first call's answer and that the server's RSS stays within
# 20% + 32 MiB of its value after warm-up (docs/reliability.md, "Load and
# soak"); nothing about time. The long run is a command in that document.
add_test(NAME loadgen_soak_short
         COMMAND parapath_loadgen --concurrency 64 --calls 20000 --warmup 2000
                 --max-rss-growth-percent 20 --max-rss-growth-mib 32)
set_tests_properties(loadgen_soak_short PROPERTIES LABELS soak TIMEOUT 600)
