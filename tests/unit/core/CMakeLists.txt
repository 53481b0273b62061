# Unit tests of core/: one file per header, each linked against parapath_core.
parapath_test(geometry_test.cc LIBS parapath_core)
parapath_test(interval_set_test.cc LIBS parapath_core)
parapath_test(polynomial_test.cc LIBS parapath_core)
parapath_test(quadratic_bezier_test.cc LIBS parapath_core)
