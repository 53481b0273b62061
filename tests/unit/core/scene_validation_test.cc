// Tests of core/scene_validation.h: every rejection has the right code and a
// message that starts with the path of the offending field.

#include "core/scene_validation.h"

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <random>
#include <string>
#include <utility>
#include <vector>

#include "absl/status/status.h"
#include "absl/strings/match.h"
#include "absl/strings/str_cat.h"
#include "core/geometry.h"
#include "core/scene.h"
#include "gtest/gtest.h"

namespace parapath {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

struct RawScene {
  Polygon2 workspace;
  std::vector<Polygon2> obstacles;
  std::vector<Polyline2> walls;
};

// The valid 10 x 10 box with two obstacles and a wall.
RawScene BoxScene() {
  return {
      Polygon2{{{0, 0}, {10, 0}, {10, 10}, {0, 10}}},
      {Polygon2{{{4, 4}, {6, 4}, {6, 6}, {4, 6}}}, Polygon2{{{7, 1}, {9, 1}, {8, 3}}}},
      {Polyline2{{{1, 8}, {3, 8}, {3, 9}}}}};
}

absl::Status Validate(const RawScene& s, const SceneLimits& limits = SceneLimits()) {
  return ValidateScene(s.workspace, s.obstacles, s.walls, limits);
}

Scene Build(const RawScene& s) { return Scene::Build(s.workspace, s.obstacles, s.walls); }

void ExpectError(const absl::Status& status, absl::StatusCode code,
                 const std::string& prefix) {
  EXPECT_EQ(status.code(), code) << status;
  EXPECT_TRUE(absl::StartsWith(status.message(), prefix))
      << "message \"" << status.message() << "\" does not start with \"" << prefix
      << "\"";
}

// ---------------------------------------------------------------------------
// ValidateScene

TEST(ValidateScene, AcceptsTheBoxSceneWithObstaclesAndWalls) {
  EXPECT_TRUE(Validate(BoxScene()).ok()) << Validate(BoxScene());
}

TEST(ValidateScene, AcceptsEitherOrientationAndOptionalParts) {
  RawScene s = BoxScene();
  std::reverse(s.workspace.points.begin(), s.workspace.points.end());
  std::reverse(s.obstacles[0].points.begin(), s.obstacles[0].points.end());
  EXPECT_TRUE(Validate(s).ok()) << Validate(s);
  s.obstacles.clear();
  s.walls.clear();
  EXPECT_TRUE(Validate(s).ok()) << Validate(s);
  // A concave workspace.
  s.workspace =
      Polygon2{{{0, 0}, {4, 0}, {4, 4}, {3, 4}, {3, 2}, {1, 2}, {1, 4}, {0, 4}}};
  EXPECT_TRUE(Validate(s).ok()) << Validate(s);
  // A two-point wall.
  s.walls.push_back(Polyline2{{{0.5, 0.5}, {0.5, 1.5}}});
  EXPECT_TRUE(Validate(s).ok()) << Validate(s);
}

TEST(ValidateScene, RejectsEachBadFieldWithItsPath) {
  struct Case {
    const char* name;
    std::function<void(RawScene*)> mutate;
    absl::StatusCode code;
    std::string prefix;
  };
  using absl::StatusCode;
  const StatusCode kBad = StatusCode::kInvalidArgument;
  const std::vector<Case> cases = {
      {"workspace with 2 points", [](RawScene* s) { s->workspace.points.resize(2); },
       kBad, "workspace.points:"},
      {"workspace with no points", [](RawScene* s) { s->workspace.points.clear(); }, kBad,
       "workspace.points:"},
      {"obstacle with 2 points", [](RawScene* s) { s->obstacles[1].points.resize(2); },
       kBad, "obstacles[1].points:"},
      {"NaN in the workspace", [](RawScene* s) { s->workspace.points[2].x = kNaN; }, kBad,
       "workspace.points[2]:"},
      {"NaN y in an obstacle", [](RawScene* s) { s->obstacles[1].points[0].y = kNaN; },
       kBad, "obstacles[1].points[0]:"},
      {"Inf in an obstacle", [](RawScene* s) { s->obstacles[0].points[1].y = kInf; },
       kBad, "obstacles[0].points[1]:"},
      {"-Inf in a wall", [](RawScene* s) { s->walls[0].points[2].x = -kInf; }, kBad,
       "walls[0].points[2]:"},
      {"1e300 in a wall", [](RawScene* s) { s->walls[0].points[1].x = 1e300; }, kBad,
       "walls[0].points[1]:"},
      {"-1e300 in the workspace", [](RawScene* s) { s->workspace.points[3].y = -1e300; },
       kBad, "workspace.points[3]:"},
      {"repeated consecutive workspace point",
       [](RawScene* s) {
         s->workspace.points.insert(s->workspace.points.begin() + 2,
                                    s->workspace.points[1]);
       },
       kBad, "workspace.points[2]:"},
      {"repeated consecutive obstacle point",
       [](RawScene* s) {
         s->obstacles[0].points.push_back(s->obstacles[0].points.back());
       },
       kBad, "obstacles[0].points[4]:"},
      {"workspace repeating its first point at the end",
       [](RawScene* s) { s->workspace.points.push_back(s->workspace.points.front()); },
       kBad, "workspace.points[4]:"},
      {"obstacle repeating its first point at the end",
       [](RawScene* s) {
         s->obstacles[1].points.push_back(s->obstacles[1].points.front());
       },
       kBad, "obstacles[1].points[3]:"},
      {"zero-area workspace (collinear)",
       [](RawScene* s) {
         s->workspace = Polygon2{{{0, 0}, {5, 0}, {10, 0}}};
       },
       kBad, "workspace.points:"},
      {"zero-area workspace (folded)",
       [](RawScene* s) {
         s->workspace = Polygon2{{{0, 0}, {10, 0}, {10, 10}, {10, 0}}};
       },
       kBad, "workspace.points:"},
      {"bow-tie workspace (symmetric)",
       [](RawScene* s) {
         s->workspace = Polygon2{{{0, 0}, {10, 10}, {10, 0}, {0, 10}}};
       },
       kBad, "workspace.points:"},
      {"bow-tie workspace (asymmetric)",
       [](RawScene* s) {
         s->workspace = Polygon2{{{0, 0}, {10, 10}, {10, 0}, {0, 4}}};
       },
       kBad, "workspace.points:"},
      {"workspace with a spike folding back",
       [](RawScene* s) {
         s->workspace =
             Polygon2{{{0, 0}, {10, 0}, {10, 10}, {6, 10}, {6, 2}, {6, 8}, {0, 10}}};
       },
       kBad, "workspace.points:"},
      {"1-point wall", [](RawScene* s) { s->walls[0].points.resize(1); }, kBad,
       "walls[0].points:"},
      {"empty wall", [](RawScene* s) { s->walls.push_back(Polyline2{}); }, kBad,
       "walls[1].points:"},
      {"zero-length wall",
       [](RawScene* s) {
         s->walls[0] = Polyline2{{{2, 2}, {2, 2}}};
       },
       kBad, "walls[0].points[1]:"},
      {"zero-length segment inside a wall",
       [](RawScene* s) { s->walls[0].points.push_back(s->walls[0].points.back()); }, kBad,
       "walls[0].points[3]:"},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.name);
    RawScene s = BoxScene();
    c.mutate(&s);
    ExpectError(Validate(s), c.code, c.prefix);
  }
}

