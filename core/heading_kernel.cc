#include "core/heading_kernel.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace parapath {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// lambda of the one curve through the point with oblique coordinates (a, b),
// 0 < a < 1 (the analogue of eq. 8).
double LambdaAt(double a, double b) {
  const double sa = std::sqrt(a);
  return b * (1.0 + sa) / (2.0 * sa * (1.0 - a));
}

// The blocked lambda-range of the edge with ends (a0, b0), (a1, b1).
Interval BlockedInStrip(double a0, double b0, double a1, double b1) {
  if ((a0 <= 0.0 && a1 <= 0.0) || (a0 >= 1.0 && a1 >= 1.0)) return Interval::Empty();
  double lo = kInf;
  double hi = -kInf;
  auto take = [&](double v) {
    lo = std::min(lo, v);
    hi = std::max(hi, v);
  };
  const bool in0 = a0 > 0.0 && a0 < 1.0;
  const bool in1 = a1 > 0.0 && a1 < 1.0;
  if (in0) take(LambdaAt(a0, b0));  // Vertex contact.
  if (in1) take(LambdaAt(a1, b1));
  const double da = a1 - a0;
  if (da == 0.0) return {lo, hi};  // Parallel to u: lambda is linear in b.
  if (in0 && in1) {
    // The stationary point is on the piece iff d lambda / d sigma changes sign
    // between the ends. Its sign (times da, the same at both ends) is that of
    // 2 sigma^2 (1 - sigma) (b1 - b0) - da b (1 - 2 sigma), no division.
    const double s0 = std::sqrt(a0);
    const double s1 = std::sqrt(a1);
    const double d0 = 2.0 * a0 * (1.0 - s0) * (b1 - b0) - da * b0 * (1.0 - 2.0 * s0);
    const double d1 = 2.0 * a1 * (1.0 - s1) * (b1 - b0) - da * b1 * (1.0 - 2.0 * s1);
    if (!(d0 * d1 < 0.0)) return {lo, hi};
  }
  // b where the edge's line crosses a = 0 (alpha) and a = 1 (gamma).
  const double alpha = (b0 * a1 - b1 * a0) / da;
  const double gamma = (b0 * (a1 - 1.0) - b1 * (a0 - 1.0)) / da;
  if (!(in0 && in1)) {
    auto run_off = [&](double b_side) {
      if (b_side > 0.0) {
        hi = kInf;
      } else if (b_side < 0.0) {
        lo = -kInf;
      } else {
        lo = -kInf;  // Through S or T: block everything (conservative).
        hi = kInf;
      }
    };
    if ((a0 <= 0.0) != (a1 <= 0.0)) run_off(alpha);
    if ((a0 >= 1.0) != (a1 >= 1.0)) run_off(gamma);
  }
  if (alpha * gamma > 0.0) {
    const double sa = std::sqrt(std::abs(alpha));
    const double sg = std::sqrt(std::abs(gamma));
    const double sigma = sa / (sa + sg);
    const double a_star = sigma * sigma;
    if (a_star > std::min(a0, a1) && a_star < std::max(a0, a1)) {
      take(std::copysign(std::abs(alpha) + sa * sg, alpha));
    }
  }
  return {lo, hi};
}

}  // namespace

HeadingRay HeadingRay::Create(Point2 start, Point2 goal, double heading, double r_star) {
  HeadingRay ray;
  ray.start_ = start;
  ray.goal_ = goal;
  ray.u_ = {std::cos(heading), std::sin(heading)};
  ray.l_ = goal - start;
  ray.det_ = Cross(ray.l_, ray.u_);
  ray.degenerate_ = std::abs(ray.det_) <= 1e-12 * Norm(ray.l_);
  const Point2 w = start - 0.5 * (start + goal);
  const double uw = Dot(ray.u_, w);
  const double disc = uw * uw - Dot(w, w) + 4.0 * r_star * r_star;
  ray.lambda_max_ = -uw + std::sqrt(std::max(disc, 0.0));
  return ray;
}

Interval HeadingRay::EdgeBlockedLambda(Point2 a, Point2 b) const {
  if (degenerate_) {
    if (Dot(u_, l_) < 0.0) return {-kInf, kInf};  // Every curve has a cusp.
    return SegmentsIntersect({a, b}, {start_, goal_}) ? Interval{-kInf, kInf}
                                                      : Interval::Empty();
  }
  const Point2 va = a - start_;
  const Point2 vb = b - start_;
  return BlockedInStrip(Cross(va, u_) / det_, Cross(l_, va) / det_, Cross(vb, u_) / det_,
                        Cross(l_, vb) / det_);
}

IntervalSet HeadingRay::ClearSet(const EdgeArrays& edges) const {
  ClearSetBuilder builder;
  builder.Reset();
  const double inv = 1.0 / lambda_max_;
  auto add = [&](Interval iv) {
    if (iv.is_empty()) return;
    builder.Add({iv.lo * inv, iv.hi * inv});
  };
  if (degenerate_) {
    // Toward T, lambda >= |L| overshoots T through a cusp; away, all do.
    add({Dot(u_, l_) < 0.0 ? -kInf : Norm(l_), kInf});
    for (size_t i = 0; i < edges.num_edges(); ++i) {
      const Segment2 e = edges.edge(i);
      add(EdgeBlockedLambda(e.a, e.b));
    }
    return builder.ClearSet();
  }
  const size_t nv = edges.num_vertices();
  std::vector<double> a(nv);
  std::vector<double> b(nv);
  for (size_t v = 0; v < nv; ++v) {
    const Point2 p{edges.x[v] - start_.x, edges.y[v] - start_.y};
    a[v] = Cross(p, u_) / det_;
    b[v] = Cross(l_, p) / det_;
  }
  for (size_t i = 0; i < edges.num_edges(); ++i) {
    const uint32_t p = edges.from[i];
    const uint32_t q = edges.to[i];
    // Curves with lambda > 0 have b > 0 inside the strip.
    if (b[p] < 0.0 && b[q] < 0.0) continue;
    add(BlockedInStrip(a[p], b[p], a[q], b[q]));
  }
  return builder.ClearSet();
}

}  // namespace parapath
