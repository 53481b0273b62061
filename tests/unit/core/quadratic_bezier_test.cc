// Tests of core/quadratic_bezier.h against references that share no code with
// it: the Bernstein form evaluated here in long double, adaptive Simpson
// integration of the speed, finite differences, and dense sampling with local
// golden-section refinement for curvature maxima and distances.

#include "core/quadratic_bezier.h"

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <numbers>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "absl/strings/str_cat.h"
#include "core/geometry.h"
#include "gtest/gtest.h"

namespace parapath {
namespace {

using ld = long double;

struct LPoint {
  ld x = 0;
  ld y = 0;
};

LPoint L(Point2 p) { return {p.x, p.y}; }

std::string Str(const QuadraticBezier& c) {
  std::ostringstream out;
  out.precision(17);
  out << "P0=(" << c.p0().x << ", " << c.p0().y << ") P1=(" << c.p1().x << ", "
      << c.p1().y << ") P2=(" << c.p2().x << ", " << c.p2().y << ")";
  return out.str();
}

std::string Str(const Segment2& s) {
  std::ostringstream out;
  out.precision(17);
  out << "A=(" << s.a.x << ", " << s.a.y << ") B=(" << s.b.x << ", " << s.b.y << ")";
  return out.str();
}

// Reference curve in long double, Bernstein form.
struct RefCurve {
  LPoint p0, p1, p2;
  explicit RefCurve(const QuadraticBezier& c)
      : p0(L(c.p0())), p1(L(c.p1())), p2(L(c.p2())) {}
  LPoint At(ld s) const {
    const ld t = 1 - s;
    return {t * t * p0.x + 2 * s * t * p1.x + s * s * p2.x,
            t * t * p0.y + 2 * s * t * p1.y + s * s * p2.y};
  }
  // Derivative of the Bernstein form, term by term.
  LPoint D1(ld s) const {
    return {-2 * (1 - s) * p0.x + (2 - 4 * s) * p1.x + 2 * s * p2.x,
            -2 * (1 - s) * p0.y + (2 - 4 * s) * p1.y + 2 * s * p2.y};
  }
  LPoint D2() const {
    return {2 * p0.x - 4 * p1.x + 2 * p2.x, 2 * p0.y - 4 * p1.y + 2 * p2.y};
  }
  ld Speed(ld s) const {
    const LPoint d = D1(s);
    return std::sqrt(d.x * d.x + d.y * d.y);
  }
  ld Curvature(ld s) const {
    const LPoint d = D1(s);
    const LPoint dd = D2();
    const ld num = std::fabs(d.x * dd.y - d.y * dd.x);
    const ld sp2 = d.x * d.x + d.y * d.y;
    return num / (sp2 * std::sqrt(sp2));
  }
};

ld RefPointSegmentDistance(LPoint p, LPoint a, LPoint b) {
  const ld dx = b.x - a.x, dy = b.y - a.y;
  const ld len2 = dx * dx + dy * dy;
  ld t = ((p.x - a.x) * dx + (p.y - a.y) * dy) / len2;
  t = std::clamp<ld>(t, 0, 1);
  const ld ex = a.x + t * dx - p.x, ey = a.y + t * dy - p.y;
  return std::sqrt(ex * ex + ey * ey);
}

// Adaptive Simpson on [a, b] in long double.
ld Simpson(const std::function<ld(ld)>& f, ld a, ld b, ld fa, ld fm, ld fb, ld whole,
           ld eps, int depth) {
  const ld m = (a + b) / 2, lm = (a + m) / 2, rm = (m + b) / 2;
  const ld flm = f(lm), frm = f(rm);
  const ld left = (m - a) / 6 * (fa + 4 * flm + fm);
  const ld right = (b - m) / 6 * (fm + 4 * frm + fb);
  const ld delta = left + right - whole;
  if (depth <= 0 || std::fabs(delta) <= 15 * eps) return left + right + delta / 15;
  return Simpson(f, a, m, fa, flm, fm, left, eps / 2, depth - 1) +
         Simpson(f, m, b, fm, frm, fb, right, eps / 2, depth - 1);
}

ld RefArcLength(const QuadraticBezier& c) {
  const RefCurve r(c);
  auto f = [&](ld s) { return r.Speed(s); };
  // Start from 16 panels so that no feature hides between the first nodes.
  ld total = 0;
  const int panels = 16;
  ld scale = 0;
  for (int i = 0; i <= panels; ++i) scale = std::max(scale, f(ld(i) / panels));
  const ld eps = 1e-15L * std::max<ld>(scale, 1e-300L);
  for (int i = 0; i < panels; ++i) {
    const ld a = ld(i) / panels, b = ld(i + 1) / panels, m = (a + b) / 2;
    const ld fa = f(a), fm = f(m), fb = f(b);
    total +=
        Simpson(f, a, b, fa, fm, fb, (b - a) / 6 * (fa + 4 * fm + fb), eps / panels, 40);
  }
  return total;
}

// Minimises g over [0, 1]: dense samples, then golden-section refinement
// around the best few local minima of the samples. Returns the least value.
ld RefMinimise(const std::function<ld(ld)>& g, int samples) {
  std::vector<ld> v(samples + 1);
  for (int i = 0; i <= samples; ++i) v[i] = g(ld(i) / samples);
  std::vector<int> minima;
  for (int i = 0; i <= samples; ++i) {
    const bool left_ok = i == 0 || v[i] <= v[i - 1];
    const bool right_ok = i == samples || v[i] <= v[i + 1];
    if (left_ok && right_ok) minima.push_back(i);
  }
  std::sort(minima.begin(), minima.end(), [&](int a, int b) { return v[a] < v[b]; });
  if (minima.size() > 4) minima.resize(4);
  ld best = *std::min_element(v.begin(), v.end());
  const ld phi = (std::sqrt(5.0L) - 1) / 2;
  for (int i : minima) {
    ld a = std::max<ld>(0, ld(i - 1) / samples);
    ld b = std::min<ld>(1, ld(i + 1) / samples);
    ld x1 = b - phi * (b - a), x2 = a + phi * (b - a);
    ld f1 = g(x1), f2 = g(x2);
    for (int k = 0; k < 120; ++k) {
      if (f1 < f2) {
        b = x2;
        x2 = x1;
        f2 = f1;
        x1 = b - phi * (b - a);
        f1 = g(x1);
      } else {
        a = x1;
        x1 = x2;
        f1 = f2;
        x2 = a + phi * (b - a);
        f2 = g(x2);
      }
    }
    best = std::min({best, f1, f2, g(a), g(b)});
  }
  return best;
}

ld RefDistanceToPoint(const QuadraticBezier& c, Point2 p) {
  const RefCurve r(c);
  const LPoint lp = L(p);
  return RefMinimise(
      [&](ld s) {
        const LPoint q = r.At(s);
        return std::sqrt((q.x - lp.x) * (q.x - lp.x) + (q.y - lp.y) * (q.y - lp.y));
      },
      4000);
}

ld RefDistanceToSegment(const QuadraticBezier& c, const Segment2& seg) {
  const RefCurve r(c);
  const LPoint a = L(seg.a), b = L(seg.b);
  return RefMinimise([&](ld s) { return RefPointSegmentDistance(r.At(s), a, b); }, 4000);
}

// Random curves of several kinds, all with coordinates in [-10, 10].
class CurveGenerator {
 public:
  explicit CurveGenerator(uint64_t seed) : rng_(seed) {}

