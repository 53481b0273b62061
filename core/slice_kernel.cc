#include "core/slice_kernel.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

namespace parapath {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// Smallest rho whose degenerate curve reaches tau beyond the far end of ST
// (tau > 0 in units of |L|): (m + 1)^2 / (4 m) = 1 + tau with m = 2 k rho.
double DegenerateReachRho(double tau, double k) {
  const double m = 1.0 + 2.0 * tau + 2.0 * std::sqrt(tau * (1.0 + tau));
  return m / (2.0 * k);
}

// theta = 0 or pi: curves lie on the x'-axis.
Interval DegenerateEdgeInterval(Point2 a, Point2 b, const SliceParams& p) {
  // Where the edge meets the line y' = 0, as a range of x'.
  double sig_lo;
  double sig_hi;
  if (a.y == 0.0 && b.y == 0.0) {
    sig_lo = std::min(a.x, b.x);
    sig_hi = std::max(a.x, b.x);
  } else if ((a.y > 0.0 && b.y > 0.0) || (a.y < 0.0 && b.y < 0.0)) {
    return Interval::Empty();
  } else {
    const double t = a.y / (a.y - b.y);
    sig_lo = sig_hi = a.x + t * (b.x - a.x);
  }
  if (p.kind == SliceKind::kTowardGoal) {
    // Curves cover [0, sigma_max], sigma_max >= 1.
    if (sig_hi < 0.0) return Interval::Empty();
    if (sig_lo <= 1.0) return {-kInf, kInf};
    return {DegenerateReachRho(sig_lo - 1.0, p.k), kInf};
  }
  // kTowardStart: curves cover [sigma_min, 1], sigma_min <= 0.
  if (sig_lo > 1.0) return Interval::Empty();
  if (sig_hi >= 0.0) return {-kInf, kInf};
  return {DegenerateReachRho(-sig_hi, p.k), kInf};
}

// One end of an edge in slice coordinates: frame (x', y'), oblique s, and
// f = y' / (s (1 - s)) (read only when 0 < s < 1).
struct EdgeEnd {
  double x, y, s, f;
};

// The kernel proper. Returns the blocked range of f; rho = g f.
Interval EdgeBlockedF(const EdgeEnd& e0, const EdgeEnd& e1, const SliceParams& p) {
  const double s0 = e0.s;
  const double s1 = e1.s;
  if ((s0 <= 0.0 && s1 <= 0.0) || (s0 >= 1.0 && s1 >= 1.0)) return Interval::Empty();
  double lo = kInf;
  double hi = -kInf;
  auto take = [&](double f) {
    lo = std::min(lo, f);
    hi = std::max(hi, f);
  };
  // Ends inside the strip: vertex contact (eqs. 7-8).
  if (s0 > 0.0 && s0 < 1.0) take(e0.f);
  if (s1 > 0.0 && s1 < 1.0) take(e1.f);
  const double ds = s1 - s0;
  if (ds == 0.0) return {lo, hi};  // Parallel to d: f is linear in y' on the edge.
  const double dx = e1.x - e0.x;
  const double dy = e1.y - e0.y;
  const bool inside = s0 > 0.0 && s0 < 1.0 && s1 > 0.0 && s1 < 1.0;
  if (inside) {
    // The common case. f' has at most one root in (0, 1), so the piece holds
    // the stationary point exactly when ds * f' changes sign between its ends:
    // ds * f'(s) ~ dy s(1 - s) - ds y (1 - 2 s), with no division.
    const double d0 = dy * s0 * (1.0 - s0) - ds * e0.y * (1.0 - 2.0 * s0);
    const double d1 = dy * s1 * (1.0 - s1) - ds * e1.y * (1.0 - 2.0 * s1);
    if (!(d0 * d1 < 0.0)) return {lo, hi};
  }
  // y' where the edge's line meets the strip's sides s = 0 (the line through S
  // along d) and s = 1 (through T): alpha = lambda sin(theta), with lambda the
  // distance along d from S (or T) to the crossing. Computed from the ends'
  // coordinates directly, this stays accurate when |cot theta| is huge, where
  // extrapolating y' along s from far-away ends would cancel.
  const double den = p.cos * dy - p.sin * dx;
  const double alpha = p.sin * (e0.x * dy - e0.y * dx) / den;
  const double gamma = p.sin * ((e0.x - 1.0) * dy - e0.y * dx) / den;
  if (!inside) {
    // A piece reaching the strip's sides runs off to +-infinity there.
    auto run_off = [&](double y_side) {
      if (y_side > 0.0) {
        hi = kInf;
      } else if (y_side < 0.0) {
        lo = -kInf;
      } else {
        lo = -kInf;  // Through S or T itself: block everything (conservative).
        hi = kInf;
      }
    };
    if ((s0 <= 0.0) != (s1 <= 0.0)) run_off(alpha);
    if ((s0 >= 1.0) != (s1 >= 1.0)) run_off(gamma);
  }
  // Tangency contact (eqs. 10-13): one stationary point when alpha gamma > 0,
  // at s* = |alpha| / (|alpha| + sqrt(alpha gamma)), with
  // f(s*) = sign(alpha) (sqrt|alpha| + sqrt|gamma|)^2 (eq. 12's larger root).
  if (alpha * gamma > 0.0) {
    const double abs_alpha = std::abs(alpha);
    const double root = std::sqrt(alpha * gamma);
    const double s_star = abs_alpha / (abs_alpha + root);
    if (s_star > std::min(s0, s1) && s_star < std::max(s0, s1)) {
      const double sum = std::sqrt(abs_alpha) + std::sqrt(std::abs(gamma));
      take(std::copysign(sum * sum, alpha));
    }
  }
  return {lo, hi};
}

double VertexF(double s, double y) { return y / (s * (1.0 - s)); }

Interval FToRho(Interval f, double g) {
  if (f.is_empty()) return f;
  const double a = g * f.lo;
  const double b = g * f.hi;
  return a <= b ? Interval{a, b} : Interval{b, a};
}

}  // namespace