TEST(ValidateScene, AsymmetricBowTieIsReportedAsSelfIntersecting) {
  RawScene s = BoxScene();
  s.workspace = Polygon2{{{0, 0}, {10, 10}, {10, 0}, {0, 4}}};
  ASSERT_NE(SignedArea(s.workspace), 0.0);
  const absl::Status status = Validate(s);
  ExpectError(status, absl::StatusCode::kInvalidArgument, "workspace.points:");
  EXPECT_TRUE(absl::StrContains(status.message(), "intersect")) << status;
}

TEST(ValidateScene, CoordinateLimitIsInclusive) {
  SceneLimits limits;
  limits.max_abs_coordinate = 100;
  RawScene s = BoxScene();
  s.workspace.points[2] = {100, 100};
  EXPECT_TRUE(Validate(s, limits).ok()) << Validate(s, limits);
  s.workspace.points[2] = {100.5, 100};
  ExpectError(Validate(s, limits), absl::StatusCode::kInvalidArgument,
              "workspace.points[2]:");
  // The default limit accepts large but sane coordinates.
  RawScene big = BoxScene();
  for (Point2& p : big.workspace.points) p = 1e12 * p;
  EXPECT_TRUE(Validate(big).ok()) << Validate(big);
}

// Regression (once a bug in core/geometry.cc, SignedArea; seen here through
// ValidateScene): a small valid workspace far from the origin is rejected with
// "workspace.points: the ring has zero area" because SignedArea cancels
// catastrophically on absolute coordinates. Minimal repro: ValidateScene on
// the unit square {(1e8, 1e8), (1e8 + 1, 1e8), (1e8 + 1, 1e8 + 1),
// (1e8, 1e8 + 1)} with no obstacles. Fixed in core; kept as a regression test.
TEST(ValidateScene, AcceptsASmallWorkspaceFarFromTheOrigin) {
  struct Case {
    double offset, size;
  };
  const Case cases[] = {
      {1e8, 1.0}, {1e9, 1.0}, {1e12, 10.0}, {1e14, 10.0}, {1e7, 1.0 / 1024}};
  for (const Case& c : cases) {
    SCOPED_TRACE(absl::StrCat("offset ", c.offset, " size ", c.size));
    const double o = c.offset, h = c.size;
    const Polygon2 ws{{{o, o}, {o + h, o}, {o + h, o + h}, {o, o + h}}};
    const Polygon2 obstacle{
        {{o + h / 4, o + h / 4}, {o + h / 2, o + h / 4}, {o + h / 2, o + h / 2}}};
    const absl::Status status = ValidateScene(ws, {obstacle}, {});
    EXPECT_TRUE(status.ok()) << status;
  }
}

