// Tests of core/geometry.h: point-segment distance, exact segment predicates,
// point-in-ring classification, signed area and self-intersection search.
//
// References are independent: distances from a closed-form projection written
// here, intersections from a long-double brute force over all edge pairs.

#include "core/geometry.h"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <numbers>
#include <random>
#include <string>
#include <vector>

#include "absl/strings/str_cat.h"
#include "gtest/gtest.h"

namespace parapath {
namespace {

std::string Str(Point2 p) { return absl::StrCat("(", p.x, ", ", p.y, ")"); }

Polygon2 Reversed(Polygon2 ring) {
  std::reverse(ring.points.begin(), ring.points.end());
  return ring;
}

Polygon2 Rotated(const Polygon2& ring, size_t k) {
  Polygon2 out = ring;
  std::rotate(out.points.begin(), out.points.begin() + static_cast<long>(k),
              out.points.end());
  return out;
}

// ---------------------------------------------------------------------------
// PointSegmentDistance

TEST(PointSegmentDistance, MatchesHandComputedCases) {
  const Segment2 s{{0, 0}, {4, 0}};
  struct Case {
    Point2 p;
    double expected;
  };
  const Case cases[] = {
      {{2, 3}, 3.0},      // Foot inside the segment.
      {{2, -3}, 3.0},     // Other side.
      {{-3, 4}, 5.0},     // Beyond a: distance to a.
      {{7, -4}, 5.0},     // Beyond b: distance to b.
      {{0, 0}, 0.0},      // On an end.
      {{1.5, 0}, 0.0},    // On the segment.
      {{6, 0}, 2.0},      // On the line, beyond b.
      {{4, 1e-9}, 1e-9},  // Just off the end.
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(Str(c.p));
    EXPECT_NEAR(PointSegmentDistance(c.p, s), c.expected, 1e-15);
  }
}

TEST(PointSegmentDistance, DegenerateSegmentIsDistanceToItsPoint) {
  EXPECT_DOUBLE_EQ(PointSegmentDistance({3, 4}, {{0, 0}, {0, 0}}), 5.0);
}

TEST(PointSegmentDistance, RandomPointsMatchProjectionReference) {
  std::mt19937_64 rng(20240611);
  std::uniform_real_distribution<double> u(-10, 10);
  for (int i = 0; i < 2000; ++i) {
    const Segment2 s{{u(rng), u(rng)}, {u(rng), u(rng)}};
    const Point2 p{u(rng), u(rng)};
    // Reference in long double: the least of the two end distances and the
    // perpendicular distance when the foot lies inside.
    const long double dx = static_cast<long double>(s.b.x) - s.a.x;
    const long double dy = static_cast<long double>(s.b.y) - s.a.y;
    const long double px = static_cast<long double>(p.x) - s.a.x;
    const long double py = static_cast<long double>(p.y) - s.a.y;
    const long double qx = static_cast<long double>(p.x) - s.b.x;
    const long double qy = static_cast<long double>(p.y) - s.b.y;
    long double ref =
        std::min(std::sqrt(px * px + py * py), std::sqrt(qx * qx + qy * qy));
    const long double t = (px * dx + py * dy) / (dx * dx + dy * dy);
    if (t > 0 && t < 1) {
      ref = std::min(ref, std::fabs(px * dy - py * dx) / std::sqrt(dx * dx + dy * dy));
    }
    ASSERT_NEAR(PointSegmentDistance(p, s), static_cast<double>(ref), 1e-13) << i;
  }
}

// ---------------------------------------------------------------------------
// PointOnSegment

TEST(PointOnSegment, ExactPredicateOnRepresentablePoints) {
  const Segment2 s{{0, 0}, {4, 2}};
  struct Case {
    Point2 p;
    bool on;
  };
  const Case cases[] = {
      {{0, 0}, true},          {{4, 2}, true},          {{2, 1}, true},
      {{1, 0.5}, true},        {{6, 3}, false},         {{-2, -1}, false},
      {{2, 1.0000001}, false}, {{2, 0.9999999}, false}, {{3, 0}, false},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(Str(c.p));
    EXPECT_EQ(PointOnSegment(c.p, s), c.on);
    EXPECT_EQ(PointOnSegment(c.p, {s.b, s.a}), c.on) << "reversed segment";
  }
}

TEST(PointOnSegment, AxisAlignedSegments) {
  EXPECT_TRUE(PointOnSegment({0, 5}, {{0, 0}, {0, 10}}));
  EXPECT_FALSE(PointOnSegment({0, 11}, {{0, 0}, {0, 10}}));
  EXPECT_TRUE(PointOnSegment({7, 3}, {{10, 3}, {-1, 3}}));
  EXPECT_FALSE(PointOnSegment({7, 3.0000000001}, {{10, 3}, {-1, 3}}));
}

// ---------------------------------------------------------------------------
// SegmentsIntersect

TEST(SegmentsIntersect, TableOfConfigurations) {
  struct Case {
    const char* name;
    Segment2 s;
    Segment2 t;
    bool expected;
  };
  const Case cases[] = {
      {"crossing", {{0, 0}, {2, 2}}, {{0, 2}, {2, 0}}, true},
      {"touching at an end (T)", {{0, 0}, {2, 0}}, {{1, 0}, {1, 5}}, true},
      {"sharing an end point", {{0, 0}, {2, 0}}, {{2, 0}, {3, 7}}, true},
      {"end touching interior from below", {{0, 0}, {4, 4}}, {{2, 2}, {3, -5}}, true},
      {"collinear overlapping", {{0, 0}, {3, 0}}, {{2, 0}, {5, 0}}, true},
      {"collinear containing", {{0, 0}, {10, 10}}, {{2, 2}, {3, 3}}, true},
      {"collinear touching at ends", {{0, 0}, {1, 1}}, {{1, 1}, {2, 2}}, true},
      {"collinear disjoint", {{0, 0}, {1, 0}}, {{2, 0}, {3, 0}}, false},
      {"collinear disjoint diagonal", {{0, 0}, {1, 1}}, {{1.5, 1.5}, {3, 3}}, false},
      {"parallel", {{0, 0}, {4, 0}}, {{0, 1}, {4, 1}}, false},
      {"parallel diagonal", {{0, 0}, {4, 4}}, {{1, 0}, {5, 4}}, false},
      {"disjoint, lines cross outside", {{0, 0}, {1, 1}}, {{3, 0}, {2, 1}}, false},
      {"near miss", {{0, 0}, {2, 0}}, {{1, 1e-12}, {1, 5}}, false},
      {"identical", {{1, 2}, {3, 4}}, {{1, 2}, {3, 4}}, true},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.name);
    // Symmetric in the order of the segments and of their ends.
    for (int flip = 0; flip < 8; ++flip) {
      Segment2 s = c.s;
      Segment2 t = c.t;
      if (flip & 1) std::swap(s.a, s.b);
      if (flip & 2) std::swap(t.a, t.b);
      if (flip & 4) std::swap(s, t);
      EXPECT_EQ(SegmentsIntersect(s, t), c.expected) << "flip " << flip;
    }
  }
}

// ---------------------------------------------------------------------------
// ClassifyPoint

TEST(ClassifyPoint, SquareInsideOutsideEdgeVertexBothOrientations) {
  const Polygon2 ccw{{{0, 0}, {4, 0}, {4, 4}, {0, 4}}};
  struct Case {
    Point2 p;
    RingSide side;
  };
  const Case cases[] = {
      {{2, 2}, RingSide::kInside},     {{0.001, 3.999}, RingSide::kInside},
      {{5, 2}, RingSide::kOutside},    {{-1, -1}, RingSide::kOutside},
      {{2, 4.5}, RingSide::kOutside},  {{2, 0}, RingSide::kOnBoundary},
      {{4, 3}, RingSide::kOnBoundary}, {{0, 1}, RingSide::kOnBoundary},
      {{0, 0}, RingSide::kOnBoundary}, {{4, 4}, RingSide::kOnBoundary},
      {{5, 0}, RingSide::kOutside},   // On the line of an edge, beyond it.
      {{-3, 4}, RingSide::kOutside},  // Ray level with a vertex.
      {{6, 4}, RingSide::kOutside},
  };
  for (const Polygon2& ring : {ccw, Reversed(ccw)}) {
    SCOPED_TRACE(SignedArea(ring) > 0 ? "ccw" : "cw");
    for (const Case& c : cases) {
      SCOPED_TRACE(Str(c.p));
      EXPECT_EQ(ClassifyPoint(ring, c.p), c.side);
    }
  }
}

TEST(ClassifyPoint, ConcaveRingAllRotationsAndOrientations) {
  // A "U": the notch (1..3 x 2..4) is outside.
  const Polygon2 u{{{0, 0}, {4, 0}, {4, 4}, {3, 4}, {3, 2}, {1, 2}, {1, 4}, {0, 4}}};
  struct Case {
    Point2 p;
    RingSide side;
  };
  const Case cases[] = {
      {{2, 1}, RingSide::kInside},     {{0.5, 3}, RingSide::kInside},
      {{3.5, 3.9}, RingSide::kInside}, {{2, 3}, RingSide::kOutside},  // In the notch.
      {{2, 2}, RingSide::kOnBoundary}, {{3, 3}, RingSide::kOnBoundary},
      {{1, 2}, RingSide::kOnBoundary}, {{3, 4}, RingSide::kOnBoundary},
      {{2, 4}, RingSide::kOutside},   // Level with the top, across the notch.
      {{-1, 2}, RingSide::kOutside},  // Level with the notch floor.
      {{0.5, 2}, RingSide::kInside},  // Level with the notch floor, inside.
      {{3.5, 2}, RingSide::kInside},   {{5, 4}, RingSide::kOutside},
  };
  for (int orientation = 0; orientation < 2; ++orientation) {
    const Polygon2 base = orientation == 0 ? u : Reversed(u);
    for (size_t k = 0; k < base.points.size(); ++k) {
      const Polygon2 ring = Rotated(base, k);
      SCOPED_TRACE(absl::StrCat("orientation ", orientation, " rotation ", k));
      for (const Case& c : cases) {
        SCOPED_TRACE(Str(c.p));
        EXPECT_EQ(ClassifyPoint(ring, c.p), c.side);
      }
    }
  }
}

TEST(ClassifyPoint, RandomPointsInConvexPolygonMatchHalfPlaneTest) {
  // A regular 7-gon: inside iff left of every (ccw) edge.
  Polygon2 ring;
  for (int i = 0; i < 7; ++i) {
    const double a = 2 * std::numbers::pi * i / 7 + 0.1;
    ring.points.push_back({3 * std::cos(a), 3 * std::sin(a)});
  }
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(-4, 4);
  for (int i = 0; i < 5000; ++i) {
    const Point2 p{u(rng), u(rng)};
    bool inside = true;
    for (size_t e = 0; e < ring.num_edges(); ++e) {
      const Segment2 s = ring.edge(e);
      const long double cr = (static_cast<long double>(s.b.x) - s.a.x) *
                                 (static_cast<long double>(p.y) - s.a.y) -
                             (static_cast<long double>(s.b.y) - s.a.y) *
                                 (static_cast<long double>(p.x) - s.a.x);
      if (cr <= 0) inside = false;
    }
    const RingSide expected = inside ? RingSide::kInside : RingSide::kOutside;
    ASSERT_EQ(ClassifyPoint(ring, p), expected) << Str(p);
    ASSERT_EQ(ClassifyPoint(Reversed(ring), p), expected) << Str(p);
  }
}

// ---------------------------------------------------------------------------
// SignedArea

TEST(SignedArea, PositiveForCounterClockwiseNegativeForClockwise) {
  struct Case {
    const char* name;
    Polygon2 ring;
    double area;  // Counter-clockwise area.
  };
  const Case cases[] = {
      {"unit square", {{{0, 0}, {1, 0}, {1, 1}, {0, 1}}}, 1.0},
      {"triangle", {{{0, 0}, {4, 0}, {0, 3}}}, 6.0},
      {"offset square", {{{10, 10}, {12, 10}, {12, 13}, {10, 13}}}, 6.0},
      {"concave U",
       {{{0, 0}, {4, 0}, {4, 4}, {3, 4}, {3, 2}, {1, 2}, {1, 4}, {0, 4}}},
       12.0},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.name);
    EXPECT_DOUBLE_EQ(SignedArea(c.ring), c.area);
    EXPECT_DOUBLE_EQ(SignedArea(Reversed(c.ring)), -c.area);
    for (size_t k = 1; k < c.ring.points.size(); ++k) {
      EXPECT_DOUBLE_EQ(SignedArea(Rotated(c.ring, k)), c.area) << "rotation " << k;
    }
  }
}

