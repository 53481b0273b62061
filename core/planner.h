// The planner entry point: scene + start + goal -> a verified parabola, or the
// full CPS that proves none exists at the requested theta resolution.
//
//   1. Validate the query against the scene (scene_validation.h).
//   2. Grow the edges by the robot radius when one is given (robot_offset.h).
//   3. Map the CPS on the pool (cps_mapper.h).
//   4. Rank the clear area by the objective (path_selection.h).
//   5. Return the first candidate that passes the closed-form check against
//      every original edge with clearance >= RequiredClearance (path_verifier.h).
//
// Objective::kShortest without options.full_cps runs steps 3-5 lazily
// (lazy_shortest.h, shortest_merge.h): it maps only the slices, edges and
// rho-ranges that can still hold a shorter verified curve, and returns the
// same path as steps 3-5 on the full CPS, bit for bit; when no candidate is
// accepted it maps the full CPS, and steps 4-5 run on it as usual.
//
// Objective::kFirstFound (first_found.h) runs steps 3-5 interleaved: slices
// are mapped lazily in a fixed order and the first verified candidate is
// returned; when none is, every slice has been mapped and steps 4-5 run on the
// full CPS as for kShortest (so its NO_PARABOLIC_PATH and errors are the same).
//
// FOUND and NO_PARABOLIC_PATH are answers, not errors; NO_PARABOLIC_PATH is
// returned only with a full CPS (the proof). Errors are bad input
// (INVALID_ARGUMENT), stopping (CANCELLED, DEADLINE_EXCEEDED), and, when the
// CPS has clear area but no candidate from it passes step 5 (reported as such
// rather than as a false proof):
//  - FAILED_PRECONDITION when the scene's only passages are too narrow to
//    verify: every clear rho-interval is narrower than kResolvableClearWidth,
//    or every candidate is collision-free but closer to an edge than the
//    rounding margin (RequiredClearance with radius 0);
//  - INTERNAL otherwise (a candidate from a resolvable clear interval meets
//    an edge: the kernel and the verifier disagree, a bug).
//
// Thread-safe: concurrent calls share only the pool.

#ifndef PARAPATH_CORE_PLANNER_H_
#define PARAPATH_CORE_PLANNER_H_

#include <cstddef>
#include <cstdint>
#include <functional>
#include <optional>
#include <vector>

#include "absl/status/statusor.h"
#include "absl/strings/string_view.h"
#include "core/cps.h"
#include "core/geometry.h"
#include "core/path_selection.h"
#include "core/scene.h"
#include "core/stop_token.h"
#include "core/thread_pool.h"

