// Runs the real `parapath` binary on maps and meshes: `import MAP.yaml` and
// `import MESH` (a Scene and a Scene3 in proto JSON, the numbers on stderr),
// `plan --map` in embedded mode and with --server against a real
// parapath_server child, and its --svg (well-formed XML holding the cells as
// an embedded PNG, the polygons and the path). The map files are written by
// the test (a PGM and its YAML), never taken from elsewhere.

#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <regex>
#include <string>
#include <vector>

#include "absl/strings/escaping.h"
#include "absl/strings/match.h"
#include "absl/strings/str_cat.h"
#include "google/protobuf/util/message_differencer.h"
#include "gtest/gtest.h"
#include "parapath/v1/plan.pb.h"
#include "parapath/v1/scene.pb.h"
#include "parapath/v1/scene3.pb.h"
#include "proto/json.h"
#include "tests/integration/cli_test_util.h"
#include "tests/reference/grid_path_check.h"
#include "tests/unit/render/svg_dom.h"

namespace parapath {
namespace {

namespace fs = std::filesystem;
using integration::CliRun;
using integration::ReadAll;
using integration::RunCli;
using integration::ServerProcess;
using integration::WriteAll;

// 20 x 10 cells of 0.5 m from (-1, -2): a wall in column 10, rows 0-7, and an
// unknown patch in rows 0-2, columns 15-17.
reference::RawGrid TestGrid() {
  reference::RawGrid g;
  g.width = 20;
  g.height = 10;
  g.resolution = 0.5;
  g.origin_x = -1.0;
  g.origin_y = -2.0;
  g.cells.assign(200, 0);
  for (int r = 0; r <= 7; ++r) g.cells[r * 20 + 10] = 100;
  for (int r = 0; r <= 2; ++r) {
    for (int c = 15; c <= 17; ++c) g.cells[r * 20 + c] = -1;
  }
  return g;
}

std::string Centre(const reference::RawGrid& g, int row, int col) {
  return absl::StrCat(g.origin_x + g.resolution * (col + 0.5), ",",
                      g.origin_y + g.resolution * (row + 0.5));
}

class CliMapTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = absl::StrCat(::testing::TempDir(), "cli_map_", ::getpid());
    fs::create_directories(dir_);
    // The grid as a trinary PGM (0 occupied, 254 free, 205 unknown), image
    // rows top to bottom.
    const reference::RawGrid g = TestGrid();
    std::string pgm = absl::StrCat("P5\n# written by cli_map_test\n", g.width, " ",
                                   g.height, "\n255\n");
    for (int row = static_cast<int>(g.height) - 1; row >= 0; --row) {
      for (uint32_t col = 0; col < g.width; ++col) {
        const int8_t v = g.cells[row * g.width + col];
        pgm.push_back(static_cast<char>(v < 0 ? 205 : v >= 65 ? 0 : 254));
      }
    }
    WriteAll(dir_ + "/room.pgm", pgm);
    yaml_ = dir_ + "/room.yaml";
    WriteAll(yaml_,
             "image: room.pgm\nresolution: 0.5\norigin: [-1.0, -2.0, 0.0]\nnegate: 0\n"
             "occupied_thresh: 0.65\nfree_thresh: 0.196\n");
  }
  void TearDown() override { fs::remove_all(dir_); }

  std::string dir_;
  std::string yaml_;
};

TEST_F(CliMapTest, ImportWritesTheSceneAndPrintsCellsPolygonsEdgesAndSeconds) {
  const std::string out = dir_ + "/room.scene.json";
  const CliRun run = RunCli({"import", yaml_, "-o", out});
  ASSERT_EQ(run.exit_code, 0) << run.err;
  const std::regex line(
      R"(parapath import: .*room\.yaml: cells=200 \(20 x 10\) blocked=17 polygons=2 )"
      R"(holes=0 edges=(\d+) \(exact (\d+)\) seconds=[0-9.e-]+ -> .*room\.scene\.json\n)");
  std::smatch m;
  ASSERT_TRUE(std::regex_match(run.err, m, line)) << run.err;
  EXPECT_EQ(m[1], m[2]);  // No simplification.
  v1::Scene scene;
  ASSERT_TRUE(ReadJsonFile(out, &scene).ok());
  EXPECT_EQ(scene.workspace().points_size(), 4);
  EXPECT_EQ(scene.obstacles_size(), 2);
  size_t edges = 0;
  for (const v1::Polygon2& o : scene.obstacles()) edges += o.points_size();
  EXPECT_EQ(std::to_string(edges), m[1].str());
  // Written with the proto field names.
  EXPECT_TRUE(absl::StrContains(ReadAll(out), "\"workspace\"")) << ReadAll(out);

  // The scene is an ordinary scene file: batch plans on it.
  const std::string queries = dir_ + "/q.json";
  WriteAll(queries, absl::StrCat(R"({"queries": [{"start": {"x": 0, "y": 0}, )",
                                 R"("goal": {"x": 2, "y": 1}}]})"));
  const CliRun batch = RunCli({"batch", out, queries});
  EXPECT_EQ(batch.exit_code, 0) << batch.err;
  EXPECT_TRUE(absl::StrContains(batch.out, "FOUND")) << batch.out;
}