// Reference: the shoelace formula about the first vertex in long double. For
// the rings below the differences of coordinates are exact, so this is the
// area of the ring as given.
long double RefArea(const Polygon2& ring) {
  const Point2 o = ring.points[0];
  long double twice = 0;
  for (size_t i = 1; i + 1 < ring.points.size(); ++i) {
    const long double ax = static_cast<long double>(ring.points[i].x) - o.x;
    const long double ay = static_cast<long double>(ring.points[i].y) - o.y;
    const long double bx = static_cast<long double>(ring.points[i + 1].x) - o.x;
    const long double by = static_cast<long double>(ring.points[i + 1].y) - o.y;
    twice += ax * by - ay * bx;
  }
  return twice / 2;
}

TEST(SignedArea, TranslatedSquaresNearTheOrigin) {
  for (double offset : {0.0, -3.0, 100.0, 1e3}) {
    for (double h : {1.0 / 1024, 1.0, 16.0}) {
      SCOPED_TRACE(absl::StrCat("offset ", offset, " size ", h));
      if ((offset + h) - offset != h) continue;  // Not representable at this offset.
      const Polygon2 sq{{{offset, offset},
                         {offset + h, offset},
                         {offset + h, offset + h},
                         {offset, offset + h}}};
      const double ref = static_cast<double>(RefArea(sq));
      EXPECT_NEAR(SignedArea(sq), ref, 1e-12 * ref);
      EXPECT_NEAR(SignedArea(Reversed(sq)), -ref, 1e-12 * ref);
    }
  }
}

