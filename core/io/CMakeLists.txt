# parapath_io: map_server maps (YAML + image, through GraphicsMagick++, as
# nav2_map_server reads them) and mesh files (through assimp). No gRPC,
# protobuf or logging.
find_package(PkgConfig REQUIRED)
pkg_check_modules(GraphicsMagickPP REQUIRED IMPORTED_TARGET GLOBAL GraphicsMagick++)
find_package(yaml-cpp CONFIG REQUIRED)
find_package(assimp CONFIG REQUIRED)

add_library(parapath_io
  file_bytes.cc
  map_file.cc
  mesh_file.cc
)
target_link_libraries(parapath_io
  PUBLIC parapath_map parapath_core absl::status absl::statusor absl::strings
  PRIVATE PkgConfig::GraphicsMagickPP yaml-cpp assimp::assimp parapath_warnings)
