# parapath_build_info: the version, git commit and build type of the build
# (build_info.h), for --version and the parapath_build_info metric. The commit
# is read at every build by write_build_info.cmake into a generated header that
# changes only when the commit does; -DPARAPATH_GIT_COMMIT=... sets it instead
# (e.g. for a container build without .git).
set(PARAPATH_GIT_COMMIT "" CACHE STRING
    "The git commit --version reports (empty: read with git at build time)")
set(build_info_dir ${CMAKE_CURRENT_BINARY_DIR}/gen)
set(build_info_values ${build_info_dir}/version/build_info_values.h)
add_custom_target(parapath_build_info_values
  COMMAND ${CMAKE_COMMAND} -E make_directory ${build_info_dir}/version
  COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR} -DOUT=${build_info_values}
          -DVERSION=${PROJECT_VERSION} -DBUILD_TYPE=${CMAKE_BUILD_TYPE}
          -DCOMMIT=${PARAPATH_GIT_COMMIT}
          -P ${CMAKE_CURRENT_SOURCE_DIR}/write_build_info.cmake
  BYPRODUCTS ${build_info_values}
  COMMENT "build info: version ${PROJECT_VERSION}, ${CMAKE_BUILD_TYPE}, the git commit"
  VERBATIM)

add_library(parapath_build_info build_info.cc)
add_dependencies(parapath_build_info parapath_build_info_values)
target_include_directories(parapath_build_info PUBLIC ${PROJECT_SOURCE_DIR}
                           PRIVATE ${build_info_dir})
target_link_libraries(parapath_build_info PUBLIC absl::strings PRIVATE parapath_warnings)
