// Tests of core/robot_offset.h against a long-double reference distance that
// shares no code with core/geometry:
//  - conservative: a segment from a point farther than 1.01 r from every edge
//    (on a side a start can reach) to a point closer than r to an edge always
//    meets a grown edge, on random soups, rings, chains and staircases;
//  - excess: every grown edge lies within r (1 + kMaxOffsetExcess) of an
//    original edge (sampled densely), and the arcs' vertices reach that far;
//  - sides: a simple ring grows on its free side only, a wall on both;
//  - the chain layout of the output, and Scene::GrownEdges's cache.

#include "core/robot_offset.h"

#include <algorithm>
#include <cmath>
#include <memory>
#include <numbers>
#include <random>
#include <vector>

#include "core/geometry.h"
#include "core/scene.h"
#include "gtest/gtest.h"
#include "tests/big_scenes.h"

namespace parapath {
namespace {

using ld = long double;

// Long-double point-segment distance, independent of core/geometry.
ld RefDistance(Point2 p, const Segment2& s) {
  const ld dx = static_cast<ld>(s.b.x) - s.a.x, dy = static_cast<ld>(s.b.y) - s.a.y;
  const ld px = static_cast<ld>(p.x) - s.a.x, py = static_cast<ld>(p.y) - s.a.y;
  ld t = (px * dx + py * dy) / (dx * dx + dy * dy);
  t = std::clamp<ld>(t, 0, 1);
  return std::hypot(px - t * dx, py - t * dy);
}

ld RefDistance(Point2 p, const EdgeArrays& e) {
  ld best = 1e300L;
  for (size_t i = 0; i < e.num_edges(); ++i)
    best = std::min(best, RefDistance(p, e.edge(i)));
  return best;
}

// Exact-sign segment intersection in long double (touching counts).
int Orient(Point2 a, Point2 b, Point2 c) {
  const ld v = (static_cast<ld>(b.x) - a.x) * (static_cast<ld>(c.y) - a.y) -
               (static_cast<ld>(b.y) - a.y) * (static_cast<ld>(c.x) - a.x);
  return (v > 0) - (v < 0);
}
bool RefIntersect(const Segment2& s, const Segment2& t) {
  const int o1 = Orient(s.a, s.b, t.a), o2 = Orient(s.a, s.b, t.b);
  const int o3 = Orient(t.a, t.b, s.a), o4 = Orient(t.a, t.b, s.b);
  if (o1 != o2 && o3 != o4) return true;
  auto on = [](Point2 a, Point2 b, Point2 p) {
    return std::min(a.x, b.x) <= p.x && p.x <= std::max(a.x, b.x) &&
           std::min(a.y, b.y) <= p.y && p.y <= std::max(a.y, b.y);
  };
  return (o1 == 0 && on(s.a, s.b, t.a)) || (o2 == 0 && on(s.a, s.b, t.b)) ||
         (o3 == 0 && on(t.a, t.b, s.a)) || (o4 == 0 && on(t.a, t.b, s.b));
}

bool MeetsGrown(const EdgeArrays& grown, Point2 a, Point2 b) {
  for (size_t i = 0; i < grown.num_edges(); ++i) {
    if (RefIntersect(grown.edge(i), {a, b})) return true;
  }
  return false;
}

// True when p may be a start point of `scene`: inside the workspace and
// outside every obstacle (even-odd, reference crossing count).
bool Reachable(const Scene& scene, Point2 p) {
  auto inside = [&](const std::vector<Point2>& ring) {
    bool in = false;
    for (size_t i = 0, j = ring.size() - 1; i < ring.size(); j = i++) {
      const Point2 a = ring[j], b = ring[i];
      if ((a.y > p.y) != (b.y > p.y) &&
          p.x < a.x + (p.y - a.y) * (b.x - a.x) / (b.y - a.y)) {
        in = !in;
      }
    }
    return in;
  };
  if (!inside(scene.workspace().points)) return false;
  for (const Polygon2& o : scene.obstacles()) {
    if (inside(o.points)) return false;
  }
  return true;
}

struct Counts {
  int probes = 0;
};

// Random segments from free points (beyond 1.01 r) to points within r of an
// edge (found by walking from the free point towards a random edge point):
// each must meet a grown edge.
void ExpectConservative(const Scene& scene, double r, uint32_t seed, int probes,
                        Counts* counts) {
  const EdgeArrays grown = GrowEdges(scene.edges(), r);
  std::mt19937 rng(seed);
  Box2 box;
  for (const Point2& p : scene.workspace().points) box.Extend(p);
  std::uniform_real_distribution<double> ux(box.x0, box.x1), uy(box.y0, box.y1),
      u01(0.0, 1.0);
  const EdgeArrays& e = scene.edges();
  int done = 0;
  for (int attempt = 0; done < probes && attempt < 200 * probes; ++attempt) {
    const Point2 a{ux(rng), uy(rng)};
    if (!Reachable(scene, a) || RefDistance(a, e) <= 1.01L * r * (1 + 1e-9L)) continue;
    // A target near a random point of a random edge, within r of it.
    const Segment2 s = e.edge(static_cast<size_t>(rng() % e.num_edges()));
    const Point2 q = s.a + u01(rng) * (s.b - s.a);
    const double ang = 2.0 * std::numbers::pi * u01(rng);
    const Point2 b = q + (r * u01(rng) * 0.999) * Point2{std::cos(ang), std::sin(ang)};
    ASSERT_LT(RefDistance(b, e), r);
    ++done;
    ++counts->probes;
    ASSERT_TRUE(MeetsGrown(grown, a, b))
        << "from " << a.x << "," << a.y << " to " << b.x << "," << b.y << " (r " << r
        << ") no grown edge is met";
  }
  EXPECT_EQ(done, probes);
}

void ExpectExcessAtMostOnePercent(const EdgeArrays& edges, double r) {
  const EdgeArrays grown = GrowEdges(edges, r);
  ld worst = 0;
  for (size_t i = 0; i < grown.num_edges(); ++i) {
    const Segment2 g = grown.edge(i);
    for (int k = 0; k <= 16; ++k) {
      const Point2 p = g.a + (k / 16.0) * (g.b - g.a);
      worst = std::max(worst, RefDistance(p, edges) / r);
    }
  }
  EXPECT_LE(worst, 1.0L + kMaxOffsetExcess);
  EXPECT_GE(worst, 1.0L) << "some arc vertex should lie beyond r";
}

Scene Soup(uint32_t seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-20, 20), v(-2, 2);
  std::vector<Polyline2> walls;
  for (int i = 0; i < 30; ++i) {
    const Point2 a{u(rng), u(rng)};
    Polyline2 w{{a, a + Point2{v(rng), v(rng)}}};
    if (i % 3 == 0) w.points.push_back(w.points.back() + Point2{v(rng), v(rng)});
    walls.push_back(w);
  }
  std::vector<Polygon2> obstacles{
      big_scenes::Rect(-3, -3, 3, 1),                      // Simple, CCW.
      Polygon2{{{10, 10}, {10, 14}, {14, 14}, {14, 10}}},  // Simple, CW.
      Polygon2{{{-15, 5}, {-10, 9}, {-10, 5}, {-15, 9}}},  // A bow tie (crosses itself).
      big_scenes::DigitizedDisc({-10, -10}, 6, 0.5)};      // A staircase.
  return Scene::Build(big_scenes::Rect(-25, -25, 25, 25), obstacles, walls);
}

TEST(GrowEdges, EveryPathIntoTheRadiusMeetsAGrownEdge) {
  Counts counts;
  for (uint32_t seed = 1; seed <= 6; ++seed) {
    SCOPED_TRACE(seed);
    const Scene scene = Soup(seed);
    for (double r : {0.05, 0.4, 1.5}) {
      SCOPED_TRACE(r);
      ExpectConservative(scene, r, seed * 31 + static_cast<uint32_t>(r * 100), 300,
                         &counts);
      if (HasFatalFailure()) return;
    }
  }
  // Staircase blobs (cells of 0.05) with radii of 1 to 4 cells.
  const Scene blobs = big_scenes::Blobs(4, 9);
  for (double r : {0.05, 0.1, 0.2}) {
    SCOPED_TRACE(r);
    ExpectConservative(blobs, r, 77, 400, &counts);
    if (HasFatalFailure()) return;
  }
  std::printf("%d segments into the radius, each met a grown edge\n", counts.probes);
}

TEST(GrowEdges, StaysWithinOnePercentOfTheRadius) {
  for (uint32_t seed = 1; seed <= 3; ++seed) {
    const Scene scene = Soup(seed);
    for (double r : {0.05, 0.4, 1.5}) ExpectExcessAtMostOnePercent(scene.edges(), r);
  }
  const Scene blobs = big_scenes::Blobs(3, 2);
  for (double r : {0.05, 0.2}) ExpectExcessAtMostOnePercent(blobs.edges(), r);
  EXPECT_EQ(GrowEdges(EdgeArrays{}, 1.0).num_edges(), 0u);
}

TEST(GrowEdges, ASimpleRingGrowsOnItsFreeSideOnly) {
  const Scene scene =
      Scene::Build(big_scenes::Rect(0, 0, 10, 10), {big_scenes::Rect(4, 4, 6, 6)}, {});
  const EdgeArrays& e = scene.edges();
  ASSERT_EQ(e.free_sides.size(), 8u);
  for (size_t i = 0; i < 4; ++i) EXPECT_EQ(e.free_sides[i], kLeftSide);  // Inside (CCW).
  for (size_t i = 4; i < 8; ++i)
    EXPECT_EQ(e.free_sides[i], kRightSide);  // Outside (CCW).
  const double r = 0.5;
  const EdgeArrays grown = GrowEdges(e, r);
  // The workspace's inner offset (4 sides, corners concave) and the box's
  // outer offset: 4 sides and 4 quarter arcs of ceil((pi / 2) / 0.281) = 6
  // sides, 5 of them chords between the offsets.
  EXPECT_EQ(grown.num_edges(), 4u + 4u + 4u * 5u);
  for (size_t i = 0; i < grown.num_edges(); ++i) {
    const Segment2 g = grown.edge(i);
    const Point2 m = 0.5 * (g.a + g.b);
    // Nothing inside the box or outside the workspace.
    EXPECT_FALSE(m.x > 4 && m.x < 6 && m.y > 4 && m.y < 6);
    EXPECT_TRUE(m.x > 0 && m.x < 10 && m.y > 0 && m.y < 10);
  }
}

TEST(GrowEdges, AWallGrowsOnBothSidesAndRoundItsEnds) {
  EdgeArrays e;
  e.AppendSegment({0, 0}, {4, 0});
  const double r = 1.0;
  const EdgeArrays grown = GrowEdges(e, r);
  // Two offsets and two half circles of ceil(pi / 0.281) = 12 sides, whose
  // first and last sides extend the offsets: 2 + 2 * 11 edges.
  EXPECT_EQ(grown.num_edges(), 24u);
  ld near = 1e300L, far = 0;
  for (size_t i = 0; i < grown.num_edges(); ++i) {
    const Point2 p = grown.edge(i).a;
    near = std::min(near, RefDistance(p, e.edge(0)));
    far = std::max(far, RefDistance(p, e.edge(0)));
  }
  EXPECT_GE(near, 1.0L - 1e-12L);
  EXPECT_LE(far, 1.0L + kMaxOffsetExcess);
}

TEST(GrowEdges, ChainsListEveryEdgeOnceWithSharedVertices) {
  const Scene scene = Soup(4);
  const EdgeArrays grown = GrowEdges(scene.edges(), 0.4);
  const EdgeChains& c = grown.chains;
  ASSERT_EQ(c.vertex.size(), c.link.size());
  size_t linked = 0;
  for (size_t j = 0; j + 1 < c.size(); ++j) {
    if (c.link[j] == 0) continue;
    // Stream pair j is an edge of the arrays, in its own direction.
    const Segment2 s{{grown.x[c.vertex[j]], grown.y[c.vertex[j]]},
                     {grown.x[c.vertex[j + 1]], grown.y[c.vertex[j + 1]]}};
    const Segment2 e = grown.edge(linked);
    EXPECT_EQ(s.a, e.a);
    EXPECT_EQ(s.b, e.b);
    ++linked;
  }
  EXPECT_EQ(linked, grown.num_edges());
  EXPECT_EQ(c.link.back(), 0);
}

TEST(GrowEdges, StaircasesLoseTheirCoveredPieces) {
  // Digitized discs, radius 2 cells: most offsets and arcs lie inside the
  // neighbouring steps' capsules.
  const Scene blobs = big_scenes::Blobs(6, 3);
  const size_t grown = GrowEdges(blobs.edges(), 0.1).num_edges();
  std::printf("staircases: %zu edges grow into %zu (%.2f per edge; octagons: 8)\n",
              blobs.num_edges(), grown,
              static_cast<double>(grown) / static_cast<double>(blobs.num_edges()));
  EXPECT_LT(grown, 3 * blobs.num_edges());
}

// Scene::GrownEdges keeps the last radius's edges (with their index and
// chains) and gives the same edges, bit for bit, as GrowEdges of the scene's;
// another radius replaces them, and ByteSize counts what is kept.
TEST(GrowEdges, TheScenesCacheGivesGrowEdgesOfItsEdges) {
  const Scene blobs = big_scenes::Blobs(4, 3);
  const size_t bare = blobs.ByteSize();
  for (const double r : {0.1, 0.1, 0.25, 0.1}) {
    const std::shared_ptr<const EdgeArrays> cached = blobs.GrownEdges(r);
    const EdgeArrays direct = GrowEdges(blobs.edges(), r);
    ASSERT_EQ(cached->num_edges(), direct.num_edges());
    EXPECT_EQ(cached->x, direct.x);
    EXPECT_EQ(cached->y, direct.y);
    EXPECT_EQ(cached->from, direct.from);
    EXPECT_EQ(cached->to, direct.to);
    EXPECT_EQ(cached->chains.vertex, direct.chains.vertex);
    EXPECT_EQ(cached->chains.link, direct.chains.link);
    EXPECT_TRUE(cached->has_index());
    EXPECT_EQ(blobs.GrownEdges(r), cached);  // Kept: the same object.
    EXPECT_GE(blobs.ByteSize(), bare + cached->ByteSize());
  }
  const Scene copy = blobs;  // Copies share the cache.
  EXPECT_EQ(copy.GrownEdges(0.1), blobs.GrownEdges(0.1));
}

}  // namespace
}  // namespace parapath