  Point2 RandomPoint() { return {u_(rng_), u_(rng_)}; }

  QuadraticBezier Random() { return {RandomPoint(), RandomPoint(), RandomPoint()}; }

  // Control point `offset` off the midpoint, perpendicular to the chord.
  QuadraticBezier NearlyStraight(double offset) {
    const Point2 p0 = RandomPoint(), p2 = RandomPoint();
    const Point2 d = p2 - p0;
    const Point2 n = (1.0 / Norm(d)) * Point2{-d.y, d.x};
    return {p0, 0.5 * (p0 + p2) + offset * n, p2};
  }

  // Control point exactly at the midpoint of an axis-aligned chord (exact
  // collinearity), or anywhere on a general chord.
  QuadraticBezier Straight() {
    const double x0 = std::round(u_(rng_)), x2 = std::round(u_(rng_)) + 21, y = u_(rng_);
    return {{x0, y}, {0.5 * (x0 + x2), y}, {x2, y}};
  }

  // Collinear control point outside the chord: the curve runs past an end
  // and back (a cusp of the speed, R' = 0 inside (0, 1)).
  QuadraticBezier Overshoot(bool axis_aligned) {
    std::uniform_real_distribution<double> t(1.1, 3.0);
    const double k = t(rng_) * (coin_(rng_) ? 1 : -1) + (coin_(rng_) ? 0 : 1);
    if (axis_aligned) {
      const double y = u_(rng_), x0 = u_(rng_), x2 = x0 + 1 + std::abs(u_(rng_));
      return {{x0, y}, {x0 + k * (x2 - x0), y}, {x2, y}};
    }
    const Point2 p0 = RandomPoint(), p2 = RandomPoint();
    return {p0, p0 + k * (p2 - p0), p2};
  }

  std::mt19937_64& rng() { return rng_; }

