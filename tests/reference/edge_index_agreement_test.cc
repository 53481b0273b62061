// The spatial index (core/edge_index.h) changes no answer: on many seeded
// inputs, every indexed query gives bit for bit the result of the plain scan
// over every edge that it replaces, kept in core as the reference:
//  - CheckCurve against CheckCurveByScan: the same collides flag, the same
//    nearest edge and the same clearance, compared as bits;
//  - ValidateEndpoint against ValidateEndpointByScan: the same status code
//    and message, for points anywhere (outside, inside obstacles, on and
//    near edges and vertices) and several robot radii.
// Inputs: fixed-seed random scenes (tests/reference/random_scene.h) and
// bigger random soups of overlapping stars and walls; OMPL's planar worlds
// (../shared/scenes/ompl, skipped when absent); big synthetic scenes
// (tests/big_scenes.h): a warehouse, staircase blobs and a local room with a
// far field. Each test prints how many comparisons it made.

#include <bit>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <limits>
#include <string>
#include <vector>

#include "core/path_verifier.h"
#include "core/quadratic_bezier.h"
#include "core/scene.h"
#include "core/scene_validation.h"
#include "gtest/gtest.h"
#include "tests/big_scenes.h"
#include "tests/ompl_world.h"
#include "tests/reference/random_scene.h"