TEST(ValidateScene, ResourceExhaustedOverMaxEdges) {
  // The box scene has 4 + 4 + 3 + 2 = 13 edges.
  SceneLimits limits;
  limits.max_edges = 13;
  EXPECT_TRUE(Validate(BoxScene(), limits).ok());
  limits.max_edges = 12;
  const absl::Status status = Validate(BoxScene(), limits);
  EXPECT_EQ(status.code(), absl::StatusCode::kResourceExhausted) << status;
  // Size is checked before anything else, even on an otherwise bad scene.
  RawScene bad = BoxScene();
  bad.workspace.points[0].x = kNaN;
  EXPECT_EQ(Validate(bad, limits).code(), absl::StatusCode::kResourceExhausted);
}

// ---------------------------------------------------------------------------
// EdgeOwner

TEST(EdgeOwner, NamesWorkspaceObstaclesAndWalls) {
  RawScene raw = BoxScene();
  raw.walls.push_back(Polyline2{{{0.5, 0.5}, {0.5, 1.5}}});
  const Scene scene = Build(raw);
  // Edges: workspace 0-3, obstacles[0] 4-7, obstacles[1] 8-10, walls[0]
  // 11-12, walls[1] 13.
  ASSERT_EQ(scene.num_edges(), 14u);
  const char* expected[] = {
      "workspace",    "workspace",    "workspace",    "workspace",    "obstacles[0]",
      "obstacles[0]", "obstacles[0]", "obstacles[0]", "obstacles[1]", "obstacles[1]",
      "obstacles[1]", "walls[0]",     "walls[0]",     "walls[1]"};
  for (size_t i = 0; i < scene.num_edges(); ++i) {
    SCOPED_TRACE(i);
    EXPECT_EQ(EdgeOwner(scene, i), expected[i]);
  }
}