SliceParams SliceParams::ForIndex(uint32_t index, uint32_t n, double k) {
  if (index == 0) return ForTheta(0.0, k);
  if (2 * static_cast<uint64_t>(index) == n) return ForTheta(std::numbers::pi, k);
  return ForTheta(2.0 * std::numbers::pi * index / n, k);
}

SliceParams SliceParams::ForTheta(double theta, double k) {
  if (theta == 0.0 || theta == std::numbers::pi) return FromTrig(theta, 0.0, 0.0, k);
  return FromTrig(theta, std::sin(theta), std::cos(theta), k);
}

SliceParams SliceParams::FromTrig(double theta, double sin, double cos, double k) {
  SliceParams p;
  p.theta = theta;
  p.k = k;
  if (theta == 0.0) {
    p.kind = SliceKind::kTowardGoal;
  } else if (theta == std::numbers::pi) {
    p.kind = SliceKind::kTowardStart;
  } else {
    p.sin = sin;
    p.cos = cos;
    if (std::abs(p.sin) < 1e-150) {
      // Within 1e-150 of 0 or pi the exact degenerate answer is the answer
      // to far below rounding, and 1 / sin would overflow.
      p.kind = p.cos > 0.0 ? SliceKind::kTowardGoal : SliceKind::kTowardStart;
    } else {
      p.cot = p.cos / p.sin;
      p.g = 1.0 / (2.0 * k * p.sin);
    }
  }
  return p;
}

Interval EdgeBlockedInterval(Point2 a, Point2 b, const SliceParams& p) {
  if (p.kind != SliceKind::kRegular) return DegenerateEdgeInterval(a, b, p);
  const double s0 = a.x - a.y * p.cot;
  const double s1 = b.x - b.y * p.cot;
  return FToRho(
      EdgeBlockedF({a.x, a.y, s0, VertexF(s0, a.y)}, {b.x, b.y, s1, VertexF(s1, b.y)}, p),
      p.g);
}

IntervalSet MapSlice(const EdgeArrays& e, const SliceParams& p, SliceScratch* scratch) {
  ClearSetBuilder& blocked = scratch->blocked;
  blocked.Reset();
  const size_t ne = e.num_edges();
  if (p.kind != SliceKind::kRegular) {
    for (size_t i = 0; i < ne; ++i) {
      blocked.Add(DegenerateEdgeInterval({e.x[e.from[i]], e.y[e.from[i]]},
                                         {e.x[e.to[i]], e.y[e.to[i]]}, p));
    }
    return blocked.ClearSet();
  }
  // Each vertex is transformed once and shared by its edges.
  std::vector<double>& s = scratch->s;
  std::vector<double>& f = scratch->f;
  const size_t nv = e.num_vertices();
  s.resize(nv);
  f.resize(nv);
  const double cot = p.cot;
  for (size_t v = 0; v < nv; ++v) {
    s[v] = e.x[v] - e.y[v] * cot;
    f[v] = VertexF(s[v], e.y[v]);
  }
  // Curves with rho in [0, 1] lie on the side of ST where sign(y') = sign(g);
  // an edge strictly on the other side blocks only rho < 0.
  const bool upper = p.g > 0.0;
  for (size_t i = 0; i < ne; ++i) {
    const uint32_t a = e.from[i];
    const uint32_t b = e.to[i];
    const double ya = e.y[a];
    const double yb = e.y[b];
    if (upper ? (ya < 0.0 && yb < 0.0) : (ya > 0.0 && yb > 0.0)) continue;
    blocked.Add(
        FToRho(EdgeBlockedF({e.x[a], ya, s[a], f[a]}, {e.x[b], yb, s[b], f[b]}, p), p.g));
  }
  return blocked.ClearSet();
}

}  // namespace parapath
