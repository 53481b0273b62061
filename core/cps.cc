#include "core/cps.h"

namespace parapath {

bool Cps::IsFull() const {
  for (const CpsSlice& s : slices_) {
    if (!s.clear.empty()) return false;
  }
  return true;
}

double Cps::ClearFraction() const {
  if (slices_.empty()) return 0.0;
  double sum = 0.0;
  for (const CpsSlice& s : slices_) sum += s.clear.Measure();
  return sum / static_cast<double>(slices_.size());
}

CpsRaster Cps::Raster(uint32_t rho_cells) const {
  CpsRaster r;
  r.theta_cells = theta_slices();
  r.rho_cells = rho_cells;
  r.clear.assign(static_cast<size_t>(r.theta_cells) * rho_cells, 0);
  for (uint32_t i = 0; i < r.theta_cells; ++i) {
    const IntervalSet& clear = slices_[i].clear;
    for (uint32_t j = 0; j < rho_cells; ++j) {
      const double rho = (j + 0.5) / rho_cells;
      // Clear components are open at blocked ends; a centre on an end is blocked.
      bool is_clear = false;
      for (const Interval& iv : clear.intervals()) {
        if (rho > iv.lo && rho < iv.hi) {
          is_clear = true;
          break;
        }
      }
      r.clear[static_cast<size_t>(i) * rho_cells + j] = is_clear ? 1 : 0;
    }
  }
  return r;
}

bool operator==(const Cps& a, const Cps& b) {
  const QueryFrame& fa = a.frame_;
  const QueryFrame& fb = b.frame_;
  if (!(fa.start() == fb.start()) || !(fa.goal() == fb.goal()) ||
      fa.r_star() != fb.r_star()) {
    return false;
  }
  if (a.straight_clear_ != b.straight_clear_) return false;
  if (a.slices_.size() != b.slices_.size()) return false;
  for (size_t i = 0; i < a.slices_.size(); ++i) {
    if (a.slices_[i].theta != b.slices_[i].theta) return false;
    if (!(a.slices_[i].clear == b.slices_[i].clear)) return false;
  }
  return true;
}

}  // namespace parapath
