// 3D planning by phi-plane slicing (the seed paper's sec. 3, last paragraph):
// a plane through S and T at skew angle phi (plane_cut.h) cuts the obstacles,
// and the 2D Geometry Mapping kernel (cps_mapper.h) runs unchanged on the cut.
//
//   1. Validate the query (ValidateQuery3).
//   2. R* = the farthest workspace-box corner from C, the same for every phi,
//      so rho means the same control-point distance in every plane.
//   3. For phi_j = pi j / M, j < M, in parallel on the pool: cut the scene
//      (BVH-culled) and map that plane's (theta, rho) CPS.
//   4. Rank every plane's clear area by the objective (path_selection.h) and
//      merge the rankings best first (ties go to the lower phi).
//   5. Lift each candidate to 3D, Q = C + q.x u + q.y v, and return the first
//      whose curve lies in its plane and passes the closed-form 3D check
//      against every triangle and the workspace with clearance >=
//      RequiredClearance (path_verifier3.h).
//
// The CPS is (phi, theta, rho): phi-slices x theta-slices x clear rho
// intervals. FOUND and NO_PARABOLIC_PATH are answers, not errors.
//
// kShortest without options.full_cps runs steps 3-5 lazily
// (lazy_shortest3.h): only the planes' parts near the path's ellipsoid are
// cut and only the slices that can still hold a shorter verified curve are
// mapped; the path is the same, bit for bit; the result's Cps3 then has
// planes without slices, and with no candidate accepted the full Cps3 is
// mapped and steps 4-5 run on it as usual.
//
// Objectives are the 2D ones, scored inside each plane: kShortest by exact
// arc length (the plane is an isometric copy, so that is the 3D length);
// kSafest by the in-plane clearance to the cut, an upper bound of the 3D
// clearance (a triangle off the plane may come closer), which the returned
// path's `clearance` reports exactly.
//
// Thread-safe: concurrent calls share only the pool. The result does not
// depend on the thread count.

#ifndef PARAPATH_CORE_PLANNER3_H_
#define PARAPATH_CORE_PLANNER3_H_

#include <cstddef>
#include <cstdint>
#include <optional>
#include <vector>

#include "absl/status/statusor.h"
#include "absl/strings/string_view.h"
#include "core/cps.h"
#include "core/geometry3.h"
#include "core/path_selection.h"
#include "core/plane_cut.h"
#include "core/scene.h"
#include "core/scene3.h"
#include "core/stop_token.h"
#include "core/thread_pool.h"

namespace parapath {

inline constexpr uint32_t kDefaultPhiSlices = 36;
inline constexpr uint32_t kMaxPhiSlices = 3600;
// phi_slices x theta_slices above this: INVALID_ARGUMENT (memory of the CPS).
inline constexpr uint64_t kMaxCps3Slices = 4'000'000;

struct PlanOptions3 {
  uint32_t theta_slices = 360;              // REQUIRES: kMinThetaSlices..kMaxThetaSlices.
  uint32_t phi_slices = kDefaultPhiSlices;  // REQUIRES: 1..kMaxPhiSlices.
  Objective objective = Objective::kShortest;
  double robot_radius = 0.0;  // World units, >= 0.
  uint32_t path_samples = 0;  // Points of the curve to return; 0 for none.
  // The normal of plane phi = 0 before it is made perpendicular to L;
  // unset: DefaultReferenceNormal (plane_cut.h).
  std::optional<Point3> reference_normal;
  // kShortest: cut and map every plane with everything even when less
  // suffices (the same path), so that Plan3Result.cps is the full CPS (the
  // API's include_cps sets it). Without it kShortest maps lazily
  // (lazy_shortest3.h); the other objectives always map everything.
  bool full_cps = false;
};

struct PlannedPath3 {
  Point3 start;
  Point3 control;
  Point3 goal;
  uint32_t phi_index = 0;
  double phi = 0.0;             // Radians, in [0, pi).
  double theta = 0.0;           // Radians, in the plane's coordinates.
  double rho = 0.0;             // In [0, 1).
  Point3 plane_normal;          // n(phi).
  double length = 0.0;          // Exact arc length, world units.
  double clearance = 0.0;       // Exact least 3D distance to any triangle or the
                                // workspace boundary, world units.
  double max_curvature = 0.0;   // 1 / world units.
  double plane_residual = 0.0;  // Largest |n . (P - C)| of the control points.
  std::vector<Point3> samples;
};

// One phi-slice of the 3D CPS: its plane, the 2D edges it cut (plane
// coordinates; workspace section first) and their (theta, rho) CPS.
struct PlaneCps {
  CuttingPlane plane;
  Polygon2 workspace;
  EdgeArrays edges;
  Cps cps{QueryFrame{}, {}, false};
  size_t triangles_visited = 0;
  size_t triangles_cut = 0;
};

struct Cps3 {
  double r_star = 0.0;
  Point3 reference_normal;  // n0, perpendicular to L.
  std::vector<PlaneCps> planes;

  [[nodiscard]] bool IsFull() const;
  // Mean over planes of the clear fraction of the (theta, rho) area.
  [[nodiscard]] double ClearFraction() const;
};

struct Plan3Stats {
  uint32_t phi_slices = 0;
  uint32_t theta_slices = 0;
  size_t scene_triangles = 0;
  // Lazy kShortest (found without the full CPS): over every cut it made
  // (planes cut near the path's ellipsoid, some at several levels), and the
  // edges of each plane's widest level.
  size_t triangles_visited = 0;  // Summed over planes (BVH survivors).
  size_t triangles_cut = 0;      // Summed over planes.
  size_t kernel_edges = 0;       // 2D edges mapped, summed over planes.
  uint32_t slices_mapped = 0;  // (phi, theta) slices mapped; all of them for a full CPS.
  double clear_fraction = 0.0;
  uint32_t candidates_checked = 0;
  double map_seconds = 0.0;  // Cutting and mapping, wall time.
  double select_seconds = 0.0;
};

enum class PlanStatus3 { kFound, kNoParabolicPath };

struct Plan3Result {
  PlanStatus3 status = PlanStatus3::kNoParabolicPath;
  std::optional<PlannedPath3> path;
  Cps3 cps;
  Plan3Stats stats;
};

// Checks options and endpoints; messages name the PlanRequest3 fields
// ("start", "goal", "options.phi_slices", ...), scene fields prefixed by
// `scene_prefix`.
[[nodiscard]] absl::Status ValidateQuery3(const Scene3& scene, Point3 start, Point3 goal,
                                          const PlanOptions3& options,
                                          absl::string_view scene_prefix = "scene.");

// Steps 1-3 alone.
[[nodiscard]] absl::StatusOr<Cps3> MapQuery3(const Scene3& scene, Point3 start,
                                             Point3 goal, const PlanOptions3& options,
                                             ThreadPool* pool,
                                             const StopToken& stop = StopToken());

// `pool` may be null (plan on the calling thread).
[[nodiscard]] absl::StatusOr<Plan3Result> Plan3(const Scene3& scene, Point3 start,
                                                Point3 goal, const PlanOptions3& options,
                                                ThreadPool* pool,
                                                const StopToken& stop = StopToken());

}  // namespace parapath

#endif  // PARAPATH_CORE_PLANNER3_H_
