#include "proto/convert_map.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <utility>
#include <vector>

#include "absl/strings/str_cat.h"
#include "core/status_macros.h"

namespace parapath {
namespace {

constexpr int kDefaultOccupiedThreshold = 65;
constexpr double kDefaultOccupiedThresh = 0.65;
constexpr double kDefaultFreeThresh = 0.196;

absl::Status PoseFromProto(const v1::GridPose& pose, absl::string_view field,
                           GridPose* out) {
  for (const auto& [value, name] : {std::pair{pose.x(), "x"}, std::pair{pose.y(), "y"},
                                    std::pair{pose.yaw(), "yaw"}}) {
    if (!std::isfinite(value)) {
      return absl::InvalidArgumentError(
          absl::StrCat(field, ".origin.", name, ": ", value, " is not a finite number"));
    }
  }
  *out = {pose.x(), pose.y(), pose.yaw()};
  return absl::OkStatus();
}

absl::Status CheckResolution(double resolution, absl::string_view field) {
  if (std::isfinite(resolution) && resolution > 0.0) return absl::OkStatus();
  return absl::InvalidArgumentError(absl::StrCat(
      field, ".resolution: must be a finite number > 0 (world units per cell), got ",
      resolution));
}

}  // namespace

absl::StatusOr<GridPolygonOptions> MapOptionsFromProto(
    const v1::MapImportOptions& options, absl::string_view field) {
  GridPolygonOptions out;
  const uint32_t threshold = options.occupied_threshold() == 0
                                 ? kDefaultOccupiedThreshold
                                 : options.occupied_threshold();
  if (threshold > 100) {
    return absl::InvalidArgumentError(
        absl::StrCat(field, ".occupied_threshold: ", threshold,
                     " is outside [1, 100] (0 means ", kDefaultOccupiedThreshold, ")"));
  }
  out.rule.occupied_threshold = static_cast<int>(threshold);
  out.rule.unknown_is_blocked = !options.allow_unknown();
  out.simplify_tolerance = options.simplify_tolerance();
  if (!std::isfinite(out.simplify_tolerance) || out.simplify_tolerance < 0.0) {
    return absl::InvalidArgumentError(
        absl::StrCat(field, ".simplify_tolerance: must be a finite number >= 0 (world ",
                     "units), got ", out.simplify_tolerance));
  }
  RETURN_IF_ERROR(ValidateCellRule(out.rule, absl::StrCat(field, ".occupied_threshold")));
  return out;
}

absl::StatusOr<OccupancyGrid> GridFromProto(const v1::OccupancyGrid& grid,
                                            const GridLimits& limits,
                                            absl::string_view field) {
  if (grid.width() == 0 || grid.height() == 0) {
    return absl::InvalidArgumentError(
        absl::StrCat(field, grid.width() == 0 ? ".width" : ".height",
                     ": must be at least 1 cell, got 0"));
  }
  const uint64_t cells = uint64_t{grid.width()} * grid.height();
  if (cells > limits.max_cells) {
    return absl::ResourceExhaustedError(
        absl::StrCat(field, ": ", grid.width(), " x ", grid.height(), " = ", cells,
                     " cells, over the limit of ", limits.max_cells, " cells"));
  }
  if (grid.data().size() != cells) {
    return absl::InvalidArgumentError(absl::StrCat(
        field, ".data: ", grid.data().size(), " bytes, but width * height is ",
        grid.width(), " x ", grid.height(), " = ", cells, " (one int8 a cell)"));
  }
  RETURN_IF_ERROR(CheckResolution(grid.resolution(), field));
  GridPose origin;
  RETURN_IF_ERROR(PoseFromProto(grid.origin(), field, &origin));
  std::vector<int8_t> values(grid.data().size());
  for (size_t i = 0; i < values.size(); ++i) {
    const auto value = static_cast<int8_t>(static_cast<uint8_t>(grid.data()[i]));
    if (value < -1 || value > 100) {
      return absl::InvalidArgumentError(absl::StrCat(field, ".data[", i,
                                                     "]: ", static_cast<int>(value),
                                                     " is not -1 (unknown) or 0..100"));
    }
    values[i] = value;
  }
  return OccupancyGrid::Create(grid.width(), grid.height(), grid.resolution(), origin,
                               std::move(values), limits, absl::StrCat(field, "."));
}

absl::StatusOr<MapMetadata> MapMetadataFromProto(const v1::MapImage& image,
                                                 absl::string_view field) {
  MapMetadata meta;
  RETURN_IF_ERROR(CheckResolution(image.resolution(), field));
  meta.resolution = image.resolution();
  RETURN_IF_ERROR(PoseFromProto(image.origin(), field, &meta.origin));
  meta.negate = image.negate();
  meta.occupied_thresh =
      image.has_occupied_thresh() ? image.occupied_thresh() : kDefaultOccupiedThresh;
  meta.free_thresh = image.has_free_thresh() ? image.free_thresh() : kDefaultFreeThresh;
  for (const auto& [value, name] : {std::pair{meta.occupied_thresh, "occupied_thresh"},
                                    std::pair{meta.free_thresh, "free_thresh"}}) {
    if (!(value >= 0.0 && value <= 1.0)) {  // NaN fails too.
      return absl::InvalidArgumentError(
          absl::StrCat(field, ".", name, ": ", value, " is outside [0, 1]"));
    }
  }
  if (meta.free_thresh >= meta.occupied_thresh) {
    return absl::InvalidArgumentError(
        absl::StrCat(field, ".free_thresh: ", meta.free_thresh,
                     " is not below occupied_thresh ", meta.occupied_thresh));
  }
  switch (image.mode()) {
    case v1::MAP_MODE_UNSPECIFIED:
    case v1::MAP_MODE_TRINARY:
      meta.mode = MapMode::kTrinary;
      break;
    case v1::MAP_MODE_SCALE:
      meta.mode = MapMode::kScale;
      break;
    case v1::MAP_MODE_RAW:
      meta.mode = MapMode::kRaw;
      break;
    default:
      return absl::InvalidArgumentError(
          absl::StrCat(field, ".mode: unknown value ", static_cast<int>(image.mode()),
                       " (expected MAP_MODE_TRINARY, MAP_MODE_SCALE or MAP_MODE_RAW)"));
  }
  RETURN_IF_ERROR(ValidateMapMetadata(meta, field));
  return meta;
}

absl::StatusOr<OccupancyGrid> GridFromProto(const v1::MapImage& image,
                                            const GridLimits& limits,
                                            absl::string_view field) {
  ASSIGN_OR_RETURN(MapMetadata meta, MapMetadataFromProto(image, field));
  const std::string image_field = absl::StrCat(field, ".image");
  if (image.image().empty()) {
    return absl::InvalidArgumentError(
        absl::StrCat(image_field, ": missing (the image file's bytes: PNG, PGM, BMP)"));
  }
  return DecodeMapImage(image.image(), meta, limits, image_field);
}

absl::StatusOr<MapGrid> MapGridFromProto(const v1::ImportMapRequest& request,
                                         const GridLimits& limits) {
  ASSIGN_OR_RETURN(GridPolygonOptions options, MapOptionsFromProto(request.options()));
  absl::StatusOr<OccupancyGrid> grid;
  switch (request.map_source_case()) {
    case v1::ImportMapRequest::kGrid:
      grid = GridFromProto(request.grid(), limits);
      break;
    case v1::ImportMapRequest::kMapImage:
      grid = GridFromProto(request.map_image(), limits);
      break;
    case v1::ImportMapRequest::MAP_SOURCE_NOT_SET:
      return absl::InvalidArgumentError("map_source: missing (give grid or map_image)");
  }
  if (!grid.ok()) return grid.status();
  return MapGrid{*std::move(grid), options};
}

absl::StatusOr<ImportedMap> ImportMapScene(MapGrid map, const SceneLimits& limits) {
  // The polygons stop as soon as they are over the limit (the workspace's 4
  // edges count too), before a huge scene is assembled.
  map.options.max_edges = limits.max_edges > 4 ? limits.max_edges - 4 : 0;
  ASSIGN_OR_RETURN(GridScene polygons, GridToPolygons(map.grid, map.options));
  RETURN_IF_ERROR(
      ValidateScene(polygons.workspace, polygons.obstacles, {}, limits, "scene"));
  Scene scene =
      Scene::Build(std::move(polygons.workspace), std::move(polygons.obstacles), {});
  return ImportedMap{std::move(map.grid), map.options.rule, std::move(scene),
                     polygons.stats, 0.0};
}

v1::GridPose ToProto(const GridPose& pose) {
  v1::GridPose out;
  out.set_x(pose.x);
  out.set_y(pose.y);
  out.set_yaw(pose.yaw);
  return out;
}

v1::OccupancyGrid ToProto(const OccupancyGrid& grid) {
  v1::OccupancyGrid out;
  out.set_width(grid.width());
  out.set_height(grid.height());
  out.set_resolution(grid.resolution());
  *out.mutable_origin() = ToProto(grid.origin());
  const std::vector<int8_t>& cells = grid.cells();
  out.mutable_data()->assign(reinterpret_cast<const char*>(cells.data()), cells.size());
  return out;
}

v1::MapImage ToProto(const MapMetadata& meta, std::string image_bytes) {
  v1::MapImage out;
  out.set_image(std::move(image_bytes));
  out.set_resolution(meta.resolution);
  *out.mutable_origin() = ToProto(meta.origin);
  out.set_negate(meta.negate);
  out.set_occupied_thresh(meta.occupied_thresh);
  out.set_free_thresh(meta.free_thresh);
  switch (meta.mode) {
    case MapMode::kTrinary:
      out.set_mode(v1::MAP_MODE_TRINARY);
      break;
    case MapMode::kScale:
      out.set_mode(v1::MAP_MODE_SCALE);
      break;
    case MapMode::kRaw:
      out.set_mode(v1::MAP_MODE_RAW);
      break;
  }
  return out;
}

v1::ImportMapStats ToProto(const ImportedMap& map) {
  v1::ImportMapStats out;
  out.set_width(map.grid.width());
  out.set_height(map.grid.height());
  out.set_cells(map.stats.cells);
  out.set_blocked_cells(map.stats.blocked_cells);
  out.set_obstacles(static_cast<uint32_t>(map.stats.components));
  out.set_holes(static_cast<uint32_t>(map.stats.holes));
  out.set_corner_joins(static_cast<uint32_t>(map.stats.corner_joins));
  out.set_edges_exact(map.stats.edges_exact);
  out.set_edges(map.stats.edges);
  out.set_scene_edges(map.scene.num_edges());
  out.set_free_area_lost(map.stats.free_area_lost);
  out.set_seconds(map.seconds);
  return out;
}

v1::Scene3 MeshSceneToProto(const MeshFile& mesh, double margin_fraction,
                            double min_margin) {
  const Aabb3& b = mesh.bounds;
  const double side = std::max({b.max.x - b.min.x, b.max.y - b.min.y, b.max.z - b.min.z});
  const double margin = std::max(margin_fraction * side, min_margin);
  v1::Scene3 out;
  auto set = [](const Point3& p, v1::Point3* q) {
    q->set_x(p.x);
    q->set_y(p.y);
    q->set_z(p.z);
  };
  set({b.min.x - margin, b.min.y - margin, b.min.z - margin},
      out.mutable_workspace()->mutable_min());
  set({b.max.x + margin, b.max.y + margin, b.max.z + margin},
      out.mutable_workspace()->mutable_max());
  v1::Mesh3* m = out.add_meshes();
  m->mutable_vertices()->Reserve(static_cast<int>(mesh.mesh.vertices.size()));
  for (const Point3& p : mesh.mesh.vertices) set(p, m->add_vertices());
  m->mutable_triangles()->Add(mesh.mesh.triangles.begin(), mesh.mesh.triangles.end());
  return out;
}

}  // namespace parapath