namespace parapath::reference {
namespace {

struct Counts {
  int curves = 0;
  int collisions = 0;
  int endpoints = 0;
  int rejected = 0;
};

Box2 SceneBox(const Scene& scene) {
  Box2 b;
  for (const Point2& p : scene.workspace().points) b.Extend(p);
  return b;
}

void CompareCurve(const Scene& scene, const QuadraticBezier& c, Counts* counts) {
  const CurveCheck got = CheckCurve(c, scene.edges());
  const CurveCheck want = CheckCurveByScan(c, scene.edges());
  ++counts->curves;
  counts->collisions += want.collides;
  ASSERT_EQ(got.collides, want.collides)
      << c.p0().x << "," << c.p0().y << " " << c.p1().x << "," << c.p1().y << " "
      << c.p2().x << "," << c.p2().y;
  ASSERT_EQ(got.nearest_edge, want.nearest_edge);
  ASSERT_EQ(std::bit_cast<uint64_t>(got.clearance),
            std::bit_cast<uint64_t>(want.clearance));
}

void CompareEndpoint(const Scene& scene, Point2 p, double radius, Counts* counts) {
  const absl::Status got = ValidateEndpoint(scene, p, "start", radius, "scene.");
  const absl::Status want = ValidateEndpointByScan(scene, p, "start", radius, "scene.");
  ++counts->endpoints;
  counts->rejected += !want.ok();
  ASSERT_EQ(got.code(), want.code()) << p.x << "," << p.y << " r " << radius;
  ASSERT_EQ(got.message(), want.message()) << p.x << "," << p.y << " r " << radius;
}

// Points that probe every branch: uniform ones, vertices, points on edges
// (to rounding), and points at distances around the tolerance and the radius.
std::vector<Point2> ProbePoints(const Scene& scene, Rng& rng, int uniform,
                                int per_edge_kind) {
  std::vector<Point2> out;
  const Box2 b = SceneBox(scene);
  const double w = b.x1 - b.x0;
  const double h = b.y1 - b.y0;
  for (int i = 0; i < uniform; ++i) {
    out.push_back({rng.Uniform(b.x0 - 0.05 * w, b.x1 + 0.05 * w),
                   rng.Uniform(b.y0 - 0.05 * h, b.y1 + 0.05 * h)});
  }
  const EdgeArrays& e = scene.edges();
  const double extent = WorkspaceExtent(scene.workspace());
  for (int i = 0; i < per_edge_kind; ++i) {
    const size_t k =
        static_cast<size_t>(rng.UniformInt(0, static_cast<int>(e.num_edges()) - 1));
    const Segment2 s = e.edge(k);
    const Point2 d = s.b - s.a;
    const Point2 n = (1.0 / Norm(d)) * Point2{-d.y, d.x};
    out.push_back(s.a);                              // A vertex.
    out.push_back(s.a + rng.Uniform(0.0, 1.0) * d);  // On the edge, to rounding.
    const double offsets[] = {1e-10, 9e-10, 1.1e-9, 1e-6, 1e-3, 0.05};
    for (double o : offsets) {
      const double sign = rng.Uniform(0.0, 1.0) < 0.5 ? -1.0 : 1.0;
      out.push_back(s.a + rng.Uniform(0.0, 1.0) * d + (sign * o * extent) * n);
    }
    // On the ray towards +x from a vertex, and at the vertex's height.
    out.push_back({s.a.x - rng.Uniform(0.0, 0.1) * extent, s.a.y});
  }
  return out;
}

// Curves that probe every branch: random control points, ends at vertices,
// curves through vertices, tiny and long curves.
std::vector<QuadraticBezier> ProbeCurves(const Scene& scene, Rng& rng, int n) {
  std::vector<QuadraticBezier> out;
  const Box2 b = SceneBox(scene);
  const double w = b.x1 - b.x0;
  const double h = b.y1 - b.y0;
  const EdgeArrays& e = scene.edges();
  auto random_point = [&]() {
    return Point2{rng.Uniform(b.x0, b.x1), rng.Uniform(b.y0, b.y1)};
  };
  auto vertex = [&]() {
    const size_t v =
        static_cast<size_t>(rng.UniformInt(0, static_cast<int>(e.num_vertices()) - 1));
    return Point2{e.x[v], e.y[v]};
  };
  // A free point and its distance to the nearest edge (by the plain scan).
  auto free_point = [&](double* clearance) {
    for (;;) {
      const Point2 p = random_point();
      if (!ValidateEndpointByScan(scene, p, "p", 0.0).ok()) continue;
      *clearance = std::numeric_limits<double>::infinity();
      for (size_t k = 0; k < e.num_edges(); ++k) {
        *clearance = std::min(*clearance, PointSegmentDistance(p, e.edge(k)));
      }
      return p;
    }
  };
  for (int i = 0; i < n; ++i) {
    const Point2 p0 = random_point();
    if (i % 2 == 1) {
      // Near a free point, a curve of about its clearance: some clear, some
      // touching or crossing the nearest edges.
      double clearance = 0.0;
      const Point2 p = free_point(&clearance);
      const double s = clearance * rng.Uniform(0.2, 3.0);
      out.emplace_back(p, p + Point2{rng.Uniform(-s, s), rng.Uniform(-s, s)},
                       p + Point2{rng.Uniform(-s, s), rng.Uniform(-s, s)});
      continue;
    }
    switch (i / 2 % 5) {
      case 0:  // Anywhere.
        out.emplace_back(p0, random_point(), random_point());
        break;
      case 1: {  // Local: a short curve.
        const double s = 0.02 * std::max(w, h);
        out.emplace_back(p0, p0 + Point2{rng.Uniform(-s, s), rng.Uniform(-s, s)},
                         p0 + Point2{rng.Uniform(-s, s), rng.Uniform(-s, s)});
        break;
      }
      case 2:  // From a vertex (touching counts).
        out.emplace_back(vertex(), random_point(), random_point());
        break;
      case 3: {  // Through a vertex: control point beyond it.
        const Point2 v = vertex();
        const Point2 p2 = random_point();
        out.emplace_back(p0, 2.0 * v - 0.5 * (p0 + p2), p2);
        break;
      }
      default: {  // Straight.
        const Point2 p2 = random_point();
        out.emplace_back(p0, 0.5 * (p0 + p2), p2);
        break;
      }
    }
  }
  return out;
}

void CompareScene(const Scene& scene, uint32_t seed, int curves, int uniform_points,
                  int per_edge_kind, Counts* counts) {
  Rng rng(seed);
  for (const QuadraticBezier& c : ProbeCurves(scene, rng, curves)) {
    CompareCurve(scene, c, counts);
    if (::testing::Test::HasFatalFailure()) return;
  }
  const double extent = WorkspaceExtent(scene.workspace());
  const double radii[] = {0.0, 1e-3 * extent, 0.02 * extent};
  int k = 0;
  for (const Point2& p : ProbePoints(scene, rng, uniform_points, per_edge_kind)) {
    CompareEndpoint(scene, p, radii[k++ % 3], counts);
    if (::testing::Test::HasFatalFailure()) return;
  }
}

// A soup of overlapping random stars and walls: a few thousand edges.
Scene RandomSoup(uint32_t seed) {
  Rng rng(seed);
  const double half = 100.0;
  Polygon2 workspace{{{-half, -half}, {half, -half}, {half, half}, {-half, half}}};
  std::vector<Polygon2> obstacles;
  std::vector<Polyline2> walls;
  const int stars = rng.UniformInt(50, 200);
  for (int i = 0; i < stars; ++i) {
    const Point2 c{rng.Uniform(-90, 90), rng.Uniform(-90, 90)};
    obstacles.push_back(
        Polygon2{RandomStar(rng, c, rng.Uniform(0.5, 8.0), rng.UniformInt(3, 14), 0.3)});
  }
  const int num_walls = rng.UniformInt(20, 150);
  for (int i = 0; i < num_walls; ++i) {
    Polyline2 w;
    Point2 p{rng.Uniform(-95, 95), rng.Uniform(-95, 95)};
    w.points.push_back(p);
    const int n = rng.UniformInt(1, 5);
    for (int j = 0; j < n; ++j) {
      p = p + Point2{rng.Uniform(-6, 6), rng.Uniform(-6, 6)};
      w.points.push_back(p);
    }
    walls.push_back(w);
  }
  return Scene::Build(std::move(workspace), std::move(obstacles), std::move(walls));
}

TEST(EdgeIndexAgreement, RandomQueryScenes) {
  Counts counts;
  for (uint32_t seed = 1; seed <= 400; ++seed) {
    const RandomQuery q = MakeRandomQuery(seed);
    CompareScene(q.scene, seed, 20, 10, 3, &counts);
    CompareCurve(q.scene, QuadraticBezier(q.start, 0.5 * (q.start + q.goal), q.goal),
                 &counts);
    if (HasFatalFailure()) return;
  }
  std::printf("random queries: %d curves (%d colliding), %d endpoints (%d rejected)\n",
              counts.curves, counts.collisions, counts.endpoints, counts.rejected);
  EXPECT_GT(counts.collisions, 500);
  EXPECT_GT(counts.rejected, 1000);
}

TEST(EdgeIndexAgreement, RandomSoups) {
  Counts counts;
  for (uint32_t seed = 1; seed <= 30; ++seed) {
    const Scene scene = RandomSoup(seed);
    CompareScene(scene, seed, 400, 100, 50, &counts);
    if (HasFatalFailure()) return;
  }
  std::printf("random soups: %d curves (%d colliding), %d endpoints (%d rejected)\n",
              counts.curves, counts.collisions, counts.endpoints, counts.rejected);
}

TEST(EdgeIndexAgreement, OmplWorlds) {
  if (!std::filesystem::exists(worlds::OmplDir())) {
    GTEST_SKIP() << worlds::OmplDir() << " is absent; the OMPL worlds are not bundled";
  }
  Counts counts;
  uint32_t seed = 100;
  for (const char* name : worlds::kOmplWorlds) {
    absl::StatusOr<worlds::OmplWorld> w = worlds::LoadOmplWorld(name);
    ASSERT_TRUE(w.ok()) << w.status();
    CompareScene(w->scene, ++seed, 1000, 300, 200, &counts);
    if (HasFatalFailure()) return;
    // Each shared query's straight segment and a few arcs over it.
    Rng rng(seed);
    for (const Endpoints& e : w->queries) {
      const Point2 mid = 0.5 * (e.start + e.goal);
      const Point2 n{-(e.goal.y - e.start.y), e.goal.x - e.start.x};
      for (double k : {0.0, 0.3, -0.3, 1.0, -1.0}) {
        CompareCurve(w->scene, QuadraticBezier(e.start, mid + k * n, e.goal), &counts);
      }
      CompareEndpoint(w->scene, e.start, 0.0, &counts);
      CompareEndpoint(w->scene, e.goal, rng.Uniform(0.0, 1.0), &counts);
    }
  }
  std::printf("OMPL worlds: %d curves (%d colliding), %d endpoints (%d rejected)\n",
              counts.curves, counts.collisions, counts.endpoints, counts.rejected);
}

TEST(EdgeIndexAgreement, BigSyntheticScenes) {
  Counts counts;
  const Scene scenes[] = {big_scenes::Warehouse(40, 40, 3), big_scenes::Blobs(20, 4),
                          big_scenes::LocalAndFar(100000)};
  uint32_t seed = 200;
  for (const Scene& scene : scenes) {
    CompareScene(scene, ++seed, 1000, 300, 300, &counts);
    if (HasFatalFailure()) return;
  }
  // The local queries of the scaling benchmark.
  for (const big_scenes::Query& q :
       {big_scenes::kLocalChain, big_scenes::kLocalParabola}) {
    CompareEndpoint(scenes[2], q.start, 0.0, &counts);
    CompareEndpoint(scenes[2], q.goal, 0.5, &counts);
  }
  std::printf("big scenes: %d curves (%d colliding), %d endpoints (%d rejected)\n",
              counts.curves, counts.collisions, counts.endpoints, counts.rejected);
}

}  // namespace
}  // namespace parapath::reference
