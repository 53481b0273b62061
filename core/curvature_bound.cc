#include "core/curvature_bound.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <utility>
#include <vector>

namespace parapath {

double CurvatureRhoCap(double sin_theta, double cos_theta, double k, double length,
                       double kappa) {
  const double sn = std::abs(sin_theta);
  const double c = std::abs(cos_theta);
  if (sn == 0.0) return 1.0 / (2.0 * k);  // Straight; m < 1 has no cusp.
  const double big_k = kappa * length;
  const double sn2 = sn * sn;
  if (big_k >= 2.0 * c / sn2) return big_k * sn2 / 2.0 / (2.0 * k);
  // kappa(m) = 2 m sn / (1 - 2 m c + m^2)^(3/2) is increasing on [0, c]: the
  // least m with kappa(m) > K, by bisection; kappa(0) = 0 <= K < kappa(c).
  auto exceeds = [&](double m) {
    const double q = 1.0 - 2.0 * m * c + m * m;
    return 2.0 * m * sn > big_k * q * std::sqrt(q);
  };
  double lo = 0.0;
  double hi = c;
  while (true) {
    const double mid = 0.5 * (lo + hi);
    if (mid <= lo || mid >= hi) break;
    (exceeds(mid) ? hi : lo) = mid;
  }
  return lo / (2.0 * k);
}

CpsSlice BoundSliceCurvature(const CpsSlice& slice, const QueryFrame& frame,
                             double kappa) {
  const bool degenerate = slice.theta == 0.0 || slice.theta == std::numbers::pi;
  const double cap = CurvatureRhoCap(degenerate ? 0.0 : std::sin(slice.theta),
                                     degenerate ? 1.0 : std::cos(slice.theta), frame.k(),
                                     frame.length(), kappa);
  std::vector<Interval> kept;
  for (const Interval& iv : slice.clear.intervals()) {
    if (iv.lo >= cap) break;
    kept.push_back({iv.lo, std::min(iv.hi, cap)});
  }
  return {slice.theta, IntervalSet::UnionOf(&kept)};
}

Cps BoundCurvature(const Cps& cps, double kappa) {
  const QueryFrame& frame = cps.frame();
  std::vector<CpsSlice> slices;
  slices.reserve(cps.slices().size());
  for (const CpsSlice& slice : cps.slices()) {
    slices.push_back(BoundSliceCurvature(slice, frame, kappa));
  }
  return Cps(frame, std::move(slices), cps.straight_clear());
}

}  // namespace parapath
