# Tests of the proto <-> core conversion and the JSON helpers.
parapath_test(convert_test.cc LIBS parapath_convert)
parapath_test(json_test.cc LIBS parapath_convert)
parapath_test(convert3_test.cc LIBS parapath_convert)
parapath_test(convert_map_test.cc LIBS parapath_convert_map)