 private:
  std::mt19937_64 rng_;
  std::uniform_real_distribution<double> u_{-10, 10};
  std::uniform_int_distribution<int> coin_{0, 1};
};

// ---------------------------------------------------------------------------
// Eval, Derivative, SecondDerivative

TEST(QuadraticBezier, EvalAtEndsAndMiddle) {
  const QuadraticBezier c({1, 2}, {5, 8}, {9, -4});
  EXPECT_EQ(c.Eval(0.0), (Point2{1, 2}));
  EXPECT_EQ(c.Eval(1.0), (Point2{9, -4}));
  // 0.25 P0 + 0.5 P1 + 0.25 P2.
  const Point2 mid = c.Eval(0.5);
  EXPECT_DOUBLE_EQ(mid.x, 0.25 * 1 + 0.5 * 5 + 0.25 * 9);
  EXPECT_DOUBLE_EQ(mid.y, 0.25 * 2 + 0.5 * 8 + 0.25 * -4);
}

TEST(QuadraticBezier, EvalMatchesBernsteinReferenceOnRandomCurves) {
  CurveGenerator gen(1);
  for (int i = 0; i < 200; ++i) {
    const QuadraticBezier c = gen.Random();
    const RefCurve r(c);
    for (double s : {0.0, 0.1, 0.25, 0.5, 0.77, 1.0, -0.5, 1.5}) {
      const LPoint q = r.At(s);
      const Point2 got = c.Eval(s);
      ASSERT_NEAR(got.x, static_cast<double>(q.x), 1e-13) << Str(c) << " s=" << s;
      ASSERT_NEAR(got.y, static_cast<double>(q.y), 1e-13) << Str(c) << " s=" << s;
    }
  }
}

TEST(QuadraticBezier, DerivativeMatchesCentralDifferences) {
  CurveGenerator gen(2);
  const double h = 1e-5;
  for (int i = 0; i < 200; ++i) {
    const QuadraticBezier c = gen.Random();
    for (double s : {0.0, 0.3, 0.5, 0.9, 1.0}) {
      // Central differences are exact for a quadratic, up to rounding.
      const Point2 fd = (1.0 / (2 * h)) * (c.Eval(s + h) - c.Eval(s - h));
      const Point2 d = c.Derivative(s);
      ASSERT_NEAR(d.x, fd.x, 1e-8) << Str(c) << " s=" << s;
      ASSERT_NEAR(d.y, fd.y, 1e-8) << Str(c) << " s=" << s;
    }
    // End tangents point along the control polygon: R'(0) = 2 (P1 - P0).
    EXPECT_NEAR(c.Derivative(0).x, 2 * (c.p1().x - c.p0().x), 1e-13);
    EXPECT_NEAR(c.Derivative(1).y, 2 * (c.p2().y - c.p1().y), 1e-13);
  }
}

TEST(QuadraticBezier, SecondDerivativeMatchesSecondDifferences) {
  CurveGenerator gen(3);
  const double h = 1e-3;
  for (int i = 0; i < 200; ++i) {
    const QuadraticBezier c = gen.Random();
    const Point2 dd = c.SecondDerivative();
    for (double s : {0.1, 0.5, 0.9}) {
      const Point2 fd =
          (1.0 / (h * h)) * (c.Eval(s + h) - 2.0 * c.Eval(s) + c.Eval(s - h));
      ASSERT_NEAR(dd.x, fd.x, 1e-7) << Str(c);
      ASSERT_NEAR(dd.y, fd.y, 1e-7) << Str(c);
    }
    // And it is the change of the first derivative over [0, 1].
    const Point2 diff = c.Derivative(1) - c.Derivative(0);
    EXPECT_NEAR(dd.x, diff.x, 1e-12);
    EXPECT_NEAR(dd.y, diff.y, 1e-12);
  }
}

TEST(QuadraticBezier, SampleIsUniformInSIncludingEnds) {
  const QuadraticBezier c({0, 0}, {1, 2}, {2, 0});
  const std::vector<Point2> s = c.Sample(5);
  ASSERT_EQ(s.size(), 5u);
  EXPECT_EQ(s.front(), c.p0());
  EXPECT_EQ(s.back(), c.p2());
  for (int i = 0; i < 5; ++i) {
    EXPECT_NEAR(s[i].x, c.Eval(i / 4.0).x, 1e-15);
    EXPECT_NEAR(s[i].y, c.Eval(i / 4.0).y, 1e-15);
  }
}

// ---------------------------------------------------------------------------
// ArcLength

void ExpectArcLength(const QuadraticBezier& c) {
  const ld ref = RefArcLength(c);
  const double got = c.ArcLength();
  ASSERT_TRUE(std::isfinite(got)) << Str(c);
  ASSERT_LE(std::fabs(got - ref), 1e-10L * ref)
      << Str(c) << " got " << got << " ref " << static_cast<double>(ref);
}

TEST(QuadraticBezier, ArcLengthHandComputedCases) {
  // Straight, uniform speed.
  EXPECT_NEAR(QuadraticBezier({0, 0}, {1.5, 2}, {3, 4}).ArcLength(), 5.0, 1e-14);
  // Straight, control point at P0 (zero speed at s = 0).
  EXPECT_NEAR(QuadraticBezier({0, 0}, {0, 0}, {3, 4}).ArcLength(), 5.0, 1e-14);
  // Runs from 0 to 4/3 and back to 1 on the x axis: (x(s) = 4s - 3s^2/...)
  // P1 = (2, 0): x(s) = 4 s (1 - s) + s^2, max at s = 2/3 with x = 4/3.
  EXPECT_NEAR(QuadraticBezier({0, 0}, {2, 0}, {1, 0}).ArcLength(), 4.0 / 3 + 1.0 / 3,
              1e-14);
  // A point: zero length.
  EXPECT_EQ(QuadraticBezier({1, 1}, {1, 1}, {1, 1}).ArcLength(), 0.0);
  // y = x^2 from (-1, 1) to (1, 1): sqrt(5) + asinh(2) / 2.
  EXPECT_NEAR(QuadraticBezier({-1, 1}, {0, -1}, {1, 1}).ArcLength(),
              std::sqrt(5.0) + std::asinh(2.0) / 2, 1e-14);
}

TEST(QuadraticBezier, ArcLengthOfRandomCurvesMatchesAdaptiveSimpson) {
  CurveGenerator gen(10);
  for (int i = 0; i < 300; ++i) {
    SCOPED_TRACE(i);
    ExpectArcLength(gen.Random());
  }
}

TEST(QuadraticBezier, ArcLengthOfNearlyStraightCurvesMatchesAdaptiveSimpson) {
  CurveGenerator gen(11);
  for (double offset : {1e-6, 1e-4, 1e-3, 5e-3, 1e-2, 0.1}) {
    SCOPED_TRACE(offset);
    for (int i = 0; i < 50; ++i) ExpectArcLength(gen.NearlyStraight(offset));
  }
  // Control points a random small vector (1e-7 to 1e-1 of the chord) off the
  // midpoint: both sides of the formula switch, the vertex near or far.
  std::uniform_real_distribution<double> expo(-7, -1), ang(0, 2 * std::numbers::pi);
  for (int i = 0; i < 300; ++i) {
    const Point2 p0 = gen.RandomPoint(), p2 = gen.RandomPoint();
    const double len = Norm(p2 - p0) * std::pow(10.0, expo(gen.rng())),
                 a = ang(gen.rng());
    ExpectArcLength(
        {p0, 0.5 * (p0 + p2) + Point2{len * std::cos(a), len * std::sin(a)}, p2});
  }
  // Control point 1e-6 off the midpoint along the chord (straight, speed
  // nearly constant) and off it in both directions.
  for (int i = 0; i < 50; ++i) {
    const Point2 p0 = gen.RandomPoint(), p2 = gen.RandomPoint();
    const Point2 mid = 0.5 * (p0 + p2);
    ExpectArcLength({p0, mid + 1e-6 * (p2 - p0), p2});
    ExpectArcLength({p0, mid + Point2{1e-6, -1e-6}, p2});
  }
}

TEST(QuadraticBezier, ArcLengthOfStraightCurves) {
  CurveGenerator gen(12);
  for (int i = 0; i < 50; ++i) {
    const QuadraticBezier c = gen.Straight();
    ExpectArcLength(c);
    EXPECT_NEAR(c.ArcLength(), c.p2().x - c.p0().x, 1e-12) << Str(c);
  }
  // Control point anywhere inside the chord: still the chord's length.
  for (double t : {0.0, 0.1, 0.3, 0.5, 0.9, 1.0}) {
    const QuadraticBezier c({-2, 3}, {-2 + 4 * t, 3}, {2, 3});
    EXPECT_NEAR(c.ArcLength(), 4.0, 1e-13) << t;
    ExpectArcLength(c);
  }
}

TEST(QuadraticBezier, ArcLengthOfCollinearOvershootWithCusp) {
  CurveGenerator gen(13);
  for (int i = 0; i < 100; ++i) {
    SCOPED_TRACE(i);
    ExpectArcLength(gen.Overshoot(/*axis_aligned=*/true));
    ExpectArcLength(gen.Overshoot(/*axis_aligned=*/false));
  }
  // Nearly collinear overshoot: the speed dips close to 0 without vanishing.
  for (double off : {1e-12, 1e-9, 1e-6, 1e-3}) {
    SCOPED_TRACE(off);
    ExpectArcLength({{0, 0}, {3, off}, {1, 0}});
    ExpectArcLength({{1, 2}, {7, 5 + off}, {3, 3}});
  }
  // Exact: P0 = 0, P1 = 3, P2 = 1 on the x axis. x(s) = 6 s (1 - s) + s^2,
  // turning at s = 3/5 with x = 9/5: length 9/5 + 4/5.
  EXPECT_NEAR(QuadraticBezier({0, 0}, {3, 0}, {1, 0}).ArcLength(), 13.0 / 5, 1e-14);
  // P1 behind P0: x(s) = -2 s (1 - s) + s^2 = 3 s^2 - 2 s, turning at s = 1/3
  // (x = -1/3), ending at 1: length 1/3 + 4/3.
  EXPECT_NEAR(QuadraticBezier({0, 0}, {-1, 0}, {1, 0}).ArcLength(), 5.0 / 3, 1e-14);
}

TEST(QuadraticBezier, ArcLengthNearTheNearlyStraightSwitch) {
  // The implementation switches formulas at |M| = 1e-3 |B|; both sides must
  // agree with the reference.
  for (double ratio : {0.9e-3, 0.999e-3, 1e-3, 1.001e-3, 1.1e-3, 2e-3}) {
    SCOPED_TRACE(ratio);
    // P0 = 0, P2 = (10, 0): B = 2 P1, M = P2 - 2 P1. Choose P1 = (5, h): |M| = 2h,
    // |B| = 2 sqrt(25 + h^2), so h / sqrt(25 + h^2) = ratio.
    const double h = 5 * ratio / std::sqrt(1 - ratio * ratio);
    ExpectArcLength({{0, 0}, {5, h}, {10, 0}});
    // The same ratio with the control point displaced along the chord too.
    ExpectArcLength({{0, 0}, {5.0 + 0.7 * h, 0.7 * h}, {10, 0}});
  }
}

// ---------------------------------------------------------------------------
// Curvature and MaxCurvature

TEST(QuadraticBezier, CurvatureMatchesIndependentFormula) {
  CurveGenerator gen(20);
  for (int i = 0; i < 300; ++i) {
    const QuadraticBezier c = gen.Random();
    const RefCurve r(c);
    for (double s : {0.0, 0.2, 0.5, 0.8, 1.0}) {
      const ld ref = r.Curvature(s);
      ASSERT_LE(std::fabs(c.Curvature(s) - ref), 1e-12L * ref + 1e-300L)
          << Str(c) << " s=" << s;
    }
  }
  // y = x^2 at its vertex: curvature 2.
  EXPECT_NEAR(QuadraticBezier({-1, 1}, {0, -1}, {1, 1}).Curvature(0.5), 2.0, 1e-14);
  // A straight curve has zero curvature.
  EXPECT_EQ(QuadraticBezier({0, 0}, {1, 1}, {2, 2}).Curvature(0.3), 0.0);
}

TEST(QuadraticBezier, MaxCurvatureMatchesDenseSampling) {
  CurveGenerator gen(21);
  for (int i = 0; i < 200; ++i) {
    const QuadraticBezier c = gen.Random();
    const RefCurve r(c);
    // Dense sampling in two levels: 20000 cells over [0, 1], then 20000
    // samples over the two cells around the best sample (sharp curves have a
    // narrow peak that the first level alone can miss by more than 1e-6).
    const int n = 20000;
    ld sampled = 0;
    int best_k = 0;
    for (int k = 0; k <= n; ++k) {
      const ld v = r.Curvature(ld(k) / n);
      if (v > sampled) {
        sampled = v;
        best_k = k;
      }
    }
    const ld lo = std::max<ld>(0, ld(best_k - 1) / n),
             hi = std::min<ld>(1, ld(best_k + 1) / n);
    for (int k = 0; k <= n; ++k)
      sampled = std::max(sampled, r.Curvature(lo + (hi - lo) * k / n));
    // Golden-section refinement of the maximum, for a tighter comparison.
    const ld refined = -RefMinimise([&](ld s) { return -r.Curvature(s); }, 2000);
    const double got = c.MaxCurvature();
    SCOPED_TRACE(Str(c));
    ASSERT_GE(got, static_cast<double>(std::max(sampled, refined)) * (1 - 1e-12));
    ASSERT_LE(std::fabs(got - sampled), 1e-6L * sampled);
    ASSERT_LE(std::fabs(got - refined), 1e-10L * refined);
  }
}

TEST(QuadraticBezier, MaxCurvatureOfVertexInsideAndOutside) {
  // y = x^2 over [-1, 1]: vertex inside, curvature 2.
  EXPECT_NEAR(QuadraticBezier({-1, 1}, {0, -1}, {1, 1}).MaxCurvature(), 2.0, 1e-14);
  // y = x^2 over [1, 3] (P1 = (2, 3), where the end tangents meet): vertex
  // outside, so the maximum is at x = 1: 2 / (1 + 4)^1.5.
  EXPECT_NEAR(QuadraticBezier({1, 1}, {2, 3}, {3, 9}).MaxCurvature(),
              2 / std::pow(5.0, 1.5), 1e-14);
}

TEST(QuadraticBezier, MaxCurvatureOfStraightCurveIsZero) {
  // Control point strictly inside the chord: straight, speed never zero.
  EXPECT_EQ(QuadraticBezier({0, 0}, {1, 1}, {2, 2}).MaxCurvature(), 0.0);
  EXPECT_EQ(QuadraticBezier({0, 0}, {0.3, 0}, {2, 0}).MaxCurvature(), 0.0);
  EXPECT_EQ(QuadraticBezier({0, 0}, {1.9, 0}, {2, 0}).MaxCurvature(), 0.0);
  // A single point.
  EXPECT_EQ(QuadraticBezier({1, 1}, {1, 1}, {1, 1}).MaxCurvature(), 0.0);
}

// Regression (once a bug in core/quadratic_bezier.cc, MaxCurvature): a straight curve
// whose control point coincides with an end point (zero speed at that end, but no
// reversal: the curve is the plain segment P0P2 and Curvature(s) is 0 everywhere) gives
// +inf, against the header's "0 for a straight curve". The speed is exactly 0
// at s* = 0 (or 1), |R' x R''| is 0, and the `mm == 0.0` condition sends it to
// +inf. The planner can return such a curve: in the theta = pi slice,
// rho = |L| / (4 R*) puts Q on S. Fixed in core; kept as a regression test.
TEST(QuadraticBezier, MaxCurvatureOfStraightCurveWithZeroSpeedEndIsZero) {
  EXPECT_EQ(QuadraticBezier({-3, 2}, {-3, 2}, {5, 2}).MaxCurvature(), 0.0);  // P1 = P0.
  EXPECT_EQ(QuadraticBezier({-3, 2}, {5, 2}, {5, 2}).MaxCurvature(), 0.0);   // P1 = P2.
  // Curvature agrees that the curve is straight.
  EXPECT_EQ(QuadraticBezier({-3, 2}, {-3, 2}, {5, 2}).Curvature(0.0), 0.0);
  EXPECT_EQ(QuadraticBezier({-3, 2}, {-3, 2}, {5, 2}).Curvature(0.5), 0.0);
}

// Regression (once a bug in core/quadratic_bezier.cc, MaxCurvature): the header promises
// +inf for a cusp. A collinear control point outside the chord makes the curve run past
// an end and reverse (R'(s*) = 0 with s* inside (0, 1)), but the computed
// speed at s* is a rounding residue (~1e-16) in most cases, and then
// 0 / tiny^3 = 0 is returned; only when the residue happens to be exactly 0
// (e.g. P0 (0,0), P1 (1.5,1.5), P2 (1,1)) is the answer +inf. So the same kind
// of curve reports 0 or +inf by rounding luck. Fixed in core; kept as a regression test.
TEST(QuadraticBezier, MaxCurvatureOfCollinearOvershootIsInfinite) {
  struct Case {
    Point2 p0, p1, p2;
  };
  const Case cases[] = {
      {{0, 0}, {2, 0}, {1, 0}}, {{0, 0}, {-1, 0}, {1, 0}},    {{0, 0}, {3, 0}, {1, 0}},
      {{0, 0}, {0, 2}, {0, 1}}, {{0, 0}, {1.5, 1.5}, {1, 1}}, {{-2, 1}, {-6, 1}, {4, 1}},
  };
  for (const Case& c : cases) {
    const QuadraticBezier q(c.p0, c.p1, c.p2);
    SCOPED_TRACE(Str(q));
    EXPECT_EQ(q.MaxCurvature(), std::numeric_limits<double>::infinity());
  }
}

// ---------------------------------------------------------------------------
// Intersects

// Brute-force classification of curve-segment contact. Returns +1 when the
// curve surely crosses the segment transversally away from its ends, -1 when
// the curve is surely more than 1e-6 away, 0 when ambiguous.
int RefContact(const QuadraticBezier& c, const Segment2& seg) {
  const RefCurve r(c);
  const LPoint a = L(seg.a), b = L(seg.b);
  const ld dx = b.x - a.x, dy = b.y - a.y, len = std::sqrt(dx * dx + dy * dy);
  const int n = 4000;
  auto side = [&](LPoint q) { return (dx * (q.y - a.y) - dy * (q.x - a.x)) / len; };
  auto along = [&](LPoint q) {
    return (dx * (q.x - a.x) + dy * (q.y - a.y)) / (len * len);
  };
  LPoint prev = r.At(0);
  for (int i = 1; i <= n; ++i) {
    const LPoint q = r.At(ld(i) / n);
    const ld f0 = side(prev), f1 = side(q);
    if (f0 * f1 < 0 && std::fabs(f0) > 1e-12L && std::fabs(f1) > 1e-12L) {
      const ld t0 = along(prev), t1 = along(q);
      const ld m = 1e-6L;
      if (t0 > m && t0 < 1 - m && t1 > m && t1 < 1 - m) return +1;
    }
    prev = q;
  }
  return RefDistanceToSegment(c, seg) > 1e-6L ? -1 : 0;
}

TEST(QuadraticBezier, IntersectsMatchesBruteForceOnRandomPairs) {
  CurveGenerator gen(30);
  int hits = 0, misses = 0;
  for (int i = 0; i < 3000; ++i) {
    QuadraticBezier c = gen.Random();
    switch (i % 8) {
      case 4:
        c = gen.NearlyStraight(1e-3);
        break;
      case 5:
        c = gen.NearlyStraight(1e-6);
        break;
      case 6:
        c = gen.Straight();
        break;
      case 7:
        c = gen.Overshoot(i % 16 == 7);
        break;
      default:
        break;
    }
    // A segment through a point near the curve, so that both outcomes occur.
    std::uniform_real_distribution<double> s(0, 1), off(-3, 3),
        ang(0, 2 * std::numbers::pi);
    const Point2 near = c.Eval(s(gen.rng())) + Point2{off(gen.rng()), off(gen.rng())};
    const double a = ang(gen.rng()), len = 0.5 + 5 * s(gen.rng()), t = s(gen.rng());
    const Point2 dir{std::cos(a), std::sin(a)};
    const Segment2 seg{near - (t * len) * dir, near + ((1 - t) * len) * dir};
    const int ref = RefContact(c, seg);
    if (ref == 0) continue;
    (ref > 0 ? hits : misses)++;
    ASSERT_EQ(c.Intersects(seg), ref > 0)
        << "iteration " << i << " " << Str(c) << " " << Str(seg);
    ASSERT_EQ(c.Intersects({seg.b, seg.a}), ref > 0) << "reversed, iteration " << i;
  }
  EXPECT_GT(hits, 400);
  EXPECT_GT(misses, 400);
}

TEST(QuadraticBezier, IntersectsHandCases) {
  const QuadraticBezier arch({0, 0}, {1, 2}, {2, 0});  // Apex (1, 1).
  struct Case {
    const char* name;
    Segment2 seg;
    bool hit;
  };
  const Case cases[] = {
      {"vertical through apex", {{1, -1}, {1, 3}}, true},
      {"below the chord", {{-1, -0.5}, {3, -0.5}}, false},
      {"crossing both arms", {{-1, 0.5}, {3, 0.5}}, true},
      {"above the apex", {{-1, 1.5}, {3, 1.5}}, false},
      {"tangent at apex (touching counts)", {{0, 1}, {2, 1}}, true},
      {"ending exactly on the curve", {{1, 3}, {1, 1}}, true},
      {"containing an end point", {{-1, 0}, {0.5, 0}}, true},
      {"inside the arch", {{0.8, 0.2}, {1.2, 0.4}}, false},
      {"short, between curve and chord", {{0.9, 0.9}, {1.1, 0.9}}, false},
      {"beyond the end, on the tangent line", {{-2, -4}, {-1, -2}}, false},
      {"on the tangent line through an end", {{-1, -2}, {0, 0}}, true},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.name);
    EXPECT_EQ(arch.Intersects(c.seg), c.hit);
  }
}

TEST(QuadraticBezier, IntersectsStraightAndCollinearCurves) {
  // The curve on the x axis from 0 out to 4/3 and back to 1.
  const QuadraticBezier over({0, 0}, {2, 0}, {1, 0});
  EXPECT_TRUE(over.Intersects({{1.2, 0}, {2, 0}})) << "overlap only in the overshoot";
  EXPECT_FALSE(over.Intersects({{1.4, 0}, {2, 0}})) << "beyond the overshoot";
  EXPECT_TRUE(over.Intersects({{1.25, -1}, {1.25, 1}})) << "crossing the overshoot";
  EXPECT_FALSE(over.Intersects({{1.5, -1}, {1.5, 1}}));
  EXPECT_TRUE(over.Intersects({{-1, 0}, {0, 0}})) << "touching the start";
  EXPECT_FALSE(over.Intersects({{-1, 0}, {-0.1, 0}}));
  EXPECT_FALSE(over.Intersects({{0, 1}, {1, 1}})) << "parallel";
  const QuadraticBezier straight({0, 0}, {1, 1}, {2, 2});
  EXPECT_TRUE(straight.Intersects({{0, 2}, {2, 0}}));
  EXPECT_TRUE(straight.Intersects({{2, 2}, {3, 3}})) << "collinear, touching the end";
  EXPECT_FALSE(straight.Intersects({{2.5, 2.5}, {3, 3}})) << "collinear, disjoint";
}

// ---------------------------------------------------------------------------
// DistanceToPoint, DistanceToSegment

QuadraticBezier MixedCurve(CurveGenerator& gen, int i) {
  switch (i % 6) {
    case 0:
      return gen.NearlyStraight(1e-6);
    case 1:
      return gen.Straight();
    case 2:
      return gen.Overshoot(i % 4 == 2);
    default:
      return gen.Random();
  }
}

TEST(QuadraticBezier, DistanceToPointMatchesBruteForce) {
  CurveGenerator gen(40);
  for (int i = 0; i < 600; ++i) {
    const QuadraticBezier c = MixedCurve(gen, i);
    const Point2 p = i % 2 == 0 ? gen.RandomPoint()
                                : c.Eval(0.5) + 0.1 * (gen.RandomPoint() - Point2{0, 0});
    const ld ref = RefDistanceToPoint(c, p);
    double s_at = -1;
    const double got = c.DistanceToPoint(p, &s_at);
    SCOPED_TRACE(absl::StrCat("iteration ", i, " ", Str(c)));
    ASSERT_LE(std::fabs(got - ref), 1e-9L) << "got " << got << " ref " << double(ref);
    ASSERT_LE(got, ref + 1e-12L) << "larger than an attained distance: unsafe";
    ASSERT_GE(s_at, 0.0);
    ASSERT_LE(s_at, 1.0);
    EXPECT_NEAR(Norm(c.Eval(s_at) - p), got, 1e-12);
  }
}

TEST(QuadraticBezier, DistanceToPointNearTheEvoluteMatchesBruteForce) {
  // At a centre of curvature the distance cubic has a double root (a triple
  // one at the vertex's); points just off it have two nearly equal roots.
  CurveGenerator gen(41);
  std::uniform_real_distribution<double> s01(0, 1);
  for (int i = 0; i < 400; ++i) {
    const QuadraticBezier c = gen.Random();
    const RefCurve r(c);
    const ld s0 = i % 10 == 0 ? 0.0L : (i % 10 == 1 ? 1.0L : ld(s01(gen.rng())));
    const LPoint q = r.At(s0), d = r.D1(s0), dd = r.D2();
    const ld cross = d.x * dd.y - d.y * dd.x;
    if (std::fabs(cross) < 1e-6L) continue;
    const ld sp2 = d.x * d.x + d.y * d.y;
    // Centre of curvature: R + (|R'|^2 / (R' x R'')) perp(R').
    const ld k = sp2 / cross;
    for (ld eps : {0.0L, 1e-9L, -1e-9L, 1e-6L, -1e-6L}) {
      const ld f = k * (1 + eps);
      const Point2 p{static_cast<double>(q.x - f * d.y),
                     static_cast<double>(q.y + f * d.x)};
      const ld ref = RefDistanceToPoint(c, p);
      const double got = c.DistanceToPoint(p);
      SCOPED_TRACE(
          absl::StrCat("iteration ", i, " eps ", static_cast<double>(eps), " ", Str(c)));
      ASSERT_LE(std::fabs(got - ref), 1e-9L) << "got " << got << " ref " << double(ref);
      ASSERT_LE(got, ref + 1e-12L) << "larger than an attained distance: unsafe";
    }
  }
}

TEST(QuadraticBezier, DistanceToPointOnTheAxisOfASharpParabola) {
  // y = x^2 over [-1, 1]; points on the axis above the centre of curvature
  // (0, 1/2) have two symmetric nearest points, below it the vertex. At
  // (0, 1/2) itself the distance cubic has a triple root.
  const QuadraticBezier c({-1, 1}, {0, -1}, {1, 1});
  for (double y : {-1.0, 0.0, 0.25, 0.5, 0.5 + 1e-9, 0.75, 1.0, 1.5, 2.0, 5.0}) {
    SCOPED_TRACE(y);
    const ld ref = RefDistanceToPoint(c, {0, y});
    // Closed form: d^2 = x^2 + (x^2 - y)^2 is stationary at x = 0 and at
    // x^2 = y - 1/2 (d^2 = y - 1/4); beyond x^2 = 1 the ends are nearest.
    double exact = std::abs(y);
    if (y > 0.5) {
      exact = y - 0.5 <= 1.0 ? std::sqrt(y - 0.25) : std::sqrt(1 + (1 - y) * (1 - y));
    }
    EXPECT_NEAR(static_cast<double>(ref), exact, 1e-12);
    EXPECT_NEAR(c.DistanceToPoint({0, y}), exact, 1e-12);
  }
}

TEST(QuadraticBezier, DistanceToSegmentMatchesBruteForce) {
  CurveGenerator gen(50);
  std::uniform_real_distribution<double> s01(0, 1), off(-2, 2);
  int touching = 0;
  for (int i = 0; i < 600; ++i) {
    const QuadraticBezier c = MixedCurve(gen, i);
    Segment2 seg;
    if (i % 3 == 0) {
      seg = {gen.RandomPoint(), gen.RandomPoint()};
    } else {
      const Point2 near = c.Eval(s01(gen.rng())) + Point2{off(gen.rng()), off(gen.rng())};
      seg = {near, near + Point2{off(gen.rng()), off(gen.rng())}};
    }
    const ld ref = RefDistanceToSegment(c, seg);
    const double got = c.DistanceToSegment(seg);
    if (got == 0.0) ++touching;
    SCOPED_TRACE(absl::StrCat("iteration ", i, " ", Str(c), " ", Str(seg)));
    ASSERT_LE(std::fabs(got - ref), 1e-9L) << "got " << got << " ref " << double(ref);
    ASSERT_LE(got, ref + 1e-12L) << "larger than an attained distance: unsafe";
    ASSERT_NEAR(c.DistanceToSegment({seg.b, seg.a}), got, 1e-12) << "reversed segment";
  }
  EXPECT_GT(touching, 20);
}

TEST(QuadraticBezier, DistanceToSegmentHandCases) {
  const QuadraticBezier arch({0, 0}, {1, 2}, {2, 0});  // Apex (1, 1).
  EXPECT_NEAR(arch.DistanceToSegment({{-1, 1.5}, {3, 1.5}}), 0.5, 1e-15)
      << "tangent parallel";
  EXPECT_NEAR(arch.DistanceToSegment({{3, 0}, {4, 0}}), 1.0, 1e-15) << "curve end";
  EXPECT_NEAR(arch.DistanceToSegment({{1, 1.25}, {1, 3}}), 0.25, 1e-15) << "segment end";
  EXPECT_EQ(arch.DistanceToSegment({{1, 0}, {1, 3}}), 0.0) << "crossing";
  EXPECT_EQ(arch.DistanceToSegment({{0, 1}, {2, 1}}), 0.0) << "touching";
  // Parallel to a straight curve.
  EXPECT_NEAR(
      QuadraticBezier({0, 0}, {1, 0}, {2, 0}).DistanceToSegment({{0.5, 2}, {1.5, 2}}),
      2.0, 1e-15);
}

// Finding F1 (docs/reliability.md): a curve and segment in tiny units (or
// huge ones) answer as their unit-sized originals, scaled. Scaling by a power
// of two is exact, so lengths and distances scale exactly up to rounding in
// the final step, and yes/no answers are identical.
TEST(QuadraticBezier, TinyAndHugeUnitsGiveTheScaledAnswers) {
  CurveGenerator gen(77);
  for (int i = 0; i < 200; ++i) {
    const QuadraticBezier c = MixedCurve(gen, i);
    const Segment2 seg{gen.RandomPoint(), gen.RandomPoint()};
    const Point2 p = gen.RandomPoint();
    for (const int e : {-1000, -700, -300, 300, 700}) {
      SCOPED_TRACE(absl::StrCat("iteration ", i, " 2^", e, " ", Str(c), " ", Str(seg)));
      auto sc = [e](Point2 q) { return Point2{std::ldexp(q.x, e), std::ldexp(q.y, e)}; };
      const QuadraticBezier t(sc(c.p0()), sc(c.p1()), sc(c.p2()));
      const Segment2 ts{sc(seg.a), sc(seg.b)};
      const double k = std::ldexp(1.0, e);
      ASSERT_EQ(t.Intersects(ts), c.Intersects(seg));
      const double d = c.DistanceToSegment(seg);
      EXPECT_NEAR(t.DistanceToSegment(ts) / k, d, 1e-12 * (1 + d));
      const double dp = c.DistanceToPoint(p);
      EXPECT_NEAR(t.DistanceToPoint(sc(p)) / k, dp, 1e-12 * (1 + dp));
      const double len = c.ArcLength();
      EXPECT_NEAR(t.ArcLength() / k, len, 1e-12 * len);
      const double kappa = c.MaxCurvature();
      if (std::isfinite(kappa)) {
        EXPECT_NEAR(t.MaxCurvature() * k, kappa, 1e-9 * kappa);
      } else {
        EXPECT_EQ(t.MaxCurvature(), kappa);
      }
    }
  }
}

// The reproducers of tests/fuzz/regressions/fuzz_bezier_segment/f1_*.
TEST(QuadraticBezier, SubnormalDifferencesFoundByTheFuzzer) {
  // A segment whose y extent is subnormal, 7e-9 below a short curve: it does
  // not intersect.
  const QuadraticBezier c({7.0415291131710959e-09, 7.0415291131711472e-09},
                          {7.0415288217376032e-09, 7.0415291131711472e-09},
                          {4.7293724492357022e-10, 7.0415291131711472e-09});
  EXPECT_FALSE(c.Intersects({{1, 5.3049897837338812e-315}, {0, 0}}));
  EXPECT_GT(c.DistanceToSegment({{1, 5.3049897837338812e-315}, {0, 0}}), 7e-9);
  // A curve of extent 1e-135 and a segment of that length 1 away.
  const QuadraticBezier tiny({1.3758210268297398e-135, 1.3758210268297396e-135}, {0, 0},
                             {0, 0});
  EXPECT_FALSE(tiny.Intersects({{-1, 0}, {-1, 1.3758210268297396e-135}}));
  EXPECT_NEAR(tiny.DistanceToSegment({{-1, 0}, {-1, 1.3758210268297396e-135}}), 1.0,
              1e-15);
  // Subnormal curves: a finite length, between chord and control polygon.
  const QuadraticBezier sub({1, 0}, {1, -1.2598673968951787e-321},
                            {1, 1.2598673968951787e-321});
  EXPECT_TRUE(std::isfinite(sub.ArcLength()));
  EXPECT_GE(sub.ArcLength(), 1.2598673968951787e-321);
  EXPECT_LE(sub.ArcLength(), 3 * 1.2598673968951787e-321);
  const QuadraticBezier sub2({3.1620201333839779e-322, 0}, {0, 0}, {0, 0});
  EXPECT_EQ(sub2.ArcLength(), 3.1620201333839779e-322);
}

}  // namespace
}  // namespace parapath
