// Proves that the kernel's per-edge blocked intervals are the seed paper's own
// contacts (Namgung, sec. 3.2), by implementing the paper's formulas literally
// in world coordinates and comparing them with EdgeBlockedInterval (whose inputs
// are in the normalised frame, so they go through QueryFrame::ToFrame):
//
//   eq. 4   Q_max(theta) = C + (|Q_max - C| / |T - S|) Rot(theta) (T - S). The
//           printed y row, (T_y - S_y) cos - (T_x - S_x) sin, is a misprint: it
//           is a plain rotation, (T_y - S_y) cos + (T_x - S_x) sin.
//   eq. 7   s of a vertex P;  eq. 8  rho of P (one coordinate of a vector
//           equation; the one with the larger |Q_max - C| component is used).
//   eq. 10  A rho s^2 + (-A rho + B) s + C = 0 with the paper's A, B, C.
//   eq. 12  rho of tangency: (B + 2C +- 2 sqrt((B + C) C)) / A; the valid root
//           is the larger in magnitude (the larger one whenever rho > 0).
//   eq. 13  s of tangency. The printed formula is garbled; from eq. 10 with its
//           double root, s = -(-A rho + B) / (2 A rho), which for the valid root
//           is (C + sqrt((B + C) C)) / (B + 2C + 2 sqrt((B + C) C)).
//   eq. 9   t of the contact on the edge, from the contact point.
//
// For every regular slice of random single-edge scenes, each finite end of the
// kernel's interval must equal (1e-9 relative) the paper's vertex contact
// (eq. 8) or tangency contact (eq. 12) that bounds it, and a tangency end's
// contact (eq. 13, eq. 9) must lie inside the edge with 0 < s < 1. Infinite
// ends appear exactly where the edge crosses the lines s = 0 or s = 1 (there
// eq. 8's denominator vanishes). Edges built tangent to a chosen curve check
// eq. 12 against a value known by construction. The paper's singular cases
// (an edge on line ST: B = C = 0; an edge parallel to CQ: A = 0) are checked
// on their own.

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <limits>
#include <numbers>
#include <vector>

#include "core/geometry.h"
#include "core/interval_set.h"
#include "core/query_frame.h"
#include "core/slice_kernel.h"
#include "gtest/gtest.h"
#include "tests/reference/random_scene.h"

