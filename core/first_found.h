// FIRST_FOUND (Objective::kFirstFound): the first verified parabola of a fixed
// slice order, mapping the CPS lazily.
//
// SHORTEST maps all N slices before it ranks anything. A caller who wants any
// verified parabola quickly need not pay for them: FindFirstPath checks the
// straight segment ST first (when it is clear), then maps slices in
// FirstFoundSliceOrder, in batches of fixed, growing size (1, 2, 4, ... up to
// kMaxFirstFoundBatch) on the pool, and stops after the first batch in which a
// candidate is accepted.
//
// Candidates: exactly kShortest's (path_selection.h): in each offered slice,
// after the curvature cut when a bound is given (BoundSliceCurvature), every
// clear interval's ShortestCandidateRho, in increasing rho (increasing
// length); each verified as the planner verifies (CheckCurve against the
// scene's own edges, JudgeCandidate). Hence, on the same N-slice CPS, a path
// is found exactly when SHORTEST finds one, and it is never shorter.
//
// Determinism: the answer is the accepted candidate of the earliest slice in
// the order (within it, the least rho), whatever the thread count and the
// order in which a batch's slices complete: every slice before it in the order
// has been mapped and all its candidates rejected. Batch sizes are fixed, so
// slices_mapped and candidates_checked do not depend on the threads either.
//
// When nothing is accepted every slice has been mapped, and the result
// carries the full CPS, bit for bit CpsMapper::Map's (the planner then runs
// its usual selection and errors on it).
//
// Thread-safe: concurrent calls share only the pool.

#ifndef PARAPATH_CORE_FIRST_FOUND_H_
#define PARAPATH_CORE_FIRST_FOUND_H_

#include <cstdint>
#include <optional>
#include <vector>

#include "absl/status/statusor.h"
#include "core/cps.h"
#include "core/path_selection.h"
#include "core/path_verifier.h"
#include "core/query_frame.h"
#include "core/scene.h"
#include "core/stop_token.h"
#include "core/thread_pool.h"

namespace parapath {

// The largest batch of slices mapped between two looks at the results (and at
// the stop token).
inline constexpr uint32_t kMaxFirstFoundBatch = 256;

// The order in which FIRST_FOUND maps the slices of an N-slice CPS: a
// permutation of 0..N-1.
//
// The regular slices come in van der Corput order (bit-reversed counting,
// scaled to N) rotated by a quarter turn, so that theta = pi/2 and 3 pi/2 come
// first, then pi/4 + pi/2 steps, and so on: every prefix of the order is
// spread nearly evenly over the circle, so a clear theta-range of width w is
// met after about 2 pi / w slices wherever it lies, and the first two slices
// are the two sides of ST, where the control point moves perpendicular to it
// (the shortest curves for a given bulge). The degenerate slices theta = 0 and
// theta = pi come last: they offer no candidate (path_selection.h) and are
// mapped only for a full CPS.
// REQUIRES: n > 0.
[[nodiscard]] std::vector<uint32_t> FirstFoundSliceOrder(uint32_t n);
// The first min(count, n) entries of FirstFoundSliceOrder(n), in O(count)
// for the regular ones (the lazy SHORTEST probes them: shortest_merge.h).
[[nodiscard]] std::vector<uint32_t> FirstFoundSliceOrderPrefix(uint32_t n, size_t count);

struct FirstFoundOptions {
  uint32_t theta_slices = 360;
  double required_clearance = 0.0;  // RequiredClearance(robot_radius, R*), > 0.
  std::optional<double> max_curvature;
  // Map every slice even after a path is accepted (the same path), so that
  // the result carries the full CPS.
  bool map_every_slice = false;
};

struct FirstFoundResult {
  bool found = false;
  CpsPoint point;    // When found: theta, rho (0, 0 for ST); score = -arc length.
  CurveCheck check;  // When found: the accepted curve's closed-form check.
  // Every slice as mapped (before any curvature cut), when every slice was
  // mapped: always when nothing was found. nullopt otherwise.
  std::optional<Cps> cps;
  bool straight_clear = false;
  uint32_t slices_mapped = 0;
  // Candidates verified up to and including the accepted one (in the order).
  uint32_t candidates_checked = 0;
  // Mean clear rho-measure of the slices mapped (after the curvature cut);
  // 0 when none was.
  double mapped_clear_fraction = 0.0;
};

// `kernel_edges` are the edges GM maps (the scene's, or GrowEdges of them for
// a robot radius), `check_edges` the scene's own, which candidates are
// verified against; both in world coordinates. Stops with CANCELLED or
// DEADLINE_EXCEEDED when `stop` says so (checked before every batch).
// `pool` may be null (map on the calling thread).
// REQUIRES: a query that ValidateQuery accepts, options.theta_slices > 0.
[[nodiscard]] absl::StatusOr<FirstFoundResult> FindFirstPath(
    const EdgeArrays& kernel_edges, const EdgeArrays& check_edges,
    const QueryFrame& frame, const FirstFoundOptions& options, ThreadPool* pool,
    const StopToken& stop = StopToken());

}  // namespace parapath

#endif  // PARAPATH_CORE_FIRST_FOUND_H_
