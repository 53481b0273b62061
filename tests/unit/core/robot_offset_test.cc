// Tests of core/robot_offset.h: each edge grows into an octagon that contains
// its capsule of radius r and stays within r / cos(pi / 8) of it.

#include "core/robot_offset.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <random>

#include "absl/strings/str_cat.h"
#include "core/geometry.h"
#include "core/scene.h"
#include "gtest/gtest.h"

namespace parapath {
namespace {

using ld = long double;

const double kVertexRadius = 1.0 / std::cos(std::numbers::pi / 8);

// Long-double point-segment distance, independent of core/geometry.
ld RefDistance(Point2 p, const Segment2& s) {
  const ld dx = static_cast<ld>(s.b.x) - s.a.x, dy = static_cast<ld>(s.b.y) - s.a.y;
  const ld px = static_cast<ld>(p.x) - s.a.x, py = static_cast<ld>(p.y) - s.a.y;
  ld t = (px * dx + py * dy) / (dx * dx + dy * dy);
  t = std::clamp<ld>(t, 0, 1);
  return std::hypot(px - t * dx, py - t * dy);
}

Polygon2 Octagon(const EdgeArrays& grown, size_t edge) {
  Polygon2 ring;
  for (size_t k = 0; k < 8; ++k) {
    const Segment2 e = grown.edge(8 * edge + k);
    ring.points.push_back(e.a);
  }
  return ring;
}

EdgeArrays RandomEdges(uint64_t seed, int count) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(-20, 20);
  EdgeArrays e;
  for (int i = 0; i < count; ++i) {
    Point2 a{u(rng), u(rng)}, b{u(rng), u(rng)};
    if (i % 4 == 0) b = a + Point2{1e-3, 2e-3};  // Very short edges too.
    e.AppendSegment(a, b);
  }
  // Rings and chains share vertices between edges.
  e.AppendRing({{0, 0}, {3, 0}, {3, 2}, {0, 2}});
  e.AppendChain({{5, 5}, {6, 7}, {8, 7}});
  return e;
}

TEST(GrowEdges, EightEdgesPerInputEdgeFormingClosedRings) {
  const EdgeArrays edges = RandomEdges(1, 20);
  const EdgeArrays grown = GrowEdges(edges, 0.5);
  ASSERT_EQ(grown.num_edges(), 8 * edges.num_edges());
  for (size_t i = 0; i < edges.num_edges(); ++i) {
    // Consecutive octagon edges join, and the last closes the ring.
    for (size_t k = 0; k < 8; ++k) {
      const Segment2 e = grown.edge(8 * i + k);
      const Segment2 next = grown.edge(8 * i + (k + 1) % 8);
      EXPECT_EQ(e.b, next.a) << "edge " << i << " side " << k;
    }
  }
  EXPECT_EQ(GrowEdges(EdgeArrays{}, 1.0).num_edges(), 0u);
}

TEST(GrowEdges, OctagonIsSimpleAndConvexWithSidesAtDistanceR) {
  for (double r : {1e-3, 0.5, 2.0}) {
    SCOPED_TRACE(r);
    const EdgeArrays edges = RandomEdges(2, 20);
    const EdgeArrays grown = GrowEdges(edges, r);
    for (size_t i = 0; i < edges.num_edges(); ++i) {
      const Polygon2 oct = Octagon(grown, i);
      size_t e1 = 0, e2 = 0;
      EXPECT_FALSE(FindSelfIntersection(oct, &e1, &e2)) << i;
      // Convex: every turn has the same sign.
      int positive = 0, negative = 0;
      for (size_t k = 0; k < 8; ++k) {
        const Point2 a = oct.points[k], b = oct.points[(k + 1) % 8],
                     c = oct.points[(k + 2) % 8];
        const double cr = Cross(b - a, c - b);
        (cr > 0 ? positive : negative)++;
      }
      EXPECT_TRUE(positive == 8 || negative == 8) << i;
    }
  }
}

TEST(GrowEdges, VerticesLieAtVertexRadiusFromTheirEnd) {
  for (double r : {1e-3, 0.5, 2.0}) {
    SCOPED_TRACE(r);
    const EdgeArrays edges = RandomEdges(3, 20);
    const EdgeArrays grown = GrowEdges(edges, r);
    for (size_t i = 0; i < edges.num_edges(); ++i) {
      const Segment2 e = edges.edge(i);
      for (size_t k = 0; k < 8; ++k) {
        const Point2 v = grown.edge(8 * i + k).a;
        // Each vertex sits at r / cos(pi/8) from one of the edge's ends.
        const double da = Norm(v - e.a), db = Norm(v - e.b);
        const double d =
            std::min(std::abs(da - r * kVertexRadius), std::abs(db - r * kVertexRadius));
        ASSERT_LE(d, 1e-12 * (1 + r)) << "edge " << i << " vertex " << k;
        // And at least r from the edge itself.
        ASSERT_GE(static_cast<double>(RefDistance(v, e)), r - 1e-12) << i << " " << k;
      }
      // Four vertices around each end.
      int near_a = 0, near_b = 0;
      for (size_t k = 0; k < 8; ++k) {
        const Point2 v = grown.edge(8 * i + k).a;
        if (std::abs(Norm(v - e.a) - r * kVertexRadius) <= 1e-12 * (1 + r)) ++near_a;
        if (std::abs(Norm(v - e.b) - r * kVertexRadius) <= 1e-12 * (1 + r)) ++near_b;
      }
      EXPECT_GE(near_a, 4) << i;
      EXPECT_GE(near_b, 4) << i;
    }
  }
}

TEST(GrowEdges, EveryPointCloserThanRIsInsideTheEdgesOctagon) {
  std::mt19937_64 rng(4);
  std::uniform_real_distribution<double> unit(0, 1), ang(0, 2 * std::numbers::pi);
  for (double r : {1e-3, 0.5, 2.0}) {
    SCOPED_TRACE(r);
    const EdgeArrays edges = RandomEdges(5, 30);
    const EdgeArrays grown = GrowEdges(edges, r);
    for (size_t i = 0; i < edges.num_edges(); ++i) {
      const Segment2 e = edges.edge(i);
      const Polygon2 oct = Octagon(grown, i);
      for (int k = 0; k < 300; ++k) {
        // A point on the edge plus an offset of length < r in any direction;
        // a third of them very close to r.
        const Point2 base = e.a + unit(rng) * (e.b - e.a);
        const double len = r * (k % 3 == 0 ? 1 - 1e-9 * unit(rng) : unit(rng));
        const double a = ang(rng);
        const Point2 p = base + Point2{len * std::cos(a), len * std::sin(a)};
        if (RefDistance(p, e) >= r) continue;
        ASSERT_EQ(ClassifyPoint(oct, p), RingSide::kInside)
            << "edge " << i << " point (" << p.x << ", " << p.y << ")";
      }
      // The edge's own ends and middle.
      EXPECT_EQ(ClassifyPoint(oct, e.a), RingSide::kInside);
      EXPECT_EQ(ClassifyPoint(oct, e.b), RingSide::kInside);
      EXPECT_EQ(ClassifyPoint(oct, 0.5 * (e.a + e.b)), RingSide::kInside);
    }
  }
}

TEST(GrowEdges, EveryOctagonBoundaryPointIsAtLeastRFromTheEdge) {
  for (double r : {1e-3, 0.5, 2.0}) {
    SCOPED_TRACE(r);
    const EdgeArrays edges = RandomEdges(6, 30);
    const EdgeArrays grown = GrowEdges(edges, r);
    for (size_t i = 0; i < edges.num_edges(); ++i) {
      const Segment2 e = edges.edge(i);
      double least = INFINITY;
      double most = 0;
      for (size_t k = 0; k < 8; ++k) {
        const Segment2 side = grown.edge(8 * i + k);
        for (int j = 0; j <= 200; ++j) {
          const double t = j / 200.0;
          const Point2 p = side.a + t * (side.b - side.a);
          const double d = static_cast<double>(RefDistance(p, e));
          least = std::min(least, d);
          most = std::max(most, d);
        }
      }
      ASSERT_GE(least, r - 1e-12) << "edge " << i;
      // Conservative but tight: no boundary point beyond r / cos(pi / 8).
      ASSERT_LE(most, r * kVertexRadius + 1e-12) << "edge " << i;
      // The parallel sides touch the capsule: the least distance is r.
      ASSERT_NEAR(least, r, 1e-9 * (1 + r)) << "edge " << i;
    }
  }
}

TEST(GrowEdges, AxisAlignedEdgeHasTheExpectedOctagon) {
  EdgeArrays e;
  e.AppendSegment({0, 0}, {4, 0});
  const EdgeArrays g = GrowEdges(e, 1.0);
  const Polygon2 oct = Octagon(g, 0);
  // Extent: x in [-1, 5] (apothem 1 beyond each end), y in [-1, 1].
  double x0 = INFINITY, x1 = -INFINITY, y0 = INFINITY, y1 = -INFINITY;
  for (const Point2& p : oct.points) {
    x0 = std::min(x0, p.x);
    x1 = std::max(x1, p.x);
    y0 = std::min(y0, p.y);
    y1 = std::max(y1, p.y);
  }
  EXPECT_NEAR(x0, -1.0, 1e-15);
  EXPECT_NEAR(x1, 5.0, 1e-15);
  EXPECT_NEAR(y0, -1.0, 1e-15);
  EXPECT_NEAR(y1, 1.0, 1e-15);
  // Area: rectangle 4 x 2 plus one regular octagon of apothem 1 (8 tan(pi/8)).
  EXPECT_NEAR(std::abs(SignedArea(oct)), 8.0 + 8 * std::tan(std::numbers::pi / 8), 1e-13);
  EXPECT_EQ(ClassifyPoint(oct, {-0.99, 0}), RingSide::kInside);
  EXPECT_EQ(ClassifyPoint(oct, {2, 0.999}), RingSide::kInside);
  EXPECT_EQ(ClassifyPoint(oct, {2, 1.001}), RingSide::kOutside);
  EXPECT_EQ(ClassifyPoint(oct, {5.001, 0}), RingSide::kOutside);
}

}  // namespace
}  // namespace parapath
