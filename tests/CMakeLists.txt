# Test suite. Every test program is one file named *_test.cc, added with
# parapath_test(), which registers it with CTest under its file name.
find_package(GTest CONFIG REQUIRED)

# The shared scenes live beside the clone (../shared/scenes). Tests that need
# them read this path and skip with a message when it does not exist.
set(PARAPATH_SHARED_SCENES "${PROJECT_SOURCE_DIR}/../shared/scenes" CACHE PATH
    "Folder of shared scenes (basic/, ompl/, ompl3d/); optional")
get_filename_component(PARAPATH_SHARED_SCENES "${PARAPATH_SHARED_SCENES}" ABSOLUTE)
# The shared real maps (map_server YAML + image), likewise optional.
set(PARAPATH_SHARED_MAPS "${PROJECT_SOURCE_DIR}/../shared/maps" CACHE PATH
    "Folder of shared map_server maps (*.yaml + image); optional")
get_filename_component(PARAPATH_SHARED_MAPS "${PARAPATH_SHARED_MAPS}" ABSOLUTE)

# parapath_test(<source.cc> LIBS <libs...>)
function(parapath_test source)
  cmake_parse_arguments(ARG "" "" "LIBS" ${ARGN})
  get_filename_component(name ${source} NAME_WE)
  add_executable(${name} ${source})
  target_link_libraries(${name} PRIVATE ${ARG_LIBS} GTest::gtest GTest::gtest_main
                        parapath_warnings)
  target_compile_definitions(${name} PRIVATE
    PARAPATH_SHARED_SCENES="${PARAPATH_SHARED_SCENES}"
    PARAPATH_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  set_target_properties(${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/tests)
  add_test(NAME ${name} COMMAND ${name})
endfunction()

add_subdirectory(unit)
add_subdirectory(reference)
add_subdirectory(integration)
add_subdirectory(container)  # podman: the image of docker/Dockerfile
if(PARAPATH_BUILD_BENCHMARKS)
  add_subdirectory(bench)
endif()
