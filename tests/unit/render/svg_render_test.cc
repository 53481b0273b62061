// parapath_render: the SVG is parsed as XML (libexpat, tests/unit/render/
// svg_dom.h), and its structure and coordinates are checked against the
// messages it was drawn from: the control point's markers sit where
// Path.control maps in the workspace panel and where C + rho d(theta) maps in
// the control-point plane, the theta-rho chart draws every slice's blocked
// ranges, and so on.

#include "client/render/svg_render.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <functional>
#include <iostream>
#include <optional>
#include <random>
#include <string>
#include <utility>
#include <vector>

#include "gtest/gtest.h"
#include "parapath/v1/cps.pb.h"
#include "parapath/v1/geometry.pb.h"
#include "parapath/v1/plan.pb.h"
#include "parapath/v1/scene.pb.h"
#include "tests/unit/render/svg_dom.h"

namespace parapath {
namespace {

using render::RenderCpsSvg;
using render::RenderPlanSvg;
using render::SvgOptions;
using testing_svg::Document;
using testing_svg::Element;
using testing_svg::ParsePathData;
using testing_svg::ParseTranslate;
using testing_svg::ParseXml;
using testing_svg::Point;
using testing_svg::Subpaths;

// Markers and the scene are written to 0.01 px.
constexpr double kFineTolerance = 0.006;

using Intervals = std::vector<std::pair<double, double>>;

v1::Point2 P(double x, double y) {
  v1::Point2 p;
  p.set_x(x);
  p.set_y(y);
  return p;
}

void AddRing(v1::Polygon2* ring, const std::vector<std::pair<double, double>>& points) {
  for (const auto& [x, y] : points) *ring->add_points() = P(x, y);
}

// The examples' two_boxes scene with a wall, from `start` to `goal`.
v1::PlanPathRequest Request(v1::Point2 start = P(1, 5), v1::Point2 goal = P(9, 5)) {
  v1::PlanPathRequest r;
  v1::Scene* scene = r.mutable_scene();
  AddRing(scene->mutable_workspace(), {{0, 0}, {10, 0}, {10, 10}, {0, 10}});
  AddRing(scene->add_obstacles(), {{4, 4}, {6, 4}, {6, 6}, {4, 6}});
  AddRing(scene->add_obstacles(), {{2, 7}, {2, 8.5}, {3, 8.5}, {3, 7}});  // Clockwise.
  v1::Polyline2* wall = scene->add_walls();
  *wall->add_points() = P(7, 1);
  *wall->add_points() = P(8, 2.5);
  *wall->add_points() = P(8.5, 2);
  *r.mutable_start() = start;
  *r.mutable_goal() = goal;
  return r;
}

// The CpsGrid of `request`'s frame with `n` slices, slice k clear on
// clear(k).
v1::CpsGrid Grid(const v1::PlanPathRequest& request, int n,
                 const std::function<Intervals(int)>& clear) {
  v1::CpsGrid grid;
  grid.set_theta_slices(static_cast<uint32_t>(n));
  *grid.mutable_start() = request.start();
  *grid.mutable_goal() = request.goal();
  const double cx = (request.start().x() + request.goal().x()) / 2;
  const double cy = (request.start().y() + request.goal().y()) / 2;
  *grid.mutable_center() = P(cx, cy);
  double r_star = 0;
  for (const v1::Point2& w : request.scene().workspace().points()) {
    r_star = std::max(r_star, std::hypot(w.x() - cx, w.y() - cy));
  }
  grid.set_max_control_distance(2 * r_star);
  for (int k = 0; k < n; ++k) {
    v1::CpsSlice* slice = grid.add_slices();
    slice->set_theta(2 * M_PI * k / n);
    for (const auto& [lo, hi] : clear(k)) {
      v1::Interval* i = slice->add_clear();
      i->set_lo(lo);
      i->set_hi(hi);
    }
  }
  return grid;
}

// The angle of L = T - S, radians.
double LAngle(const v1::CpsGrid& grid) {
  return std::atan2(grid.goal().y() - grid.start().y(),
                    grid.goal().x() - grid.start().x());
}

// C + rho d(theta), world units.
v1::Point2 ControlPoint(const v1::CpsGrid& grid, double theta, double rho) {
  const double a = LAngle(grid) + theta;
  return P(grid.center().x() + rho * grid.max_control_distance() * std::cos(a),
           grid.center().y() + rho * grid.max_control_distance() * std::sin(a));
}

v1::PlanPathResponse Found(const v1::CpsGrid& grid, int k, double rho) {
  v1::PlanPathResponse response;
  response.set_status(v1::PLAN_STATUS_FOUND);
  v1::Path* path = response.mutable_path();
  const double theta = 2 * M_PI * k / grid.slices_size();
  *path->mutable_start() = grid.start();
  *path->mutable_goal() = grid.goal();
  *path->mutable_control() = ControlPoint(grid, theta, rho);
  path->set_theta(theta);
  path->set_rho(rho);
  path->set_length(9.5);
  path->set_clearance(0.25);
  *response.mutable_cps() = grid;
  return response;
}

Intervals ClearBand(int /*k*/) { return {{0.25, 0.75}}; }
Intervals AllBlocked(int /*k*/) { return {}; }

// The world -> SVG map panel a declares.
struct WorldMap {
  double scale = 0;
  double ox = 0;
  double oy = 0;
  [[nodiscard]] Point operator()(const v1::Point2& p) const {
    return {ox + scale * p.x(), oy - scale * p.y()};
  }
};

WorldMap ReadWorldMap(const Element& root) {
  const Element* panel = root.FindById("panel-workspace");
  if (panel == nullptr) return {};
  return {panel->Number("data-scale"), panel->Number("data-origin-x"),
          panel->Number("data-origin-y")};
}

// Where a marker group is (its translate()).
std::optional<Point> MarkerAt(const Element& root, const std::string& id) {
  const Element* e = root.FindById(id);
  if (e == nullptr || !e->Attr("transform").has_value()) return std::nullopt;
  return ParseTranslate(*e->Attr("transform"));
}

void ExpectNear(const std::optional<Point>& got, Point want, double tolerance,
                const std::string& what) {
  SCOPED_TRACE(what);
  ASSERT_TRUE(got.has_value());
  EXPECT_NEAR(got->x, want.x, tolerance);
  EXPECT_NEAR(got->y, want.y, tolerance);
}

std::vector<testing_svg::PathCommand> PathOf(const Element& root, const std::string& id) {
  const Element* e = root.FindById(id);
  if (e == nullptr || !e->Attr("d").has_value()) return {};
  return ParsePathData(*e->Attr("d")).value_or(std::vector<testing_svg::PathCommand>{});
}

Document Parse(const std::string& svg) {
  Document doc = ParseXml(svg);
  EXPECT_NE(doc.root, nullptr) << doc.error;
  return doc;
}

// (b - a) x (c - a), on the screen.
double Cross(Point a, Point b, Point c) {
  return (b.x - a.x) * (c.y - a.y) - (b.y - a.y) * (c.x - a.x);
}

TEST(SvgRender, IsWellFormedXmlWithThreePanelsALegendAndScaleBars) {
  const v1::PlanPathRequest request = Request();
  const v1::CpsGrid grid = Grid(request, 72, ClearBand);
  SvgOptions options;
  options.title = "plan two_boxes.request.json";
  const Document doc = Parse(RenderPlanSvg(request, Found(grid, 18, 0.5), options));
  ASSERT_NE(doc.root, nullptr);
  const Element& root = *doc.root;
  EXPECT_EQ(root.name, "svg");
  EXPECT_EQ(root.Attr("xmlns"), "http://www.w3.org/2000/svg");
  EXPECT_GT(root.Number("width"), 0);
  EXPECT_GT(root.Number("height"), 0);
  for (const char* id :
       {"panel-workspace", "panel-cps-polar", "panel-cps-chart", "legend", "workspace",
        "obstacles", "walls", "path-curve", "control-triangle", "cps-polar-blocked",
        "cps-polar-rim", "cps-polar-l-line", "cps-chart-blocked", "scale-bar-workspace",
        "scale-bar-polar"}) {
    EXPECT_NE(root.FindById(id), nullptr) << id;
  }
  ASSERT_EQ(root.FindAll("title").size(), 1u);
  EXPECT_EQ(root.FindAll("title")[0]->text, "plan two_boxes.request.json");
  // Ids are unique.
  std::vector<std::string> ids;
  for (const Element* e : root.Descendants()) {
    if (e->Attr("id").has_value()) ids.push_back(*e->Attr("id"));
  }
  std::sort(ids.begin(), ids.end());
  EXPECT_EQ(std::adjacent_find(ids.begin(), ids.end()), ids.end());
  // The legend names what the panels draw.
  const std::string legend = root.FindById("legend")->AllText();
  for (const char* entry : {"obstacle", "wall", "start S", "goal T", "parabola",
                            "control point Q", "CPS blocked", "CPS clear"}) {
    EXPECT_NE(legend.find(entry), std::string::npos) << entry;
  }
}

TEST(SvgRender, HasNoExternalReferences) {
  const v1::PlanPathRequest request = Request();
  const v1::CpsGrid grid = Grid(request, 72, ClearBand);
  SvgOptions options;
  options.bundle = true;
  const std::string svg = RenderPlanSvg(request, Found(grid, 18, 0.5), options);
  // "http" only in the namespace declaration.
  size_t count = 0;
  for (size_t at = svg.find("http"); at != std::string::npos;
       at = svg.find("http", at + 1)) {
    ++count;
  }
  EXPECT_EQ(count, 1u);
  EXPECT_EQ(svg.find("xlink"), std::string::npos);
  EXPECT_EQ(svg.find("<!DOCTYPE"), std::string::npos);
  EXPECT_EQ(svg.find("<!ENTITY"), std::string::npos);
  EXPECT_EQ(svg.find("@import"), std::string::npos);

  const Document doc = Parse(svg);
  ASSERT_NE(doc.root, nullptr);
  for (const Element* e : doc.root->Descendants()) {
    SCOPED_TRACE(e->name);
    for (const char* tag :
         {"image", "script", "a", "use", "foreignObject", "iframe", "style", "feImage"}) {
      EXPECT_NE(e->name, tag);
    }
    for (const auto& [name, value] : e->attributes) {
      EXPECT_NE(name, "href");
      EXPECT_NE(name, "src");
      if (name == "font-family") {
        EXPECT_TRUE(value == "sans-serif" || value == "serif" || value == "monospace")
            << value;
      }
      // The only url() is a reference to an element of this file.
      for (size_t at = value.find("url("); at != std::string::npos;
           at = value.find("url(", at + 1)) {
        ASSERT_EQ(value.substr(at, 5), "url(#") << value;
        const size_t end = value.find(')', at);
        ASSERT_NE(end, std::string::npos);
        EXPECT_NE(doc.root->FindById(value.substr(at + 5, end - at - 5)), nullptr)
            << value;
      }
    }
  }
}

TEST(SvgRender, MarksStartGoalAndQWhereTheyMapInTheWorkspace) {
  const v1::PlanPathRequest request = Request();
  const v1::CpsGrid grid = Grid(request, 72, ClearBand);
  const v1::PlanPathResponse response = Found(grid, 18, 0.5);  // theta = pi/2.
  const Document doc = Parse(RenderPlanSvg(request, response, {}));
  ASSERT_NE(doc.root, nullptr);
  const Element& root = *doc.root;
  const WorldMap map = ReadWorldMap(root);
  ASSERT_GT(map.scale, 0);

  // The declared map is the one the workspace was drawn with: its vertices,
  // in order, y flipped.
  const std::vector<std::vector<Point>> ws = Subpaths(PathOf(root, "workspace"));
  ASSERT_EQ(ws.size(), 1u);
  ASSERT_EQ(ws[0].size(), 4u);
  const v1::Polygon2& w = request.scene().workspace();
  for (int i = 0; i < 4; ++i) {
    EXPECT_NEAR(ws[0][i].x, map(w.points(i)).x, kFineTolerance);
    EXPECT_NEAR(ws[0][i].y, map(w.points(i)).y, kFineTolerance);
  }
  EXPECT_LT(ws[0][2].y, ws[0][1].y);  // (10, 10) above (10, 0).
  // The view fits inside the panel's clip rectangle and fills most of it.
  const Element* clip = root.FindById("clip-workspace");
  ASSERT_NE(clip, nullptr);
  const Element* frame = clip->FindAll("rect").at(0);
  const double fx = frame->Number("x");
  const double fy = frame->Number("y");
  const double fw = frame->Number("width");
  const double fh = frame->Number("height");
  for (const Point& p : ws[0]) {
    EXPECT_GE(p.x, fx);
    EXPECT_LE(p.x, fx + fw);
    EXPECT_GE(p.y, fy);
    EXPECT_LE(p.y, fy + fh);
  }
  EXPECT_GT(std::max(ws[0][1].x - ws[0][0].x, ws[0][1].y - ws[0][2].y), 0.7 * fw);

  const v1::Path& path = response.path();
  ExpectNear(MarkerAt(root, "start-marker"), map(path.start()), kFineTolerance, "S");
  ExpectNear(MarkerAt(root, "goal-marker"), map(path.goal()), kFineTolerance, "T");
  ExpectNear(MarkerAt(root, "q-marker-workspace"), map(path.control()), kFineTolerance,
             "Q");
  // Q lies outside the workspace here (y = 12.07), and still in view.
  EXPECT_GT(path.control().y(), 10);
  EXPECT_GE(map(path.control()).y, fy);
  // The curve is the quadratic Bezier S, Q, T itself; the triangle S-Q-T.
  const std::vector<testing_svg::PathCommand> curve = PathOf(root, "path-curve");
  ASSERT_EQ(curve.size(), 2u);
  EXPECT_EQ(curve[0].command, 'M');
  EXPECT_EQ(curve[1].command, 'Q');
  EXPECT_NEAR(curve[0].args[0], map(path.start()).x, kFineTolerance);
  EXPECT_NEAR(curve[0].args[1], map(path.start()).y, kFineTolerance);
  EXPECT_NEAR(curve[1].args[0], map(path.control()).x, kFineTolerance);
  EXPECT_NEAR(curve[1].args[1], map(path.control()).y, kFineTolerance);
  EXPECT_NEAR(curve[1].args[2], map(path.goal()).x, kFineTolerance);
  EXPECT_NEAR(curve[1].args[3], map(path.goal()).y, kFineTolerance);
  const std::vector<std::vector<Point>> triangle =
      Subpaths(PathOf(root, "control-triangle"));
  ASSERT_EQ(triangle.size(), 1u);
  ASSERT_EQ(triangle[0].size(), 3u);
  EXPECT_NEAR(triangle[0][1].x, map(path.control()).x, kFineTolerance);
  EXPECT_NEAR(triangle[0][1].y, map(path.control()).y, kFineTolerance);
  // theta = pi/2 bends left of S->T, which points +x: up the screen.
  EXPECT_LT(MarkerAt(root, "q-marker-workspace")->y, map(grid.center()).y);
}

TEST(SvgRender, ObstaclesAreOneRingEachAndWallsArePolylines) {
  const v1::PlanPathRequest request = Request();
  const Document doc =
      Parse(RenderPlanSvg(request, Found(Grid(request, 36, ClearBand), 9, 0.5), {}));
  ASSERT_NE(doc.root, nullptr);
  const WorldMap map = ReadWorldMap(*doc.root);
  const std::vector<std::vector<Point>> obstacles =
      Subpaths(PathOf(*doc.root, "obstacles"));
  ASSERT_EQ(obstacles.size(), 2u);
  for (const std::vector<Point>& ring : obstacles) {
    ASSERT_EQ(ring.size(), 4u);
    // Each ring counter-clockwise in the world, clockwise on the screen (the
    // nonzero rule fills their union).
    double area = 0;
    for (size_t i = 0; i < ring.size(); ++i) {
      const Point& a = ring[i];
      const Point& b = ring[(i + 1) % ring.size()];
      area += a.x * b.y - b.x * a.y;
    }
    EXPECT_LT(area, 0);
  }
  const std::vector<std::vector<Point>> walls = Subpaths(PathOf(*doc.root, "walls"));
  ASSERT_EQ(walls.size(), 1u);
  ASSERT_EQ(walls[0].size(), 3u);
  const v1::Polyline2& wall = request.scene().walls(0);
  for (int i = 0; i < 3; ++i) {
    EXPECT_NEAR(walls[0][i].x, map(wall.points(i)).x, kFineTolerance);
    EXPECT_NEAR(walls[0][i].y, map(wall.points(i)).y, kFineTolerance);
  }
  EXPECT_EQ(doc.root->FindById("walls")->Attr("fill"), "none");
}

// The polar panel's declared centre C and rim radius, and the angle of L.
struct PolarMap {
  Point center;
  double radius = 0;
  double l_angle = 0;
  // Where (theta, rho) is drawn: C + rho d(theta), y flipped.
  [[nodiscard]] Point operator()(double theta, double rho) const {
    return {center.x + rho * radius * std::cos(l_angle + theta),
            center.y - rho * radius * std::sin(l_angle + theta)};
  }
};

PolarMap ReadPolarMap(const Element& root, const v1::CpsGrid& grid) {
  const Element* panel = root.FindById("panel-cps-polar");
  if (panel == nullptr) return {};
  return {{panel->Number("data-center-x"), panel->Number("data-center-y")},
          panel->Number("data-radius"),
          LAngle(grid)};
}

TEST(SvgRender, MarksQAtCPlusRhoDThetaInTheControlPointPlane) {
  // S->T along a diagonal, so that the rotation by the angle of L matters.
  const v1::PlanPathRequest request = Request(P(2, 1.5), P(8, 7));
  const v1::CpsGrid grid = Grid(request, 72, ClearBand);
  for (const auto& [k, rho] : std::vector<std::pair<int, double>>{
           {0, 0.5}, {9, 0.3}, {18, 0.7}, {40, 0.6}, {63, 0.4}}) {
    SCOPED_TRACE(k);
    const v1::PlanPathResponse response = Found(grid, k, rho);
    const Document doc = Parse(RenderPlanSvg(request, response, {}));
    ASSERT_NE(doc.root, nullptr);
    const PolarMap polar = ReadPolarMap(*doc.root, grid);
    ASSERT_GT(polar.radius, 0);
    const v1::Path& path = response.path();
    const std::optional<Point> q = MarkerAt(*doc.root, "q-marker-polar");
    ExpectNear(q, polar(path.theta(), path.rho()), kFineTolerance, "C + rho d(theta)");
    // The same point as Path.control, scaled about C: the plane is the
    // world's, rho = 1 at the rim.
    const double s = polar.radius / grid.max_control_distance();
    ExpectNear(q,
               {polar.center.x + s * (path.control().x() - grid.center().x()),
                polar.center.y - s * (path.control().y() - grid.center().y())},
               kFineTolerance, "Path.control");
    // Q is on the same side of S->T as in the workspace panel.
    const WorldMap map = ReadWorldMap(*doc.root);
    const double side_world = Cross(map(grid.start()), map(grid.goal()),
                                    *MarkerAt(*doc.root, "q-marker-workspace"));
    const Point c = polar.center;
    const double side_polar = Cross(polar(M_PI, 0.1), c, *q);  // S lies at theta = pi.
    if (k % 36 != 0) {
      EXPECT_GT(side_world * side_polar, 0);
    }
  }
}

TEST(SvgRender, PolarPanelDrawsTheRimAndTheLineAlongL) {
  const v1::PlanPathRequest request = Request(P(2, 1.5), P(8, 7));
  const v1::CpsGrid grid = Grid(request, 72, ClearBand);
  const Document doc = Parse(RenderPlanSvg(request, Found(grid, 9, 0.5), {}));
  ASSERT_NE(doc.root, nullptr);
  const PolarMap polar = ReadPolarMap(*doc.root, grid);
  const Element* rim = doc.root->FindById("cps-polar-rim");
  ASSERT_NE(rim, nullptr);
  EXPECT_NEAR(rim->Number("cx"), polar.center.x, kFineTolerance);
  EXPECT_NEAR(rim->Number("cy"), polar.center.y, kFineTolerance);
  EXPECT_NEAR(rim->Number("r"), polar.radius, kFineTolerance);
  // The line through C along L, from theta = pi (behind S) to theta = 0.
  const std::vector<std::vector<Point>> line =
      Subpaths(PathOf(*doc.root, "cps-polar-l-line"));
  ASSERT_EQ(line.size(), 1u);
  ASSERT_EQ(line[0].size(), 2u);
  EXPECT_NEAR(line[0][0].x, polar(M_PI, 1).x, kFineTolerance);
  EXPECT_NEAR(line[0][0].y, polar(M_PI, 1).y, kFineTolerance);
  EXPECT_NEAR(line[0][1].x, polar(0, 1).x, kFineTolerance);
  EXPECT_NEAR(line[0][1].y, polar(0, 1).y, kFineTolerance);
}

// Blocks the upper half (theta in (0, pi)) only; its image must lie left of
// S->T as the screen shows it, whichever way S->T points.
TEST(SvgRender, UpperHalfIsDrawnLeftOfStartToGoal) {
  for (const auto& [start, goal] : std::vector<std::pair<v1::Point2, v1::Point2>>{
           {P(1, 5), P(9, 5)}, {P(5, 9), P(5, 1)}, {P(8, 2), P(2, 7)}}) {
    SCOPED_TRACE(start.DebugString() + goal.DebugString());
    const v1::PlanPathRequest request = Request(start, goal);
    constexpr int kN = 72;
    const v1::CpsGrid grid = Grid(request, kN, [](int k) {
      return k > 0 && k < kN / 2 ? Intervals{} : Intervals{{0.0, 1.0}};
    });
    const Document doc = Parse(RenderCpsSvg(request, grid, {}));
    ASSERT_NE(doc.root, nullptr);
    const PolarMap polar = ReadPolarMap(*doc.root, grid);
    const Point s = polar(M_PI, 0.5);
    const Point t = polar(0, 0.5);
    const std::vector<std::vector<Point>> blocked =
        Subpaths(PathOf(*doc.root, "cps-polar-blocked"));
    ASSERT_FALSE(blocked.empty());
    // Left of S->T on a y-down screen is a negative cross product.
    for (const std::vector<Point>& wedge : blocked) {
      for (const Point& p : wedge) {
        EXPECT_LT(Cross(s, t, p) / std::hypot(t.x - s.x, t.y - s.y), 0.2)
            << p.x << "," << p.y;
      }
    }
    // And the workspace agrees: a control point at theta = pi/2 is left.
    const WorldMap map = ReadWorldMap(*doc.root);
    EXPECT_LT(Cross(map(start), map(goal), map(ControlPoint(grid, M_PI / 2, 0.5))), 0);
  }
}

// The theta-rho chart's declared frame.
struct ChartMap {
  double x0 = 0;
  double y0 = 0;
  double width = 0;
  double height = 0;
  int slices = 0;
};

ChartMap ReadChartMap(const Element& root) {
  const Element* panel = root.FindById("panel-cps-chart");
  if (panel == nullptr) return {};
  return {panel->Number("data-x0"), panel->Number("data-y0"), panel->Number("data-width"),
          panel->Number("data-height"),
          static_cast<int>(panel->Number("data-theta-slices"))};
}

// The chart's blocked outlines, closed polygons.
std::vector<std::vector<Point>> ChartOutlines(const Element& root) {
  return Subpaths(PathOf(root, "cps-chart-blocked"));
}

// Blocked rho-ranges drawn at x: where the vertical line at x crosses the
// outlines, merged.
Intervals BlockedAt(const std::vector<std::vector<Point>>& outlines,
                    const ChartMap& chart, double x) {
  Intervals out;
  for (const std::vector<Point>& poly : outlines) {
    std::vector<double> ys;
    for (size_t i = 0; i < poly.size(); ++i) {
      const Point& a = poly[i];
      const Point& b = poly[(i + 1) % poly.size()];
      if ((a.x < x) != (b.x < x))
        ys.push_back(a.y + (b.y - a.y) * (x - a.x) / (b.x - a.x));
    }
    std::sort(ys.begin(), ys.end());
    EXPECT_EQ(ys.size() % 2, 0u);
    for (size_t i = 0; i + 1 < ys.size(); i += 2) {
      out.emplace_back((chart.y0 - ys[i + 1]) / chart.height,
                       (chart.y0 - ys[i]) / chart.height);
    }
  }
  std::sort(out.begin(), out.end());
  Intervals merged;
  for (const auto& i : out) {
    if (!merged.empty() && i.first <= merged.back().second + 1e-9) {
      merged.back().second = std::max(merged.back().second, i.second);
    } else {
      merged.push_back(i);
    }
  }
  return merged;
}

// The bounding box of an outline: {min x, max x, min y, max y}.
std::array<double, 4> Bounds(const std::vector<Point>& poly) {
  std::array<double, 4> b = {poly[0].x, poly[0].x, poly[0].y, poly[0].y};
  for (const Point& p : poly) {
    b[0] = std::min(b[0], p.x);
    b[1] = std::max(b[1], p.x);
    b[2] = std::min(b[2], p.y);
    b[3] = std::max(b[3], p.y);
  }
  return b;
}

// The complement of `clear` in [0, 1].
Intervals Complement(const Intervals& clear) {
  Intervals out;
  double pos = 0;
  for (const auto& [lo, hi] : clear) {
    if (lo > pos) out.emplace_back(pos, lo);
    pos = std::max(pos, hi);
  }
  if (pos < 1) out.emplace_back(pos, 1.0);
  return out;
}

// Slices that differ from their neighbours: every one is drawn, in its own
// column, centred on theta_k.
Intervals Varied(int k) {
  switch (k % 3) {
    case 0:
      return {{0.1 + 0.005 * k, 0.4}, {0.6, 0.9 - 0.005 * k}};
    case 1:
      return {};
    default:
      return {{0.0, 0.2 + 0.01 * k}};
  }
}

TEST(SvgRender, ChartDrawsEverySliceInItsColumn) {
  const v1::PlanPathRequest request = Request();
  constexpr int kN = 36;
  const v1::CpsGrid grid = Grid(request, kN, Varied);
  const Document doc = Parse(RenderCpsSvg(request, grid, {}));
  ASSERT_NE(doc.root, nullptr);
  const ChartMap chart = ReadChartMap(*doc.root);
  EXPECT_EQ(chart.slices, kN);
  ASSERT_GT(chart.width, 0);
  ASSERT_GT(chart.height, 0);
  const std::vector<std::vector<Point>> outlines = ChartOutlines(*doc.root);
  ASSERT_FALSE(outlines.empty());
  const double column = chart.width / kN;
  // Every vertex is on a half-column: slice k spans [k - 1/2, k + 1/2].
  for (const std::vector<Point>& poly : outlines) {
    for (const Point& p : poly) {
      const double units = (p.x - chart.x0) / column * 2;
      EXPECT_NEAR(units, std::round(units), 0.051 / column * 2) << p.x;
      EXPECT_GE(p.x, chart.x0 - 0.05);
      EXPECT_LE(p.x, chart.x0 + chart.width + 0.05);
    }
  }
  // Rho is rounded to 0.1 px.
  const double tolerance = 0.06 / chart.height;
  for (int k = 0; k < kN; ++k) {
    SCOPED_TRACE(k);
    const Intervals want = Complement(Varied(k));
    std::vector<double> xs = {chart.x0 + k * column};
    if (k == 0) xs = {chart.x0 + 0.25 * column, chart.x0 + chart.width - 0.25 * column};
    for (double x : xs) {
      const Intervals got = BlockedAt(outlines, chart, x);
      ASSERT_EQ(got.size(), want.size());
      for (size_t i = 0; i < got.size(); ++i) {
        EXPECT_NEAR(got[i].first, want[i].first, tolerance);
        EXPECT_NEAR(got[i].second, want[i].second, tolerance);
      }
    }
  }
}

TEST(SvgRender, MarksQAtThetaRhoInTheChart) {
  const v1::PlanPathRequest request = Request();
  const v1::CpsGrid grid = Grid(request, 72, ClearBand);
  const v1::PlanPathResponse response = Found(grid, 50, 0.4);
  const Document doc = Parse(RenderPlanSvg(request, response, {}));
  ASSERT_NE(doc.root, nullptr);
  const ChartMap chart = ReadChartMap(*doc.root);
  ExpectNear(MarkerAt(*doc.root, "q-marker-chart"),
             {chart.x0 + response.path().theta() / (2 * M_PI) * chart.width,
              chart.y0 - 0.4 * chart.height},
             kFineTolerance, "chart Q");
}

TEST(SvgRender, MergesRunsOfEqualSlices) {
  const v1::PlanPathRequest request = Request();
  const v1::CpsGrid grid = Grid(request, 3600, ClearBand);
  const std::string svg = RenderCpsSvg(request, grid, {});
  const Document doc = Parse(svg);
  ASSERT_NE(doc.root, nullptr);
  // One rectangle a blocked range across the whole chart.
  const ChartMap chart = ReadChartMap(*doc.root);
  const std::vector<std::vector<Point>> outlines = ChartOutlines(*doc.root);
  ASSERT_EQ(outlines.size(), 2u);
  for (const std::vector<Point>& poly : outlines) {
    EXPECT_LE(poly.size(), 5u);
    EXPECT_NEAR(Bounds(poly)[0], chart.x0, 0.05);
    EXPECT_NEAR(Bounds(poly)[1], chart.x0 + chart.width, 0.05);
  }
  // In the plane: one annulus a range.
  EXPECT_EQ(Subpaths(PathOf(*doc.root, "cps-polar-blocked")).size(), 2u);
  EXPECT_LT(svg.size(), 30000u);
}

TEST(SvgRender, NoParabolicPathStillDrawsTheWholeCps) {
  const v1::PlanPathRequest request = Request();
  v1::PlanPathResponse response;
  response.set_status(v1::PLAN_STATUS_NO_PARABOLIC_PATH);
  *response.mutable_cps() = Grid(request, 360, AllBlocked);
  SvgOptions options;
  options.bundle = true;  // Nothing to draw it for.
  const Document doc = Parse(RenderPlanSvg(request, response, options));
  ASSERT_NE(doc.root, nullptr);
  const Element& root = *doc.root;
  for (const char* id : {"q-marker-workspace", "q-marker-polar", "q-marker-chart",
                         "path-curve", "control-triangle", "bundle"}) {
    EXPECT_EQ(root.FindById(id), nullptr) << id;
  }
  EXPECT_NE(root.FindById("start-marker"), nullptr);
  EXPECT_NE(root.FindById("goal-marker"), nullptr);
  EXPECT_NE(root.AllText().find("NO_PARABOLIC_PATH"), std::string::npos);
  // The legend lists nothing that is not drawn.
  const std::string legend = root.FindById("legend")->AllText();
  EXPECT_EQ(legend.find("control point Q"), std::string::npos) << legend;
  EXPECT_EQ(legend.find("parabola"), std::string::npos) << legend;
  // Both CPS panels, fully blocked.
  const ChartMap chart = ReadChartMap(root);
  EXPECT_EQ(chart.slices, 360);
  const std::vector<std::vector<Point>> outlines = ChartOutlines(root);
  ASSERT_EQ(outlines.size(), 1u);
  const std::array<double, 4> box = Bounds(outlines[0]);
  EXPECT_NEAR(box[0], chart.x0, 0.05);
  EXPECT_NEAR(box[1], chart.x0 + chart.width, 0.05);
  EXPECT_NEAR(box[2], chart.y0 - chart.height, 0.05);
  EXPECT_NEAR(box[3], chart.y0, 0.05);
  // The whole disk: from C to the rim, round it, back to C.
  const std::vector<std::vector<Point>> disk =
      Subpaths(PathOf(root, "cps-polar-blocked"));
  ASSERT_EQ(disk.size(), 1u);
  const PolarMap polar = ReadPolarMap(root, response.cps());
  ASSERT_GE(disk[0].size(), 6u);
  EXPECT_NEAR(disk[0][0].x, polar.center.x, 0.05);
  EXPECT_NEAR(disk[0][0].y, polar.center.y, 0.05);
  for (size_t i = 1; i + 1 < disk[0].size(); ++i) {
    EXPECT_NEAR(std::hypot(disk[0][i].x - polar.center.x, disk[0][i].y - polar.center.y),
                polar.radius, 0.05);
  }
  EXPECT_NEAR(disk[0].back().x, polar.center.x, 0.05);
  EXPECT_NEAR(disk[0].back().y, polar.center.y, 0.05);
}

TEST(SvgRender, WithoutACpsTheCpsPanelsSaySo) {
  const v1::PlanPathRequest request = Request();
  v1::PlanPathResponse response = Found(Grid(request, 36, ClearBand), 9, 0.5);
  response.clear_cps();
  const Document doc = Parse(RenderPlanSvg(request, response, {}));
  ASSERT_NE(doc.root, nullptr);
  EXPECT_EQ(doc.root->FindById("panel-cps-polar"), nullptr);
  EXPECT_EQ(doc.root->FindById("panel-cps-chart"), nullptr);
  EXPECT_NE(doc.root->FindById("q-marker-workspace"), nullptr);
  EXPECT_NE(doc.root->AllText().find("no CPS in the response"), std::string::npos);
}

TEST(SvgRender, AGridWithoutSlicesDrawsAsNoCps) {
  // What a FIRST_FOUND plan that stopped early converts to when a CpsGrid is
  // asked of it: the frame and no slice.
  const v1::PlanPathRequest request = Request();
  v1::PlanPathResponse response = Found(Grid(request, 36, ClearBand), 9, 0.5);
  response.mutable_cps()->clear_slices();
  response.mutable_cps()->set_theta_slices(0);
  const Document doc = Parse(RenderPlanSvg(request, response, {}));
  ASSERT_NE(doc.root, nullptr);
  EXPECT_EQ(doc.root->FindById("panel-cps-chart"), nullptr);
  EXPECT_NE(doc.root->FindById("q-marker-workspace"), nullptr);
  EXPECT_NE(doc.root->AllText().find("no CPS in the response"), std::string::npos);
}

TEST(SvgRender, BundleDrawsTheParabolasOfTheChosenTheta) {
  const v1::PlanPathRequest request = Request();
  const v1::CpsGrid grid = Grid(request, 72, ClearBand);
  const v1::PlanPathResponse response = Found(grid, 14, 0.3);
  SvgOptions options;
  EXPECT_EQ(Parse(RenderPlanSvg(request, response, options)).root->FindById("bundle"),
            nullptr);
  options.bundle = true;
  const Document doc = Parse(RenderPlanSvg(request, response, options));
  ASSERT_NE(doc.root, nullptr);
  const WorldMap map = ReadWorldMap(*doc.root);
  const std::vector<testing_svg::PathCommand> bundle = PathOf(*doc.root, "bundle");
  ASSERT_EQ(bundle.size(), 24u);  // 12 x (M S, Q Q_i T).
  for (int i = 0; i < 12; ++i) {
    SCOPED_TRACE(i);
    const testing_svg::PathCommand& m = bundle[2 * static_cast<size_t>(i)];
    const testing_svg::PathCommand& q = bundle[2 * static_cast<size_t>(i) + 1];
    ASSERT_EQ(m.command, 'M');
    ASSERT_EQ(q.command, 'Q');
    const Point want =
        map(ControlPoint(grid, response.path().theta(), 0.1 + 0.9 * i / 11));
    EXPECT_NEAR(q.args[0], want.x, kFineTolerance);
    EXPECT_NEAR(q.args[1], want.y, kFineTolerance);
    EXPECT_NEAR(q.args[2], map(grid.goal()).x, kFineTolerance);
  }
  // Clipped to the panel.
  EXPECT_NE(doc.root->FindById("clip-workspace"), nullptr);
}

TEST(SvgRender, CpsOnlyDrawsNoPath) {
  const v1::PlanPathRequest request = Request();
  const Document doc = Parse(RenderCpsSvg(request, Grid(request, 90, Varied), {}));
  ASSERT_NE(doc.root, nullptr);
  EXPECT_EQ(doc.root->FindById("path-curve"), nullptr);
  EXPECT_EQ(doc.root->FindById("q-marker-polar"), nullptr);
  EXPECT_EQ(ReadChartMap(*doc.root).slices, 90);
  EXPECT_NE(doc.root->FindById("cps-polar-blocked"), nullptr);
}

TEST(SvgRender, ASceneByIdDrawsWithoutTheScene) {
  v1::PlanPathRequest request = Request();
  const v1::CpsGrid grid = Grid(request, 36, ClearBand);
  request.set_scene_id("scene-1234");  // Replaces the inline scene.
  const Document doc = Parse(RenderPlanSvg(request, Found(grid, 9, 0.5), {}));
  ASSERT_NE(doc.root, nullptr);
  EXPECT_EQ(doc.root->FindById("workspace"), nullptr);
  EXPECT_NE(doc.root->AllText().find("not drawn"), std::string::npos);
  const WorldMap map = ReadWorldMap(*doc.root);
  ExpectNear(MarkerAt(*doc.root, "start-marker"), map(grid.start()), kFineTolerance, "S");
}

TEST(SvgRender, EscapesTheTitle) {
  const v1::PlanPathRequest request = Request();
  SvgOptions options;
  options.title = "plan <a&b> \"c\" 'd'";
  const Document doc =
      Parse(RenderCpsSvg(request, Grid(request, 36, ClearBand), options));
  ASSERT_NE(doc.root, nullptr);
  EXPECT_EQ(doc.root->FindAll("title").at(0)->text, options.title);
}

TEST(SvgRender, ScaleBarIsAsLongAsItSays) {
  const v1::PlanPathRequest request = Request();
  const v1::CpsGrid grid = Grid(request, 36, ClearBand);
  const Document doc = Parse(RenderPlanSvg(request, Found(grid, 9, 0.5), {}));
  ASSERT_NE(doc.root, nullptr);
  const double world_scale = ReadWorldMap(*doc.root).scale;
  const double polar_scale =
      ReadPolarMap(*doc.root, grid).radius / grid.max_control_distance();
  for (const auto& [id, scale] : std::vector<std::pair<std::string, double>>{
           {"scale-bar-workspace", world_scale}, {"scale-bar-polar", polar_scale}}) {
    SCOPED_TRACE(id);
    const Element* bar = doc.root->FindById(id);
    ASSERT_NE(bar, nullptr);
    const double length = bar->Number("data-length");
    EXPECT_GT(length, 0);
    const std::vector<Element const*> paths = bar->FindAll("path");
    ASSERT_EQ(paths.size(), 1u);
    const std::vector<std::vector<Point>> sub =
        Subpaths(*ParsePathData(*paths[0]->Attr("d")));
    ASSERT_EQ(sub.size(), 1u);
    ASSERT_EQ(sub[0].size(), 4u);
    EXPECT_NEAR(sub[0][2].x - sub[0][1].x, length * scale, 0.02);
    EXPECT_NE(bar->AllText().find("world units"), std::string::npos);
  }
}

// A scene of 1,200 walls at 3,600 slices, every slice different from its
// neighbours at the drawing's resolution (the worst case for merging):
// still a file a browser opens.
TEST(SvgRender, ABigSceneStaysSmall) {
  v1::PlanPathRequest request;
  AddRing(request.mutable_scene()->mutable_workspace(),
          {{-55, -55}, {55, -55}, {55, 55}, {-55, 55}});
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> coord(-50, 50);
  std::uniform_real_distribution<double> step(-3, 3);
  for (int i = 0; i < 1200; ++i) {
    v1::Polyline2* wall = request.mutable_scene()->add_walls();
    const double x = coord(rng);
    const double y = coord(rng);
    *wall->add_points() = P(x, y);
    *wall->add_points() = P(x + step(rng), y + step(rng));
  }
  *request.mutable_start() = P(-40, 30);
  *request.mutable_goal() = P(35, -20);
  constexpr int kN = 3600;
  const v1::CpsGrid grid = Grid(request, kN, [](int k) {
    const double t = 2 * M_PI * k / kN;
    return Intervals{{0.05 + 0.04 * (1 + std::sin(7 * t)), 0.2 + 0.02 * std::cos(3 * t)},
                     {0.35 + 0.05 * std::sin(5 * t), 0.5},
                     {0.62, 0.8 + 0.1 * std::sin(11 * t)}};
  });
  v1::PlanPathResponse response = Found(grid, 300, 0.15);
  SvgOptions options;
  options.bundle = true;
  const std::string svg = RenderPlanSvg(request, response, options);
  const Document doc = Parse(svg);
  ASSERT_NE(doc.root, nullptr);
  EXPECT_EQ(ReadChartMap(*doc.root).slices, kN);
  EXPECT_EQ(Subpaths(PathOf(*doc.root, "walls")).size(), 1200u);
  // One element a colour, not one a slice.
  EXPECT_LT(doc.root->FindAll("path").size(), 60u);
  EXPECT_LT(svg.size(), size_t{1} << 20) << svg.size();
  std::cout << "note: " << kN << " slices x 4 blocked ranges, 1200 walls: " << svg.size()
            << " bytes\n";
}

}  // namespace
}  // namespace parapath
