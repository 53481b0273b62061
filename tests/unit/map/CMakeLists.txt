# Unit tests of core/map and core/io (parapath_map, parapath_io). The tests
# write their own grids, images and meshes into temporary folders; the shared
# real maps (../shared/maps) are read when present and skipped otherwise.
parapath_test(grid_polygons_property_test.cc LIBS parapath_map)
parapath_test(grid_polygons_test.cc LIBS parapath_map)
