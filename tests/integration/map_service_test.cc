// ImportMap on a real PlannerServer in-process on 127.0.0.1:0: a grid (raw
// cells or a PNG with its YAML fields) becomes a stored scene that
// PlanPath, PlanBatch and ComputeCps use by id; a start or goal in a cell
// that is not free is INVALID_ARGUMENT naming the cell; every bad input gets
// its code and a message naming the field (over a limit: RESOURCE_EXHAUSTED
// naming the flag), and the server keeps serving after each.

#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <functional>
#include <limits>
#include <memory>
#include <string>
#include <vector>

#include "absl/strings/match.h"
#include "absl/strings/str_cat.h"
#include "client/render/png_image.h"
#include "grpcpp/grpcpp.h"
#include "gtest/gtest.h"
#include "parapath/v1/map.pb.h"
#include "parapath/v1/planner.grpc.pb.h"
#include "proto/convert.h"
#include "server/server.h"
#include "tests/integration/server_test_util.h"
#include "tests/reference/grid_path_check.h"

namespace parapath {
namespace {

using integration::HealthCheck;
using integration::StatusText;
using HealthResponse = grpc::health::v1::HealthCheckResponse;
using Code = grpc::StatusCode;

constexpr double kNan = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

// The test map, 20 x 10 cells of 0.5 m from (-1, -2): a wall in column 10
// from row 0 to row 7 (a gap in rows 8 and 9), an unknown 3 x 3 patch at rows
// 0-2, columns 15-17, one cell of occupancy 40 (free at the default 65) at
// row 5, column 3.
struct TestMap {
  uint32_t width = 20;
  uint32_t height = 10;
  double resolution = 0.5;
  double ox = -1.0;
  double oy = -2.0;
  double yaw = 0.0;
  std::vector<int8_t> cells;

  TestMap() : cells(200, 0) {
    for (int r = 0; r <= 7; ++r) At(r, 10) = 100;
    for (int r = 0; r <= 2; ++r) {
      for (int c = 15; c <= 17; ++c) At(r, c) = -1;
    }
    At(5, 3) = 40;
  }
  int8_t& At(int row, int col) { return cells[static_cast<size_t>(row) * width + col]; }

  // The world point at lattice (u, v), by this test's own transform.
  [[nodiscard]] v1::Point2 World(double u, double v) const {
    v1::Point2 p;
    p.set_x(ox + resolution * (std::cos(yaw) * u - std::sin(yaw) * v));
    p.set_y(oy + resolution * (std::sin(yaw) * u + std::cos(yaw) * v));
    return p;
  }
  [[nodiscard]] v1::Point2 CellCentre(int row, int col) const {
    return World(col + 0.5, row + 0.5);
  }

  [[nodiscard]] v1::OccupancyGrid Grid() const {
    v1::OccupancyGrid g;
    g.set_width(width);
    g.set_height(height);
    g.set_resolution(resolution);
    g.mutable_origin()->set_x(ox);
    g.mutable_origin()->set_y(oy);
    g.mutable_origin()->set_yaw(yaw);
    g.set_data(std::string(reinterpret_cast<const char*>(cells.data()), cells.size()));
    return g;
  }

  // The same cells as a trinary map_server PNG (negate 0: 0 occupied, 254
  // free, 205 unknown; the 40 cell as free), with its YAML fields.
  [[nodiscard]] v1::MapImage Image() const {
    std::vector<uint8_t> pixels(cells.size());
    for (uint32_t r = 0; r < height; ++r) {
      for (uint32_t c = 0; c < width; ++c) {
        const int8_t v = cells[static_cast<size_t>(r) * width + c];
        pixels[static_cast<size_t>(height - 1 - r) * width + c] = v < 0     ? 205
                                                                  : v >= 65 ? 0
                                                                            : 254;
      }
    }
    absl::StatusOr<std::string> png = render::EncodeGrayPng(width, height, pixels);
    EXPECT_TRUE(png.ok()) << png.status();
    v1::MapImage image;
    image.set_image(png.ok() ? *png : "");
    image.set_resolution(resolution);
    image.mutable_origin()->set_x(ox);
    image.mutable_origin()->set_y(oy);
    image.mutable_origin()->set_yaw(yaw);
    image.set_occupied_thresh(0.65);
    image.set_free_thresh(0.196);
    return image;
  }