// Regression (once a bug in core/geometry.cc, SignedArea): the shoelace sum of Cross(p_j,
// p_i) uses absolute coordinates, so far from the origin it cancels catastrophically.
// Minimal repro: the unit square at (1e8, 1e8), i.e. {(1e8, 1e8),
// (1e8 + 1, 1e8), (1e8 + 1, 1e8 + 1), (1e8, 1e8 + 1)}, has SignedArea 0 (should
// be 1), and at (1e12, 1e12) it is -1.3e8 (wrong sign). ValidateScene then
// rejects such a workspace as "zero area" although every coordinate is far
// under max_abs_coordinate (1e15) (see scene_validation_test). Summing
// Cross(p_j - p_0, p_i - p_0) fixes it. Fixed in core; kept as a regression test.
TEST(SignedArea, AccurateFarFromTheOrigin) {
  for (double offset : {1e4, 1e6, 1e8, 1e10, 1e12, 1e14}) {
    for (double h : {1.0 / 1024, 1.0, 16.0}) {
      SCOPED_TRACE(absl::StrCat("offset ", offset, " size ", h));
      if ((offset + h) - offset != h) continue;  // Not representable at this offset.
      const Polygon2 sq{{{offset, offset},
                         {offset + h, offset},
                         {offset + h, offset + h},
                         {offset, offset + h}}};
      const double ref = static_cast<double>(RefArea(sq));
      ASSERT_GT(ref, 0.0);
      EXPECT_NEAR(SignedArea(sq), ref, 1e-9 * ref);
      EXPECT_NEAR(SignedArea(Reversed(sq)), -ref, 1e-9 * ref);
    }
  }
}

