// Tests of core/query_frame.h against docs/design.md section 1, recomputed here
// from the formulas: C = (S + T) / 2, L = T - S, R* = max |W_i - C|,
// d(theta) = (2 R* / |L|) Rot(theta) L, Q = C + rho d.

#include "core/query_frame.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <random>

#include "absl/strings/str_cat.h"
#include "core/scene.h"
#include "gtest/gtest.h"

namespace parapath {
namespace {

using ld = long double;

Polygon2 Box(double x0, double y0, double x1, double y1) {
  return Polygon2{{{x0, y0}, {x1, y0}, {x1, y1}, {x0, y1}}};
}

struct Query {
  Point2 s;
  Point2 t;
  Polygon2 workspace;
};

std::vector<Query> RandomQueries(uint64_t seed, int count) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(-50, 50);
  std::uniform_int_distribution<int> sides(3, 9);
  std::vector<Query> out;
  for (int i = 0; i < count; ++i) {
    Query q;
    q.s = {u(rng), u(rng)};
    do {
      q.t = {u(rng), u(rng)};
    } while (Norm(q.t - q.s) < 1e-3);
    const int n = sides(rng);
    for (int k = 0; k < n; ++k) q.workspace.points.push_back({2 * u(rng), 2 * u(rng)});
    out.push_back(q);
  }
  return out;
}

TEST(QueryFrame, BasicQuantities) {
  const QueryFrame f = QueryFrame::Create({1, 2}, {4, 6}, Box(0, 0, 10, 10));
  EXPECT_EQ(f.start(), (Point2{1, 2}));
  EXPECT_EQ(f.goal(), (Point2{4, 6}));
  EXPECT_EQ(f.center(), (Point2{2.5, 4}));
  EXPECT_DOUBLE_EQ(f.length(), 5.0);
  // Farthest vertex from C = (2.5, 4) is (10, 10) or (10, 0): sqrt(7.5^2 + 6^2).
  EXPECT_DOUBLE_EQ(f.r_star(), std::hypot(7.5, 6.0));
  EXPECT_DOUBLE_EQ(f.k(), 2 * std::hypot(7.5, 6.0) / 5.0);
}

TEST(QueryFrame, RStarIsTheFarthestWorkspaceVertexDistance) {
  for (const Query& q : RandomQueries(3, 300)) {
    const QueryFrame f = QueryFrame::Create(q.s, q.t, q.workspace);
    const ld cx = (static_cast<ld>(q.s.x) + q.t.x) / 2,
             cy = (static_cast<ld>(q.s.y) + q.t.y) / 2;
    ld r = 0;
    for (const Point2& w : q.workspace.points)
      r = std::max(r, std::hypot(w.x - cx, w.y - cy));
    ASSERT_NEAR(f.r_star(), static_cast<double>(r), 1e-12 * static_cast<double>(r));
    const ld len =
        std::hypot(static_cast<ld>(q.t.x) - q.s.x, static_cast<ld>(q.t.y) - q.s.y);
    ASSERT_NEAR(f.length(), static_cast<double>(len), 1e-13 * static_cast<double>(len));
    ASSERT_NEAR(f.k(), static_cast<double>(2 * r / len),
                1e-12 * static_cast<double>(2 * r / len));
  }
}

TEST(QueryFrame, ToFrameMapsStartAndGoalToUnitPoints) {
  for (const Query& q : RandomQueries(4, 300)) {
    const QueryFrame f = QueryFrame::Create(q.s, q.t, q.workspace);
    const Point2 s = f.ToFrame(q.s);
    const Point2 t = f.ToFrame(q.t);
    EXPECT_EQ(s.x, 0.0);
    EXPECT_EQ(s.y, 0.0);
    ASSERT_NEAR(t.x, 1.0, 1e-14);
    ASSERT_NEAR(t.y, 0.0, 1e-14);
    const Point2 c = f.ToFrame(f.center());
    ASSERT_NEAR(c.x, 0.5, 1e-14);
    ASSERT_NEAR(c.y, 0.0, 1e-14);
  }
}

TEST(QueryFrame, ToFrameIsTheNormalisedObliqueFrame) {
  // x' = ((P - S) . L) / |L|^2, y' = (L x (P - S)) / |L|^2, recomputed.
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> u(-50, 50);
  for (const Query& q : RandomQueries(6, 200)) {
    const QueryFrame f = QueryFrame::Create(q.s, q.t, q.workspace);
    const ld lx = static_cast<ld>(q.t.x) - q.s.x, ly = static_cast<ld>(q.t.y) - q.s.y;
    const ld l2 = lx * lx + ly * ly;
    for (int i = 0; i < 10; ++i) {
      const Point2 p{u(rng), u(rng)};
      const ld vx = static_cast<ld>(p.x) - q.s.x, vy = static_cast<ld>(p.y) - q.s.y;
      const Point2 got = f.ToFrame(p);
      const double scale = 1 + 100 / std::sqrt(static_cast<double>(l2));
      ASSERT_NEAR(got.x, static_cast<double>((vx * lx + vy * ly) / l2), 1e-13 * scale);
      ASSERT_NEAR(got.y, static_cast<double>((lx * vy - ly * vx) / l2), 1e-13 * scale);
    }
  }
}

TEST(QueryFrame, PointLeftOfStartGoalHasPositiveY) {
  struct Case {
    Point2 s, t, p;
    double sign;
  };
  const Case cases[] = {
      {{0, 0}, {1, 0}, {0.5, 1}, +1},  {{0, 0}, {1, 0}, {0.5, -1}, -1},
      {{0, 0}, {0, 1}, {-1, 0.5}, +1}, {{0, 0}, {0, 1}, {1, 0.5}, -1},
      {{3, 3}, {1, 1}, {1, 3}, -1},    {{3, 3}, {1, 1}, {3, 1}, +1},
      {{0, 0}, {1, 0}, {5, 0}, 0},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(absl::StrCat("S (", c.s.x, ", ", c.s.y, ") T (", c.t.x, ", ", c.t.y,
                              ") P (", c.p.x, ", ", c.p.y, ")"));
    const QueryFrame f = QueryFrame::Create(c.s, c.t, Box(-10, -10, 10, 10));
    const double y = f.ToFrame(c.p).y;
    if (c.sign > 0) {
      EXPECT_GT(y, 0.0);
    } else if (c.sign < 0) {
      EXPECT_LT(y, 0.0);
    } else {
      EXPECT_EQ(y, 0.0);
    }
  }
}

TEST(QueryFrame, ToFrameIsInvariantUnderRigidMotionAndScaling) {
  const Polygon2 ws = Box(-5, -3, 7, 9);
  const Point2 s{1, 1}, t{4, 2}, p{2.5, -1.25};
  const QueryFrame base = QueryFrame::Create(s, t, ws);
  const double angle = 0.7, scale = 3.5;
  const Point2 shift{10, -4};
  auto move = [&](Point2 q) {
    return shift + scale * Point2{std::cos(angle) * q.x - std::sin(angle) * q.y,
                                  std::sin(angle) * q.x + std::cos(angle) * q.y};
  };
  Polygon2 moved_ws;
  for (const Point2& w : ws.points) moved_ws.points.push_back(move(w));
  const QueryFrame moved = QueryFrame::Create(move(s), move(t), moved_ws);
  EXPECT_NEAR(moved.ToFrame(move(p)).x, base.ToFrame(p).x, 1e-13);
  EXPECT_NEAR(moved.ToFrame(move(p)).y, base.ToFrame(p).y, 1e-13);
  EXPECT_NEAR(moved.k(), base.k(), 1e-13);
}

TEST(QueryFrame, EdgeArraysToFrameTransformsEveryVertexAndKeepsIndices) {
  EdgeArrays e;
  e.AppendRing({{0, 0}, {4, 0}, {4, 4}});
  e.AppendChain({{1, 1}, {2, 3}});
  const QueryFrame f = QueryFrame::Create({1, 0}, {3, 0}, Box(-1, -1, 5, 5));
  const EdgeArrays out = f.ToFrame(e);
  ASSERT_EQ(out.num_vertices(), e.num_vertices());
  EXPECT_EQ(out.from, e.from);
  EXPECT_EQ(out.to, e.to);
  for (size_t i = 0; i < e.num_vertices(); ++i) {
    // S = (1, 0), L = (2, 0): x' = (x - 1) / 2, y' = y / 2.
    EXPECT_DOUBLE_EQ(out.x[i], (e.x[i] - 1) / 2) << i;
    EXPECT_DOUBLE_EQ(out.y[i], e.y[i] / 2) << i;
  }
}

TEST(QueryFrame, DirectionAtZeroIsParallelToL) {
  for (const Query& q : RandomQueries(7, 200)) {
    const QueryFrame f = QueryFrame::Create(q.s, q.t, q.workspace);
    const Point2 d = f.Direction(0.0);
    const Point2 l = q.t - q.s;
    // Parallel and in the same direction, with length 2 R*.
    ASSERT_NEAR(Cross(d, l) / (Norm(d) * Norm(l)), 0.0, 1e-15);
    ASSERT_GT(Dot(d, l), 0.0);
    ASSERT_NEAR(Norm(d), 2 * f.r_star(), 1e-12 * f.r_star());
    // theta = pi: anti-parallel.
    const Point2 dpi = f.Direction(std::numbers::pi);
    ASSERT_NEAR(Cross(dpi, l) / (Norm(dpi) * Norm(l)), 0.0, 1e-15);
    ASSERT_LT(Dot(dpi, l), 0.0);
  }
}

TEST(QueryFrame, ControlPointMatchesPaperEquations4And5) {
  std::mt19937_64 rng(8);
  std::uniform_real_distribution<double> theta_d(0, 2 * std::numbers::pi), rho_d(0, 1);
  for (const Query& q : RandomQueries(9, 200)) {
    const QueryFrame f = QueryFrame::Create(q.s, q.t, q.workspace);
    // R* recomputed independently.
    const ld cx = (static_cast<ld>(q.s.x) + q.t.x) / 2,
             cy = (static_cast<ld>(q.s.y) + q.t.y) / 2;
    ld r_star = 0;
    for (const Point2& w : q.workspace.points) {
      r_star = std::max(r_star, std::hypot(w.x - cx, w.y - cy));
    }
    const ld lx = static_cast<ld>(q.t.x) - q.s.x, ly = static_cast<ld>(q.t.y) - q.s.y;
    const ld len = std::hypot(lx, ly);
    for (int i = 0; i < 10; ++i) {
      const double theta = i == 0 ? 0.0 : theta_d(rng);
      const double rho = i == 1 ? 1.0 : rho_d(rng);
      // Q = C + rho (2 R* / |L|) Rot(theta) L, Rot counter-clockwise.
      const ld k = 2 * r_star / len;
      const ld c = std::cos(static_cast<ld>(theta)), s = std::sin(static_cast<ld>(theta));
      const ld qx = cx + rho * k * (c * lx - s * ly);
      const ld qy = cy + rho * k * (s * lx + c * ly);
      const Point2 got = f.ControlPoint(theta, rho);
      const double tol = 1e-12 * static_cast<double>(r_star + 100);
      ASSERT_NEAR(got.x, static_cast<double>(qx), tol) << theta << " " << rho;
      ASSERT_NEAR(got.y, static_cast<double>(qy), tol) << theta << " " << rho;
    }
    // rho = 0 is the centre; rho = 1 lies at 2 R* from it (the largest
    // control point, paper eq. 3).
    const Point2 c0 = f.ControlPoint(1.234, 0.0);
    EXPECT_EQ(c0, f.center());
    ASSERT_NEAR(Norm(f.ControlPoint(2.5, 1.0) - f.center()), 2 * f.r_star(),
                1e-12 * f.r_star());
  }
}

TEST(QueryFrame, DirectionInFrameIsKTimesUnitAngle) {
  // In the normalised frame d(theta) becomes k (cos theta, sin theta).
  const QueryFrame f = QueryFrame::Create({2, -1}, {-1, 3}, Box(-10, -10, 10, 10));
  for (double theta : {0.0, 0.5, 1.0, std::numbers::pi / 2, 3.0, 4.5, 6.0}) {
    SCOPED_TRACE(theta);
    const Point2 q = f.ToFrame(f.ControlPoint(theta, 1.0));
    const Point2 c = f.ToFrame(f.center());
    EXPECT_NEAR(q.x - c.x, f.k() * std::cos(theta), 1e-12);
    EXPECT_NEAR(q.y - c.y, f.k() * std::sin(theta), 1e-12);
  }
}

}  // namespace
}  // namespace parapath
