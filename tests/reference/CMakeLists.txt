# Independent evidence that the slice kernel is exact: a brute-force sampler
# that shares no code with the kernel (parapath_reference), the paper's own
# formulas, metamorphic relations, degenerate geometry and determinism.
add_library(parapath_reference STATIC
  brute_force_heading.cc
  brute_force_mapper.cc
  random_scene.cc
)
target_link_libraries(parapath_reference PUBLIC parapath_core PRIVATE parapath_warnings)

parapath_test(kernel_agreement_test.cc LIBS parapath_reference parapath_core)
parapath_test(paper_formulas_test.cc LIBS parapath_reference parapath_core)
parapath_test(metamorphic_test.cc LIBS parapath_reference parapath_core)
parapath_test(determinism_test.cc LIBS parapath_reference parapath_core)
parapath_test(degenerate_geometry_test.cc LIBS parapath_reference parapath_core)

# 3D: phi-plane slicing against a brute-force 3D reference (brute_force3d.h).
add_library(parapath_reference3 STATIC brute_force3d.cc)
target_link_libraries(parapath_reference3 PUBLIC parapath_core PRIVATE parapath_warnings)
parapath_test(planner3_agreement_test.cc LIBS parapath_reference3 parapath_core parapath_convert)
parapath_test(heading_agreement_test.cc LIBS parapath_reference parapath_core)
parapath_test(curvature_agreement_test.cc LIBS parapath_reference parapath_core)
parapath_test(fuzz_findings_test.cc LIBS parapath_reference parapath_convert parapath_core)
parapath_test(first_found_agreement_test.cc LIBS parapath_reference parapath_convert parapath_core)

# Maps: every path planned on an imported occupancy grid, checked against the
# raw cells by grid_path_check.h (its own transform, cell rule and PGM reader:
# no code shared with core/map, core/io or proto/convert_map).
add_library(parapath_reference_map STATIC grid_path_check.cc random_grids.cc)
target_include_directories(parapath_reference_map PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(parapath_reference_map PRIVATE parapath_warnings)
parapath_test(map_paths_test.cc LIBS parapath_reference_map parapath_cli_lib)

parapath_test(lazy_shortest_agreement_test.cc LIBS parapath_reference parapath_convert parapath_core)
parapath_test(lazy_shortest3_agreement_test.cc LIBS parapath_convert parapath_core)
parapath_test(edge_index_agreement_test.cc LIBS parapath_reference parapath_convert parapath_core)
parapath_test(any_angle_agreement_test.cc LIBS parapath_reference parapath_convert parapath_core)
