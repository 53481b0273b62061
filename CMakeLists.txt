cmake_minimum_required(VERSION 3.25)
project(parapath VERSION 0.1.0 LANGUAGES CXX)

# Parapath: collision-free parabolic paths by Geometry Mapping, served over gRPC.
#   core/    the planning library (Eigen + Abseil status only)
#   proto/   the parapath.v1 messages and the one proto <-> core conversion
#   client/  the `parapath` CLI
#   tests/   unit/, integration/, reference/ (brute force), bench/

option(PARAPATH_BUILD_TESTS "Build the test suite" ON)
option(PARAPATH_BUILD_BENCHMARKS "Build the Google Benchmark programs" ON)
option(PARAPATH_BUILD_FUZZ "Build libFuzzer targets (clang only)" OFF)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

# Sanitizers for every target of the build, e.g. -DPARAPATH_SANITIZE=address,undefined
# (build-asan) or -DPARAPATH_SANITIZE=thread (build-tsan); scripts/test-sanitizers.sh
# uses both. Debian's gRPC, protobuf and Abseil libraries are not instrumented.
set(PARAPATH_SANITIZE "" CACHE STRING
    "Comma-separated -fsanitize= list for all targets (empty: none)")
if(PARAPATH_SANITIZE)
  if(PARAPATH_SANITIZE MATCHES "thread" AND PARAPATH_SANITIZE MATCHES "address")
    message(FATAL_ERROR "PARAPATH_SANITIZE: thread cannot be combined with address")
  endif()
  add_compile_options(-fsanitize=${PARAPATH_SANITIZE} -fno-omit-frame-pointer)
  add_link_options(-fsanitize=${PARAPATH_SANITIZE})
  if(PARAPATH_SANITIZE MATCHES "undefined")
    # Any undefined behaviour fails the test that hits it.
    add_compile_options(-fno-sanitize-recover=undefined)
  endif()
endif()

# libFuzzer (PARAPATH_BUILD_FUZZ, tests/fuzz/) needs clang. Every library is
# built with coverage instrumentation so that the fuzzers see inside core/ and
# proto/; only the fuzz targets link libFuzzer itself.
if(PARAPATH_BUILD_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "PARAPATH_BUILD_FUZZ=ON needs clang (libFuzzer), but the C++ "
            "compiler is ${CMAKE_CXX_COMPILER_ID} ${CMAKE_CXX_COMPILER}. Configure a "
            "fresh build dir with -DCMAKE_CXX_COMPILER=clang++ (scripts/fuzz.sh does).")
  endif()
  add_compile_options(-fsanitize=fuzzer-no-link)
endif()

# Binaries land at build/parapath and build/parapath_server.
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})

find_package(Threads REQUIRED)
find_package(absl CONFIG REQUIRED)
find_package(Eigen3 3.4 REQUIRED NO_MODULE)

# Warnings for the project's own targets only.
add_library(parapath_warnings INTERFACE)
target_compile_options(parapath_warnings INTERFACE -Wall -Wextra -Wpedantic -Wshadow
                       -Wnon-virtual-dtor -Wno-unused-parameter)

add_subdirectory(version)  # parapath_build_info: --version and parapath_build_info
add_subdirectory(core)
add_subdirectory(proto)
add_subdirectory(server)
add_subdirectory(client)

if(PARAPATH_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()

# libFuzzer targets (clang only): tests/fuzz/, see docs/reliability.md and
# scripts/fuzz.sh.
if(PARAPATH_BUILD_FUZZ)
  enable_testing()
  add_subdirectory(tests/fuzz)
endif()
