// The Control Point Space of one query: theta-slices, each with its sorted
// clear rho-intervals (the paper's Fig. 6 in polar coordinates around C).
//
// Slice k has theta_k = 2 pi k / N. A point (theta_k, rho) inside a clear
// interval is a collision-free parabola with control point
// Q = C + rho d(theta_k) (query_frame.h). Mapping is discrete in theta and
// exact in rho.
//
// rho = 0 is the same curve, the segment ST, in every slice. Whether it is
// clear is kept once, in straight_clear(): a clear interval [0, hi] of a slice
// is [0, hi) when ST is clear and (0, hi) when ST only touches an obstacle.
//
// An immutable value after construction; const methods are thread-safe.

#ifndef PARAPATH_CORE_CPS_H_
#define PARAPATH_CORE_CPS_H_

#include <cstddef>
#include <cstdint>
#include <utility>
#include <vector>

#include "core/interval_set.h"
#include "core/query_frame.h"

namespace parapath {

struct CpsSlice {
  double theta = 0.0;  // Radians, in [0, 2 pi).
  IntervalSet clear;   // Clear rho-components, sorted, inside [0, 1].
};

// A theta x rho occupancy raster: cell (i, j) covers slice i and
// rho in [j / rho_cells, (j + 1) / rho_cells).
struct CpsRaster {
  uint32_t theta_cells = 0;
  uint32_t rho_cells = 0;
  // Row-major by slice: 1 when the cell's centre rho is clear, else 0.
  std::vector<uint8_t> clear;
};

class Cps {
 public:
  Cps(QueryFrame frame, std::vector<CpsSlice> slices, bool straight_clear)
      : frame_(frame), slices_(std::move(slices)), straight_clear_(straight_clear) {}

  [[nodiscard]] const QueryFrame& frame() const { return frame_; }
  [[nodiscard]] const std::vector<CpsSlice>& slices() const { return slices_; }
  // True when rho = 0, the straight segment ST, touches nothing.
  [[nodiscard]] bool straight_clear() const { return straight_clear_; }
  [[nodiscard]] uint32_t theta_slices() const {
    return static_cast<uint32_t>(slices_.size());
  }

  // True when no slice has any clear rho: no parabola joins S and T (at this
  // theta resolution). A Cps without slices (a plan with a heading, or a
  // FIRST_FOUND plan that stopped early: planner.h) is full vacuously and
  // proves nothing.
  [[nodiscard]] bool IsFull() const;
  // Fraction of the (theta, rho) unit area that is clear.
  [[nodiscard]] double ClearFraction() const;

  // REQUIRES: rho_cells > 0.
  [[nodiscard]] CpsRaster Raster(uint32_t rho_cells) const;

  // Same query (start, goal, R*), same straight_clear and bit-identical slices.
  friend bool operator==(const Cps& a, const Cps& b);

 private:
  QueryFrame frame_;
  std::vector<CpsSlice> slices_;
  bool straight_clear_ = false;
};

}  // namespace parapath

#endif  // PARAPATH_CORE_CPS_H_
