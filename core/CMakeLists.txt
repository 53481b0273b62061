# parapath_core: the Geometry Mapping library. No gRPC, protobuf or logging.
add_library(parapath_core
  cps.cc
  geometry.cc
  cps_mapper.cc
  interval_set.cc
  path_selection.cc
  path_verifier.cc
  planner.cc
  polynomial.cc
  quadratic_bezier.cc
  query_frame.cc
  robot_offset.cc
  scene.cc
  scene_validation.cc
  slice_kernel.cc
  thread_pool.cc
)
target_include_directories(parapath_core PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(parapath_core
  PUBLIC absl::status absl::statusor absl::strings Eigen3::Eigen Threads::Threads
  PRIVATE parapath_warnings)
# The slice kernel's AVX2 and AVX-512 code (target attributes) must round like
# its scalar code, bit for bit: GCC would otherwise fuse a multiply and an add
# into one FMA (one rounding instead of two) inside those functions.
set_source_files_properties(slice_kernel.cc PROPERTIES COMPILE_OPTIONS "-ffp-contract=off")