namespace parapath::reference {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kRelTol = 1e-9;
constexpr uint32_t kSlices = 36;

// One slice in the paper's world-coordinate terms.
struct PaperSlice {
  Point2 s;      // S
  Point2 t;      // T
  Point2 c;      // C = (S + T) / 2
  Point2 q_max;  // Q_max(theta), eq. 4 (y row corrected)
};

PaperSlice MakePaperSlice(Point2 s, Point2 t, const Polygon2& workspace, double theta) {
  PaperSlice p;
  p.s = s;
  p.t = t;
  p.c = {(s.x + t.x) / 2, (s.y + t.y) / 2};
  double r_star = 0.0;  // The QWS radius: farthest workspace vertex from C.
  for (const Point2& w : workspace.points) {
    r_star = std::max(r_star, std::hypot(w.x - p.c.x, w.y - p.c.y));
  }
  const double q_len = 2.0 * r_star;  // eq. 3: |Q_max - C| = 2 |R* - C|.
  const double ts = std::hypot(t.x - s.x, t.y - s.y);
  p.q_max = {
      q_len / ts * ((t.x - s.x) * std::cos(theta) - (t.y - s.y) * std::sin(theta)) +
          p.c.x,
      q_len / ts * ((t.y - s.y) * std::cos(theta) + (t.x - s.x) * std::sin(theta)) +
          p.c.y};
  return p;
}

// eq. 7.
double PaperS(const PaperSlice& p, Point2 v) {
  const Point2 c = p.c;
  const Point2 q = p.q_max;
  return ((c.y - q.y) * (v.x - p.s.x) - (c.x - q.x) * (v.y - p.s.y)) /
         ((c.y - q.y) * (p.t.x - p.s.x) - (c.x - q.x) * (p.t.y - p.s.y));
}

// eq. 8, from the coordinate in which Q_max - C is larger.
double PaperRho(const PaperSlice& p, Point2 v, double s) {
  const double dx = p.q_max.x - p.c.x;
  const double dy = p.q_max.y - p.c.y;
  if (std::abs(dx) >= std::abs(dy)) {
    return ((v.x - p.s.x) - (p.t.x - p.s.x) * s) / (2 * s * (1 - s) * dx);
  }
  return ((v.y - p.s.y) - (p.t.y - p.s.y) * s) / (2 * s * (1 - s) * dy);
}

// The sign eq. 8's numerator takes at a point with s -> 0 or 1 (the side of
// line ST, measured along Q_max - C).
double PaperU(const PaperSlice& p, Point2 v, double s) {
  const double dx = p.q_max.x - p.c.x;
  const double dy = p.q_max.y - p.c.y;
  if (std::abs(dx) >= std::abs(dy)) return ((v.x - p.s.x) - (p.t.x - p.s.x) * s) / dx;
  return ((v.y - p.s.y) - (p.t.y - p.s.y) * s) / dy;
}

struct Eq10 {
  double a;
  double b;
  double c;
};

// eq. 10's coefficients for the edge Pi Pj.
Eq10 PaperEq10(const PaperSlice& p, Point2 pi, Point2 pj) {
  const Point2 q = p.q_max;
  const Point2 c = p.c;
  return {2 * (q.x - c.x) * (pj.y - pi.y) - 2 * (q.y - c.y) * (pj.x - pi.x),
          (p.t.y - p.s.y) * (pj.x - pi.x) - (p.t.x - p.s.x) * (pj.y - pi.y),
          (p.s.y - pi.y) * (pj.x - pi.x) - (p.s.x - pi.x) * (pj.y - pi.y)};
}

// eq. 6: the curve point R(rho, s).
Point2 PaperCurve(const PaperSlice& p, double rho, double s) {
  const Point2 d{p.q_max.x - p.c.x, p.q_max.y - p.c.y};
  return {2 * (p.c.x - p.q_max.x) * rho * s * s + 2 * d.x * rho * s +
              (p.t.x - p.s.x) * s + p.s.x,
          2 * (p.c.y - p.q_max.y) * rho * s * s + 2 * d.y * rho * s +
              (p.t.y - p.s.y) * s + p.s.y};
}

struct Tangency {
  bool exists = false;     // eq. 11 has two real roots (A != 0, (B + C) C > 0).
  double rho = 0.0;        // eq. 12, the root larger in magnitude.
  double s = 0.0;          // eq. 13 for it.
  double t = 0.0;          // eq. 9 for it.
  double other_rho = 0.0;  // eq. 12, the other root.
  double other_s = 0.0;    // eq. 13 for the other root.
};

Tangency PaperTangency(const PaperSlice& p, Point2 pi, Point2 pj) {
  Tangency out;
  const Eq10 e = PaperEq10(p, pi, pj);
  const double disc = (e.b + e.c) * e.c;
  if (e.a == 0.0 || !(disc > 0.0)) return out;
  const double plus = (e.b + 2 * e.c + 2 * std::sqrt(disc)) / e.a;   // eq. 12
  const double minus = (e.b + 2 * e.c - 2 * std::sqrt(disc)) / e.a;  // eq. 12
  const bool plus_larger = std::abs(plus) >= std::abs(minus);
  out.exists = true;
  out.rho = plus_larger ? plus : minus;
  const double other = plus_larger ? minus : plus;
  out.other_rho = other;
  // eq. 13 (clean form): the double root of eq. 10.
  out.s = -(-e.a * out.rho + e.b) / (2 * e.a * out.rho);
  out.other_s = -(-e.a * other + e.b) / (2 * e.a * other);
  // eq. 9: (Pj - Pi) t = R(rho, s) - Pi.
  const Point2 r = PaperCurve(p, out.rho, out.s);
  const Point2 ed = pj - pi;
  out.t = ((r.x - pi.x) * ed.x + (r.y - pi.y) * ed.y) / (ed.x * ed.x + ed.y * ed.y);
  return out;
}

enum class EndSource { kNone, kVertex, kTangency, kRunOff };

struct PaperEnd {
  double value = 0.0;
  EndSource source = EndSource::kNone;
  double s = 0.5;  // The contact's s (eq. 7 or eq. 13).
};

// The paper's prediction of one edge's blocked rho-interval (not clipped).
struct PaperInterval {
  PaperEnd lo{kInf, EndSource::kNone};
  PaperEnd hi{-kInf, EndSource::kNone};
  Tangency tangency;
  bool empty() const { return lo.source == EndSource::kNone; }
};

PaperInterval PaperEdgeInterval(const PaperSlice& p, Point2 a, Point2 b) {
  PaperInterval out;
  auto take = [&](double v, EndSource src, double s) {
    if (out.lo.source == EndSource::kNone || v < out.lo.value) out.lo = {v, src, s};
    if (out.hi.source == EndSource::kNone || v > out.hi.value) out.hi = {v, src, s};
  };
  const double sa = PaperS(p, a);
  const double sb = PaperS(p, b);
  // Vertex contacts (eqs. 7-8).
  if (sa > 0 && sa < 1) take(PaperRho(p, a, sa), EndSource::kVertex, sa);
  if (sb > 0 && sb < 1) take(PaperRho(p, b, sb), EndSource::kVertex, sb);
  // Tangency contact (eqs. 10-13), valid when it lies on the edge.
  out.tangency = PaperTangency(p, a, b);
  const Tangency& tg = out.tangency;
  if (tg.exists && tg.s > 0 && tg.s < 1 && tg.t >= 0 && tg.t <= 1) {
    take(tg.rho, EndSource::kTangency, tg.s);
  }
  // Crossing s = 0 or s = 1: eq. 8's denominator vanishes there and rho runs
  // off to the side of line ST the crossing lies on.
  for (double side : {0.0, 1.0}) {
    if ((sa <= side) != (sb <= side)) {
      const double f = (side - sa) / (sb - sa);
      const Point2 x{a.x + f * (b.x - a.x), a.y + f * (b.y - a.y)};
      const double u = PaperU(p, x, side);
      if (u > 0) {
        if (out.lo.source == EndSource::kNone) out.lo = {kInf, EndSource::kRunOff};
        out.hi = {kInf, EndSource::kRunOff};
      } else {
        if (out.hi.source == EndSource::kNone) out.hi = {-kInf, EndSource::kRunOff};
        out.lo = {-kInf, EndSource::kRunOff};
      }
    }
  }
  return out;
}

struct Counts {
  size_t vertex = 0;
  size_t tangency = 0;
  size_t run_off = 0;
  size_t empty = 0;
  double max_rel_error = 0.0;    // Over the condition factor.
  double max_rel_in_unit = 0.0;  // Plain relative error of ends in [0, 1].
};

// Compares one kernel end with the paper's.
void ExpectEnd(double kernel, const PaperEnd& paper, const Tangency& tg, Counts* counts) {
  if (paper.source == EndSource::kRunOff) {
    EXPECT_EQ(kernel, paper.value);
    ++counts->run_off;
    return;
  }
  // 1e-9 relative. A contact within 1e-3 of S or T in s is known only to
  // about eps / (s (1 - s)) relative (s itself carries an absolute rounding
  // error, and rho grows like 1 / (s (1 - s))), so the tolerance grows with
  // that condition number there. Such ends have |rho| > ~100, outside [0, 1].
  const double cond = std::max(1.0, 1e-3 / (paper.s * (1 - paper.s)));
  const double rel = std::abs(kernel - paper.value) / std::abs(paper.value) / cond;
  EXPECT_LE(rel, kRelTol) << "kernel " << kernel << " paper " << paper.value
                          << " contact s " << paper.s
                          << (paper.source == EndSource::kVertex ? " (vertex, eq. 8)"
                                                                 : " (tangency, eq. 12)");
  counts->max_rel_error = std::max(counts->max_rel_error, rel);
  if (paper.value >= 0 && paper.value <= 1) {
    counts->max_rel_in_unit = std::max(
        counts->max_rel_in_unit, std::abs(kernel - paper.value) / std::abs(paper.value));
  }
  if (paper.source == EndSource::kVertex) {
    ++counts->vertex;
  } else {
    ++counts->tangency;
    // The contact of eq. 13 lies on the edge, inside the curve's range...
    EXPECT_GT(tg.s, 0.0);
    EXPECT_LT(tg.s, 1.0);
    EXPECT_GE(tg.t, 0.0);
    EXPECT_LE(tg.t, 1.0);
    // ... and, as the paper says (Fig. 5), the smaller root's contact does not.
    EXPECT_TRUE(tg.other_s <= 0.0 || tg.other_s >= 1.0)
        << "other root's s " << tg.other_s;
    // The valid root is the larger one when it is positive.
    if (tg.rho > 0) {
      EXPECT_GT(tg.rho, tg.other_rho);
    }
  }
}

void CompareEdge(Point2 start, Point2 goal, const Polygon2& workspace, Point2 a, Point2 b,
                 uint32_t index, uint32_t n, Counts* counts) {
  const QueryFrame frame = QueryFrame::Create(start, goal, workspace);
  const SliceParams params = SliceParams::ForIndex(index, n, frame.k());
  const Interval k = EdgeBlockedInterval(frame.ToFrame(a), frame.ToFrame(b), params);
  const PaperSlice p = MakePaperSlice(start, goal, workspace, params.theta);
  const PaperInterval paper = PaperEdgeInterval(p, a, b);
  if (paper.empty()) {
    EXPECT_TRUE(k.is_empty()) << "kernel [" << k.lo << ", " << k.hi << "]";
    ++counts->empty;
    return;
  }
  ASSERT_FALSE(k.is_empty());
  ExpectEnd(k.lo, paper.lo, paper.tangency, counts);
  ExpectEnd(k.hi, paper.hi, paper.tangency, counts);
}

Polygon2 RandomWorkspace(Rng& rng, Point2 c) {
  return Polygon2{RandomStar(rng, c, rng.Uniform(6.0, 12.0), rng.UniformInt(5, 12), 0.6)};
}

TEST(PaperFormulas, KernelEndsAreVertexOrTangencyContactsOnRandomEdges) {
  Counts counts;
  Rng rng(20240601);
  for (int trial = 0; trial < 10000; ++trial) {
    const Point2 o{rng.Uniform(-50, 50), rng.Uniform(-50, 50)};
    const Polygon2 workspace = RandomWorkspace(rng, o);
    const Point2 start{o.x + rng.Uniform(-4, 4), o.y + rng.Uniform(-4, 4)};
    Point2 goal;
    do {
      goal = {o.x + rng.Uniform(-4, 4), o.y + rng.Uniform(-4, 4)};
    } while (std::hypot(goal.x - start.x, goal.y - start.y) < 0.5);
    const Point2 a{o.x + rng.Uniform(-8, 8), o.y + rng.Uniform(-8, 8)};
    const double len = rng.Uniform(0.1, 6.0);
    const double dir = rng.Uniform(0, 2 * std::numbers::pi);
    const Point2 b{a.x + len * std::cos(dir), a.y + len * std::sin(dir)};
    for (uint32_t i = 1; i < kSlices; ++i) {
      if (2 * i == kSlices) continue;  // theta = pi: eq. 7's denominator vanishes.
      SCOPED_TRACE(testing::Message() << "trial " << trial << " slice " << i);
      CompareEdge(start, goal, workspace, a, b, i, kSlices, &counts);
    }
  }
  std::printf(
      "[paper formulas] vertex ends %zu, tangency ends %zu, run-off ends %zu, "
      "empty %zu; max relative error %.3g (over the condition factor), "
      "%.3g for ends in [0, 1]\n",
      counts.vertex, counts.tangency, counts.run_off, counts.empty, counts.max_rel_error,
      counts.max_rel_in_unit);
  EXPECT_GT(counts.vertex, 50000u);
  EXPECT_GT(counts.tangency, 10000u);
  EXPECT_GT(counts.run_off, 10000u);
}

// An edge tangent to the curve (theta_k, rho0) at s0 blocks an interval with
// an end at rho0 exactly, and that end is eq. 12's root with eq. 13's s = s0.
TEST(PaperFormulas, EdgeTangentToAChosenCurveEndsAtItsRho) {
  Counts counts;
  Rng rng(77);
  double max_rel = 0.0;
  for (int trial = 0; trial < 3000; ++trial) {
    const Point2 o{rng.Uniform(-50, 50), rng.Uniform(-50, 50)};
    const Polygon2 workspace = RandomWorkspace(rng, o);
    const Point2 start{o.x + rng.Uniform(-4, 4), o.y + rng.Uniform(-4, 4)};
    Point2 goal;
    do {
      goal = {o.x + rng.Uniform(-4, 4), o.y + rng.Uniform(-4, 4)};
    } while (std::hypot(goal.x - start.x, goal.y - start.y) < 0.5);
    uint32_t i = static_cast<uint32_t>(rng.UniformInt(1, kSlices - 1));
    if (2 * i == kSlices) ++i;
    const QueryFrame frame = QueryFrame::Create(start, goal, workspace);
    const SliceParams params = SliceParams::ForIndex(i, kSlices, frame.k());
    const PaperSlice p = MakePaperSlice(start, goal, workspace, params.theta);
    const double rho0 = rng.Uniform(0.02, 0.98);
    const double s0 = rng.Uniform(0.05, 0.95);
    // The contact point and the curve's tangent there (derivative of eq. 6).
    const Point2 x = PaperCurve(p, rho0, s0);
    const Point2 d{p.q_max.x - p.c.x, p.q_max.y - p.c.y};
    const Point2 tangent{(p.t.x - p.s.x) + 2 * rho0 * (1 - 2 * s0) * d.x,
                         (p.t.y - p.s.y) + 2 * rho0 * (1 - 2 * s0) * d.y};
    const double h = rng.Uniform(0.001, 0.05);  // Short, so it stays in the strip.
    const double before = rng.Uniform(0.2, 0.8);
    const Point2 a{x.x - before * h * tangent.x, x.y - before * h * tangent.y};
    const Point2 b{x.x + (1 - before) * h * tangent.x,
                   x.y + (1 - before) * h * tangent.y};
    SCOPED_TRACE(testing::Message() << "trial " << trial << " slice " << i);
    const Interval k = EdgeBlockedInterval(frame.ToFrame(a), frame.ToFrame(b), params);
    ASSERT_FALSE(k.is_empty());
    // The tangency is an end; the other end is a vertex contact.
    const double end = std::abs(k.lo - rho0) <= std::abs(k.hi - rho0) ? k.lo : k.hi;
    const double rel = std::abs(end - rho0) / rho0;
    max_rel = std::max(max_rel, rel);
    EXPECT_LE(rel, kRelTol) << "kernel [" << k.lo << ", " << k.hi << "], rho0 " << rho0;
    const Tangency tg = PaperTangency(p, a, b);
    ASSERT_TRUE(tg.exists);
    EXPECT_LE(std::abs(tg.rho - rho0) / rho0, kRelTol) << "eq. 12 " << tg.rho;
    EXPECT_NEAR(tg.s, s0, 1e-6) << "eq. 13";
    EXPECT_NEAR(tg.t, before, 1e-4) << "eq. 9";
    CompareEdge(start, goal, workspace, a, b, i, kSlices, &counts);
  }
  std::printf(
      "[paper formulas, tangent edges] %zu tangency ends; max relative error %.3g\n",
      counts.tangency, max_rel);
  EXPECT_GE(counts.tangency, 3000u);
}

// The paper: "If an edge of an obstacle under consideration lies on the line
// ST, coefficients B and C vanish ... rho becomes zero". Inside the strip the
// edge then blocks rho = 0 alone.
TEST(PaperFormulas, EdgeOnLineStHasZeroBAndCAndBlocksOnlyRhoZero) {
  const Point2 start{0, 0};
  const Point2 goal{4, 0};
  const Polygon2 workspace{{{-10, -10}, {10, -10}, {10, 10}, {-10, 10}}};
  const Point2 a{1, 0};
  const Point2 b{3, 0};
  for (uint32_t i = 1; i < kSlices; ++i) {
    if (2 * i == kSlices) continue;
    SCOPED_TRACE(testing::Message() << "slice " << i);
    const QueryFrame frame = QueryFrame::Create(start, goal, workspace);
    const SliceParams params = SliceParams::ForIndex(i, kSlices, frame.k());
    const PaperSlice p = MakePaperSlice(start, goal, workspace, params.theta);
    const Eq10 e = PaperEq10(p, a, b);
    EXPECT_EQ(e.b, 0.0);
    EXPECT_EQ(e.c, 0.0);
    const Interval k = EdgeBlockedInterval(frame.ToFrame(a), frame.ToFrame(b), params);
    EXPECT_EQ(k.lo, 0.0);
    EXPECT_EQ(k.hi, 0.0);
  }
}

// The paper: "If an edge under consideration is parallel to CQ, the
// coefficient A vanishes" and eq. 12 has no finite root; the blocked interval
// is then bounded by the two vertex contacts (eq. 8).
TEST(PaperFormulas, EdgeParallelToCqHasZeroAAndVertexContactEnds) {
  const Point2 start{0, 0};
  const Point2 goal{4, 0};
  const Polygon2 workspace{{{-10, -10}, {10, -10}, {10, 10}, {-10, 10}}};
  // Each edge runs along its slice's own Q_max - C.
  Counts counts;
  for (uint32_t i : {3u, 9u, 14u, 22u, 27u, 31u}) {
    SCOPED_TRACE(testing::Message() << "slice " << i);
    const QueryFrame frame = QueryFrame::Create(start, goal, workspace);
    const SliceParams params = SliceParams::ForIndex(i, kSlices, frame.k());
    const PaperSlice p = MakePaperSlice(start, goal, workspace, params.theta);
    const Point2 d{p.q_max.x - p.c.x, p.q_max.y - p.c.y};
    const Point2 a{1.5 + 0.05 * d.x, 0.05 * d.y};
    const Point2 b{1.5 + 0.15 * d.x, 0.15 * d.y};
    const Eq10 e = PaperEq10(p, a, b);
    EXPECT_LE(std::abs(e.a),
              1e-12 * std::hypot(d.x, d.y) * std::hypot(b.x - a.x, b.y - a.y));
    const Interval k = EdgeBlockedInterval(frame.ToFrame(a), frame.ToFrame(b), params);
    const double ra = PaperRho(p, a, PaperS(p, a));
    const double rb = PaperRho(p, b, PaperS(p, b));
    EXPECT_LE(std::abs(k.lo - std::min(ra, rb)), kRelTol * std::abs(std::min(ra, rb)));
    EXPECT_LE(std::abs(k.hi - std::max(ra, rb)), kRelTol * std::abs(std::max(ra, rb)));
    CompareEdge(start, goal, workspace, a, b, i, kSlices, &counts);
  }
}

}  // namespace
}  // namespace parapath::reference