TEST(SignedArea, CollinearRingHasZeroArea) {
  EXPECT_EQ(SignedArea(Polygon2{{{0, 0}, {1, 1}, {3, 3}}}), 0.0);
}

// ---------------------------------------------------------------------------
// FindSelfIntersection

// Independent reference: every pair of edges, non-adjacent ones must not
// share a point, adjacent ones must not overlap beyond their shared vertex.
// Orientation in long double (exact for these small integer inputs and for
// well-separated random doubles).
int RefOrient(Point2 a, Point2 b, Point2 c) {
  const long double v =
      (static_cast<long double>(b.x) - a.x) * (static_cast<long double>(c.y) - a.y) -
      (static_cast<long double>(b.y) - a.y) * (static_cast<long double>(c.x) - a.x);
  return (v > 0) - (v < 0);
}
bool RefInBox(Point2 a, Point2 b, Point2 p) {
  return std::min(a.x, b.x) <= p.x && p.x <= std::max(a.x, b.x) &&
         std::min(a.y, b.y) <= p.y && p.y <= std::max(a.y, b.y);
}
bool RefMeet(Point2 a, Point2 b, Point2 c, Point2 d) {
  const int o1 = RefOrient(a, b, c), o2 = RefOrient(a, b, d);
  const int o3 = RefOrient(c, d, a), o4 = RefOrient(c, d, b);
  if (o1 * o2 < 0 && o3 * o4 < 0) return true;
  return (o1 == 0 && RefInBox(a, b, c)) || (o2 == 0 && RefInBox(a, b, d)) ||
         (o3 == 0 && RefInBox(c, d, a)) || (o4 == 0 && RefInBox(c, d, b));
}
bool RefSelfIntersecting(const Polygon2& ring) {
  const size_t n = ring.points.size();
  for (size_t i = 0; i < n; ++i) {
    for (size_t j = i + 1; j < n; ++j) {
      const Point2 a = ring.points[i], b = ring.points[(i + 1) % n];
      const Point2 c = ring.points[j], d = ring.points[(j + 1) % n];
      const bool adjacent = (i + 1) % n == j || (j + 1) % n == i;
      if (!adjacent) {
        if (RefMeet(a, b, c, d)) return true;
        continue;
      }
      // Adjacent: shared vertex v, far ends x (of one) and y (of the other).
      // They overlap beyond v when x, v, y are collinear and x, y lie on the
      // same side of v.
      const Point2 v = (i + 1) % n == j ? b : a;
      const Point2 x = (i + 1) % n == j ? a : b;
      const Point2 y = (i + 1) % n == j ? d : c;
      if (RefOrient(x, v, y) == 0) {
        const long double dot =
            (static_cast<long double>(x.x) - v.x) *
                (static_cast<long double>(y.x) - v.x) +
            (static_cast<long double>(x.y) - v.y) * (static_cast<long double>(y.y) - v.y);
        if (dot > 0) return true;
      }
    }
  }
  return false;
}