  [[nodiscard]] reference::RawGrid Raw() const {
    reference::RawGrid g;
    g.width = width;
    g.height = height;
    g.resolution = resolution;
    g.origin_x = ox;
    g.origin_y = oy;
    g.yaw = yaw;
    g.cells = cells;
    return g;
  }
};

v1::ImportMapRequest GridRequest(const TestMap& map) {
  v1::ImportMapRequest request;
  *request.mutable_grid() = map.Grid();
  return request;
}

std::vector<reference::Leg> LegsOf(const v1::Path& path) {
  std::vector<reference::Leg> legs;
  if (path.segments_size() == 0) {
    legs.push_back({path.start().x(), path.start().y(), path.control().x(),
                    path.control().y(), path.goal().x(), path.goal().y()});
  }
  for (const v1::PathSegment& s : path.segments()) {
    legs.push_back({s.start().x(), s.start().y(), s.control().x(), s.control().y(),
                    s.goal().x(), s.goal().y()});
  }
  return legs;
}

class MapServiceTest : public ::testing::Test {
 protected:
  void StartServer(const ServerConfig& base) {
    ServerConfig config = base;
    config.listen = "127.0.0.1:0";
    config.threads = 2;
    absl::StatusOr<std::unique_ptr<PlannerServer>> server = PlannerServer::Start(config);
    ASSERT_TRUE(server.ok()) << server.status();
    server_ = *std::move(server);
    channel_ = integration::LocalChannel(server_->port());
    stub_ = v1::PlannerService::NewStub(channel_);
  }
  void SetUp() override {
    ServerConfig config;
    config.max_map_cells = 10'000;
    config.max_edges = 2'000;
    StartServer(config);
  }

  grpc::Status Import(const v1::ImportMapRequest& request,
                      v1::ImportMapResponse* response) {
    grpc::ClientContext context;
    context.set_deadline(std::chrono::system_clock::now() + std::chrono::seconds(60));
    return stub_->ImportMap(&context, request, response);
  }
  grpc::Status Plan(const v1::PlanPathRequest& request, v1::PlanPathResponse* response) {
    grpc::ClientContext context;
    context.set_deadline(std::chrono::system_clock::now() + std::chrono::seconds(60));
    return stub_->PlanPath(&context, request, response);
  }
  v1::PlanPathRequest ById(const std::string& id, v1::Point2 start, v1::Point2 goal) {
    v1::PlanPathRequest request;
    request.set_scene_id(id);
    *request.mutable_start() = start;
    *request.mutable_goal() = goal;
    request.mutable_options()->set_theta_slices(180);
    return request;
  }

