#include "core/planner.h"

#include <chrono>
#include <cmath>
#include <utility>

#include "absl/strings/str_cat.h"
#include "core/chain_planner.h"
#include "core/cps_mapper.h"
#include "core/curvature_bound.h"
#include "core/heading_planner.h"
#include "core/path_verifier.h"
#include "core/quadratic_bezier.h"
#include "core/query_frame.h"
#include "core/robot_offset.h"
#include "core/scene_validation.h"

namespace parapath {
namespace {

double SecondsSince(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

}  // namespace

absl::Status ValidateQuery(const Scene& scene, Point2 start, Point2 goal,
                           const PlanOptions& options, absl::string_view scene_prefix) {
  if (options.theta_slices < kMinThetaSlices || options.theta_slices > kMaxThetaSlices) {
    return absl::InvalidArgumentError(
        absl::StrCat("options.theta_slices: ", options.theta_slices, " is outside [",
                     kMinThetaSlices, ", ", kMaxThetaSlices, "]"));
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
  for (const auto& [value, name] :
       {std::pair{options.start_heading, "options.start_heading"},
        std::pair{options.goal_heading, "options.goal_heading"}}) {
    if (value.has_value() && !std::isfinite(*value)) {
      return absl::InvalidArgumentError(
          absl::StrCat(name, ": must be a finite number of radians, got ", *value));
    }
  }
  if (options.max_curvature.has_value() &&
      !(std::isfinite(*options.max_curvature) && *options.max_curvature > 0.0)) {
    return absl::InvalidArgumentError(
        absl::StrCat("options.max_curvature: must be a finite number > 0, got ",
                     *options.max_curvature));
  }
  if (absl::Status s =
          ValidateEndpoint(scene, start, "start", options.robot_radius, scene_prefix);
      !s.ok()) {
    return s;
  }
  if (absl::Status s =
          ValidateEndpoint(scene, goal, "goal", options.robot_radius, scene_prefix);
      !s.ok()) {
    return s;
  }
  const QueryFrame frame = QueryFrame::Create(start, goal, scene.workspace());
  if (!(frame.length() > 1e-12 * frame.r_star())) {
    return absl::InvalidArgumentError("goal: coincides with start");
  }
  return absl::OkStatus();
}

absl::StatusOr<Cps> MapQuery(
    const Scene& scene, Point2 start, Point2 goal, const PlanOptions& options,
    ThreadPool* pool, const StopToken& stop,
    std::function<void(const CpsSlice* slices, size_t begin, size_t end)> on_slices) {
  if (absl::Status s = ValidateQuery(scene, start, goal, options); !s.ok()) return s;
  const QueryFrame frame = QueryFrame::Create(start, goal, scene.workspace());
  CpsMapperOptions mapper_options;
  mapper_options.theta_slices = options.theta_slices;
  mapper_options.on_slices = std::move(on_slices);
  if (options.robot_radius > 0.0) {
    return CpsMapper(pool).Map(GrowEdges(scene.edges(), options.robot_radius), frame,
                               mapper_options, stop);
  }
  return CpsMapper(pool).Map(scene.edges(), frame, mapper_options, stop);
}

namespace {

// The single-parabola answer (steps 1-5).
absl::StatusOr<PlanResult> PlanParabola(const Scene& scene, Point2 start, Point2 goal,
                                        const PlanOptions& options, ThreadPool* pool,
                                        const StopToken& stop) {
  if (options.start_heading.has_value() || options.goal_heading.has_value()) {
    if (absl::Status s = ValidateQuery(scene, start, goal, options); !s.ok()) return s;
    return PlanWithHeadings(scene, start, goal, options, stop);
  }
  auto t0 = std::chrono::steady_clock::now();
  absl::StatusOr<Cps> cps = MapQuery(scene, start, goal, options, pool, stop);
  if (!cps.ok()) return cps.status();
  if (options.max_curvature.has_value())
    *cps = BoundCurvature(*cps, *options.max_curvature);
  const EdgeArrays& edges = scene.edges();
  PlanResult result{PlanStatus::kNoParabolicPath, std::nullopt, *std::move(cps), {}};
  const QueryFrame& frame = result.cps.frame();
  result.stats.theta_slices = options.theta_slices;
  result.stats.scene_edges = edges.num_edges();
  result.stats.kernel_edges = options.robot_radius > 0.0
                                  ? kGrownEdgesPerEdge * edges.num_edges()
                                  : edges.num_edges();
  result.stats.clear_fraction = result.cps.ClearFraction();
  result.stats.map_seconds = SecondsSince(t0);

  t0 = std::chrono::steady_clock::now();
  CandidateRanking ranking(result.cps, options.objective, edges);
  const double required = RequiredClearance(options.robot_radius, frame.r_star());
  CpsPoint c;
  while (ranking.Next(&c)) {
    if (absl::Status s = stop.Check(); !s.ok()) return s;
    ++result.stats.candidates_checked;
    const QuadraticBezier curve(start, frame.ControlPoint(c.theta, c.rho), goal);
    const CurveCheck check = CheckCurve(curve, edges);
    if (check.collides || check.clearance < required) continue;
    if (options.max_curvature.has_value() &&
        !(curve.MaxCurvature() <= *options.max_curvature)) {
      continue;
    }
    PlannedPath path;
    path.start = start;
    path.control = curve.p1();
    path.goal = goal;
    path.theta = c.theta;
    path.rho = c.rho;
    path.length = curve.ArcLength();
    path.clearance = check.clearance;
    path.max_curvature = curve.MaxCurvature();
    if (options.path_samples >= 2) path.samples = curve.Sample(options.path_samples);
    result.path = std::move(path);
    result.status = PlanStatus::kFound;
    break;
  }
  result.stats.select_seconds = SecondsSince(t0);
  return result;
}

}  // namespace

absl::StatusOr<PlanResult> Plan(const Scene& scene, Point2 start, Point2 goal,
                                const PlanOptions& options, ThreadPool* pool,
                                const StopToken& stop) {
  absl::StatusOr<PlanResult> result =
      PlanParabola(scene, start, goal, options, pool, stop);
  if (!result.ok() || result->status == PlanStatus::kFound || !options.allow_chain) {
    return result;
  }
  const auto t0 = std::chrono::steady_clock::now();
  absl::StatusOr<ChainResult> chain = PlanChain(scene, start, goal, options, stop);
  if (!chain.ok()) return chain.status();
  result->stats.route_lower_bound = chain->lower_bound;
  result->stats.chain_seconds = SecondsSince(t0);
  if (chain->path.has_value()) {
    result->status = PlanStatus::kFoundChain;
    result->path = *std::move(chain->path);
  }
  return result;
}

}  // namespace parapath
