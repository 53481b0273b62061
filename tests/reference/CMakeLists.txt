# Independent evidence that the slice kernel is exact: a brute-force sampler
# that shares no code with the kernel (parapath_reference), the paper's own
# formulas, metamorphic relations, degenerate geometry and determinism.
add_library(parapath_reference STATIC
  brute_force_mapper.cc
  random_scene.cc
)
target_link_libraries(parapath_reference PUBLIC parapath_core PRIVATE parapath_warnings)

parapath_test(kernel_agreement_test.cc LIBS parapath_reference parapath_core)
parapath_test(paper_formulas_test.cc LIBS parapath_reference parapath_core)
parapath_test(metamorphic_test.cc LIBS parapath_reference parapath_core)
parapath_test(determinism_test.cc LIBS parapath_reference parapath_core)
parapath_test(degenerate_geometry_test.cc LIBS parapath_reference parapath_core)
parapath_test(fuzz_findings_test.cc LIBS parapath_reference parapath_convert parapath_core)
