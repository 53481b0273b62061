# Benchmark programs (they print numbers; nothing here asserts a time).
find_package(benchmark CONFIG REQUIRED)

add_executable(kernel_benchmark kernel_benchmark.cc)
target_link_libraries(kernel_benchmark PRIVATE parapath_core parapath_convert
                      benchmark::benchmark parapath_warnings)
target_compile_definitions(kernel_benchmark PRIVATE
  PARAPATH_SHARED_SCENES="${PARAPATH_SHARED_SCENES}")
set_target_properties(kernel_benchmark PROPERTIES
  RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/tests)