TEST(FindSelfIntersection, TableOfRingsAllRotationsAndOrientations) {
  struct Case {
    const char* name;
    Polygon2 ring;
    bool intersecting;
  };
  const Case cases[] = {
      {"square", {{{0, 0}, {1, 0}, {1, 1}, {0, 1}}}, false},
      {"triangle", {{{0, 0}, {5, 0}, {2, 3}}}, false},
      {"concave U",
       {{{0, 0}, {4, 0}, {4, 4}, {3, 4}, {3, 2}, {1, 2}, {1, 4}, {0, 4}}},
       false},
      {"straight-through vertex", {{{0, 0}, {1, 0}, {2, 0}, {2, 2}, {0, 2}}}, false},
      {"bow-tie", {{{0, 0}, {2, 2}, {2, 0}, {0, 2}}}, true},
      {"asymmetric bow-tie", {{{0, 0}, {3, 2}, {3, 0}, {0, 1}}}, true},
      // A spike from the top edge down to (3, 1) that folds back on itself to
      // (3, 3) instead of returning to where it started.
      {"spike folding back",
       {{{0, 0}, {4, 0}, {4, 4}, {3, 4}, {3, 1}, {3, 3}, {0, 4}}},
       true},
      // The spike folds all the way back past its root: overlaps an adjacent
      // edge beyond the shared vertex.
      {"fold back onto previous edge", {{{0, 0}, {4, 0}, {2, 0}, {2, 3}}}, true},
      {"collinear triangle", {{{0, 0}, {1, 0}, {2, 0}}}, true},
      {"vertex touching a far edge", {{{0, 0}, {4, 0}, {4, 4}, {2, 0.0}, {0, 4}}}, true},
      {"figure eight through a shared vertex",
       {{{0, 0}, {1, 1}, {2, 0}, {2, 2}, {1, 1}, {0, 2}}},
       true},
      {"two edges crossing far apart in x",
       {{{0, 0}, {10, 0}, {10, 1}, {5, -1}, {0, 1}}},
       true},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.name);
    ASSERT_EQ(RefSelfIntersecting(c.ring), c.intersecting) << "reference disagrees";
    for (int orientation = 0; orientation < 2; ++orientation) {
      const Polygon2 base = orientation == 0 ? c.ring : Reversed(c.ring);
      for (size_t k = 0; k < base.points.size(); ++k) {
        const Polygon2 ring = Rotated(base, k);
        SCOPED_TRACE(absl::StrCat("orientation ", orientation, " rotation ", k));
        size_t first = 99, second = 99;
        const bool found = FindSelfIntersection(ring, &first, &second);
        EXPECT_EQ(found, c.intersecting);
        if (found) {
          // The reported pair really is a bad pair.
          ASSERT_LT(first, ring.num_edges());
          ASSERT_LT(second, ring.num_edges());
          EXPECT_NE(first, second);
          const Segment2 e = ring.edge(first);
          const Segment2 f = ring.edge(second);
          EXPECT_TRUE(RefMeet(e.a, e.b, f.a, f.b));
        }
      }
    }
  }
}