TEST_F(CliMapTest, ImportOptionsChangeTheRule) {
  const std::string out = dir_ + "/lenient.json";
  const CliRun run = RunCli({"import", yaml_, "-o", out, "--allow-unknown"});
  ASSERT_EQ(run.exit_code, 0) << run.err;
  EXPECT_TRUE(absl::StrContains(run.err, "blocked=8 polygons=1")) << run.err;
  const CliRun simplified = RunCli(
      {"import", yaml_, "-o", out, "--simplify", "0.3", "--occupied-threshold", "50"});
  ASSERT_EQ(simplified.exit_code, 0) << simplified.err;
  EXPECT_TRUE(absl::StrContains(simplified.err, "polygons=2")) << simplified.err;
}

TEST_F(CliMapTest, ImportErrorsNameTheFileAndField) {
  const std::string out = dir_ + "/bad.json";
  WriteAll(dir_ + "/no_resolution.yaml",
           "image: room.pgm\norigin: [0, 0, 0]\nnegate: 0\noccupied_thresh: 0.65\n"
           "free_thresh: 0.196\n");
  CliRun run = RunCli({"import", dir_ + "/no_resolution.yaml", "-o", out});
  EXPECT_EQ(run.exit_code, 2) << run.err;
  EXPECT_TRUE(absl::StrContains(run.err, "no_resolution.yaml")) << run.err;
  EXPECT_TRUE(absl::StrContains(run.err, "resolution")) << run.err;
  WriteAll(dir_ + "/no_image.yaml",
           "image: missing.pgm\nresolution: 0.5\norigin: [0, 0, 0]\nnegate: 0\n"
           "occupied_thresh: 0.65\nfree_thresh: 0.196\n");
  run = RunCli({"import", dir_ + "/no_image.yaml", "-o", out});
  EXPECT_EQ(run.exit_code, 1) << run.err;  // NOT_FOUND
  EXPECT_TRUE(absl::StrContains(run.err, "missing.pgm")) << run.err;
  WriteAll(dir_ + "/corrupt.pgm", "P5\n20 10\n255\nshort");
  WriteAll(dir_ + "/corrupt.yaml",
           "image: corrupt.pgm\nresolution: 0.5\norigin: [0, 0, 0]\nnegate: 0\n"
           "occupied_thresh: 0.65\nfree_thresh: 0.196\n");
  run = RunCli({"import", dir_ + "/corrupt.yaml", "-o", out});
  EXPECT_EQ(run.exit_code, 2) << run.err;
  EXPECT_TRUE(absl::StrContains(run.err, "corrupt.yaml: image \"corrupt.pgm\": "))
      << run.err;
  EXPECT_FALSE(fs::exists(out));
}

// A binary STL of the unit cube: 12 triangles.
std::string CubeStl(double size) {
  const float s = static_cast<float>(size);
  const float v[8][3] = {{0, 0, 0}, {s, 0, 0}, {s, s, 0}, {0, s, 0},
                         {0, 0, s}, {s, 0, s}, {s, s, s}, {0, s, s}};
  const int faces[12][3] = {{0, 2, 1}, {0, 3, 2}, {4, 5, 6}, {4, 6, 7},
                            {0, 1, 5}, {0, 5, 4}, {1, 2, 6}, {1, 6, 5},
                            {2, 3, 7}, {2, 7, 6}, {3, 0, 4}, {3, 4, 7}};
  std::string stl(80, ' ');
  auto put = [&stl](const void* p, size_t n) {
    stl.append(static_cast<const char*>(p), n);
  };
  const uint32_t count = 12;
  put(&count, 4);
  for (const auto& f : faces) {
    const float normal[3] = {0, 0, 0};
    put(normal, 12);
    for (int k = 0; k < 3; ++k) put(v[f[k]], 12);
    const uint16_t attributes = 0;
    put(&attributes, 2);
  }
  return stl;
}

