// SHORTEST without mapping the whole CPS: the planar source of the exact
// lazy replay (shortest_merge.h), which gives the answer SHORTEST gives on
// the full CPS (planner.h), bit for bit, having verified the same candidates.
//
// A level of length X maps a slice with only the kernel edges that meet the
// ellipse |PS| + |PT| <= X + 2 eta (ellipse_filter.h; eta = kLevelMargin of
// the magnitude), so it is exact for every curve of length <= X. With a robot
// radius the kernel edges are the scene's edges grown by it (robot_offset.h):
// a level grows only the scene edges within the ellipse widened by twice the
// radius's reach (a grown edge lies within 2 r of its source edge), then
// keeps the grown edges that meet the ellipse; each grown edge is the one
// GrowEdges of every edge gives, bit for bit, since GrowEdges grows each
// edge on its own. A level that would keep more than kFullLevelFraction of
// the edges takes them all (the full layout, as CpsMapper::Map builds it).
//
// When no candidate is accepted, every slice (the degenerate ones too) has
// been or is then mapped with every edge, and the result carries that full
// CPS, bit for bit CpsMapper::Map's, for the planner's usual selection (the
// proof of NO_PARABOLIC_PATH and the errors).
//
// Thread-safe: concurrent calls share only the pool; the result does not
// depend on the thread count.

#ifndef PARAPATH_CORE_LAZY_SHORTEST_H_
#define PARAPATH_CORE_LAZY_SHORTEST_H_

#include <cstddef>
#include <cstdint>
#include <optional>

#include "absl/status/statusor.h"
#include "core/cps.h"
#include "core/path_selection.h"
#include "core/path_verifier.h"
#include "core/query_frame.h"
#include "core/scene.h"
#include "core/stop_token.h"
#include "core/thread_pool.h"

namespace parapath {

inline constexpr double kFullLevelFraction = 0.6;

struct LazyShortestOptions {
  uint32_t theta_slices = 360;
  double required_clearance = 0.0;  // RequiredClearance(robot_radius, R*).
  std::optional<double> max_curvature;
};

// Why the lazy replay ended (shortest_merge.h, MergeOutcome).
enum class LazyOutcome {
  kAccepted,      // A candidate was accepted: the answer.
  kExhausted,     // Every candidate was rejected.
  kNoCandidate,   // The probe found none (NO_PARABOLIC_PATH, narrow passages).
  kInconsistent,  // Two levels disagreed (never expected: shortest_merge.h, 3).
  kProvedNearby,  // No candidate; every slice blocked at a subset level.
};

struct LazyShortestResult {
  bool found = false;
  LazyOutcome outcome = LazyOutcome::kExhausted;
  CpsPoint point;    // When found: theta, rho (0, 0 for ST), score = -arc length.
  CurveCheck check;  // When found: its closed-form check.
  bool straight_clear = false;
  // When not found: the full CPS (every slice, every edge, before any
  // curvature cut), bit for bit CpsMapper::Map's.
  std::optional<Cps> cps;
  uint32_t slices_mapped = 0;       // Distinct slices mapped, at any level.
  uint32_t slices_mapped_full = 0;  // Of which with every edge.
  uint32_t candidates_checked = 0;  // The same as SHORTEST's on the full CPS.
  uint64_t edge_slices = 0;         // Sum over slice mappings of their edges.
  size_t levels = 0;                // Levels built (the full one included).
  size_t widest_level_edges = 0;    // Kernel edges of the widest level.
  // Mean clear measure of the slices mapped with every edge (after the
  // curvature cut); 0 when none was.
  double full_clear_fraction = 0.0;
};

// In world coordinates: the kernel maps `kernel_edges` (the scene's edges,
// or with a robot radius the scene's GrownEdges, so that a subset level is
// exactly the part of the full kernel that meets its ellipse), and
// candidates are verified against `scene_edges` (CheckCurve, JudgeCandidate).
// Edges with an index (EdgeArrays::has_index) are selected through it. Stops with
// CANCELLED or DEADLINE_EXCEEDED when `stop` says so. `pool` may be null. REQUIRES: a
// query that ValidateQuery accepts; frame from it.
[[nodiscard]] absl::StatusOr<LazyShortestResult> FindShortestPath(
    const EdgeArrays& kernel_edges, const EdgeArrays& scene_edges,
    const QueryFrame& frame, const LazyShortestOptions& options, ThreadPool* pool,
    const StopToken& stop = StopToken());

}  // namespace parapath

#endif  // PARAPATH_CORE_LAZY_SHORTEST_H_