TEST(FindSelfIntersection, RandomStarPolygonWith500VerticesIsSimple) {
  std::mt19937_64 rng(500);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  // Distinct sorted angles (jittered grid so no gap reaches pi), radii in
  // [0.5, 1.5]: a star-shaped ring around the origin, simple by construction.
  const int n = 500;
  Polygon2 ring;
  for (int i = 0; i < n; ++i) {
    const double a = 2 * std::numbers::pi * (i + 0.8 * unit(rng)) / n;
    const double r = 0.5 + unit(rng);
    ring.points.push_back({r * std::cos(a), r * std::sin(a)});
  }
  size_t first = 0, second = 0;
  EXPECT_FALSE(FindSelfIntersection(ring, &first, &second)) << first << " " << second;
  EXPECT_FALSE(FindSelfIntersection(Reversed(ring), &first, &second))
      << first << " " << second;
  EXPECT_FALSE(RefSelfIntersecting(ring));

  // Pushing one vertex through the far side of the ring makes it intersect.
  Polygon2 broken = ring;
  broken.points[100] = {-2.0 * ring.points[100].x, -2.0 * ring.points[100].y};
  EXPECT_TRUE(RefSelfIntersecting(broken));
  EXPECT_TRUE(FindSelfIntersection(broken, &first, &second));
}

TEST(FindSelfIntersection, RandomSmallRingsMatchBruteForce) {
  std::mt19937_64 rng(1234);
  std::uniform_int_distribution<int> coord(0, 6);  // Small integer grid: many touches.
  std::uniform_int_distribution<int> size(3, 8);
  int simple = 0;
  int intersecting = 0;
  for (int iter = 0; iter < 4000; ++iter) {
    Polygon2 ring;
    const int n = size(rng);
    for (int i = 0; i < n; ++i) {
      const Point2 p{static_cast<double>(coord(rng)), static_cast<double>(coord(rng))};
      if (!ring.points.empty() && p == ring.points.back()) continue;
      ring.points.push_back(p);
    }
    if (ring.points.size() < 3 || ring.points.front() == ring.points.back()) continue;
    const bool expected = RefSelfIntersecting(ring);
    (expected ? intersecting : simple)++;
    size_t first = 0, second = 0;
    ASSERT_EQ(FindSelfIntersection(ring, &first, &second), expected)
        << "iteration " << iter << " n=" << ring.points.size();
  }
  // The generator exercises both outcomes.
  EXPECT_GT(simple, 100);
  EXPECT_GT(intersecting, 100);
}

}  // namespace
}  // namespace parapath
