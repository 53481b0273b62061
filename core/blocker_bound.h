// A lower bound on the length of every SHORTEST candidate of a slice, found
// without mapping it, from the obstacles that cross the segment ST.
//
// When ST is blocked, the edges that cross it block small rho in every slice,
// and so do the edges joined to them. In the kernel's own arithmetic
// (slice_kernel.h; f = y' / (s (1 - s)), s = x' - y' cot(theta), rho = g f):
//   - an edge whose two ends lie in the strip 0 < s < 1 blocks at least
//     [min, max] of its ends' rho, unless the kernel culls it, which it does
//     only when both ends lie on the far side of ST (g y' < 0: it blocks only
//     rho < 0) or both lie outside one side of the triangle S, Q_max, T (then
//     both have rho > 1; a vertex with rho <= 0.9 is inside it);
//   - an edge crossing ST (ends of opposite y' signs) has ends of opposite
//     rho signs, so its interval holds 0;
//   - an edge from a vertex in the strip to one beyond it, both well on the
//     slice's side (g y' > 0), meets the strip's side at u > 0, where its
//     interval runs off to rho = +infinity (EdgeBlockedF's run_off).
// So from the ends of a crossing edge, through edges kept by the kernel with
// both ends in the strip, the union of the blocked intervals stays connected
// and holds 0 and the rho of every vertex reached; it reaches +infinity if a
// vertex reached has an edge running off the strip on the slice's side. The
// clear set, the complement of the union, then starts beyond the largest rho
// reached, and every candidate lies beyond that: its curve is longer than the
// curve there (shortest_merge.h, 1), whose length CheapLengthBounds bounds.
// Any subset of the kernel's edges gives a valid bound (the full union only
// holds more); a level's edges are welded by their exact coordinates into a
// graph, and a walk visits at most kMaxBlockerVisits vertices per slice.
//
// Not thread-safe (the walk keeps scratch); build one per level.

#ifndef PARAPATH_CORE_BLOCKER_BOUND_H_
#define PARAPATH_CORE_BLOCKER_BOUND_H_

#include <cstddef>
#include <cstdint>
#include <vector>

#include "core/geometry.h"
#include "core/query_frame.h"
#include "core/scene.h"

namespace parapath {

inline constexpr size_t kMaxBlockerVisits = 64;

class BlockerBound {
 public:
  // The edges `kept` of `edges` (world coordinates), in the query's frame.
  BlockerBound(const EdgeArrays& edges, const std::vector<uint32_t>& kept,
               const QueryFrame& frame);

  [[nodiscard]] bool empty() const { return crossing_.empty(); }

  // For the slice with these sine and cosine (a regular one: sin != 0): a
  // lower bound of every candidate's computed arc length, kUnbounded when
  // [0, 1] is blocked, and -kUnbounded when nothing is known. The walk stops
  // once the bound reaches `enough`. `magnitude` as in MergeConfig (the
  // slack of the arc length).
  [[nodiscard]] double LowerBound(double theta, double sin_theta, double cos_theta,
                                  double enough, double magnitude);

 private:
  const QueryFrame& frame_;
  std::vector<Point2> vertex_;   // Welded, in the frame.
  std::vector<uint32_t> start_;  // CSR of neighbours.
  std::vector<uint32_t> neighbour_;
  std::vector<std::pair<uint32_t, uint32_t>> crossing_;  // Edges crossing ST.
  std::vector<uint32_t> stamp_;                          // Walk scratch.
  uint32_t generation_ = 0;
  std::vector<uint32_t> queue_;
  std::vector<double> rho_;
};

}  // namespace parapath

#endif  // PARAPATH_CORE_BLOCKER_BOUND_H_
