// SHORTEST in 3D without mapping every plane's whole CPS: the phi-plane
// source of the exact lazy replay (shortest_merge.h), which gives the answer
// Plan3's SHORTEST gives on the full (phi, theta, rho) CPS (planner3.h), bit
// for bit, having verified the same candidates.
//
// The lists are every plane's slices (and its ST); the replay's key
// (length, plane, theta, rho) is Plan3's merge of the planes' rankings. A
// level of length X cuts a plane only where it meets the ellipsoid
// |PS| + |PT| <= X + 2 eta (CutSceneNear: the BVH visits the boxes that
// straddle the plane and come within that ellipsoid; of their cuts, the edges
// that meet the plane's ellipse are kept), so it is exact for every curve of
// the plane of length <= X; each edge is one of CutScene's, bit for bit. The
// full level is CutScene itself, as MapQuery3 maps it. Candidates are verified
// as Plan3 verifies them (in the plane, then CheckCurve3 against the scene).
//
// When no candidate is accepted, the result carries the full Cps3, bit for
// bit MapQuery3's, for Plan3's usual selection.
//
// Thread-safe: concurrent calls share only the pool; the result does not
// depend on the thread count.

#ifndef PARAPATH_CORE_LAZY_SHORTEST3_H_
#define PARAPATH_CORE_LAZY_SHORTEST3_H_

#include <cstddef>
#include <cstdint>
#include <optional>
#include <vector>

#include "absl/status/statusor.h"
#include "core/path_selection.h"
#include "core/path_verifier3.h"
#include "core/plane_cut.h"
#include "core/planner3.h"
#include "core/query_frame.h"
#include "core/scene3.h"
#include "core/stop_token.h"
#include "core/thread_pool.h"

namespace parapath {

struct LazyShortest3Options {
  uint32_t theta_slices = 360;
  double robot_radius = 0.0;
  double required_clearance = 0.0;  // RequiredClearance(robot_radius, R*).
  double plane_tolerance = 0.0;     // Plan3's: 1e-9 R*.
};

struct LazyShortest3Result {
  bool found = false;
  uint32_t plane = 0;  // When found: the plane's index, the point and its check.
  CpsPoint point;
  CurveCheck3 check;
  double residual = 0.0;  // Largest distance of the control points to the plane.
  // When not found: every plane cut and mapped with everything, bit for bit
  // MapQuery3's planes (reference_normal and r_star are the caller's).
  std::optional<std::vector<PlaneCps>> planes;
  uint32_t candidates_checked = 0;
  uint32_t slices_mapped = 0;    // Distinct (plane, slice) pairs mapped.
  size_t triangles_visited = 0;  // Summed over every level's cuts.
  size_t triangles_cut = 0;
  size_t kernel_edges = 0;  // Summed over planes: their widest level's edges.
};

// `planes` are the query's cutting planes (PlaneForPhi, phi_j = pi j / M),
// `frame` the planes' common 2D frame (S = (-|L|/2, 0), T = (|L|/2, 0), R*).
// REQUIRES: a query that ValidateQuery3 accepts.
[[nodiscard]] absl::StatusOr<LazyShortest3Result> FindShortestPath3(
    const Scene3& scene, Point3 start, Point3 goal,
    const std::vector<CuttingPlane>& planes, const QueryFrame& frame,
    const LazyShortest3Options& options, ThreadPool* pool,
    const StopToken& stop = StopToken());

}  // namespace parapath

#endif  // PARAPATH_CORE_LAZY_SHORTEST3_H_