TEST(EdgeOwner, SceneWithOnlyWalls) {
  const Scene scene = Scene::Build(
      Polygon2{{{0, 0}, {1, 0}, {0, 1}}}, {},
      {Polyline2{{{0.1, 0.1}, {0.2, 0.1}}}, Polyline2{{{0.1, 0.3}, {0.2, 0.3}}}});
  EXPECT_EQ(EdgeOwner(scene, 2), "workspace");
  EXPECT_EQ(EdgeOwner(scene, 3), "walls[0]");
  EXPECT_EQ(EdgeOwner(scene, 4), "walls[1]");
}

// ---------------------------------------------------------------------------
// ValidateEndpoint

TEST(ValidateEndpoint, AcceptsFreePoints) {
  const Scene scene = Build(BoxScene());
  for (Point2 p : {Point2{1, 1}, Point2{5, 8}, Point2{9.5, 9.5}, Point2{2, 8.5}}) {
    SCOPED_TRACE(absl::StrCat(p.x, ", ", p.y));
    EXPECT_TRUE(ValidateEndpoint(scene, p, "start", 0.0).ok())
        << ValidateEndpoint(scene, p, "start", 0.0);
  }
  // (1, 1) is 1 from the workspace boundary, its nearest edge.
  EXPECT_TRUE(ValidateEndpoint(scene, {1, 1}, "start", 0.99).ok());
}

TEST(ValidateEndpoint, RejectsEachBadPointWithTheFieldName) {
  const Scene scene = Build(BoxScene());
  struct Case {
    const char* name;
    Point2 p;
    double radius;
    std::string contains;  // Names the scene field involved.
  };
  const Case cases[] = {
      {"outside", {11, 5}, 0, "workspace"},
      {"far outside", {-100, -100}, 0, "workspace"},
      {"on the workspace boundary", {10, 5}, 0, "workspace"},
      {"on a workspace vertex", {0, 0}, 0, "workspace"},
      {"inside an obstacle", {5, 5}, 0, "obstacles[0]"},
      {"inside the triangle obstacle", {8, 2}, 0, "obstacles[1]"},
      {"on an obstacle edge", {4, 5}, 0, "obstacles[0]"},
      {"on an obstacle vertex", {6, 6}, 0, "obstacles[0]"},
      {"on a sloped obstacle edge", {8.5, 2}, 0, "obstacles[1]"},
      {"on a wall", {2, 8}, 0, "walls[0]"},
      {"on a wall's inner vertex", {3, 8}, 0, "walls[0]"},
      {"on a wall's end", {3, 9}, 0, "walls[0]"},
      {"within robot_radius of an obstacle", {3.5, 5}, 0.6, "obstacles[0]"},
      {"exactly robot_radius from an obstacle", {3.5, 5}, 0.5, "obstacles[0]"},
      {"within robot_radius of a wall", {2, 7.8}, 0.3, "walls[0]"},
      {"within robot_radius of the workspace", {0.2, 5}, 0.25, "workspace"},
      {"NaN", {kNaN, 1}, 0, ""},
      {"Inf", {1, kInf}, 0, ""},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.name);
    const absl::Status status = ValidateEndpoint(scene, c.p, "start", c.radius);
    ExpectError(status, absl::StatusCode::kInvalidArgument, "start:");
    EXPECT_TRUE(absl::StrContains(status.message(), c.contains)) << status;
    const absl::Status goal = ValidateEndpoint(scene, c.p, "goal", c.radius, "scene.");
    ExpectError(goal, absl::StatusCode::kInvalidArgument, "goal:");
    if (!std::string(c.contains).empty()) {
      EXPECT_TRUE(absl::StrContains(goal.message(), "scene." + c.contains)) << goal;
    }
  }
}

