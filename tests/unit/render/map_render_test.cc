// The map drawing (client/render/map_render.h): well-formed XML, the cells as
// one embedded PNG whose pixels carry the three shades at the right image
// positions, an image transform that puts every cell where the panel's own
// world-to-screen mapping puts it (yaw included), and the polygons, path and
// markers in that mapping. The PNG is decoded by GraphicsMagick here.

#include "client/render/map_render.h"

#include <Magick++.h>

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <string>
#include <vector>

#include "absl/strings/escaping.h"
#include "absl/strings/match.h"
#include "absl/strings/str_split.h"
#include "client/render/png_image.h"
#include "gtest/gtest.h"
#include "tests/unit/render/svg_dom.h"

namespace parapath::render {
namespace {

using testing_svg::Element;
using testing_svg::ParseXml;

constexpr double kYaw = 0.5;

// 6 x 4 cells of 0.25 from (1, 2) rotated by kYaw: row 0 free except an
// occupied cell at col 1; row 1 unknown at col 4; row 3 (the top) all
// occupied; one cell of occupancy 50 at (2, 2).
MapDrawing Drawing(const v1::PlanPathResponse* response) {
  MapDrawing d;
  v1::OccupancyGrid& g = d.grid;
  g.set_width(6);
  g.set_height(4);
  g.set_resolution(0.25);
  g.mutable_origin()->set_x(1.0);
  g.mutable_origin()->set_y(2.0);
  g.mutable_origin()->set_yaw(kYaw);
  std::string cells(24, '\0');
  cells[0 * 6 + 1] = 100;
  cells[1 * 6 + 4] = static_cast<char>(-1);
  for (int c = 0; c < 6; ++c) cells[3 * 6 + c] = 100;
  cells[2 * 6 + 2] = 50;
  g.set_data(cells);
  d.occupied_threshold = 65;
  auto ring = d.scene.add_obstacles();
  for (const auto& [x, y] :
       {std::pair{1.1, 2.1}, std::pair{1.3, 2.1}, std::pair{1.3, 2.3}}) {
    v1::Point2* p = ring->add_points();
    p->set_x(x);
    p->set_y(y);
  }
  d.start.set_x(1.2);
  d.start.set_y(2.4);
  d.goal.set_x(1.9);
  d.goal.set_y(2.5);
  d.response = response;
  return d;
}

// The world point at lattice (u, v) of the drawing's grid.
std::pair<double, double> World(double u, double v) {
  const double c = std::cos(kYaw);
  const double s = std::sin(kYaw);
  return {1.0 + 0.25 * (c * u - s * v), 2.0 + 0.25 * (s * u + c * v)};
}

struct Panel {
  double scale = 0;
  double ox = 0;
  double oy = 0;
  [[nodiscard]] std::pair<double, double> Screen(double x, double y) const {
    return {ox + scale * x, oy - scale * y};
  }
};

std::vector<double> MatrixOf(const std::string& transform) {
  std::string inside = transform;
  EXPECT_TRUE(absl::StartsWith(inside, "matrix(")) << transform;
  inside = inside.substr(7, inside.size() - 8);
  std::vector<double> m;
  for (absl::string_view part : absl::StrSplit(inside, ' ', absl::SkipEmpty())) {
    m.push_back(std::stod(std::string(part)));
  }
  EXPECT_EQ(m.size(), 6u);
  return m;
}

TEST(MapRender, CellsArePlacedAndShadedAsTheGridSays) {
  v1::PlanPathResponse response;
  response.set_status(v1::PLAN_STATUS_FOUND);
  v1::Path* path = response.mutable_path();
  path->mutable_start()->set_x(1.2);
  path->mutable_start()->set_y(2.4);
  path->mutable_control()->set_x(1.5);
  path->mutable_control()->set_y(2.8);
  path->mutable_goal()->set_x(1.9);
  path->mutable_goal()->set_y(2.5);
  MapSvgOptions options;
  options.title = "a <map> & \"title\"";
  options.crop_to_known = false;
  absl::StatusOr<std::string> svg = RenderMapSvg(Drawing(&response), options);
  ASSERT_TRUE(svg.ok()) << svg.status();
  const testing_svg::Document doc = ParseXml(*svg);
  ASSERT_NE(doc.root, nullptr) << doc.error;
  EXPECT_TRUE(absl::StrContains(doc.root->AllText(), "a <map> & \"title\""));

  const Element* panel = doc.root->FindById("panel-map");
  ASSERT_NE(panel, nullptr);
  const Panel p{panel->Number("data-scale"), panel->Number("data-origin-x"),
                panel->Number("data-origin-y")};
  ASSERT_GT(p.scale, 0);

  const Element* image = doc.root->FindById("map-cells");
  ASSERT_NE(image, nullptr);
  const std::vector<double> m = MatrixOf(image->Attr("transform").value_or(""));
  ASSERT_EQ(m.size(), 6u);
  // Image pixel (i, j) -> screen (m0 i + m2 j + m4, m1 i + m3 j + m5); pixel
  // centre (col + 0.5, 3 - row + 0.5) is cell (row, col)'s centre.
  for (int row = 0; row < 4; ++row) {
    for (int col = 0; col < 6; ++col) {
      const double i = col + 0.5;
      const double j = (3 - row) + 0.5;
      const auto [wx, wy] = World(col + 0.5, row + 0.5);
      const auto [sx, sy] = p.Screen(wx, wy);
      EXPECT_NEAR(m[0] * i + m[2] * j + m[4], sx, 1e-6) << row << "," << col;
      EXPECT_NEAR(m[1] * i + m[3] * j + m[5], sy, 1e-6) << row << "," << col;
    }
  }

  // The PNG's pixels: top image row is grid row 3.
  const std::string href = image->Attr("xlink:href").value_or("");
  constexpr absl::string_view kPrefix = "data:image/png;base64,";
  ASSERT_TRUE(absl::StartsWith(href, kPrefix));
  std::string png;
  ASSERT_TRUE(absl::Base64Unescape(href.substr(kPrefix.size()), &png));
  Magick::InitializeMagick(nullptr);
  Magick::Image decoded;
  decoded.read(Magick::Blob(png.data(), png.size()));
  ASSERT_EQ(decoded.columns(), 6u);
  ASSERT_EQ(decoded.rows(), 4u);
  std::vector<uint8_t> pixels(24);
  decoded.write(0, 0, 6, 4, "I", Magick::CharPixel, pixels.data());
  auto at = [&](int row, int col) { return pixels[(3 - row) * 6 + col]; };
  const uint8_t free_shade = at(0, 0);
  const uint8_t occupied_shade = at(0, 1);
  const uint8_t unknown_shade = at(1, 4);
  EXPECT_GT(free_shade, unknown_shade);
  EXPECT_GT(unknown_shade, occupied_shade);
  for (int c = 0; c < 6; ++c) EXPECT_EQ(at(3, c), occupied_shade);
  EXPECT_EQ(at(2, 2), free_shade);  // 50 < 65.
  EXPECT_EQ(at(2, 3), free_shade);

  // Start marker and path in the same mapping.
  const Element* start = doc.root->FindById("start-marker");
  ASSERT_NE(start, nullptr);
  const std::optional<testing_svg::Point> s =
      testing_svg::ParseTranslate(start->Attr("transform").value_or(""));
  ASSERT_TRUE(s.has_value());
  const auto [ex, ey] = p.Screen(1.2, 2.4);
  EXPECT_NEAR(s->x, ex, 0.01);
  EXPECT_NEAR(s->y, ey, 0.01);
  const Element* curve = doc.root->FindById("path-curve");
  ASSERT_NE(curve, nullptr);
  const std::optional<std::vector<testing_svg::PathCommand>> d =
      testing_svg::ParsePathData(curve->Attr("d").value_or(""));
  ASSERT_TRUE(d.has_value());
  ASSERT_EQ(d->size(), 2u);
  EXPECT_EQ((*d)[0].command, 'M');
  EXPECT_EQ((*d)[1].command, 'Q');
  EXPECT_NEAR((*d)[1].args[2], p.Screen(1.9, 2.5).first, 0.01);
  const Element* obstacles = doc.root->FindById("obstacles");
  ASSERT_NE(obstacles, nullptr);
  EXPECT_EQ(
      testing_svg::Subpaths(*testing_svg::ParsePathData(*obstacles->Attr("d"))).size(),
      1u);
  std::printf("map drawing of 6 x 4 cells: %zu bytes\n", svg->size());
}

TEST(MapRender, ABigMapIsOneImageNotACellPerElement) {
  MapDrawing d = Drawing(nullptr);
  d.grid.set_width(1000);
  d.grid.set_height(1000);
  std::string cells(1'000'000, '\0');
  for (size_t i = 0; i < cells.size(); i += 7) cells[i] = 100;
  d.grid.set_data(cells);
  absl::StatusOr<std::string> svg = RenderMapSvg(d, {});
  ASSERT_TRUE(svg.ok()) << svg.status();
  const testing_svg::Document doc = ParseXml(*svg);
  ASSERT_NE(doc.root, nullptr) << doc.error;
  EXPECT_EQ(doc.root->FindAll("image").size(), 1u);
  EXPECT_LT(doc.root->Descendants().size(), 100u);
}

TEST(MapRender, DataOfTheWrongSizeIsInvalidArgument) {
  MapDrawing d = Drawing(nullptr);
  d.grid.mutable_data()->pop_back();
  const absl::StatusOr<std::string> svg = RenderMapSvg(d, {});
  EXPECT_EQ(svg.status().code(), absl::StatusCode::kInvalidArgument);
  EXPECT_EQ(EncodeGrayPng(2, 2, {1, 2, 3}).status().code(),
            absl::StatusCode::kInvalidArgument);
}

}  // namespace
}  // namespace parapath::render
