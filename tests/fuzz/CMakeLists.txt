# libFuzzer targets (PARAPATH_BUILD_FUZZ=ON; clang only, checked in the
# top-level CMakeLists.txt, which also builds every library with
# -fsanitize=fuzzer-no-link). docs/reliability.md describes them and
# scripts/fuzz.sh builds build-fuzz and runs one.
#
#   build-fuzz/fuzz/fuzz_<name>            the fuzzers
#   build-fuzz/fuzz/seeds/<name>/          seed corpora, made at build time by
#                                          make_corpus from examples/ (never
#                                          committed)
#   tests/fuzz/regressions/fuzz_<name>/    minimised reproducers of past findings
#
# CTest runs each fuzzer once over its seeds and regressions (no mutation).
if(NOT PARAPATH_SANITIZE MATCHES "address")
  message(WARNING "PARAPATH_BUILD_FUZZ without PARAPATH_SANITIZE=address,undefined: "
          "memory errors and undefined behaviour will go unnoticed")
endif()

set(PARAPATH_FUZZ_DIR ${CMAKE_BINARY_DIR}/fuzz)
set(PARAPATH_FUZZ_SEEDS ${PARAPATH_FUZZ_DIR}/seeds)

# The seed corpora: every examples/*.request.json through make_corpus.
add_executable(make_corpus make_corpus.cc)
target_link_libraries(make_corpus PRIVATE parapath_convert parapath_core parapath_warnings)
set_target_properties(make_corpus PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PARAPATH_FUZZ_DIR})
file(GLOB PARAPATH_FUZZ_EXAMPLES CONFIGURE_DEPENDS
     ${PROJECT_SOURCE_DIR}/examples/*.request.json)
add_custom_command(
  OUTPUT ${PARAPATH_FUZZ_SEEDS}/stamp
  COMMAND ${CMAKE_COMMAND} -E rm -rf ${PARAPATH_FUZZ_SEEDS}
  COMMAND make_corpus ${PARAPATH_FUZZ_SEEDS} ${PARAPATH_FUZZ_EXAMPLES}
  COMMAND ${CMAKE_COMMAND} -E touch ${PARAPATH_FUZZ_SEEDS}/stamp
  DEPENDS make_corpus ${PARAPATH_FUZZ_EXAMPLES}
  COMMENT "make_corpus: seed corpora from examples/*.request.json"
  VERBATIM)
add_custom_target(parapath_fuzz_seeds ALL DEPENDS ${PARAPATH_FUZZ_SEEDS}/stamp)

# parapath_fuzzer(<name> SEEDS <seed subdir> LIBS <libs...>): fuzz_<name>.cc.
add_custom_target(parapath_fuzz)
function(parapath_fuzzer name)
  cmake_parse_arguments(ARG "" "SEEDS" "LIBS" ${ARGN})
  add_executable(${name} ${name}.cc)
  target_link_libraries(${name} PRIVATE ${ARG_LIBS} parapath_warnings)
  target_compile_options(${name} PRIVATE -fsanitize=fuzzer)
  target_link_options(${name} PRIVATE -fsanitize=fuzzer)
  set_target_properties(${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PARAPATH_FUZZ_DIR})
  add_dependencies(${name} parapath_fuzz_seeds)
  add_dependencies(parapath_fuzz ${name})
  set(inputs ${PARAPATH_FUZZ_SEEDS}/${ARG_SEEDS})
  if(IS_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/regressions/${name})
    list(APPEND inputs ${CMAKE_CURRENT_SOURCE_DIR}/regressions/${name})
  endif()
  add_test(NAME ${name}_seeds COMMAND ${name} -runs=0 ${inputs})
endfunction()

parapath_fuzzer(fuzz_plan_request SEEDS plan_request
  LIBS parapath_convert parapath_core absl::strings)
parapath_fuzzer(fuzz_slice_kernel SEEDS slice_kernel LIBS parapath_core)
parapath_fuzzer(fuzz_bezier_segment SEEDS bezier_segment LIBS parapath_core)