// Finding F2 (docs/reliability.md): a point within rounding of an edge, but
// not exactly on it, counts as on the edge; the tolerance is
// kEndpointEdgeTolerance of the workspace's extent (10 here).
TEST(ValidateEndpoint, WithinTheEdgeToleranceIsOnTheEdge) {
  const Scene scene = Build(BoxScene());
  const double tol = kEndpointEdgeTolerance * 10.0;
  ASSERT_EQ(WorkspaceExtent(scene.workspace()), 10.0);
  // (4, 5) is on obstacles[0]'s edge x = 4; (2, 8) on walls[0].
  for (const double d : {std::nextafter(0.0, 1.0), 4.84e-322, 1e-300, 0.9 * tol}) {
    SCOPED_TRACE(d);
    for (const auto& [p, owner] : {std::pair{Point2{4 - d, 5}, "obstacles[0]"},
                                   std::pair{Point2{2, 8 + d}, "walls[0]"},
                                   std::pair{Point2{d, 5}, "workspace"}}) {
      const absl::Status status = ValidateEndpoint(scene, p, "start", 0.0, "scene.");
      ExpectError(status, absl::StatusCode::kInvalidArgument, "start: ");
      EXPECT_TRUE(absl::StrContains(status.message(),
                                    absl::StrCat("lies on an edge of scene.", owner)))
          << status;
    }
  }
  EXPECT_TRUE(ValidateEndpoint(scene, {4 - 1.1 * tol, 5}, "start", 0.0).ok());
  EXPECT_TRUE(ValidateEndpoint(scene, {2, 8 + 1.1 * tol}, "start", 0.0).ok());
}

// Finding F1: a workspace too small for products of its coordinates.
TEST(ValidateScene, RejectsAWorkspaceBelowTheMinimumExtent) {
  for (const double size : {1e-101, 1e-200, 1e-310}) {
    SCOPED_TRACE(size);
    const Polygon2 ws{{{0, 0}, {size, 0}, {size, size}, {0, size}}};
    const absl::Status status = ValidateScene(ws, {}, {});
    ExpectError(status, absl::StatusCode::kInvalidArgument, "workspace.points: ");
    EXPECT_TRUE(absl::StrContains(status.message(), "extent")) << status;
  }
  const Polygon2 ws{{{0, 0}, {1e-100, 0}, {1e-100, 1e-100}, {0, 1e-100}}};
  EXPECT_TRUE(ValidateScene(ws, {}, {}).ok()) << ValidateScene(ws, {}, {});
}

// Finding F4: geometry far outside the workspace is refused (max_reach
// extents of the workspace's bounding box; 100 by default).
TEST(ValidateScene, RejectsPointsBeyondTheMaximumReach) {
  // The box scene's workspace is [0, 10]^2: the reach is 1000 beyond it.
  RawScene near = BoxScene();
  near.walls[0].points.push_back({3, 1010});
  EXPECT_TRUE(Validate(near).ok()) << Validate(near);
  RawScene far = BoxScene();
  far.walls[0].points.push_back({3, 1010.5});
  ExpectError(Validate(far), absl::StatusCode::kInvalidArgument, "walls[0].points[3]: ");
  RawScene far_obstacle = BoxScene();
  far_obstacle.obstacles[1].points[1] = {-1.3e14, 5};
  ExpectError(Validate(far_obstacle), absl::StatusCode::kInvalidArgument,
              "obstacles[1].points[1]: ");
  SceneLimits limits;
  limits.max_reach = 1e14;
  EXPECT_TRUE(Validate(far_obstacle, limits).ok()) << Validate(far_obstacle, limits);
}

TEST(ValidateEndpoint, JustMoreThanRobotRadiusIsAccepted) {
  const Scene scene = Build(BoxScene());
  // (3.5, 5) is 0.5 from obstacles[0]'s edge x = 4 and farther from the rest.
  EXPECT_TRUE(ValidateEndpoint(scene, {3.5, 5}, "start", 0.4999).ok());
}

}  // namespace
}  // namespace parapath

