# parapath_core: the Geometry Mapping library. No gRPC, protobuf or logging.
add_library(parapath_core
  any_angle_search.cc
  chain_planner.cc
  blocker_bound.cc
  cps.cc
  cps_mapper.cc
  ellipse_filter.cc
  edge_index.cc
  curvature_bound.cc
  first_found.cc
  geometry.cc
  geometry3.cc
  heading_kernel.cc
  heading_planner.cc
  interval_set.cc
  lazy_shortest3.cc
  lazy_shortest.cc
  nav_mesh.cc
  packed_rtree.cc
  path_selection.cc
  path_verifier.cc
  path_verifier3.cc
  plane_cut.cc
  planner.cc
  planner3.cc
  polynomial.cc
  quadratic_bezier.cc
  query_frame.cc
  robot_offset.cc
  scene.cc
  scene3.cc
  scene_validation.cc
  shortest_merge.cc
  slice_kernel.cc
  taut_route.cc
  thread_pool.cc
  triangle_bvh.cc
  visibility_graph.cc
)
target_include_directories(parapath_core PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(parapath_core
  PUBLIC absl::status absl::statusor absl::strings Eigen3::Eigen Threads::Threads
  PRIVATE parapath_warnings)
# The slice kernel's AVX2 and AVX-512 code (target attributes) must round like
# its scalar code, bit for bit: GCC would otherwise fuse a multiply and an add
# into one FMA (one rounding instead of two) inside those functions.
set_source_files_properties(slice_kernel.cc PROPERTIES COMPILE_OPTIONS "-ffp-contract=off")

# Occupancy grids and their polygons (parapath_map), and the map and mesh
# file readers (parapath_io).
add_subdirectory(map)
add_subdirectory(io)
# The navigation mesh is CGAL's constrained Delaunay triangulation, header-only
# (Debian libcgal-dev): its exact fallback uses Boost.Multiprecision instead of
# GMP, so core links no new library. CGAL's interval filters need the rounding
# mode respected (-frounding-math).
set_source_files_properties(nav_mesh.cc PROPERTIES
  COMPILE_DEFINITIONS "CGAL_DISABLE_GMP=1"
  COMPILE_OPTIONS "-frounding-math")
