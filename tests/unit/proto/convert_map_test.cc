// proto/convert_map.h: map messages to core grids and back, the defaults of
// unset fields, field names in messages, the two import steps with their
// limits, and the Scene3 of a mesh file.

#include "proto/convert_map.h"

#include <cmath>
#include <cstdint>
#include <limits>
#include <string>
#include <vector>

#include "absl/strings/match.h"
#include "gtest/gtest.h"

namespace parapath {
namespace {

v1::OccupancyGrid Grid3x2() {
  v1::OccupancyGrid g;
  g.set_width(3);
  g.set_height(2);
  g.set_resolution(0.1);
  g.mutable_origin()->set_x(-1);
  g.mutable_origin()->set_y(2);
  g.mutable_origin()->set_yaw(0.25);
  // Row 0: free, occupied, unknown; row 1: 10, 64, 65.
  const int8_t cells[6] = {0, 100, -1, 10, 64, 65};
  g.set_data(std::string(reinterpret_cast<const char*>(cells), 6));
  return g;
}

TEST(ConvertMap, GridRoundTripsThroughCore) {
  absl::StatusOr<OccupancyGrid> grid = GridFromProto(Grid3x2());
  ASSERT_TRUE(grid.ok()) << grid.status();
  EXPECT_EQ(grid->width(), 3u);
  EXPECT_EQ(grid->height(), 2u);
  EXPECT_EQ(grid->at(0, 1), 100);
  EXPECT_EQ(grid->at(0, 2), -1);
  EXPECT_EQ(grid->at(1, 2), 65);
  EXPECT_DOUBLE_EQ(grid->origin().yaw, 0.25);
  const v1::OccupancyGrid back = ToProto(*grid);
  EXPECT_EQ(back.SerializeAsString(), Grid3x2().SerializeAsString());
}

TEST(ConvertMap, OptionsDefaultToNav2sRule) {
  absl::StatusOr<GridPolygonOptions> options = MapOptionsFromProto({});
  ASSERT_TRUE(options.ok());
  EXPECT_EQ(options->rule.occupied_threshold, 65);
  EXPECT_TRUE(options->rule.unknown_is_blocked);
  EXPECT_EQ(options->simplify_tolerance, 0.0);
  v1::MapImportOptions lenient;
  lenient.set_allow_unknown(true);
  lenient.set_occupied_threshold(30);
  options = MapOptionsFromProto(lenient);
  ASSERT_TRUE(options.ok());
  EXPECT_EQ(options->rule.occupied_threshold, 30);
  EXPECT_FALSE(options->rule.unknown_is_blocked);
}

TEST(ConvertMap, MapImageFieldsDefaultAndRoundTrip) {
  v1::MapImage image;
  image.set_resolution(0.05);
  absl::StatusOr<MapMetadata> meta = MapMetadataFromProto(image);
  ASSERT_TRUE(meta.ok()) << meta.status();
  EXPECT_DOUBLE_EQ(meta->occupied_thresh, 0.65);
  EXPECT_DOUBLE_EQ(meta->free_thresh, 0.196);
  EXPECT_EQ(meta->mode, MapMode::kTrinary);
  meta->mode = MapMode::kRaw;
  meta->negate = true;
  meta->origin = {1, 2, 3};
  const v1::MapImage back = ToProto(*meta, "bytes");
  EXPECT_EQ(back.image(), "bytes");
  EXPECT_EQ(back.mode(), v1::MAP_MODE_RAW);
  EXPECT_TRUE(back.negate());
  absl::StatusOr<MapMetadata> again = MapMetadataFromProto(back);
  ASSERT_TRUE(again.ok());
  EXPECT_EQ(again->mode, MapMode::kRaw);
  EXPECT_DOUBLE_EQ(again->origin.yaw, 3);
}

TEST(ConvertMap, BadFieldsAreNamed) {
  struct Case {
    const char* name;
    v1::ImportMapRequest request;
    absl::StatusCode code;
    const char* prefix;
  };
  std::vector<Case> cases;
  auto grid_case = [&](const char* name, auto spoil, absl::StatusCode code,
                       const char* prefix) {
    v1::ImportMapRequest r;
    *r.mutable_grid() = Grid3x2();
    spoil(&r);
    cases.push_back({name, r, code, prefix});
  };
  const double nan = std::numeric_limits<double>::quiet_NaN();
  grid_case(
      "no map", [](v1::ImportMapRequest* r) { r->clear_map_source(); },
      absl::StatusCode::kInvalidArgument, "map_source: missing");
  grid_case(
      "height 0", [](v1::ImportMapRequest* r) { r->mutable_grid()->set_height(0); },
      absl::StatusCode::kInvalidArgument, "grid.height: ");
  grid_case(
      "data 5 bytes",
      [](v1::ImportMapRequest* r) { r->mutable_grid()->mutable_data()->pop_back(); },
      absl::StatusCode::kInvalidArgument, "grid.data: 5 bytes");
  grid_case(
      "data[4] = 127",
      [](v1::ImportMapRequest* r) { (*r->mutable_grid()->mutable_data())[4] = 127; },
      absl::StatusCode::kInvalidArgument, "grid.data[4]: 127");
  grid_case(
      "resolution NaN",
      [&](v1::ImportMapRequest* r) { r->mutable_grid()->set_resolution(nan); },
      absl::StatusCode::kInvalidArgument, "grid.resolution: ");
  grid_case(
      "origin y NaN",
      [&](v1::ImportMapRequest* r) { r->mutable_grid()->mutable_origin()->set_y(nan); },
      absl::StatusCode::kInvalidArgument, "grid.origin.y: ");
  grid_case(
      "threshold 200",
      [](v1::ImportMapRequest* r) { r->mutable_options()->set_occupied_threshold(200); },
      absl::StatusCode::kInvalidArgument, "options.occupied_threshold: ");
  grid_case(
      "tolerance inf",
      [](v1::ImportMapRequest* r) {
        r->mutable_options()->set_simplify_tolerance(HUGE_VAL);
      },
      absl::StatusCode::kInvalidArgument, "options.simplify_tolerance: ");
  auto image_case = [&](const char* name, auto spoil, const char* prefix) {
    v1::ImportMapRequest r;
    r.mutable_map_image()->set_resolution(0.05);
    r.mutable_map_image()->set_image("P5\n1 1\n255\n\x01");
    spoil(r.mutable_map_image());
    cases.push_back({name, r, absl::StatusCode::kInvalidArgument, prefix});
  };
  image_case(
      "empty image", [](v1::MapImage* m) { m->clear_image(); },
      "map_image.image: missing");
  image_case(
      "corrupt image", [](v1::MapImage* m) { m->set_image("GIF89a?"); },
      "map_image.image");
  image_case(
      "occupied 2", [](v1::MapImage* m) { m->set_occupied_thresh(2); },
      "map_image.occupied_thresh: 2 is outside [0, 1]");
  image_case(
      "free NaN", [&](v1::MapImage* m) { m->set_free_thresh(nan); },
      "map_image.free_thresh: ");
  image_case(
      "free = occupied",
      [](v1::MapImage* m) {
        m->set_free_thresh(0.5);
        m->set_occupied_thresh(0.5);
      },
      "map_image.free_thresh: 0.5 is not below occupied_thresh 0.5");
  image_case(
      "resolution -1", [](v1::MapImage* m) { m->set_resolution(-1); },
      "map_image.resolution: ");
  image_case(
      "yaw NaN", [&](v1::MapImage* m) { m->mutable_origin()->set_yaw(nan); },
      "map_image.origin.yaw: ");
  image_case(
      "mode 9", [](v1::MapImage* m) { m->set_mode(static_cast<v1::MapMode>(9)); },
      "map_image.mode: unknown value 9");
  for (const Case& c : cases) {
    SCOPED_TRACE(c.name);
    absl::StatusOr<MapGrid> grid = MapGridFromProto(c.request);
    ASSERT_FALSE(grid.ok());
    EXPECT_EQ(grid.status().code(), c.code) << grid.status();
    EXPECT_TRUE(absl::StartsWith(grid.status().message(), c.prefix)) << grid.status();
  }
}

TEST(ConvertMap, EachImportStepHasItsLimit) {
  v1::ImportMapRequest request;
  *request.mutable_grid() = Grid3x2();
  GridLimits small;
  small.max_cells = 5;
  absl::StatusOr<MapGrid> grid = MapGridFromProto(request, small);
  EXPECT_EQ(grid.status().code(), absl::StatusCode::kResourceExhausted);
  EXPECT_TRUE(absl::StrContains(grid.status().message(), "over the limit of 5"))
      << grid.status();
  grid = MapGridFromProto(request);
  ASSERT_TRUE(grid.ok()) << grid.status();
  SceneLimits few;
  few.max_edges = 5;
  absl::StatusOr<ImportedMap> map = ImportMapScene(*grid, few);
  EXPECT_EQ(map.status().code(), absl::StatusCode::kResourceExhausted);
  EXPECT_TRUE(absl::StartsWith(map.status().message(), "grid: its polygons have "))
      << map.status();
  map = ImportMapScene(*grid);
  ASSERT_TRUE(map.ok()) << map.status();
  const v1::ImportMapStats stats = ToProto(*map);
  EXPECT_EQ(stats.cells(), 6u);
  // Occupied (100), unknown and 65 are blocked; 64 and 10 are not.
  EXPECT_EQ(stats.blocked_cells(), 3u);
  EXPECT_EQ(stats.scene_edges(), map->scene.num_edges());
  EXPECT_EQ(stats.scene_edges(), stats.edges() + 4);
  EXPECT_GE(map->ByteSize(), 6u + map->scene.ByteSize());
  // The limit counts the workspace's 4 edges too.
  few.max_edges = map->scene.num_edges() - 1;
  EXPECT_EQ(ImportMapScene(*grid, few).status().code(),
            absl::StatusCode::kResourceExhausted);
  few.max_edges = map->scene.num_edges();
  EXPECT_TRUE(ImportMapScene(*grid, few).ok());
}

TEST(ConvertMap, MeshSceneIsTheMeshInsideItsGrownBounds) {
  MeshFile mesh;
  mesh.mesh.vertices = {{0, 0, 0}, {4, 0, 0}, {0, 2, 1}};
  mesh.mesh.triangles = {0, 1, 2};
  mesh.bounds = {{0, 0, 0}, {4, 2, 1}};
  const v1::Scene3 scene = MeshSceneToProto(mesh, 0.05, 1e-6);
  ASSERT_EQ(scene.meshes_size(), 1);
  EXPECT_EQ(scene.meshes(0).vertices_size(), 3);
  EXPECT_EQ(scene.meshes(0).triangles_size(), 3);
  EXPECT_DOUBLE_EQ(scene.workspace().min().x(), -0.2);
  EXPECT_DOUBLE_EQ(scene.workspace().max().z(), 1.2);
  // A mesh of no extent still gets a workspace.
  mesh.bounds = {{1, 1, 1}, {1, 1, 1}};
  const v1::Scene3 point = MeshSceneToProto(mesh, 0.05, 1e-6);
  EXPECT_LT(point.workspace().min().y(), point.workspace().max().y());
}

}  // namespace
}  // namespace parapath