namespace parapath {
namespace {

// A plain reference for ValidateEndpoint's checks of a finite point: every
// ring edge and every scene edge looked at, no early outs, hypot distances.
absl::Status ReferenceEndpointCheck(const Scene& scene, Point2 p, double robot_radius) {
  auto cross = [](Point2 a, Point2 b, Point2 c) {
    return (b.x - a.x) * (c.y - a.y) - (b.y - a.y) * (c.x - a.x);
  };
  auto on = [&](Point2 a, Point2 b) {
    return cross(a, b, p) == 0.0 && std::min(a.x, b.x) <= p.x &&
           p.x <= std::max(a.x, b.x) && std::min(a.y, b.y) <= p.y &&
           p.y <= std::max(a.y, b.y);
  };
  auto side = [&](const Polygon2& ring) {
    bool inside = false, boundary = false;
    for (size_t i = 0, j = ring.points.size() - 1; i < ring.points.size(); j = i++) {
      const Point2 a = ring.points[j], b = ring.points[i];
      boundary = boundary || on(a, b);
      if ((a.y > p.y) != (b.y > p.y) &&
          p.x < a.x + (p.y - a.y) * (b.x - a.x) / (b.y - a.y)) {
        inside = !inside;
      }
    }
    return boundary ? RingSide::kOnBoundary
                    : (inside ? RingSide::kInside : RingSide::kOutside);
  };
  if (side(scene.workspace()) != RingSide::kInside)
    return absl::InvalidArgumentError("ws");
  for (const Polygon2& o : scene.obstacles()) {
    if (side(o) == RingSide::kInside) return absl::InvalidArgumentError("obstacle");
  }
  double best = std::numeric_limits<double>::infinity();
  for (size_t i = 0; i < scene.edges().num_edges(); ++i) {
    const Segment2 s = scene.edges().edge(i);
    if (on(s.a, s.b)) return absl::InvalidArgumentError(absl::StrCat("on ", i));
    best = std::min(best, PointSegmentDistance(p, s));
  }
  if (best <= kEndpointEdgeTolerance * WorkspaceExtent(scene.workspace()) ||
      (robot_radius > 0.0 && best <= robot_radius)) {
    return absl::InvalidArgumentError("near");
  }
  return absl::OkStatus();
}

TEST(ValidateEndpoint, AgreesWithAPlainReferenceOnRandomScenesAndPoints) {
  // Axis-aligned and slanted obstacles and walls on a grid of halves, points
  // on the grid (many exactly on vertices and edges), near it, and free.
  std::mt19937_64 rng(99);
  std::uniform_int_distribution<int> cell(1, 38);
  std::uniform_real_distribution<double> jitter(-1e-8, 1e-8);
  int accepted = 0, rejected = 0;
  for (int iter = 0; iter < 300; ++iter) {
    std::vector<Polygon2> obstacles;
    std::vector<Polyline2> walls;
    for (int k = 0; k < 6; ++k) {
      const double x = cell(rng) * 0.5, y = cell(rng) * 0.5;
      obstacles.push_back(Polygon2{{{x, y}, {x + 0.5, y}, {x + 0.25, y + 0.5}}});
      const double u = cell(rng) * 0.5, v = cell(rng) * 0.5;
      walls.push_back(Polyline2{{{u, v}, {u + 1.0, v + 0.5}, {u + 1.0, v + 1.5}}});
    }
    const Scene scene =
        Scene::Build(Polygon2{{{0, 0}, {21, 0}, {21, 21}, {0, 21}}}, obstacles, walls);
    for (int q = 0; q < 20; ++q) {
      Point2 p{cell(rng) * 0.5 + (q % 3 == 1 ? jitter(rng) : 0.0),
               cell(rng) * 0.5 + (q % 3 == 2 ? jitter(rng) : 0.0)};
      if (q % 5 == 0) {  // A point of an edge: its midpoint, exact here.
        const Segment2 e = scene.edges().edge(rng() % scene.edges().num_edges());
        p = 0.5 * (e.a + e.b);
      }
      const double radius = q % 4 == 0 ? 0.0 : 0.05 * (q % 4);
      const absl::Status want = ReferenceEndpointCheck(scene, p, radius);
      const absl::Status got = ValidateEndpoint(scene, p, "start", radius);
      SCOPED_TRACE(absl::StrCat(iter, ": (", p.x, ", ", p.y, ") r ", radius, ": ",
                                got.message(), " / ", want.message()));
      EXPECT_EQ(got.ok(), want.ok());
      (want.ok() ? accepted : rejected) += 1;
    }
  }
  EXPECT_GT(accepted, 1000);
  EXPECT_GT(rejected, 1000);
}

}  // namespace
}  // namespace parapath