TEST_F(CliMapTest, ImportOfAMeshWritesAScene3) {
  const std::string stl = dir_ + "/cube.stl";
  WriteAll(stl, CubeStl(2.0));
  const std::string out = dir_ + "/cube.scene3.json";
  const CliRun run = RunCli({"import", stl, "-o", out});
  ASSERT_EQ(run.exit_code, 0) << run.err;
  EXPECT_TRUE(absl::StrContains(run.err, "triangles=12")) << run.err;
  EXPECT_TRUE(absl::StrContains(run.err, "seconds=")) << run.err;
  v1::Scene3 scene;
  ASSERT_TRUE(ReadJsonFile(out, &scene).ok());
  ASSERT_EQ(scene.meshes_size(), 1);
  EXPECT_EQ(scene.meshes(0).triangles_size(), 36);
  // The workspace: the bounds [0, 2]^3 grown by 5% of 2 on every side.
  EXPECT_NEAR(scene.workspace().min().x(), -0.1, 1e-9);
  EXPECT_NEAR(scene.workspace().max().z(), 2.1, 1e-9);

  // An OBJ of quads is triangulated; --scale and --up-axis apply.
  const std::string obj = dir_ + "/box.obj";
  WriteAll(obj,
           "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nv 0 0 3\nv 1 0 3\nv 1 1 3\nv 0 1 3\n"
           "f 1 4 3 2\nf 5 6 7 8\nf 1 2 6 5\nf 2 3 7 6\nf 3 4 8 7\nf 4 1 5 8\n");
  const CliRun quads =
      RunCli({"import", obj, "-o", out, "--scale", "2", "--up-axis", "y"});
  ASSERT_EQ(quads.exit_code, 0) << quads.err;
  EXPECT_TRUE(absl::StrContains(quads.err, "triangles=12")) << quads.err;
  ASSERT_TRUE(ReadJsonFile(out, &scene).ok());
  // The file's y (0..2 after scaling) is now z; its z (0..6) lies along -y or
  // +y: either way the box is 2 x 6 x 2 across.
  const v1::Box3& ws = scene.workspace();
  EXPECT_NEAR(ws.max().z() - ws.min().z(), 2.0 * 1.3, 1e-6);
  EXPECT_NEAR(ws.max().y() - ws.min().y(), 6.0 + 2 * 0.3, 1e-6);

  const std::string corrupt = dir_ + "/corrupt.stl";
  WriteAll(corrupt, "solid nothing\nthis is not an stl\n");
  const CliRun bad = RunCli({"import", corrupt, "-o", out});
  EXPECT_EQ(bad.exit_code, 2) << bad.err;
  EXPECT_TRUE(absl::StrContains(bad.err, "corrupt.stl")) << bad.err;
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

void ClearTimings(v1::PlanPathResponse* r) {
  r->mutable_stats()->clear_map_seconds();
  r->mutable_stats()->clear_select_seconds();
  r->mutable_stats()->clear_chain_seconds();
}

TEST_F(CliMapTest, PlanOnTheMapEmbeddedAndOnAServerGiveTheSamePath) {
  const reference::RawGrid g = TestGrid();
  const std::vector<std::string> args = {
      "plan",   "--map",          yaml_,           "--start",  Centre(g, 2, 4),
      "--goal", Centre(g, 2, 13), "--allow-chain", "--slices", "180"};
  const CliRun embedded = RunCli(args);
  ASSERT_EQ(embedded.exit_code, 0) << embedded.err;
  EXPECT_TRUE(
      absl::StrContains(embedded.err, "cells=200 (20 x 10) blocked=17 polygons=2"))
      << embedded.err;
  v1::PlanPathResponse a;
  ASSERT_TRUE(ParseJson(embedded.out, "embedded", &a).ok()) << embedded.out;
  ASSERT_TRUE(a.status() == v1::PLAN_STATUS_FOUND ||
              a.status() == v1::PLAN_STATUS_FOUND_CHAIN);
  EXPECT_FALSE(reference::CheckGridPath(g, LegsOf(a.path())).touches);

  ServerProcess server;
  ASSERT_FALSE(server.target().empty());
  std::vector<std::string> remote_args = args;
  remote_args.insert(remote_args.end(), {"--server", server.target()});
  const CliRun remote = RunCli(remote_args);
  ASSERT_EQ(remote.exit_code, 0) << remote.err;
  v1::PlanPathResponse b;
  ASSERT_TRUE(ParseJson(remote.out, "remote", &b).ok()) << remote.out;
  ClearTimings(&a);
  ClearTimings(&b);
  EXPECT_TRUE(google::protobuf::util::MessageDifferencer::Equals(a, b))
      << embedded.out << "\n"
      << remote.out;

  // A start in the wall: INVALID_ARGUMENT naming the cell, in both modes.
  for (const bool on_server : {false, true}) {
    std::vector<std::string> blocked = {
        "plan", "--map", yaml_, "--start", Centre(g, 4, 10), "--goal", Centre(g, 2, 13)};
    if (on_server) blocked.insert(blocked.end(), {"--server", server.target()});
    const CliRun run = RunCli(blocked);
    EXPECT_EQ(run.exit_code, 2) << run.err;
    EXPECT_TRUE(absl::StrContains(run.err, "start: ")) << run.err;
    EXPECT_TRUE(absl::StrContains(run.err, "(row 4, col 10)")) << run.err;
    EXPECT_TRUE(absl::StrContains(run.err, "occupied")) << run.err;
    EXPECT_TRUE(absl::StrContains(run.err, "INVALID_ARGUMENT")) << run.err;
    EXPECT_TRUE(run.out.empty()) << run.out;
  }
}

TEST_F(CliMapTest, PlanOnTheMapFlagErrors) {
  CliRun run = RunCli({"plan", "--map", yaml_, "--start", "1,2"});
  EXPECT_EQ(run.exit_code, 2) << run.err;
  EXPECT_TRUE(absl::StrContains(run.err, "--goal")) << run.err;
  run = RunCli({"plan", "--map", yaml_, "--start", "1;2", "--goal", "3,4"});
  EXPECT_EQ(run.exit_code, 2) << run.err;
  EXPECT_TRUE(absl::StrContains(run.err, "--start: expected X,Y")) << run.err;
  run = RunCli({"plan", "--start", "1,2", "--goal", "3,4"});
  EXPECT_EQ(run.exit_code, 2) << run.err;
  run = RunCli({"plan"});
  EXPECT_EQ(run.exit_code, 2) << run.err;
  EXPECT_TRUE(absl::StrContains(run.err, "--map")) << run.err;
}

TEST_F(CliMapTest, SvgDrawsTheCellsThePolygonsAndThePath) {
  const reference::RawGrid g = TestGrid();
  const std::string svg = dir_ + "/plan.svg";
  const CliRun run =
      RunCli({"plan", "--map", yaml_, "--start", Centre(g, 2, 4), "--goal",
              Centre(g, 2, 13), "--allow-chain", "--slices", "180", "--svg", svg});
  ASSERT_EQ(run.exit_code, 0) << run.err;
  const testing_svg::Document doc = testing_svg::ParseXml(ReadAll(svg));
  ASSERT_NE(doc.root, nullptr) << doc.error;
  const testing_svg::Element* cells = doc.root->FindById("map-cells");
  ASSERT_NE(cells, nullptr);
  EXPECT_EQ(cells->name, "image");
  EXPECT_EQ(cells->Attr("data-cells-width"), "20");
  EXPECT_EQ(cells->Attr("data-cells-height"), "10");
  const std::string href = cells->Attr("xlink:href").value_or("");
  constexpr absl::string_view kPrefix = "data:image/png;base64,";
  ASSERT_TRUE(absl::StartsWith(href, kPrefix)) << href.substr(0, 40);
  std::string png;
  ASSERT_TRUE(absl::Base64Unescape(href.substr(kPrefix.size()), &png));
  EXPECT_EQ(png.substr(1, 3), "PNG");
  const testing_svg::Element* obstacles = doc.root->FindById("obstacles");
  ASSERT_NE(obstacles, nullptr);
  const std::string rings = obstacles->Attr("d").value_or("");
  EXPECT_EQ(std::count(rings.begin(), rings.end(), 'M'), 2) << rings;
  const testing_svg::Element* curve = doc.root->FindById("path-curve");
  ASSERT_NE(curve, nullptr);
  EXPECT_TRUE(absl::StartsWith(curve->Attr("d").value_or(""), "M"));
  EXPECT_NE(doc.root->FindById("start-marker"), nullptr);
  EXPECT_NE(doc.root->FindById("goal-marker"), nullptr);
  EXPECT_NE(doc.root->FindById("legend"), nullptr);
}

}  // namespace
}  // namespace parapath
