// Tests of core/polynomial.h: real roots of quadratics and cubics. Expected
// roots are chosen first and the coefficients built from them (exactly, where
// the roots are small integers or dyadic), so the reference shares nothing
// with the solver.

#include "core/polynomial.h"

#include <algorithm>
#include <cmath>
#include <random>
#include <string>
#include <vector>

#include "absl/strings/str_cat.h"
#include "gtest/gtest.h"

namespace parapath {
namespace {

std::vector<double> Quadratic(double a, double b, double c) {
  double r[2] = {std::nan(""), std::nan("")};
  const int n = SolveQuadratic(a, b, c, r);
  EXPECT_GE(n, 0);
  EXPECT_LE(n, 2);
  return std::vector<double>(r, r + std::clamp(n, 0, 2));
}

std::vector<double> Cubic(double a, double b, double c, double d) {
  double r[3] = {std::nan(""), std::nan(""), std::nan("")};
  const int n = SolveCubic(a, b, c, d, r);
  EXPECT_GE(n, 0);
  EXPECT_LE(n, 3);
  return std::vector<double>(r, r + std::clamp(n, 0, 3));
}

std::string Str(const std::vector<double>& v) {
  std::string out = "{";
  for (double x : v) absl::StrAppend(&out, " ", x);
  return out + " }";
}

// Every returned root is within tol of an expected one and every expected
// root is within tol of a returned one (a double root may come back once or
// twice). Roots ascend.
void ExpectRootsNear(const std::vector<double>& got, const std::vector<double>& expected,
                     double tol) {
  SCOPED_TRACE(absl::StrCat("got ", Str(got), " expected ", Str(expected)));
  EXPECT_TRUE(std::is_sorted(got.begin(), got.end()));
  for (double g : got) {
    double best = INFINITY;
    for (double e : expected) best = std::min(best, std::abs(g - e));
    EXPECT_LE(best, tol) << "spurious root " << g;
  }
  for (double e : expected) {
    double best = INFINITY;
    for (double g : got) best = std::min(best, std::abs(g - e));
    EXPECT_LE(best, tol) << "missing root " << e;
  }
}

// ---------------------------------------------------------------------------
// SolveQuadratic

TEST(SolveQuadratic, TwoDistinctRootsAscending) {
  struct Case {
    double a, b, c;
    std::vector<double> roots;
  };
  const Case cases[] = {
      {1, -3, 2, {1, 2}},   // (x-1)(x-2)
      {1, 3, 2, {-2, -1}},  // (x+1)(x+2)
      {-1, 3, -2, {1, 2}},  // Negative leading coefficient.
      {2, 0, -8, {-2, 2}},  // b = 0.
      {1, -1, 0, {0, 1}},   // c = 0: a root at 0.
      {4, -4, -3, {-0.5, 1.5}},
      {1e-8, -3e-8, 2e-8, {1, 2}},  // Tiny but proper coefficients.
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(absl::StrCat(c.a, " ", c.b, " ", c.c));
    const std::vector<double> r = Quadratic(c.a, c.b, c.c);
    ASSERT_EQ(r.size(), 2u);
    EXPECT_NEAR(r[0], c.roots[0], 1e-15);
    EXPECT_NEAR(r[1], c.roots[1], 1e-15);
  }
}

TEST(SolveQuadratic, DoubleRoot) {
  // (x - 1.5)^2 = x^2 - 3x + 2.25 and 4 (x + 0.25)^2 = 4x^2 + 2x + 0.25: exact.
  ExpectRootsNear(Quadratic(1, -3, 2.25), {1.5}, 0.0);
  ExpectRootsNear(Quadratic(4, 2, 0.25), {-0.25}, 0.0);
  EXPECT_GE(Quadratic(1, -3, 2.25).size(), 1u);
}

TEST(SolveQuadratic, NoRealRoots) {
  EXPECT_TRUE(Quadratic(1, 0, 1).empty());
  EXPECT_TRUE(Quadratic(1, 1, 1).empty());
  EXPECT_TRUE(Quadratic(-2, 1, -1).empty());
}

TEST(SolveQuadratic, LinearCase) {
  std::vector<double> r = Quadratic(0, 2, -3);
  ASSERT_EQ(r.size(), 1u);
  EXPECT_EQ(r[0], 1.5);
  r = Quadratic(0, -4, 0);
  ASSERT_EQ(r.size(), 1u);
  EXPECT_EQ(r[0], 0.0);
  EXPECT_TRUE(Quadratic(0, 0, 1).empty()) << "constant non-zero: no root";
  EXPECT_TRUE(Quadratic(0, 0, 0).empty()) << "all zero: documented as 0 roots";
}

TEST(SolveQuadratic, CancellationSmallRootIsAccurate) {
  // x^2 - 1e8 x + 1: roots 1e8 - 1e-8 - ... and 1e-8 + 1e-24 + 2e-40 + ...
  // The naive formula loses the small root entirely.
  struct Case {
    double b;
    double small;  // Small root to 1e-17 relative: 1/b + 1/b^3.
  };
  const Case cases[] = {{-1e8, 1e-8 + 1e-24}, {1e8, -(1e-8 + 1e-24)}, {-1e12, 1e-12}};
  for (const Case& c : cases) {
    SCOPED_TRACE(c.b);
    const std::vector<double> r = Quadratic(1, c.b, 1);
    ASSERT_EQ(r.size(), 2u);
    const double small = c.b < 0 ? r[0] : r[1];
    const double large = c.b < 0 ? r[1] : r[0];
    EXPECT_LE(std::abs(small - c.small), 1e-15 * std::abs(c.small)) << small;
    EXPECT_LE(std::abs(large + c.b), 1e-15 * std::abs(c.b)) << large;
  }
}

TEST(SolveQuadratic, RandomRootPairsRecovered) {
  std::mt19937_64 rng(42);
  std::uniform_real_distribution<double> u(-100, 100);
  std::uniform_real_distribution<double> scale(0.01, 100);
  for (int i = 0; i < 2000; ++i) {
    const double r1 = u(rng), r2 = u(rng), k = scale(rng);
    // k (x - r1)(x - r2) in long double, then rounded.
    const long double a = k;
    const long double b =
        -static_cast<long double>(k) * (static_cast<long double>(r1) + r2);
    const long double c = static_cast<long double>(k) * r1 * r2;
    const std::vector<double> r =
        Quadratic(static_cast<double>(a), static_cast<double>(b), static_cast<double>(c));
    ASSERT_EQ(r.size(), 2u) << i;
    const double lo = std::min(r1, r2), hi = std::max(r1, r2);
    // Conditioning: the error grows as (root scale)^2 / separation.
    const double tol = 1e-13 * (1 + std::max(std::abs(lo), std::abs(hi))) *
                       (1 + 100.0 / std::max(hi - lo, 1e-3));
    EXPECT_NEAR(r[0], lo, tol) << i;
    EXPECT_NEAR(r[1], hi, tol) << i;
  }
}

// ---------------------------------------------------------------------------
// SolveCubic

TEST(SolveCubic, ThreeDistinctRealRoots) {
  struct Case {
    double a, b, c, d;
    std::vector<double> roots;
  };
  const Case cases[] = {
      {1, -6, 11, -6, {1, 2, 3}},       // (x-1)(x-2)(x-3)
      {2, 0, -2, 0, {-1, 0, 1}},        // 2x(x^2-1)
      {-1, 0, 7, 6, {-2, -1, 3}},       // -(x+1)(x+2)(x-3)
      {1, 0, -1e6, 0, {-1e3, 0, 1e3}},  // Wide spread.
      {4, 0, -1, 0, {-0.5, 0, 0.5}},
  };
  for (size_t i = 0; i < std::size(cases); ++i) {
    const Case& c = cases[i];
    SCOPED_TRACE(i);
    const std::vector<double> r = Cubic(c.a, c.b, c.c, c.d);
    ASSERT_EQ(r.size(), 3u) << Str(r);
    for (int k = 0; k < 3; ++k) {
      EXPECT_NEAR(r[k], c.roots[k], 1e-12 * (1 + std::abs(c.roots[k])));
    }
  }
}

TEST(SolveCubic, OneRealRoot) {
  // (x - 2)(x^2 + 1) = x^3 - 2x^2 + x - 2.
  ExpectRootsNear(Cubic(1, -2, 1, -2), {2}, 1e-14);
  EXPECT_EQ(Cubic(1, -2, 1, -2).size(), 1u);
  // x^3 + 1: root -1.
  ExpectRootsNear(Cubic(1, 0, 0, 1), {-1}, 1e-15);
  EXPECT_EQ(Cubic(1, 0, 0, 1).size(), 1u);
  // 3 (x + 0.5)(x^2 + 2x + 5).
  ExpectRootsNear(Cubic(3, 7.5, 18, 7.5), {-0.5}, 1e-14);
}

// (x - r)^2 (x - q) with small integers: exact coefficients.
struct DoubleRootCase {
  int r;  // Double root.
  int q;  // Simple root.
};
std::vector<DoubleRootCase> SmallIntegerDoubleRoots() {
  std::vector<DoubleRootCase> out;
  for (int r = -6; r <= 6; ++r) {
    for (int q = -6; q <= 6; ++q) {
      if (r != q) out.push_back({r, q});
    }
  }
  return out;
}
std::vector<double> CubicOf(const DoubleRootCase& c) {
  const double r = c.r, q = c.q;
  return Cubic(1, -(2 * r + q), r * r + 2 * r * q, -r * r * q);
}

TEST(SolveCubic, DoubleRootCubicKeepsItsSimpleRootAndReturnsOnlyRoots) {
  for (const DoubleRootCase& c : SmallIntegerDoubleRoots()) {
    SCOPED_TRACE(absl::StrCat("(x - ", c.r, ")^2 (x - ", c.q, ")"));
    const std::vector<double> r = CubicOf(c);
    EXPECT_TRUE(std::is_sorted(r.begin(), r.end()));
    bool simple_found = false;
    for (double x : r) {
      // A double root is ill-conditioned (error ~ sqrt(eps)); the simple
      // root is not.
      const bool near_double = std::abs(x - c.r) <= 1e-7 * (1 + std::abs(c.r));
      const bool near_simple = std::abs(x - c.q) <= 1e-12 * (1 + std::abs(c.q));
      EXPECT_TRUE(near_double || near_simple) << "spurious root " << x;
      simple_found = simple_found || near_simple;
    }
    EXPECT_TRUE(simple_found);
  }
}

// Regression (once a bug in core/polynomial.cc, SolveCubic): the double root of a cubic
// with exact coefficients is lost in about a third of these cases. Minimal repro:
// SolveCubic(1, -4, 5, -2) = (x - 1)^2 (x - 2) returns only {2}. p / 3 is
// not exact, so the discriminant (Q/2)^2 + (P/3)^3, exactly 0, comes out as
// +1.6e-17 and the one-real-root branch runs. The discriminant needs a
// tolerance relative to the size of its terms (then the trigonometric branch,
// with the argument of acos clamped, and the Newton polish give both roots).
// Fixed in core; kept as a regression test.
TEST(SolveCubic, DoubleRootIsReported) {
  ExpectRootsNear(Cubic(1, -4, 5, -2), {1, 2}, 1e-7);  // The minimal repro.
  for (const DoubleRootCase& c : SmallIntegerDoubleRoots()) {
    SCOPED_TRACE(absl::StrCat("(x - ", c.r, ")^2 (x - ", c.q, ")"));
    ExpectRootsNear(CubicOf(c), {static_cast<double>(c.q), static_cast<double>(c.r)},
                    1e-7 * (1 + std::abs(c.r)));
  }
  // A few with non-integer roots.
  ExpectRootsNear(Cubic(8, -4, -2, 1), {-0.5, 0.5}, 1e-7);  // (2x-1)^2 (2x+1)
  ExpectRootsNear(Cubic(1, -3, 0, 0), {0, 3}, 1e-7);        // x^2 (x-3)
}

TEST(SolveCubic, TripleRoot) {
  // (x - 2)^3 = x^3 - 6x^2 + 12x - 8: exact coefficients.
  ExpectRootsNear(Cubic(1, -6, 12, -8), {2}, 1e-12);
  ExpectRootsNear(Cubic(1, 0, 0, 0), {0}, 0.0);
  // (x - 0.75)^3 = x^3 - 2.25 x^2 + 1.6875 x - 0.421875: exact in binary; the
  // root is ill-conditioned (cbrt(eps)), so 1e-5.
  ExpectRootsNear(Cubic(1, -2.25, 1.6875, -0.421875), {0.75}, 1e-5);
  ExpectRootsNear(Cubic(-2, 4.5, -3.375, 0.84375), {0.75}, 1e-5);
}

TEST(SolveCubic, NearQuadraticLeadingCoefficient) {
  // 1e-14 x^3 + x^2 - 3x + 2: the two moderate roots are those of the
  // quadratic, moved by about 1e-14; the third root is near -1e14, far
  // outside any range the planner uses. The header says the equation is then
  // treated as the quadratic it nearly is.
  const std::vector<double> r = Cubic(1e-14, 1, -3, 2);
  ASSERT_GE(r.size(), 2u) << Str(r);
  std::vector<double> moderate;
  for (double x : r) {
    if (std::abs(x) < 1e6) moderate.push_back(x);
  }
  // True roots near 1 and 2 to first order: x = x0 - a x0^3 / q'(x0).
  ExpectRootsNear(moderate, {1 + 1e-14, 2 - 8e-14}, 1e-13);
  // Every returned root is a root of the cubic (small residual).
  for (double x : r) {
    const long double xl = x;
    const long double f = ((1e-14L * xl + 1) * xl - 3) * xl + 2;
    EXPECT_LT(std::fabs(static_cast<double>(f)), 1e-12) << x;
  }
}

TEST(SolveCubic, SmallLeadingCoefficientAboveTheQuadraticCutoff) {
  // a = 1e-6 is too large to drop; the roots near 1 and 2 must still be
  // accurate even though the monic form has huge coefficients.
  const double a = 1e-6;
  const std::vector<double> r = Cubic(a, 1, -3, 2);
  std::vector<double> moderate;
  for (double x : r) {
    if (std::abs(x) < 1e3) moderate.push_back(x);
  }
  // Reference: Newton in long double from the quadratic roots.
  std::vector<double> expected;
  for (long double x : {1.0L, 2.0L}) {
    for (int k = 0; k < 50; ++k) {
      const long double f = ((a * x + 1) * x - 3) * x + 2;
      const long double df = (3 * a * x + 2) * x - 3;
      x -= f / df;
    }
    expected.push_back(static_cast<double>(x));
  }
  ExpectRootsNear(moderate, expected, 1e-12);
}

// Monic cubic with the given roots, coefficients in long double then rounded.
std::vector<double> CubicFromRoots(double r0, double r1, double r2) {
  const long double a = r0, b = r1, c = r2;
  return Cubic(1, static_cast<double>(-(a + b + c)),
               static_cast<double>(a * b + a * c + b * c),
               static_cast<double>(-a * b * c));
}

// Roots of very different sizes are each well conditioned (a moderate root
// r of (x - r)(x - R)(x - r') moves by about eps |r| when the coefficients
// are rounded), so each must come back to near full relative accuracy.
TEST(SolveCubic, WidelySpreadRootsUpTo1e7) {
  struct Case {
    double r[3];
  };
  const Case cases[] = {
      {{1e-3, 1, 1e3}}, {{0.25, 0.5, 1e4}},  {{1e-6, 1, 1e6}},
      {{0.5, 1, 1e7}},  {{-1e7, 0.5, 0.75}},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(absl::StrCat(c.r[0], " ", c.r[1], " ", c.r[2]));
    const std::vector<double> got = CubicFromRoots(c.r[0], c.r[1], c.r[2]);
    ASSERT_EQ(got.size(), 3u) << Str(got);
    for (int k = 0; k < 3; ++k) {
      EXPECT_NEAR(got[k], c.r[k], 1e-12 * std::max(1.0, std::abs(c.r[k])));
    }
  }
}

// Regression (once a bug in core/polynomial.cc, SolveCubic): with one root much larger
// than the others (spread >= ~1e8), the trigonometric form loses the moderate roots (acos
// near +-1 amplifies rounding by 1 / sqrt(eps), times the root scale) and the three
// Newton steps of PolishCubicRoot are not enough to recover them. Minimal repro: the
// roots of (x - 0.1)(x - 0.2)(x - 1e9), i.e. SolveCubic(1, -1000000000.3, 300000000.02,
// -20000000), come back as 0.1499997 and 0.1500002 (errors of 0.05), though each is
// conditioned to ~1e-16. Also (x - 1e-8)(x - 1)(x - 1e8) gives -4e-9 and 1.000000014.
// Newton iterated to convergence (or deflation by the large root) fixes it. In
// DistanceToPoint such cubics arise only for points near the evolute of a nearly straight
// curve, where the distance is flat, so no distance error was observed.
// Fixed in core; kept as a regression test.
TEST(SolveCubic, WidelySpreadRootsBeyond1e8) {
  struct Case {
    double r[3];
  };
  const Case cases[] = {{{0.1, 0.2, 1e9}}, {{1e-8, 1, 1e8}}, {{0.5, 1, 1e8}}};
  for (const Case& c : cases) {
    SCOPED_TRACE(absl::StrCat(c.r[0], " ", c.r[1], " ", c.r[2]));
    const std::vector<double> got = CubicFromRoots(c.r[0], c.r[1], c.r[2]);
    ASSERT_EQ(got.size(), 3u) << Str(got);
    for (int k = 0; k < 3; ++k) {
      EXPECT_NEAR(got[k], c.r[k], 1e-9 * std::max(1.0, std::abs(c.r[k])));
    }
  }
}

TEST(SolveCubic, ZeroLeadingCoefficientIsQuadratic) {
  ExpectRootsNear(Cubic(0, 1, -3, 2), {1, 2}, 1e-15);
  ExpectRootsNear(Cubic(0, 0, 2, -1), {0.5}, 1e-15);
  EXPECT_TRUE(Cubic(0, 1, 0, 1).empty());
}

TEST(SolveCubic, RandomCubicsFromKnownThreeRealRoots) {
  std::mt19937_64 rng(314159);
  std::uniform_real_distribution<double> u(-5, 5);
  std::uniform_real_distribution<double> scale(0.1, 10);
  std::uniform_int_distribution<int> sign(0, 1);
  int tested = 0;
  for (int i = 0; tested < 3000; ++i) {
    double r[3] = {u(rng), u(rng), u(rng)};
    std::sort(r, r + 3);
    // Well separated roots: the condition number stays moderate.
    if (r[1] - r[0] < 0.05 || r[2] - r[1] < 0.05) continue;
    ++tested;
    const long double k = scale(rng) * (sign(rng) ? 1 : -1);
    const long double a = k;
    const long double b = -k * (static_cast<long double>(r[0]) + r[1] + r[2]);
    const long double c = k * (static_cast<long double>(r[0]) * r[1] +
                               static_cast<long double>(r[0]) * r[2] +
                               static_cast<long double>(r[1]) * r[2]);
    const long double d = -k * static_cast<long double>(r[0]) * r[1] * r[2];
    const std::vector<double> got = Cubic(static_cast<double>(a), static_cast<double>(b),
                                          static_cast<double>(c), static_cast<double>(d));
    ASSERT_EQ(got.size(), 3u) << "iteration " << i << " " << Str(got);
    for (int j = 0; j < 3; ++j) {
      ASSERT_NEAR(got[j], r[j], 1e-9) << "iteration " << i << " root " << j;
    }
  }
}

TEST(SolveCubic, RandomCubicsFromOneRealRootAndAComplexPair) {
  std::mt19937_64 rng(271828);
  std::uniform_real_distribution<double> u(-5, 5);
  std::uniform_real_distribution<double> im(0.05, 5);
  for (int i = 0; i < 3000; ++i) {
    // k (x - r)((x - p)^2 + q^2).
    const long double r = u(rng), p = u(rng), q = im(rng), k = u(rng) + 5.5;
    const long double a = k;
    const long double b = k * (-2 * p - r);
    const long double c = k * (p * p + q * q + 2 * p * r);
    const long double d = -k * r * (p * p + q * q);
    const std::vector<double> got = Cubic(static_cast<double>(a), static_cast<double>(b),
                                          static_cast<double>(c), static_cast<double>(d));
    ASSERT_EQ(got.size(), 1u) << "iteration " << i << " " << Str(got);
    ASSERT_NEAR(got[0], static_cast<double>(r), 1e-9) << "iteration " << i;
  }
}

// Finding F1 (docs/reliability.md): coefficients around 1e-160 used to give a
// discriminant of exactly 0 (b^2 and 4ac underflow) and a spurious double
// root. Scaling every coefficient by one power of two changes no root.
TEST(SolveQuadratic, TinyAndHugeCoefficientsGiveTheSameRoots) {
  struct Case {
    double a, b, c;
  };
  const Case cases[] = {{1, -3, 2}, {1, 0, 1}, {2, 1, -1}, {0, 2, -1}, {1, -2, 1}};
  for (const Case& c : cases) {
    double expected[2];
    const int n = SolveQuadratic(c.a, c.b, c.c, expected);
    for (const int e : {-1070, -900, -530, -300, 300, 900}) {
      SCOPED_TRACE(testing::Message() << c.a << " " << c.b << " " << c.c << " * 2^" << e);
      double r[2];
      ASSERT_EQ(
          SolveQuadratic(std::ldexp(c.a, e), std::ldexp(c.b, e), std::ldexp(c.c, e), r),
          n);
      for (int i = 0; i < n; ++i) EXPECT_EQ(r[i], expected[i]);
    }
  }
}

// The cases found by fuzz_bezier_segment: a x^2 + a x + c with a tiny against
// c (subnormal in the first) has no real root, not a double root at -1/2.
TEST(SolveQuadratic, RelativelyTinyLeadingCoefficientsHaveNoSpuriousRoot) {
  double r[2];
  EXPECT_EQ(SolveQuadratic(5e-323, 5e-323, 7e-9, r), 0);
  EXPECT_EQ(SolveQuadratic(1.9e-270, 1.9e-270, 1.4e-135, r), 0);
}

}  // namespace
}  // namespace parapath
