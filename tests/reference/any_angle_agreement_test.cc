// The any-angle search on the navigation mesh (core/any_angle_search.h)
// against the visibility graph's bound (core/visibility_graph.h, bound mode,
// the exact shortest path over every convex corner, O(corners^2)): on many
// seeded scenes and queries both say whether S and T are connected, and the
// lengths agree to 1e-9 relative. The path itself is checked independently:
// it starts at S and ends at T, its length is the sum of its segments, every
// segment touches no scene edge except at its own ends (exact orientation
// tests), and it bends only at mesh vertices.

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <optional>
#include <vector>

#include "core/any_angle_search.h"
#include "core/nav_mesh.h"
#include "core/scene.h"
#include "core/visibility_graph.h"
#include "gtest/gtest.h"
#include "tests/big_scenes.h"
#include "tests/ompl_world.h"
#include "tests/reference/brute_force_mapper.h"
#include "tests/reference/random_scene.h"

namespace parapath::reference {
namespace {

double MinDistanceToEdges(const Scene& scene, Point2 q) {
  double best = 1e300;
  for (const Segment2& e : SceneSegments(scene)) {
    best = std::min(best, DistanceToSegment(q, e.a, e.b));
  }
  return best;
}

struct Counts {
  int queries = 0;
  int connected = 0;
  int bent = 0;  // Paths with at least one bend.
};

// The side of p relative to the line a -> b, 0 within rounding (a relative
// 1e-12 of the lengths involved).
int Side(Point2 a, Point2 b, Point2 p) {
  const double v = Cross(b - a, p - a);
  const double tol = 1e-12 * Norm(b - a) * (Norm(p - a) + Norm(p - b));
  return (v > tol) - (v < -tol);
}

// The segment a-b crosses edge e from one side to the other, beyond rounding
// (a taut path may touch edges: bend at a corner, graze one, run along a
// wall; grazing a staircase's corners along a diagonal is within rounding).
bool ProperlyCrosses(const Segment2& e, Point2 a, Point2 b) {
  return Side(a, b, e.a) * Side(a, b, e.b) < 0 &&
         Side(e.a, e.b, a) * Side(e.a, e.b, b) < 0;
}

void Compare(const Scene& scene, const NavMesh& mesh, Point2 s, Point2 t,
             Counts* counts) {
  const VisibilityGraph bound = VisibilityGraph::Build(scene.edges(), 0.0, 0.0);
  const std::optional<Route> want = bound.ShortestRoute(s, t);
  absl::StatusOr<std::optional<AnyAnglePath>> got =
      ShortestMeshPath(mesh, scene.edges(), s, t);
  ASSERT_TRUE(got.ok()) << got.status();
  ++counts->queries;
  ASSERT_EQ(got->has_value(), want.has_value())
      << "s " << s.x << "," << s.y << " t " << t.x << "," << t.y;
  if (!want.has_value()) return;
  ++counts->connected;
  const AnyAnglePath& p = **got;
  const double scale = 1.0 + want->length;
  ASSERT_NEAR(p.length, want->length, 1e-9 * scale)
      << "s " << s.x << "," << s.y << " t " << t.x << "," << t.y;
  ASSERT_GE(p.points.size(), 2u);
  EXPECT_EQ(p.points.front(), s);
  EXPECT_EQ(p.points.back(), t);
  counts->bent += p.points.size() > 2;
  double sum = 0.0;
  for (size_t i = 0; i + 1 < p.points.size(); ++i) {
    sum += Norm(p.points[i + 1] - p.points[i]);
    if (i > 0) {
      EXPECT_GE(p.vertex[i], 0) << "bend " << i << " is not a mesh vertex";
    }
    for (size_t e = 0; e < scene.num_edges(); ++e) {
      ASSERT_FALSE(ProperlyCrosses(scene.edges().edge(e), p.points[i], p.points[i + 1]))
          << "segment " << i << " crosses edge " << e;
    }
    // Sampled inside the segment: in the workspace, outside every obstacle.
    for (int k = 1; k < 8; ++k) {
      const Point2 q = p.points[i] + (k / 8.0) * (p.points[i + 1] - p.points[i]);
      if (q == p.points[i] || q == p.points[i + 1]) continue;
      EXPECT_TRUE(PointInRing(scene.workspace().points, q) ||
                  MinDistanceToEdges(scene, q) < 1e-9 * scale)
          << "segment " << i << " leaves the workspace";
      for (const Polygon2& o : scene.obstacles()) {
        EXPECT_TRUE(!PointInRing(o.points, q) ||
                    MinDistanceToEdges(scene, q) < 1e-9 * scale)
            << "segment " << i << " enters an obstacle";
      }
    }
  }
  EXPECT_NEAR(sum, p.length, 1e-12 * scale);
}

TEST(AnyAngleAgreement, RandomQueries) {
  Counts counts;
  for (uint32_t seed = 1; seed <= 1000; ++seed) {
    const RandomQuery q = MakeRandomQuery(seed);
    const NavMesh mesh = NavMesh::Build(q.scene.edges());
    Compare(q.scene, mesh, q.start, q.goal, &counts);
    // More endpoints in the same scene.
    for (const big_scenes::Query& e : big_scenes::RandomQueries(q.scene, 2, seed, 0.0)) {
      Compare(q.scene, mesh, e.start, e.goal, &counts);
    }
    if (HasFatalFailure()) return;
  }
  std::printf("random queries: %d compared, %d connected, %d with bends\n",
              counts.queries, counts.connected, counts.bent);
  EXPECT_GT(counts.bent, 100);
}

// Overlapping random stars and walls (many crossing edges: the mesh splits
// them where they cross).
TEST(AnyAngleAgreement, RandomSoups) {
  Counts counts;
  for (uint32_t seed = 1; seed <= 40; ++seed) {
    Rng rng(seed);
    std::vector<Polygon2> obstacles;
    std::vector<Polyline2> walls;
    for (int i = 0; i < 25; ++i) {
      const Point2 c{rng.Uniform(-18, 18), rng.Uniform(-18, 18)};
      obstacles.push_back(Polygon2{
          RandomStar(rng, c, rng.Uniform(0.5, 4.0), rng.UniformInt(3, 10), 0.3)});
    }
    for (int i = 0; i < 15; ++i) {
      const Point2 a{rng.Uniform(-19, 19), rng.Uniform(-19, 19)};
      walls.push_back(Polyline2{{a, a + Point2{rng.Uniform(-6, 6), rng.Uniform(-6, 6)}}});
    }
    const Scene scene =
        Scene::Build(Polygon2{{{-20, -20}, {20, -20}, {20, 20}, {-20, 20}}},
                     std::move(obstacles), std::move(walls));
    const NavMesh mesh = NavMesh::Build(scene.edges());
    for (const big_scenes::Query& e : big_scenes::RandomQueries(scene, 15, seed, 0.0)) {
      Compare(scene, mesh, e.start, e.goal, &counts);
      if (HasFatalFailure()) return;
    }
  }
  std::printf("random soups: %d compared, %d connected, %d with bends\n", counts.queries,
              counts.connected, counts.bent);
}

TEST(AnyAngleAgreement, OmplWorlds) {
  if (!std::filesystem::exists(worlds::OmplDir())) {
    GTEST_SKIP() << worlds::OmplDir() << " is absent; the OMPL worlds are not bundled";
  }
  Counts counts;
  for (const char* name : worlds::kOmplWorlds) {
    absl::StatusOr<worlds::OmplWorld> w = worlds::LoadOmplWorld(name);
    ASSERT_TRUE(w.ok()) << w.status();
    const NavMesh mesh = NavMesh::Build(w->scene.edges());
    Compare(w->scene, mesh, w->own.start, w->own.goal, &counts);
    for (const Endpoints& e : w->queries) {
      Compare(w->scene, mesh, e.start, e.goal, &counts);
      if (HasFatalFailure()) return;
    }
  }
  std::printf("OMPL worlds: %d compared, %d connected, %d with bends\n", counts.queries,
              counts.connected, counts.bent);
}

TEST(AnyAngleAgreement, SyntheticGridScenes) {
  Counts counts;
  const Scene scenes[] = {big_scenes::Warehouse(8, 8, 1), big_scenes::Blobs(5, 2),
                          big_scenes::LocalAndFar(400)};
  uint32_t seed = 10;
  for (const Scene& scene : scenes) {
    const NavMesh mesh = NavMesh::Build(scene.edges());
    for (const big_scenes::Query& q : big_scenes::RandomQueries(scene, 40, ++seed, 0.0)) {
      Compare(scene, mesh, q.start, q.goal, &counts);
      if (HasFatalFailure()) return;
    }
  }
  Compare(scenes[2], NavMesh::Build(scenes[2].edges()), big_scenes::kLocalChain.start,
          big_scenes::kLocalChain.goal, &counts);
  std::printf("synthetic grids: %d compared, %d connected, %d with bends\n",
              counts.queries, counts.connected, counts.bent);
}

// ShortestOrBoundedPath: within its node budget, the exact search's answer
// bit for bit; past it, a weighted path no shorter than the shortest one,
// with a lower bound no longer than it, both against the visibility graph's
// exact length. Budgets of 1 to 400 nodes force the weighted search on most
// of these queries.
TEST(AnyAngleAgreement, BoundedSearchBracketsTheShortestLength) {
  const Scene scenes[] = {big_scenes::Warehouse(10, 10, 3), big_scenes::Blobs(5, 4)};
  int exact = 0;
  int weighted = 0;
  uint32_t seed = 40;
  for (const Scene& scene : scenes) {
    const NavMesh mesh = NavMesh::Build(scene.edges());
    const VisibilityGraph graph = VisibilityGraph::Build(scene.edges(), 0.0, 0.0);
    for (const big_scenes::Query& q : big_scenes::RandomQueries(scene, 30, ++seed, 0.0)) {
      const std::optional<Route> want = graph.ShortestRoute(q.start, q.goal);
      absl::StatusOr<std::optional<AnyAnglePath>> full =
          ShortestMeshPath(mesh, scene.edges(), q.start, q.goal);
      ASSERT_TRUE(full.ok());
      for (const uint64_t budget : {1u, 20u, 400u, 1000000u}) {
        absl::StatusOr<std::optional<AnyAnglePath>> got = ShortestOrBoundedPath(
            mesh, scene.edges(), q.start, q.goal, AnyAngleOptions(), budget, 1.25);
        ASSERT_TRUE(got.ok()) << got.status();
        ASSERT_EQ(got->has_value(), want.has_value());
        if (!want.has_value()) continue;
        const AnyAnglePath& p = **got;
        const double tol = 1e-9 * (1.0 + want->length);
        EXPECT_LE(p.lower_bound, want->length + tol);
        EXPECT_GE(p.length, want->length - tol);
        EXPECT_GT(p.lower_bound, 0.0);
        if (p.exact) {
          ++exact;
          EXPECT_EQ(p.length, (*full)->length);
          EXPECT_EQ(p.points, (*full)->points);
          EXPECT_EQ(p.lower_bound, p.length);
        } else {
          ++weighted;
          ASSERT_GE(p.points.size(), 2u);
          EXPECT_EQ(p.points.front(), q.start);
          EXPECT_EQ(p.points.back(), q.goal);
          // A path through the mesh: no segment crosses an edge.
          for (size_t i = 0; i + 1 < p.points.size(); ++i) {
            for (size_t e = 0; e < scene.num_edges(); ++e) {
              ASSERT_FALSE(
                  ProperlyCrosses(scene.edges().edge(e), p.points[i], p.points[i + 1]));
            }
          }
        }
      }
    }
  }
  std::printf("bounded search: %d exact, %d weighted\n", exact, weighted);
  EXPECT_GT(exact, 20);
  EXPECT_GT(weighted, 20);
}

}  // namespace
}  // namespace parapath::reference
