// Conversion between the parapath.v1 map messages (map.proto) and core's
// occupancy grids (core/map, core/io), with the contract of proto/convert.h:
// *FromProto validates every field and its messages start with the field's
// path in the ImportMapRequest ("grid.data: 99 bytes, width * height is 100",
// "map_image.free_thresh: ...", "options.occupied_threshold: ..."); ToProto
// cannot fail. The server's ImportMap and the CLI's `import` and
// `plan --map` both use it, so a map imports the same way everywhere.
//
// An import runs in two steps, so that a caller can say which of its limits
// an over-limit error is about: MapGridFromProto decodes the cells (bounded
// by GridLimits::max_cells), ImportMapScene builds the polygons and the Scene
// (bounded by SceneLimits::max_edges).
//
// Pure functions (the image is decoded from bytes in memory); thread-safe.

#ifndef PARAPATH_PROTO_CONVERT_MAP_H_
#define PARAPATH_PROTO_CONVERT_MAP_H_

#include <cstddef>
#include <string>

#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "absl/strings/string_view.h"
#include "core/io/map_file.h"
#include "core/io/mesh_file.h"
#include "core/map/grid_polygons.h"
#include "core/map/occupancy_grid.h"
#include "core/scene.h"
#include "core/scene_validation.h"
#include "parapath/v1/map.pb.h"
#include "parapath/v1/scene3.pb.h"

namespace parapath {

// A map's cells with the options it was imported with.
struct MapGrid {
  OccupancyGrid grid;
  GridPolygonOptions options;
};

// An imported map: the scene of its conservative polygons, ready to plan on,
// and the cells and rule it came from (start and goal are checked against
// them with CheckEndpointCell).
struct ImportedMap {
  OccupancyGrid grid;
  CellRule rule;
  Scene scene;
  GridPolygonStats stats;
  double seconds = 0.0;  // Decoding (when timed by the caller) and polygons.

  // Approximate heap footprint of the scene and the cells.
  [[nodiscard]] size_t ByteSize() const { return scene.ByteSize() + grid.ByteSize(); }
};

// ---- Requests: proto -> core (validating) ----

// The rule and polygon options; messages name "options.<field>" (below
// `field`). occupied_threshold 0 becomes 65.
[[nodiscard]] absl::StatusOr<GridPolygonOptions> MapOptionsFromProto(
    const v1::MapImportOptions& options, absl::string_view field = "options");

// A raw grid: width and height >= 1, resolution finite and > 0, a finite
// origin, data of exactly width * height bytes, each -1 or 0..100. Over
// limits.max_cells: RESOURCE_EXHAUSTED naming the limit.
[[nodiscard]] absl::StatusOr<OccupancyGrid> GridFromProto(
    const v1::OccupancyGrid& grid, const GridLimits& limits = GridLimits(),
    absl::string_view field = "grid");

// A MapImage's YAML fields (the image bytes are not looked at): thresholds
// defaulted (0.65, 0.196) when unset and validated as map_server does.
[[nodiscard]] absl::StatusOr<MapMetadata> MapMetadataFromProto(
    const v1::MapImage& image, absl::string_view field = "map_image");

// A MapImage decoded into cells (core DecodeMapImage): an empty or corrupt
// image is INVALID_ARGUMENT naming "<field>.image".
[[nodiscard]] absl::StatusOr<OccupancyGrid> GridFromProto(
    const v1::MapImage& image, const GridLimits& limits = GridLimits(),
    absl::string_view field = "map_image");

// The request's cells (grid or map_image) and options. A request with
// neither is INVALID_ARGUMENT "map_source: missing (give grid or map_image)".
[[nodiscard]] absl::StatusOr<MapGrid> MapGridFromProto(
    const v1::ImportMapRequest& request, const GridLimits& limits = GridLimits());

// Builds the conservative polygons (GridToPolygons) and the Scene. A scene
// over limits.max_edges (obstacle edges and the workspace's 4) is
// RESOURCE_EXHAUSTED, found while the polygons are traced: "grid: its
// polygons have N edges, over the limit max_edges = M - 4 (...)". The
// result's `seconds` is 0: the caller times what it wants to report.
[[nodiscard]] absl::StatusOr<ImportedMap> ImportMapScene(
    MapGrid map, const SceneLimits& limits = SceneLimits());

// ---- Core -> proto ----

[[nodiscard]] v1::GridPose ToProto(const GridPose& pose);
// The grid as nav_msgs carries it: data holds one int8 a cell.
[[nodiscard]] v1::OccupancyGrid ToProto(const OccupancyGrid& grid);
// The YAML fields of `meta` and the image file's bytes, as one message.
[[nodiscard]] v1::MapImage ToProto(const MapMetadata& meta, std::string image_bytes);
// Stats of an import; scene_edges is the scene's whole edge count.
[[nodiscard]] v1::ImportMapStats ToProto(const ImportedMap& map);

// The Scene3 of a mesh file: meshes [the mesh] and, as the workspace, the
// mesh's bounds grown on every side by `margin_fraction` of their largest
// side (at least `min_margin` world units), so that the mesh lies strictly
// inside it.
[[nodiscard]] v1::Scene3 MeshSceneToProto(const MeshFile& mesh, double margin_fraction,
                                          double min_margin);

}  // namespace parapath

#endif  // PARAPATH_PROTO_CONVERT_MAP_H_
