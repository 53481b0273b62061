#include "core/polynomial.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

namespace parapath {
namespace {

double PolishCubicRoot(double a, double b, double c, double d, double x) {
  for (int iter = 0; iter < 8; ++iter) {
    const double f = ((a * x + b) * x + c) * x + d;
    const double df = (3.0 * a * x + 2.0 * b) * x + c;
    if (df == 0.0 || !std::isfinite(f)) break;
    const double step = f / df;
    if (!std::isfinite(step)) break;
    const double next = x - step;
    // Keep the step only when it does not make the residual worse.
    const double f_next = ((a * next + b) * next + c) * next + d;
    if (std::abs(f_next) > std::abs(f)) break;
    x = next;
    if (step == 0.0) break;
  }
  return x;
}

}  // namespace

int SolveQuadratic(double a, double b, double c, double roots[2]) {
  // The roots do not change when every coefficient is multiplied by the same
  // power of two, and that scaling is exact: bring the largest coefficient
  // into [1, 2), so that b^2 and 4ac cannot underflow (or overflow) unless the
  // roots lie astronomically far out. Without it, coefficients around 1e-160
  // give a discriminant of exactly 0 and a spurious double root (finding F1,
  // docs/reliability.md). Results are unchanged whenever no intermediate
  // under- or overflowed before.
  const double largest = std::max({std::abs(a), std::abs(b), std::abs(c)});
  if (largest > 0.0 && std::isfinite(largest)) {
    const int e = std::ilogb(largest);
    if (e != 0) {
      a = std::scalbn(a, -e);
      b = std::scalbn(b, -e);
      c = std::scalbn(c, -e);
    }
  }
  if (a == 0.0) {
    if (b == 0.0) return 0;
    roots[0] = -c / b;
    return 1;
  }
  const double disc = b * b - 4.0 * a * c;
  if (disc < 0.0) return 0;
  if (disc == 0.0) {
    roots[0] = -b / (2.0 * a);
    return 1;
  }
  // q has the sign of b, so -b and -sign(b)*sqrt(disc) never cancel.
  const double q = -0.5 * (b + std::copysign(std::sqrt(disc), b));
  double r0 = q / a;
  double r1 = q != 0.0 ? c / q : -r0;
  if (r0 > r1) std::swap(r0, r1);
  roots[0] = r0;
  roots[1] = r1;
  return 2;
}

int SolveCubic(double a, double b, double c, double d, double roots[3]) {
  const double scale = std::max({std::abs(b), std::abs(c), std::abs(d)});
  if (std::abs(a) <= 1e-12 * scale || a == 0.0) {
    double q[2];
    const int n = SolveQuadratic(b, c, d, q);
    for (int i = 0; i < n; ++i) roots[i] = PolishCubicRoot(a, b, c, d, q[i]);
    std::sort(roots, roots + n);
    return n;
  }
  // Normalise to x^3 + p x^2 + q x + r and depress with x = y - p/3.
  const double p = b / a;
  const double q = c / a;
  const double r = d / a;
  const double p3 = p / 3.0;
  const double big_p = q - p * p3;  // y^3 + P y + Q = 0
  const double big_q = 2.0 * p3 * p3 * p3 - p3 * q + r;
  const double half_q = 0.5 * big_q;
  const double third_p = big_p / 3.0;
  const double disc = half_q * half_q + third_p * third_p * third_p;
  // A discriminant within rounding of 0 is a double root. Bound the rounding
  // error of P and Q by the size of the terms they are computed from, and
  // carry it into (Q/2)^2 + (P/3)^3.
  constexpr double kEps = std::numeric_limits<double>::epsilon();
  const double err_p = 4.0 * kEps * (std::abs(q) + std::abs(p * p3));
  const double err_q =
      4.0 * kEps * (std::abs(2.0 * p3 * p3 * p3) + std::abs(p3 * q) + std::abs(r));
  const double disc_tol =
      4.0 * (std::abs(half_q) * err_q + third_p * third_p * err_p) +
      4.0 * kEps * (half_q * half_q + std::abs(third_p * third_p * third_p));
  int n = 0;
  if (disc > disc_tol) {
    // One real root; choose the cube root without cancellation.
    const double u = std::cbrt(-half_q - std::copysign(std::sqrt(disc), half_q));
    const double y = u != 0.0 ? u - third_p / u : 0.0;
    roots[n++] = y - p3;
  } else if (big_p >= 0.0) {
    roots[n++] = -p3;  // Triple root.
  } else {
    // Three real roots (two may coincide): the trigonometric form gives the
    // largest one accurately; deflating by it gives the other two from a
    // quadratic, without the acos round-off that widely spread roots suffer.
    const double m = 2.0 * std::sqrt(-third_p);
    const double arg = std::clamp(-half_q / (-third_p * std::sqrt(-third_p)), -1.0, 1.0);
    const double phi = std::acos(arg) / 3.0;
    double big = 0.0;
    for (int k = 0; k < 3; ++k) {
      const double root = m * std::cos(phi - 2.0 * std::numbers::pi * k / 3.0) - p3;
      if (std::abs(root) > std::abs(big)) big = root;
    }
    big = PolishCubicRoot(a, b, c, d, big);
    roots[n++] = big;
    // (x - big)(a x^2 + qb x + qc): backward deflation, from the constant
    // term up, is the stable direction for the largest root.
    double qb = 0.0;
    double qc = 0.0;
    if (big != 0.0) {
      qc = -d / big;
      qb = (qc - c) / big;
    }
    double rest[2];
    const int m_rest = SolveQuadratic(a, qb, qc, rest);
    if (m_rest == 0) {
      // Rounding pushed a double root's pair off the real line: keep its middle.
      roots[n++] = -qb / (2.0 * a);
    }
    for (int i = 0; i < m_rest; ++i) roots[n++] = rest[i];
  }
  for (int i = 0; i < n; ++i) roots[i] = PolishCubicRoot(a, b, c, d, roots[i]);
  std::sort(roots, roots + n);
  return n;
}

}  // namespace parapath
