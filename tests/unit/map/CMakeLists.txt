# Unit tests of core/map and core/io (parapath_map, parapath_io). The tests
# write their own grids, images and meshes into temporary folders; the shared
# real maps (../shared/maps) are read when present and skipped otherwise.
parapath_test(grid_polygons_property_test.cc LIBS parapath_map)
parapath_test(grid_polygons_test.cc LIBS parapath_map)
parapath_test(occupancy_grid_test.cc LIBS parapath_map)
parapath_test(map_file_test.cc LIBS parapath_io PkgConfig::GraphicsMagickPP)
parapath_test(mesh_file_test.cc LIBS parapath_io)
parapath_test(shared_maps_test.cc LIBS parapath_io parapath_map)
target_compile_definitions(shared_maps_test PRIVATE
  PARAPATH_SHARED_MAPS="${PARAPATH_SHARED_MAPS}")