  std::unique_ptr<PlannerServer> server_;
  std::shared_ptr<grpc::Channel> channel_;
  std::unique_ptr<v1::PlannerService::Stub> stub_;
};

TEST_F(MapServiceTest, ImportedMapIsPlannedByIdAroundItsCells) {
  const TestMap map;
  v1::ImportMapRequest request = GridRequest(map);
  request.set_include_scene(true);
  v1::ImportMapResponse imported;
  grpc::Status s = Import(request, &imported);
  ASSERT_TRUE(s.ok()) << StatusText(s);
  EXPECT_TRUE(absl::StartsWith(imported.scene_id(), "sha256:")) << imported.scene_id();
  EXPECT_EQ(imported.stats().width(), 20u);
  EXPECT_EQ(imported.stats().height(), 10u);
  EXPECT_EQ(imported.stats().cells(), 200u);
  EXPECT_EQ(imported.stats().blocked_cells(),
            8u + 9u);  // The wall and the unknown patch.
  EXPECT_EQ(imported.stats().obstacles(), 2u);
  EXPECT_GT(imported.stats().edges(), 0u);
  EXPECT_EQ(imported.stats().scene_edges(), imported.stats().edges() + 4);
  EXPECT_EQ(imported.scene().obstacles_size(), 2);
  EXPECT_GE(imported.stored_bytes(), 200u);

  // Left of the wall to right of it: through the gap in rows 8-9.
  v1::PlanPathRequest plan =
      ById(imported.scene_id(), map.CellCentre(2, 4), map.CellCentre(2, 13));
  plan.mutable_options()->set_allow_chain(true);
  v1::PlanPathResponse response;
  s = Plan(plan, &response);
  ASSERT_TRUE(s.ok()) << StatusText(s);
  ASSERT_TRUE(response.status() == v1::PLAN_STATUS_FOUND ||
              response.status() == v1::PLAN_STATUS_FOUND_CHAIN)
      << v1::PlanStatus_Name(response.status());
  const reference::GridPathReport report =
      reference::CheckGridPath(map.Raw(), LegsOf(response.path()));
  EXPECT_FALSE(report.touches) << "cell (" << report.touch_row << ", " << report.touch_col
                               << ")";
  EXPECT_EQ(response.stats().scene_edges(), imported.stats().scene_edges());

  // PlanBatch by id: a bad query gets its cell message, the others still run.
  v1::PlanBatchRequest batch;
  batch.set_scene_id(imported.scene_id());
  batch.mutable_options()->set_theta_slices(180);
  batch.mutable_options()->set_allow_chain(true);
  for (const auto& [start, goal] :
       {std::pair{map.CellCentre(1, 1), map.CellCentre(6, 8)},
        std::pair{map.CellCentre(3, 10), map.CellCentre(6, 8)},
        std::pair{map.CellCentre(9, 2), map.CellCentre(9, 18)}}) {
    v1::Query* q = batch.add_queries();
    *q->mutable_start() = start;
    *q->mutable_goal() = goal;
  }
  grpc::ClientContext context;
  auto reader = stub_->PlanBatch(&context, batch);
  std::vector<v1::PlanBatchResponse> answers;
  for (v1::PlanBatchResponse answer; reader->Read(&answer);) answers.push_back(answer);
  s = reader->Finish();
  ASSERT_TRUE(s.ok()) << StatusText(s);
  ASSERT_EQ(answers.size(), 3u);
  EXPECT_FALSE(answers[0].has_error());
  EXPECT_FALSE(answers[2].has_error());
  ASSERT_TRUE(answers[1].has_error());
  EXPECT_EQ(answers[1].error().code(), static_cast<int>(Code::INVALID_ARGUMENT));
  EXPECT_TRUE(absl::StartsWith(answers[1].error().message(), "queries[1].start: "))
      << answers[1].error().message();
  EXPECT_TRUE(absl::StrContains(answers[1].error().message(), "(row 3, col 10)"))
      << answers[1].error().message();
  for (int i : {0, 2}) {
    ASSERT_TRUE(answers[i].status() == v1::PLAN_STATUS_FOUND ||
                answers[i].status() == v1::PLAN_STATUS_FOUND_CHAIN);
    EXPECT_FALSE(reference::CheckGridPath(map.Raw(), LegsOf(answers[i].path())).touches);
  }

  // ComputeCps by id.
  grpc::ClientContext cps_context;
  v1::ComputeCpsResponse cps;
  s = stub_->ComputeCps(
      &cps_context,
      ToComputeCpsRequest(
          ById(imported.scene_id(), map.CellCentre(1, 1), map.CellCentre(6, 8))),
      &cps);
  ASSERT_TRUE(s.ok()) << StatusText(s);
  EXPECT_EQ(cps.cps().slices_size(), 180);
}

TEST_F(MapServiceTest, AStartOrGoalInACellThatIsNotFreeIsInvalidArgumentNamingTheCell) {
  TestMap map;
  map.yaw = 0.6;  // The cells are found by the rotated frame.
  v1::ImportMapResponse imported;
  grpc::Status s = Import(GridRequest(map), &imported);
  ASSERT_TRUE(s.ok()) << StatusText(s);
  struct Endpoint {
    const char* name;
    v1::Point2 start;
    v1::Point2 goal;
    std::string prefix;
    std::string cell;
    std::string why;
  };
  const std::vector<Endpoint> cases = {
      {"start in the wall", map.CellCentre(4, 10), map.CellCentre(1, 1),
       "start: ", "(row 4, col 10)", "occupied"},
      {"goal in the unknown patch", map.CellCentre(1, 1), map.CellCentre(1, 16),
       "goal: ", "(row 1, col 16)", "unknown"},
      {"start outside the map", map.World(-3, 2), map.CellCentre(1, 1),
       "start: ", "outside the map", "20 x 10"},
  };
  for (const Endpoint& c : cases) {
    SCOPED_TRACE(c.name);
    v1::PlanPathResponse response;
    s = Plan(ById(imported.scene_id(), c.start, c.goal), &response);
    EXPECT_EQ(s.error_code(), Code::INVALID_ARGUMENT) << StatusText(s);
    EXPECT_TRUE(absl::StartsWith(s.error_message(), c.prefix)) << s.error_message();
    EXPECT_TRUE(absl::StrContains(s.error_message(), c.cell)) << s.error_message();
    EXPECT_TRUE(absl::StrContains(s.error_message(), c.why)) << s.error_message();
    std::printf("%s: %s\n", c.name, s.error_message().c_str());
  }
  // The occupancy-40 cell is free at the default threshold, blocked at 30.
  v1::PlanPathResponse response;
  s = Plan(ById(imported.scene_id(), map.CellCentre(5, 3), map.CellCentre(1, 1)),
           &response);
  EXPECT_TRUE(s.ok()) << StatusText(s);
  v1::ImportMapRequest strict = GridRequest(map);
  strict.mutable_options()->set_occupied_threshold(30);
  v1::ImportMapResponse strict_imported;
  ASSERT_TRUE(Import(strict, &strict_imported).ok());
  EXPECT_NE(strict_imported.scene_id(), imported.scene_id());
  s = Plan(ById(strict_imported.scene_id(), map.CellCentre(5, 3), map.CellCentre(1, 1)),
           &response);
  EXPECT_EQ(s.error_code(), Code::INVALID_ARGUMENT) << StatusText(s);
  EXPECT_TRUE(absl::StrContains(s.error_message(), "(row 5, col 3)"))
      << s.error_message();
  EXPECT_TRUE(absl::StrContains(s.error_message(), "40")) << s.error_message();
  // With allow_unknown the unknown patch is free.
  v1::ImportMapRequest lenient = GridRequest(map);
  lenient.mutable_options()->set_allow_unknown(true);
  v1::ImportMapResponse lenient_imported;
  ASSERT_TRUE(Import(lenient, &lenient_imported).ok());
  s = Plan(ById(lenient_imported.scene_id(), map.CellCentre(1, 1), map.CellCentre(1, 16)),
           &response);
  EXPECT_TRUE(s.ok()) << StatusText(s);
}

TEST_F(MapServiceTest, TheSameCellsAsAPngGiveTheSameSceneId) {
  const TestMap map;
  v1::ImportMapResponse raw;
  ASSERT_TRUE(Import(GridRequest(map), &raw).ok());
  v1::ImportMapResponse again;
  ASSERT_TRUE(Import(GridRequest(map), &again).ok());
  EXPECT_EQ(again.scene_id(), raw.scene_id());
  // The 40 cell becomes 0 (free) in the PNG, so compare with a grid that says
  // so too.
  TestMap trinary = map;
  trinary.At(5, 3) = 0;
  v1::ImportMapResponse raw_trinary;
  ASSERT_TRUE(Import(GridRequest(trinary), &raw_trinary).ok());
  v1::ImportMapRequest request;
  *request.mutable_map_image() = map.Image();
  v1::ImportMapResponse png;
  const grpc::Status s = Import(request, &png);
  ASSERT_TRUE(s.ok()) << StatusText(s);
  EXPECT_EQ(png.scene_id(), raw_trinary.scene_id());
  EXPECT_EQ(png.stats().blocked_cells(), raw.stats().blocked_cells());
}

TEST_F(MapServiceTest, StoredBytesCountTheCells) {
  TestMap map;
  map.width = 100;
  map.height = 100;
  map.cells.assign(10'000, 0);
  for (int r = 20; r < 80; ++r) map.At(r, 50) = 100;
  v1::ImportMapRequest request = GridRequest(map);
  request.set_include_scene(true);
  v1::ImportMapResponse imported;
  ASSERT_TRUE(Import(request, &imported).ok());
  grpc::ClientContext context;
  v1::PutSceneRequest put;
  *put.mutable_scene() = imported.scene();
  v1::PutSceneResponse stored;
  ASSERT_TRUE(stub_->PutScene(&context, put, &stored).ok());
  // The same polygons without their cells: another id, 10,000 bytes fewer.
  EXPECT_NE(stored.scene_id(), imported.scene_id());
  EXPECT_GE(imported.stored_bytes(), stored.stored_bytes() + 10'000);
}

struct BadCase {
  std::string name;
  std::function<void(v1::ImportMapRequest*)> spoil;
  Code code;
  std::string start;  // The message starts with it ...
  std::string also;   // ... and contains this.
};

std::vector<BadCase> BadCases() {
  auto with_image = [](v1::ImportMapRequest* r) {
    *r->mutable_map_image() = TestMap().Image();
  };
  std::vector<BadCase> cases = {
      {"no map", [](v1::ImportMapRequest* r) { r->clear_grid(); }, Code::INVALID_ARGUMENT,
       "map_source: missing", ""},
      {"width 0", [](v1::ImportMapRequest* r) { r->mutable_grid()->set_width(0); },
       Code::INVALID_ARGUMENT, "grid.width", ""},
      {"data shorter than width * height",
       [](v1::ImportMapRequest* r) { r->mutable_grid()->mutable_data()->pop_back(); },
       Code::INVALID_ARGUMENT, "grid.data: 199 bytes", "200"},
      {"data longer than width * height",
       [](v1::ImportMapRequest* r) { r->mutable_grid()->mutable_data()->push_back(0); },
       Code::INVALID_ARGUMENT, "grid.data: 201 bytes", "200"},
      {"a cell of 101",
       [](v1::ImportMapRequest* r) { (*r->mutable_grid()->mutable_data())[7] = 101; },
       Code::INVALID_ARGUMENT, "grid.data[7]: 101", ""},
      {"a cell of -2",
       [](v1::ImportMapRequest* r) {
         (*r->mutable_grid()->mutable_data())[7] = static_cast<char>(-2);
       },
       Code::INVALID_ARGUMENT, "grid.data[7]: -2", ""},
      {"resolution 0",
       [](v1::ImportMapRequest* r) { r->mutable_grid()->set_resolution(0); },
       Code::INVALID_ARGUMENT, "grid.resolution", ""},
      {"resolution -0.5",
       [](v1::ImportMapRequest* r) { r->mutable_grid()->set_resolution(-0.5); },
       Code::INVALID_ARGUMENT, "grid.resolution", ""},
      {"resolution NaN",
       [](v1::ImportMapRequest* r) { r->mutable_grid()->set_resolution(kNan); },
       Code::INVALID_ARGUMENT, "grid.resolution", ""},
      {"origin x NaN",
       [](v1::ImportMapRequest* r) { r->mutable_grid()->mutable_origin()->set_x(kNan); },
       Code::INVALID_ARGUMENT, "grid.origin.x", ""},
      {"origin yaw infinite",
       [](v1::ImportMapRequest* r) {
         r->mutable_grid()->mutable_origin()->set_yaw(kInf);
       },
       Code::INVALID_ARGUMENT, "grid.origin.yaw", ""},
      {"over --max-map-cells (raw)",
       [](v1::ImportMapRequest* r) {
         r->mutable_grid()->set_width(101);
         r->mutable_grid()->set_height(100);
         r->mutable_grid()->set_data(std::string(10'100, '\0'));
       },
       Code::RESOURCE_EXHAUSTED, "grid: 101 x 100 = 10100 cells", "(--max-map-cells)"},
      {"over --max-edges",
       [](v1::ImportMapRequest* r) {
         // A checkerboard of single cells: 4 edges each, > 2000.
         v1::OccupancyGrid* g = r->mutable_grid();
         g->set_width(99);
         g->set_height(99);
         std::string data(99 * 99, '\0');
         for (int i = 0; i < 99 * 99; ++i) {
           if ((i / 99) % 2 == 0 && (i % 99) % 2 == 0) data[i] = 100;
         }
         g->set_data(data);
       },
       Code::RESOURCE_EXHAUSTED, "grid: its polygons have 10000 edges", "(--max-edges)"},
      {"image: empty",
       [&](v1::ImportMapRequest* r) {
         with_image(r);
         r->mutable_map_image()->clear_image();
       },
       Code::INVALID_ARGUMENT, "map_image.image: missing", ""},
      {"image: corrupt bytes",
       [&](v1::ImportMapRequest* r) {
         with_image(r);
         r->mutable_map_image()->set_image("this is not a PNG, PGM or BMP file");
       },
       Code::INVALID_ARGUMENT, "map_image.image", ""},
      {"image: truncated PNG",
       [&](v1::ImportMapRequest* r) {
         with_image(r);
         std::string bytes = r->map_image().image();
         bytes.resize(bytes.size() / 2);
         r->mutable_map_image()->set_image(bytes);
       },
       Code::INVALID_ARGUMENT, "map_image.image", ""},
      {"image: occupied_thresh 1.5",
       [&](v1::ImportMapRequest* r) {
         with_image(r);
         r->mutable_map_image()->set_occupied_thresh(1.5);
       },
       Code::INVALID_ARGUMENT, "map_image.occupied_thresh", ""},
      {"image: free_thresh -0.1",
       [&](v1::ImportMapRequest* r) {
         with_image(r);
         r->mutable_map_image()->set_free_thresh(-0.1);
       },
       Code::INVALID_ARGUMENT, "map_image.free_thresh", ""},
      {"image: occupied_thresh NaN",
       [&](v1::ImportMapRequest* r) {
         with_image(r);
         r->mutable_map_image()->set_occupied_thresh(kNan);
       },
       Code::INVALID_ARGUMENT, "map_image.occupied_thresh", ""},
      {"image: free_thresh >= occupied_thresh",
       [&](v1::ImportMapRequest* r) {
         with_image(r);
         r->mutable_map_image()->set_free_thresh(0.7);
       },
       Code::INVALID_ARGUMENT, "map_image.free_thresh", "occupied_thresh"},
      {"image: resolution 0",
       [&](v1::ImportMapRequest* r) {
         with_image(r);
         r->mutable_map_image()->set_resolution(0);
       },
       Code::INVALID_ARGUMENT, "map_image.resolution", ""},
      {"image: origin y NaN",
       [&](v1::ImportMapRequest* r) {
         with_image(r);
         r->mutable_map_image()->mutable_origin()->set_y(kNan);
       },
       Code::INVALID_ARGUMENT, "map_image.origin.y", ""},
      {"image: mode 7",
       [&](v1::ImportMapRequest* r) {
         with_image(r);
         r->mutable_map_image()->set_mode(static_cast<v1::MapMode>(7));
       },
       Code::INVALID_ARGUMENT, "map_image.mode", ""},
      {"image: over --max-map-cells",
       [&](v1::ImportMapRequest* r) {
         TestMap big;
         big.width = 200;
         big.height = 100;
         big.cells.assign(20'000, 0);
         *r->mutable_map_image() = big.Image();
       },
       Code::RESOURCE_EXHAUSTED, "map_image.image", "(--max-map-cells)"},
      {"options: occupied_threshold 101",
       [](v1::ImportMapRequest* r) { r->mutable_options()->set_occupied_threshold(101); },
       Code::INVALID_ARGUMENT, "options.occupied_threshold", ""},
      {"options: simplify_tolerance -1",
       [](v1::ImportMapRequest* r) { r->mutable_options()->set_simplify_tolerance(-1); },
       Code::INVALID_ARGUMENT, "options.simplify_tolerance", ""},
      {"options: simplify_tolerance NaN",
       [](v1::ImportMapRequest* r) {
         r->mutable_options()->set_simplify_tolerance(kNan);
       },
       Code::INVALID_ARGUMENT, "options.simplify_tolerance", ""},
  };
  return cases;
}

TEST_F(MapServiceTest, BadInputGetsItsCodeNamingTheFieldAndTheServerKeepsServing) {
  const TestMap map;
  v1::ImportMapResponse good;
  ASSERT_TRUE(Import(GridRequest(map), &good).ok());
  for (const BadCase& c : BadCases()) {
    SCOPED_TRACE(c.name);
    v1::ImportMapRequest request = GridRequest(map);
    c.spoil(&request);
    v1::ImportMapResponse response;
    const grpc::Status s = Import(request, &response);
    EXPECT_EQ(s.error_code(), c.code) << StatusText(s);
    EXPECT_TRUE(absl::StartsWith(s.error_message(), c.start))
        << "\"" << s.error_message() << "\" does not start with \"" << c.start << "\"";
    EXPECT_TRUE(absl::StrContains(s.error_message(), c.also)) << s.error_message();
    std::printf(
        "%-40s %s: %s\n", c.name.c_str(),
        absl::StatusCodeToString(static_cast<absl::StatusCode>(s.error_code())).c_str(),
        s.error_message().c_str());
    // Still serving: the map stored before plans by id.
    v1::PlanPathResponse plan;
    const grpc::Status ok =
        Plan(ById(good.scene_id(), map.CellCentre(1, 1), map.CellCentre(6, 8)), &plan);
    ASSERT_TRUE(ok.ok()) << "the server stopped serving: " << StatusText(ok);
  }
  HealthResponse::ServingStatus serving = HealthResponse::UNKNOWN;
  const grpc::Status s = HealthCheck(channel_, "parapath.v1.PlannerService", &serving);
  ASSERT_TRUE(s.ok()) << StatusText(s);
  EXPECT_EQ(serving, HealthResponse::SERVING);
}

TEST_F(MapServiceTest, AGridOverMaxMessageBytesIsResourceExhaustedAndTheServerServes) {
  ServerConfig config;
  config.max_message_bytes = 64 << 10;
  StartServer(config);
  TestMap big;
  big.width = 300;
  big.height = 300;
  big.cells.assign(90'000, 0);
  v1::ImportMapResponse response;
  grpc::Status s = Import(GridRequest(big), &response);
  EXPECT_EQ(s.error_code(), Code::RESOURCE_EXHAUSTED) << StatusText(s);
  std::printf("over --max-message-bytes: %s\n", s.error_message().c_str());
  // The same cells as a PNG fit.
  v1::ImportMapRequest request;
  *request.mutable_map_image() = big.Image();
  EXPECT_LT(request.ByteSizeLong(), size_t{64} << 10);
  s = Import(request, &response);
  ASSERT_TRUE(s.ok()) << StatusText(s);
  v1::PlanPathResponse plan;
  s = Plan(ById(response.scene_id(), big.CellCentre(1, 1), big.CellCentre(290, 290)),
           &plan);
  ASSERT_TRUE(s.ok()) << StatusText(s);
  EXPECT_EQ(plan.status(), v1::PLAN_STATUS_FOUND);
}

}  // namespace
}  // namespace parapath
