// Tests of core/path_verifier.h: CheckCurve against a dense-sampling brute
// force (long double, golden-section refinement) over random scenes of
// segments, and RequiredClearance.

#include "core/path_verifier.h"

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <random>

#include "absl/strings/str_cat.h"
#include "core/quadratic_bezier.h"
#include "core/scene.h"
#include "gtest/gtest.h"

namespace parapath {
namespace {

using ld = long double;

struct LP {
  ld x, y;
};

LP CurveAt(const QuadraticBezier& c, ld s) {
  const ld t = 1 - s;
  return {t * t * c.p0().x + 2 * s * t * c.p1().x + s * s * c.p2().x,
          t * t * c.p0().y + 2 * s * t * c.p1().y + s * s * c.p2().y};
}

ld SegDist(LP p, const Segment2& s) {
  const ld dx = static_cast<ld>(s.b.x) - s.a.x, dy = static_cast<ld>(s.b.y) - s.a.y;
  const ld px = p.x - s.a.x, py = p.y - s.a.y;
  const ld t = std::clamp<ld>((px * dx + py * dy) / (dx * dx + dy * dy), 0, 1);
  return std::hypot(px - t * dx, py - t * dy);
}

// Least distance from the curve to one segment: dense samples, then
// golden-section refinement around the best few sampled local minima.
ld BruteDistance(const QuadraticBezier& c, const Segment2& seg) {
  auto g = [&](ld s) { return SegDist(CurveAt(c, s), seg); };
  const int n = 1000;
  std::vector<ld> v(n + 1);
  for (int i = 0; i <= n; ++i) v[i] = g(ld(i) / n);
  std::vector<int> minima;
  for (int i = 0; i <= n; ++i) {
    if ((i == 0 || v[i] <= v[i - 1]) && (i == n || v[i] <= v[i + 1])) minima.push_back(i);
  }
  std::sort(minima.begin(), minima.end(), [&](int a, int b) { return v[a] < v[b]; });
  if (minima.size() > 3) minima.resize(3);
  ld best = *std::min_element(v.begin(), v.end());
  const ld phi = (std::sqrt(5.0L) - 1) / 2;
  for (int i : minima) {
    ld a = std::max<ld>(0, ld(i - 1) / n), b = std::min<ld>(1, ld(i + 1) / n);
    ld x1 = b - phi * (b - a), x2 = a + phi * (b - a), f1 = g(x1), f2 = g(x2);
    for (int k = 0; k < 100; ++k) {
      if (f1 < f2) {
        b = x2, x2 = x1, f2 = f1, x1 = b - phi * (b - a), f1 = g(x1);
      } else {
        a = x1, x1 = x2, f1 = f2, x2 = a + phi * (b - a), f2 = g(x2);
      }
    }
    best = std::min({best, f1, f2});
  }
  return best;
}

struct Brute {
  ld clearance = std::numeric_limits<ld>::infinity();
  size_t nearest = 0;
  ld second = std::numeric_limits<ld>::infinity();  // Next best edge's distance.
};

Brute BruteCheck(const QuadraticBezier& c, const EdgeArrays& edges) {
  Brute out;
  for (size_t i = 0; i < edges.num_edges(); ++i) {
    const ld d = BruteDistance(c, edges.edge(i));
    if (d < out.clearance) {
      out.second = out.clearance;
      out.clearance = d;
      out.nearest = i;
    } else {
      out.second = std::min(out.second, d);
    }
  }
  return out;
}

EdgeArrays RandomScene(std::mt19937_64& rng, int segments) {
  std::uniform_real_distribution<double> u(-10, 10), len(0.2, 4),
      ang(0, 6.283185307179586);
  EdgeArrays e;
  for (int i = 0; i < segments; ++i) {
    const Point2 a{u(rng), u(rng)};
    const double l = len(rng), t = ang(rng);
    e.AppendSegment(a, a + Point2{l * std::cos(t), l * std::sin(t)});
  }
  return e;
}

TEST(CheckCurve, CurveCrossingAnEdgeCollidesWithZeroClearance) {
  const QuadraticBezier arch({0, 0}, {1, 2}, {2, 0});  // Apex (1, 1).
  EdgeArrays e;
  e.AppendSegment({5, 5}, {6, 5});   // Far.
  e.AppendSegment({1, -1}, {1, 3});  // Through the apex.
  e.AppendSegment({-3, 0}, {-3, 1});
  const CurveCheck check = CheckCurve(arch, e);
  EXPECT_TRUE(check.collides);
  EXPECT_EQ(check.clearance, 0.0);
  EXPECT_EQ(check.nearest_edge, 1u);
}

TEST(CheckCurve, TouchingCountsAsCollision) {
  const QuadraticBezier arch({0, 0}, {1, 2}, {2, 0});
  struct Case {
    const char* name;
    Segment2 seg;
  };
  const Case cases[] = {
      {"tangent at the apex", {{0, 1}, {2, 1}}},
      {"ending on the apex", {{1, 3}, {1, 1}}},
      {"through the start", {{-1, 0}, {1, 0}}},
      {"ending at the goal", {{3, 0}, {2, 0}}},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.name);
    EdgeArrays e;
    e.AppendSegment({5, 5}, {6, 5});
    e.AppendSegment(c.seg.a, c.seg.b);
    const CurveCheck check = CheckCurve(arch, e);
    EXPECT_TRUE(check.collides);
    EXPECT_EQ(check.clearance, 0.0);
    EXPECT_EQ(check.nearest_edge, 1u);
  }
}

TEST(CheckCurve, ClearCurveHandComputedClearance) {
  const QuadraticBezier arch({0, 0}, {1, 2}, {2, 0});  // y = 2x - x^2, apex (1, 1).
  EdgeArrays e;
  e.AppendSegment({-1, 1.5}, {3, 1.5});  // 0.5 above the apex.
  // Under the apex: its top (1, 0.6) is 0.4 from the apex, nearer than the
  // centre of curvature (1, 0.5), so the apex is its nearest curve point.
  e.AppendSegment({1, 0.2}, {1, 0.6});
  e.AppendSegment({4, 0}, {5, 0});  // 2 from the goal.
  const CurveCheck check = CheckCurve(arch, e);
  EXPECT_FALSE(check.collides);
  EXPECT_NEAR(check.clearance, 0.4, 1e-15);
  EXPECT_NEAR(static_cast<double>(BruteDistance(arch, e.edge(1))), 0.4, 1e-15);
  EXPECT_EQ(check.nearest_edge, 1u);
}

TEST(CheckCurve, NoEdgesMeansInfiniteClearance) {
  const CurveCheck check =
      CheckCurve(QuadraticBezier({0, 0}, {1, 1}, {2, 0}), EdgeArrays{});
  EXPECT_FALSE(check.collides);
  EXPECT_EQ(check.clearance, std::numeric_limits<double>::infinity());
}

TEST(CheckCurve, ClearanceMatchesBruteForceOnRandomScenes) {
  std::mt19937_64 rng(777);
  std::uniform_real_distribution<double> u(-10, 10);
  int clear = 0, colliding = 0;
  for (int iter = 0; iter < 300; ++iter) {
    const EdgeArrays edges = RandomScene(rng, 1 + iter % 25);
    // Mostly general curves; every fourth is straight (the control point at
    // the chord's midpoint: rho = 0), every fourth a collinear overshoot.
    const Point2 p0{u(rng), u(rng)}, p2{u(rng), u(rng)};
    Point2 p1{u(rng), u(rng)};
    if (iter % 4 == 1) p1 = 0.5 * (p0 + p2);
    if (iter % 4 == 3) p1 = p0 + 1.7 * (p2 - p0);
    const QuadraticBezier curve(p0, p1, p2);
    const Brute ref = BruteCheck(curve, edges);
    const CurveCheck got = CheckCurve(curve, edges);
    SCOPED_TRACE(absl::StrCat("iteration ", iter, " edges ", edges.num_edges()));
    if (ref.clearance < 1e-9L) {
      // Brute force finds contact: the curve must be reported colliding
      // unless the contact is only a near miss under 1e-9.
      if (got.collides) {
        ++colliding;
        EXPECT_EQ(got.clearance, 0.0);
        EXPECT_LT(BruteDistance(curve, edges.edge(got.nearest_edge)), 1e-9L);
      } else {
        EXPECT_NEAR(got.clearance, static_cast<double>(ref.clearance), 1e-9);
      }
      continue;
    }
    ++clear;
    ASSERT_FALSE(got.collides) << "brute-force clearance "
                               << static_cast<double>(ref.clearance);
    ASSERT_NEAR(got.clearance, static_cast<double>(ref.clearance), 1e-9);
    ASSERT_LE(got.clearance, static_cast<double>(ref.clearance) + 1e-12) << "unsafe";
    // The nearest edge is the brute force's, unless two edges tie.
    if (ref.second - ref.clearance > 1e-9L) {
      EXPECT_EQ(got.nearest_edge, ref.nearest);
    } else {
      EXPECT_NEAR(static_cast<double>(BruteDistance(curve, edges.edge(got.nearest_edge))),
                  got.clearance, 1e-9);
    }
  }
  EXPECT_GT(clear, 50);
  EXPECT_GT(colliding, 50);
}

TEST(CheckCurve, BoundingBoxSkipNeverChangesTheResult) {
  // Many far edges listed before and after a near one: the result equals the
  // near edge's own distance, whatever the order.
  const QuadraticBezier curve({0, 0}, {2, 3}, {4, 0});
  EdgeArrays near_only;
  near_only.AppendSegment({1, 2.5}, {3, 2.5});
  const double expected = CheckCurve(curve, near_only).clearance;
  ASSERT_GT(expected, 0.0);
  for (int position = 0; position <= 20; position += 5) {
    SCOPED_TRACE(position);
    EdgeArrays e;
    for (int i = 0; i < 20; ++i) {
      if (i == position) e.AppendSegment({1, 2.5}, {3, 2.5});
      e.AppendSegment({10.0 + i, 10.0}, {11.0 + i, 12.0});
    }
    if (position == 20) e.AppendSegment({1, 2.5}, {3, 2.5});
    const CurveCheck check = CheckCurve(curve, e);
    EXPECT_FALSE(check.collides);
    EXPECT_EQ(check.clearance, expected);
    EXPECT_EQ(check.nearest_edge, static_cast<size_t>(position));
  }
}

TEST(CheckCurve, SkippingEdgesGivesExactlyTheResultOfCheckingEveryEdge) {
  // The skip by boxes (the control triangle's and the eight pieces') must not
  // change a bit of the result: compare with DistanceToSegment over every
  // edge, on dense scenes (many edges near every curve, some touching it),
  // far from the origin too (larger rounding of the boxes).
  std::mt19937_64 rng(4242);
  std::uniform_real_distribution<double> u(-10, 10);
  int collisions = 0;
  for (int iter = 0; iter < 400; ++iter) {
    const Point2 offset = iter % 2 == 0 ? Point2{0, 0} : Point2{1e6, -3e5};
    EdgeArrays edges;
    const EdgeArrays local = RandomScene(rng, 2 + iter % 30);
    for (size_t i = 0; i < local.num_edges(); ++i) {
      edges.AppendSegment(local.edge(i).a + offset, local.edge(i).b + offset);
    }
    const Point2 p0 = Point2{u(rng), u(rng)} + offset;
    const Point2 p1 = Point2{u(rng), u(rng)} + offset;
    const Point2 p2 = Point2{u(rng), u(rng)} + offset;
    const QuadraticBezier curve(p0, p1, p2);
    CurveCheck all;
    all.clearance = std::numeric_limits<double>::infinity();
    for (size_t i = 0; i < edges.num_edges(); ++i) {
      const double d = curve.DistanceToSegment(edges.edge(i));
      if (d < all.clearance) {
        all.clearance = d;
        all.nearest_edge = i;
      }
      if (d == 0.0) {
        all.collides = true;
        break;
      }
    }
    const CurveCheck got = CheckCurve(curve, edges);
    SCOPED_TRACE(absl::StrCat("iteration ", iter));
    EXPECT_EQ(got.collides, all.collides);
    EXPECT_EQ(got.clearance, all.clearance);
    EXPECT_EQ(got.nearest_edge, all.nearest_edge);
    collisions += all.collides ? 1 : 0;
  }
  EXPECT_GT(collisions, 50);
  EXPECT_LT(collisions, 350) << "too few clear curves to compare clearances";
}

TEST(CheckCurve, AnEdgeOverAPiecesBulgeIsNotSkipped) {
  // y(t) = 12 t (1 - t) - 10 t^2 peaks at t* = 12 / 44, inside the piece
  // [1/4, 3/8], whose ends are lower: the arc rises about 0.011 above the box
  // of the piece's ends. Edge 1 lies 0.001 over the peak; edge 0, listed
  // first, about 0.005 from the curve's end. A bound without the piece's
  // control point would skip edge 1 after edge 0.
  const QuadraticBezier curve({0, 0}, {1, 6}, {8, -10});
  const double t = 12.0 / 44.0;
  const Point2 peak = curve.Eval(t);
  EdgeArrays e;
  e.AppendSegment({8.005, -10.5}, {8.005, -9.5});
  e.AppendSegment({peak.x - 0.05, peak.y + 0.001}, {peak.x + 0.05, peak.y + 0.001});
  const double near_edge = curve.DistanceToSegment(e.edge(1));
  ASSERT_LT(near_edge, 0.0011);
  ASSERT_GT(curve.DistanceToSegment(e.edge(0)), 0.004);
  const CurveCheck check = CheckCurve(curve, e);
  EXPECT_FALSE(check.collides);
  EXPECT_EQ(check.clearance, near_edge);
  EXPECT_EQ(check.nearest_edge, 1u);
}

TEST(RequiredClearance, IsRobotRadiusOrATinyPositiveMargin) {
  struct Case {
    double radius, scale;
  };
  const Case cases[] = {{0.0, 10.0}, {0.0, 1.0},    {0.0, 1e6}, {0.5, 10.0},
                        {2.0, 1.0},  {1e-20, 10.0}, {1e-3, 1e3}};
  for (const Case& c : cases) {
    SCOPED_TRACE(absl::StrCat("radius ", c.radius, " scale ", c.scale));
    const double req = RequiredClearance(c.radius, c.scale);
    EXPECT_GT(req, 0.0);
    EXPECT_GE(req, c.radius);
    // The margin is tiny against the scene: rounding-sized, far below any
    // meaningful clearance.
    EXPECT_LE(req, std::max(c.radius, 1e-9 * c.scale));
    if (c.radius >= 1e-9 * c.scale) {
      EXPECT_EQ(req, c.radius);
    }
  }
  // The margin grows with the scene's scale.
  EXPECT_LT(RequiredClearance(0, 1), RequiredClearance(0, 1e6));
}

}  // namespace
}  // namespace parapath
