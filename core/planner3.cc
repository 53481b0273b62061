#include "core/planner3.h"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <memory>
#include <queue>
#include <utility>
#include <variant>

#include "absl/strings/str_cat.h"
#include "core/cps_mapper.h"
#include "core/lazy_shortest3.h"
#include "core/path_verifier.h"
#include "core/path_verifier3.h"
#include "core/planner.h"
#include "core/quadratic_bezier.h"
#include "core/query_frame.h"
#include "core/status_macros.h"

namespace parapath {
namespace {

double SecondsSince(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

double RStar(const OrientedBox3& box, Point3 c) {
  double r = 0.0;
  for (int i = 0; i < 8; ++i) r = std::max(r, Norm(box.Corner(i) - c));
  return r;
}

Point3 ReferenceNormal(Point3 start, Point3 goal, const PlanOptions3& options) {
  return options.reference_normal.has_value() ? *options.reference_normal
                                              : DefaultReferenceNormal(start, goal);
}

}  // namespace

bool Cps3::IsFull() const {
  return std::all_of(planes.begin(), planes.end(),
                     [](const PlaneCps& p) { return p.cps.IsFull(); });
}

double Cps3::ClearFraction() const {
  if (planes.empty()) return 0.0;
  double sum = 0.0;
  for (const PlaneCps& p : planes) sum += p.cps.ClearFraction();
  return sum / static_cast<double>(planes.size());
}

absl::Status ValidateQuery3(const Scene3& scene, Point3 start, Point3 goal,
                            const PlanOptions3& options, absl::string_view scene_prefix) {
  if (options.theta_slices < kMinThetaSlices || options.theta_slices > kMaxThetaSlices) {
    return absl::InvalidArgumentError(
        absl::StrCat("options.theta_slices: ", options.theta_slices, " is outside [",
                     kMinThetaSlices, ", ", kMaxThetaSlices, "]"));
  }
  if (options.phi_slices < 1 || options.phi_slices > kMaxPhiSlices) {
    return absl::InvalidArgumentError(
        absl::StrCat("options.phi_slices: ", options.phi_slices, " is outside [1, ",
                     kMaxPhiSlices, "]"));
  }
  if (static_cast<uint64_t>(options.phi_slices) * options.theta_slices > kMaxCps3Slices) {
    return absl::InvalidArgumentError(absl::StrCat(
        "options.phi_slices: ", options.phi_slices, " x options.theta_slices ",
        options.theta_slices, " exceeds ", kMaxCps3Slices, " slices"));
  }
  if (!std::isfinite(options.robot_radius) || options.robot_radius < 0.0) {
    return absl::InvalidArgumentError(
        absl::StrCat("options.robot_radius: must be a finite number >= 0, got ",
                     options.robot_radius));
  }
  if (options.path_samples == 1 || options.path_samples > kMaxPathSamples) {
    return absl::InvalidArgumentError(
        absl::StrCat("options.path_samples: ", options.path_samples,
                     " is neither 0 nor in [2, ", kMaxPathSamples, "]"));
  }
  RETURN_IF_ERROR(
      ValidateEndpoint3(scene, start, "start", options.robot_radius, scene_prefix));
  RETURN_IF_ERROR(
      ValidateEndpoint3(scene, goal, "goal", options.robot_radius, scene_prefix));
  const double r_star = RStar(scene.workspace(), 0.5 * (start + goal));
  if (!(Norm(goal - start) > 1e-12 * r_star)) {
    return absl::InvalidArgumentError("goal: coincides with start");
  }
  if (options.reference_normal.has_value() &&
      !IsUsableReferenceNormal(start, goal, *options.reference_normal)) {
    return absl::InvalidArgumentError(
        "options.reference_normal: must be finite and not parallel to goal - start");
  }
  return absl::OkStatus();
}

absl::StatusOr<Cps3> MapQuery3(const Scene3& scene, Point3 start, Point3 goal,
                               const PlanOptions3& options, ThreadPool* pool,
                               const StopToken& stop) {
  RETURN_IF_ERROR(ValidateQuery3(scene, start, goal, options));
  const uint32_t m = options.phi_slices;
  const Point3 n_ref = ReferenceNormal(start, goal, options);
  Cps3 out;
  out.r_star = RStar(scene.workspace(), 0.5 * (start + goal));
  out.planes.resize(m);
  const double half = 0.5 * Norm(goal - start);
  const QueryFrame frame = QueryFrame::WithRStar({-half, 0.0}, {half, 0.0}, out.r_star);
  CpsMapperOptions mapper_options;
  mapper_options.theta_slices = options.theta_slices;

  // With at least as many planes as threads, each plane is one task mapped on
  // its thread; with fewer, planes go one after another and each maps its
  // theta-slices on the pool. Either way every plane's CPS is the same
  // deterministic computation.
  const bool planes_in_parallel =
      pool != nullptr && static_cast<int>(m) >= pool->num_threads();
  const CpsMapper mapper(planes_in_parallel ? nullptr : pool);
  std::atomic<bool> failed{false};
  std::vector<absl::Status> status(m);
  auto map_plane = [&](size_t j) {
    if (failed.load(std::memory_order_relaxed)) return;
    PlaneCps& p = out.planes[j];
    p.plane = PlaneForPhi(start, goal, n_ref, PhiForIndex(static_cast<uint32_t>(j), m));
    PlaneSection section = CutScene(scene, p.plane, options.robot_radius);
    p.workspace = std::move(section.workspace);
    p.edges = std::move(section.edges);
    p.triangles_visited = section.triangles_visited;
    p.triangles_cut = section.triangles_cut;
    absl::StatusOr<Cps> cps = mapper.Map(p.edges, frame, mapper_options, stop);
    if (!cps.ok()) {
      status[j] = cps.status();
      failed.store(true, std::memory_order_relaxed);
      return;
    }
    p.cps = *std::move(cps);
  };
  if (planes_in_parallel) {
    pool->ParallelFor(m, 1, [&](size_t b, size_t e) {
      for (size_t j = b; j < e; ++j) map_plane(j);
    });
  } else {
    for (size_t j = 0; j < m; ++j) map_plane(j);
  }
  if (failed.load()) {
    for (const absl::Status& s : status) {
      RETURN_IF_ERROR(s);
    }
    absl::Status s = stop.Check();
    return s.ok() ? absl::CancelledError("mapping stopped") : s;
  }
  const Point3 u = Normalized(goal - start);
  out.reference_normal = Normalized(n_ref - Dot(n_ref, u) * u);
  return out;
}

namespace {

PlannedPath3 MakePath3(const CuttingPlane& plane, uint32_t plane_index, const CpsPoint& c,
                       const Bezier3& curve, const CurveCheck3& check, double residual,
                       const PlanOptions3& options) {
  const QuadraticBezier flat(plane.ToPlane(curve.p0), plane.ToPlane(curve.p1),
                             plane.ToPlane(curve.p2));
  PlannedPath3 path;
  path.start = curve.p0;
  path.control = curve.p1;
  path.goal = curve.p2;
  path.phi_index = plane_index;
  path.phi = plane.phi;
  path.theta = c.theta;
  path.rho = c.rho;
  path.plane_normal = plane.normal;
  path.length = flat.ArcLength();
  path.clearance = check.clearance;
  path.max_curvature = flat.MaxCurvature();
  path.plane_residual = residual;
  if (options.path_samples >= 2) {
    path.samples.reserve(options.path_samples);
    for (uint32_t i = 0; i < options.path_samples; ++i) {
      path.samples.push_back(
          curve.Eval(static_cast<double>(i) / (options.path_samples - 1)));
    }
  }
  return path;
}

// kShortest mapped lazily (lazy_shortest3.h): a result when a candidate was
// accepted, otherwise the full Cps3 for the usual selection.
absl::StatusOr<std::variant<Plan3Result, Cps3>> LazyShortest3(const Scene3& scene,
                                                              Point3 start, Point3 goal,
                                                              const PlanOptions3& options,
                                                              ThreadPool* pool,
                                                              const StopToken& stop) {
  const auto t0 = std::chrono::steady_clock::now();
  RETURN_IF_ERROR(ValidateQuery3(scene, start, goal, options));
  const uint32_t m = options.phi_slices;
  const Point3 n_ref = ReferenceNormal(start, goal, options);
  const double r_star = RStar(scene.workspace(), 0.5 * (start + goal));
  const double half = 0.5 * Norm(goal - start);
  const QueryFrame frame = QueryFrame::WithRStar({-half, 0.0}, {half, 0.0}, r_star);
  std::vector<CuttingPlane> planes(m);
  for (uint32_t j = 0; j < m; ++j)
    planes[j] = PlaneForPhi(start, goal, n_ref, PhiForIndex(j, m));
  LazyShortest3Options lazy_options;
  lazy_options.theta_slices = options.theta_slices;
  lazy_options.robot_radius = options.robot_radius;
  lazy_options.required_clearance = RequiredClearance(options.robot_radius, r_star);
  lazy_options.plane_tolerance = 1e-9 * r_star;
  ASSIGN_OR_RETURN(
      LazyShortest3Result lazy,
      FindShortestPath3(scene, start, goal, planes, frame, lazy_options, pool, stop));
  const Point3 u = Normalized(goal - start);
  Cps3 cps;
  cps.r_star = r_star;
  cps.reference_normal = Normalized(n_ref - Dot(n_ref, u) * u);
  if (!lazy.found) {
    cps.planes = *std::move(lazy.planes);
    return cps;
  }
  // Planes mapped in part: planes without slices rather than claims of
  // slices never mapped (as 2D SHORTEST, planner.h).
  cps.planes.resize(m);
  for (uint32_t j = 0; j < m; ++j) {
    cps.planes[j].plane = planes[j];
    cps.planes[j].cps = Cps(frame, {}, false);
  }
  Plan3Result result;
  result.status = PlanStatus3::kFound;
  const CuttingPlane& plane = planes[lazy.plane];
  const Bezier3 curve{
      start, plane.FromPlane(frame.ControlPoint(lazy.point.theta, lazy.point.rho)), goal};
  result.path =
      MakePath3(plane, lazy.plane, lazy.point, curve, lazy.check, lazy.residual, options);
  result.cps = std::move(cps);
  Plan3Stats& stats = result.stats;
  stats.phi_slices = options.phi_slices;
  stats.theta_slices = options.theta_slices;
  stats.scene_triangles = scene.num_triangles();
  stats.triangles_visited = lazy.triangles_visited;
  stats.triangles_cut = lazy.triangles_cut;
  stats.kernel_edges = lazy.kernel_edges;
  stats.slices_mapped = lazy.slices_mapped;
  stats.candidates_checked = lazy.candidates_checked;
  stats.map_seconds = SecondsSince(t0);
  return result;
}

}  // namespace

absl::StatusOr<Plan3Result> Plan3(const Scene3& scene, Point3 start, Point3 goal,
                                  const PlanOptions3& options, ThreadPool* pool,
                                  const StopToken& stop) {
  auto t0 = std::chrono::steady_clock::now();
  absl::StatusOr<Cps3> cps = absl::UnknownError("not mapped");
  if (options.objective == Objective::kShortest && !options.full_cps) {
    absl::StatusOr<std::variant<Plan3Result, Cps3>> lazy =
        LazyShortest3(scene, start, goal, options, pool, stop);
    if (!lazy.ok()) return lazy.status();
    if (Plan3Result* found = std::get_if<Plan3Result>(&*lazy)) return std::move(*found);
    cps = std::get<Cps3>(*std::move(lazy));  // Nothing accepted: the full Cps3.
  } else {
    cps = MapQuery3(scene, start, goal, options, pool, stop);
  }
  if (!cps.ok()) return cps.status();
  Plan3Result result;
  result.cps = *std::move(cps);
  const std::vector<PlaneCps>& planes = result.cps.planes;
  Plan3Stats& stats = result.stats;
  stats.phi_slices = options.phi_slices;
  stats.theta_slices = options.theta_slices;
  stats.scene_triangles = scene.num_triangles();
  stats.slices_mapped = options.phi_slices * options.theta_slices;
  for (const PlaneCps& p : planes) {
    stats.triangles_visited += p.triangles_visited;
    stats.triangles_cut += p.triangles_cut;
    stats.kernel_edges += p.edges.num_edges();
  }
  stats.clear_fraction = result.cps.ClearFraction();
  stats.map_seconds = SecondsSince(t0);

  t0 = std::chrono::steady_clock::now();
  // One ranking per plane, merged best first: a heap of each plane's next
  // candidate.
  std::vector<std::unique_ptr<CandidateRanking>> rankings;
  rankings.reserve(planes.size());
  struct Head {
    CpsPoint point;
    uint32_t plane;
  };
  auto worse = [](const Head& a, const Head& b) {
    if (a.point.score != b.point.score) return a.point.score < b.point.score;
    return a.plane > b.plane;
  };
  std::priority_queue<Head, std::vector<Head>, decltype(worse)> heads(worse);
  for (uint32_t j = 0; j < planes.size(); ++j) {
    rankings.push_back(std::make_unique<CandidateRanking>(
        planes[j].cps, options.objective, planes[j].edges));
    CpsPoint c;
    if (rankings[j]->Next(&c)) heads.push({c, j});
  }
  const double required = RequiredClearance(options.robot_radius, result.cps.r_star);
  const double plane_tolerance = 1e-9 * result.cps.r_star;
  while (!heads.empty()) {
    RETURN_IF_ERROR(stop.Check());
    const Head h = heads.top();
    heads.pop();
    {
      CpsPoint next;
      if (rankings[h.plane]->Next(&next)) heads.push({next, h.plane});
    }
    ++stats.candidates_checked;
    const PlaneCps& p = planes[h.plane];
    const Point2 q = p.cps.frame().ControlPoint(h.point.theta, h.point.rho);
    const Bezier3 curve{start, p.plane.FromPlane(q), goal};
    const double residual = std::max({std::abs(p.plane.SignedDistance(curve.p0)),
                                      std::abs(p.plane.SignedDistance(curve.p1)),
                                      std::abs(p.plane.SignedDistance(curve.p2))});
    if (!(residual <= plane_tolerance)) continue;
    const CurveCheck3 check = CheckCurve3(curve, scene);
    if (check.collides || check.clearance < required) continue;
    result.path = MakePath3(p.plane, h.plane, h.point, curve, check, residual, options);
    result.status = PlanStatus3::kFound;
    break;
  }
  stats.select_seconds = SecondsSince(t0);
  return result;
}

}  // namespace parapath