namespace parapath {

struct PlanOptions {
  uint32_t theta_slices = 360;  // REQUIRES: kMinThetaSlices..kMaxThetaSlices.
  Objective objective = Objective::kShortest;
  double robot_radius = 0.0;  // World units, >= 0.
  uint32_t path_samples = 0;  // Points of the curve to return; 0 for none.
  // Beyond the paper (heading_kernel.h, curvature_bound.h, chain_planner.h):
  std::optional<double> start_heading;  // Radians, finite: tangent at S.
  std::optional<double> goal_heading;   // Radians, finite: tangent at T.
  std::optional<double> max_curvature;  // 1 / world units, finite, > 0.
  bool allow_chain = false;  // A G1 chain of parabolas when no single one fits.
  // kFirstFound and kShortest: map every slice with every edge even when
  // fewer suffice (the same path), so that PlanResult.cps is the full CPS
  // (the API's include_cps sets it). kShortest without it maps lazily
  // (lazy_shortest.h). The other objectives always map every slice.
  bool full_cps = false;
};

inline constexpr uint32_t kMinThetaSlices = 4;
inline constexpr uint32_t kMaxThetaSlices = 1'000'000;
// The largest theta_slices that parapath_server (--max-slices) and the CLI's
// embedded mode (its --max-slices) accept unless told otherwise: the API
// allows kMaxThetaSlices, but a request near it maps for minutes.
inline constexpr uint32_t kDefaultMaxSlices = 36'000;
inline constexpr uint32_t kMaxPathSamples = 100'000;

// One quadratic Bezier leg of a chain.
struct PathSegment {
  Point2 start;
  Point2 control;
  Point2 goal;
};
// Clear rho-intervals narrower than this may be artefacts of rounding: the
// kernel computes the rho of a vertex shared by two edges once per edge, and
// the two values may differ by a few ulps of the largest rho involved.
inline constexpr double kResolvableClearWidth = 1e-9;

struct PlannedPath {
  Point2 start;
  Point2 control;
  Point2 goal;
  double theta = 0.0;          // Radians.
  double rho = 0.0;            // In [0, 1).
  double length = 0.0;         // Exact arc length, world units.
  double clearance = 0.0;      // Exact least distance to any edge, world units.
  double max_curvature = 0.0;  // 1 / world units.
  std::vector<Point2> samples;
  // kFoundChain: the legs S -> W1 -> ... -> T, tangent continuous at every
  // joint; start, control and goal above are then the first leg's control
  // point between S and T, and length, clearance and max_curvature are the
  // whole chain's. Empty for a single parabola.
  std::vector<PathSegment> segments;
};

enum class PlanStatus { kFound, kNoParabolicPath, kFoundChain };

// How kShortest's lazy mapping ended (lazy_shortest.h): kNotRun for the other
// objectives and with options.full_cps; otherwise kAccepted when it returned
// the path itself, or why it mapped the full CPS for the usual selection.
enum class LazyShortestEnd {
  kNotRun,
  kAccepted,
  kExhausted,
  kNoCandidate,
  kInconsistent,
  // No candidate, and every slice blocked by the edges near S and T alone:
  // NO_PARABOLIC_PATH proved without mapping the far edges.
  kProvedNearby,
};

struct PlanStats {
  uint32_t theta_slices = 0;
  // Slices mapped: theta_slices, except for kFirstFound when it stopped early
  // (fewer, possibly 0 when the straight segment was accepted) and for plans
  // with a heading (0: no CPS slices).
  // kShortest that found a path without options.full_cps: the distinct
  // slices it mapped, with every edge or with those near the path's
  // ellipse (lazy_shortest.h).
  uint32_t slices_mapped = 0;
  size_t scene_edges = 0;   // Edges of the scene as given.
  size_t kernel_edges = 0;  // Edges mapped (GrowEdges of them with a robot radius).
  // The kernel's work: the sum over slice mappings of the edges mapped
  // (theta_slices x kernel_edges for a full CPS).
  uint64_t edge_slices_mapped = 0;
  // Over the slices mapped (kFirstFound stopped early: those it mapped;
  // lazy kShortest: those it mapped with every edge, 0 when none).
  double clear_fraction = 0.0;
  uint32_t candidates_checked = 0;
  LazyShortestEnd lazy_end = LazyShortestEnd::kNotRun;
  // kFirstFound: mapping and verifying, which it interleaves (select_seconds
  // is then 0, unless nothing was found and the full CPS was ranked).
  double map_seconds = 0.0;
  double select_seconds = 0.0;
  // Chains: the visibility-graph lower bound on any free path's length
  // (visibility_graph.h; 0 when not computed) and the time to build the chain.
  double route_lower_bound = 0.0;
  double chain_seconds = 0.0;
};

struct PlanResult {
  PlanStatus status = PlanStatus::kNoParabolicPath;
  std::optional<PlannedPath> path;  // Set when status == kFound.
  // Every slice of the CPS, with one exception: kFirstFound that stopped
  // early and kShortest mapped lazily (status kFound, options.full_cps false)
  // have mapped only some slices (or some edges) and return a Cps without
  // slices rather than one that claims anything of slices never mapped.
  // NO_PARABOLIC_PATH always comes with all theta_slices slices (the proof).
  Cps cps;
  PlanStats stats;
};

// Checks options and endpoints; messages name the PlanRequest fields
// ("start", "goal", "options.theta_slices", ...), scene fields prefixed by
// `scene_prefix`.
[[nodiscard]] absl::Status ValidateQuery(const Scene& scene, Point2 start, Point2 goal,
                                         const PlanOptions& options,
                                         absl::string_view scene_prefix = "scene.");

// Steps 1-3 of Plan alone: validates the query, grows the edges by the robot
// radius and maps the CPS. `on_slices` as in CpsMapperOptions (may be empty).
[[nodiscard]] absl::StatusOr<Cps> MapQuery(
    const Scene& scene, Point2 start, Point2 goal, const PlanOptions& options,
    ThreadPool* pool, const StopToken& stop = StopToken(),
    std::function<void(const CpsSlice* slices, size_t begin, size_t end)> on_slices = {});

// `pool` may be null (plan on the calling thread).
[[nodiscard]] absl::StatusOr<PlanResult> Plan(const Scene& scene, Point2 start,
                                              Point2 goal, const PlanOptions& options,
                                              ThreadPool* pool,
                                              const StopToken& stop = StopToken());

}  // namespace parapath

#endif  // PARAPATH_CORE_PLANNER_H_
