# parapath_map: occupancy grids and their conservative polygons. No gRPC,
# protobuf, logging or image library (core/io reads the files).
add_library(parapath_map
  grid_polygons.cc
  occupancy_grid.cc
)
target_link_libraries(parapath_map
  PUBLIC parapath_core absl::status absl::statusor absl::strings
  PRIVATE parapath_warnings)
