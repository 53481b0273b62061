#include "core/planner.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <string>
#include <utility>
#include <variant>

#include "absl/strings/str_cat.h"
#include "core/chain_planner.h"
#include "core/cps_mapper.h"
#include "core/curvature_bound.h"
#include "core/first_found.h"
#include "core/heading_planner.h"
#include "core/lazy_shortest.h"
#include "core/path_verifier.h"
#include "core/quadratic_bezier.h"
#include "core/query_frame.h"
#include "core/robot_offset.h"
#include "core/scene_validation.h"
#include "core/status_macros.h"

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
  RETURN_IF_ERROR(
      ValidateEndpoint(scene, start, "start", options.robot_radius, scene_prefix));
  RETURN_IF_ERROR(
      ValidateEndpoint(scene, goal, "goal", options.robot_radius, scene_prefix));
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
  RETURN_IF_ERROR(ValidateQuery(scene, start, goal, options));
  const QueryFrame frame = QueryFrame::Create(start, goal, scene.workspace());
  CpsMapperOptions mapper_options;
  mapper_options.theta_slices = options.theta_slices;
  mapper_options.on_slices = std::move(on_slices);
  if (options.robot_radius > 0.0) {
    return CpsMapper(pool).Map(*scene.GrownEdges(options.robot_radius), frame,
                               mapper_options, stop);
  }
  return CpsMapper(pool).Map(scene.edges(), frame, mapper_options, stop);
}

namespace {

PlannedPath MakePath(const QuadraticBezier& curve, const CpsPoint& c,
                     const CurveCheck& check, const PlanOptions& options) {
  PlannedPath path;
  path.start = curve.p0();
  path.control = curve.p1();
  path.goal = curve.p2();
  path.theta = c.theta;
  path.rho = c.rho;
  path.length = curve.ArcLength();
  path.clearance = check.clearance;
  path.max_curvature = curve.MaxCurvature();
  if (options.path_samples >= 2) path.samples = curve.Sample(options.path_samples);
  return path;
}

// FIRST_FOUND (first_found.h): a PlanResult when a candidate was accepted,
// otherwise the full CPS for the usual selection.
absl::StatusOr<std::variant<PlanResult, Cps>> FirstFound(const Scene& scene, Point2 start,
                                                         Point2 goal,
                                                         const PlanOptions& options,
                                                         ThreadPool* pool,
                                                         const StopToken& stop) {
  const auto t0 = std::chrono::steady_clock::now();
  RETURN_IF_ERROR(ValidateQuery(scene, start, goal, options));
  const QueryFrame frame = QueryFrame::Create(start, goal, scene.workspace());
  FirstFoundOptions ff_options;
  ff_options.theta_slices = options.theta_slices;
  ff_options.required_clearance = RequiredClearance(options.robot_radius, frame.r_star());
  ff_options.max_curvature = options.max_curvature;
  ff_options.map_every_slice = options.full_cps;
  const EdgeArrays& edges = scene.edges();
  ASSIGN_OR_RETURN(FirstFoundResult ff,
                   options.robot_radius > 0.0
                       ? FindFirstPath(*scene.GrownEdges(options.robot_radius), edges,
                                       frame, ff_options, pool, stop)
                       : FindFirstPath(edges, edges, frame, ff_options, pool, stop));
  if (!ff.found) return *std::move(ff.cps);  // Every slice mapped.
  // An early stop leaves slices unmapped: the CPS then has no slices rather
  // than claiming anything of them (planner.h).
  Cps cps = ff.cps.has_value() ? *std::move(ff.cps) : Cps(frame, {}, ff.straight_clear);
  if (ff.cps.has_value() && options.max_curvature.has_value()) {
    cps = BoundCurvature(cps, *options.max_curvature);
  }
  PlanResult result{PlanStatus::kFound, std::nullopt, std::move(cps), {}};
  const QuadraticBezier curve(start, frame.ControlPoint(ff.point.theta, ff.point.rho),
                              goal);
  result.path = MakePath(curve, ff.point, ff.check, options);
  result.stats.theta_slices = options.theta_slices;
  result.stats.slices_mapped = ff.slices_mapped;
  result.stats.scene_edges = edges.num_edges();
  result.stats.kernel_edges = options.robot_radius > 0.0
                                  ? scene.GrownEdges(options.robot_radius)->num_edges()
                                  : edges.num_edges();
  result.stats.clear_fraction = result.cps.theta_slices() == options.theta_slices
                                    ? result.cps.ClearFraction()
                                    : ff.mapped_clear_fraction;
  result.stats.candidates_checked = ff.candidates_checked;
  result.stats.edge_slices_mapped =
      static_cast<uint64_t>(ff.slices_mapped) * result.stats.kernel_edges;
  result.stats.map_seconds = SecondsSince(t0);
  return result;
}

// SHORTEST mapped lazily (lazy_shortest.h): `found` when a candidate was
// accepted (the one SHORTEST on the full CPS accepts), otherwise the full CPS
// for the usual selection; `end` says which.
struct LazyShortestPlan {
  std::optional<PlanResult> found;
  std::optional<Cps> cps;
  LazyShortestEnd end = LazyShortestEnd::kNotRun;
};

absl::StatusOr<LazyShortestPlan> LazyShortest(const Scene& scene, Point2 start,
                                              Point2 goal, const PlanOptions& options,
                                              ThreadPool* pool, const StopToken& stop) {
  const auto t0 = std::chrono::steady_clock::now();
  RETURN_IF_ERROR(ValidateQuery(scene, start, goal, options));
  const QueryFrame frame = QueryFrame::Create(start, goal, scene.workspace());
  LazyShortestOptions lazy_options;
  lazy_options.theta_slices = options.theta_slices;
  lazy_options.required_clearance =
      RequiredClearance(options.robot_radius, frame.r_star());
  lazy_options.max_curvature = options.max_curvature;
  const EdgeArrays& edges = scene.edges();
  const std::shared_ptr<const EdgeArrays> grown =
      options.robot_radius > 0.0 ? scene.GrownEdges(options.robot_radius) : nullptr;
  ASSIGN_OR_RETURN(LazyShortestResult lazy,
                   FindShortestPath(grown != nullptr ? *grown : edges, edges, frame,
                                    lazy_options, pool, stop));
  LazyShortestPlan plan;
  switch (lazy.outcome) {
    case LazyOutcome::kAccepted:
      plan.end = LazyShortestEnd::kAccepted;
      break;
    case LazyOutcome::kExhausted:
      plan.end = LazyShortestEnd::kExhausted;
      break;
    case LazyOutcome::kNoCandidate:
      plan.end = LazyShortestEnd::kNoCandidate;
      break;
    case LazyOutcome::kInconsistent:
      plan.end = LazyShortestEnd::kInconsistent;
      break;
    case LazyOutcome::kProvedNearby:
      plan.end = LazyShortestEnd::kProvedNearby;
      break;
  }
  if (!lazy.found) {
    plan.cps = *std::move(lazy.cps);  // Every slice mapped.
    return plan;
  }
  // Slices were mapped in part only: the CPS has no slices rather than
  // claiming anything of them (planner.h).
  PlanResult result{
      PlanStatus::kFound, std::nullopt, Cps(frame, {}, lazy.straight_clear), {}};
  const QuadraticBezier curve(start, frame.ControlPoint(lazy.point.theta, lazy.point.rho),
                              goal);
  result.path = MakePath(curve, lazy.point, lazy.check, options);
  result.stats.theta_slices = options.theta_slices;
  result.stats.slices_mapped = lazy.slices_mapped;
  result.stats.scene_edges = edges.num_edges();
  result.stats.kernel_edges = options.robot_radius > 0.0
                                  ? scene.GrownEdges(options.robot_radius)->num_edges()
                                  : edges.num_edges();
  result.stats.edge_slices_mapped = lazy.edge_slices;
  result.stats.clear_fraction = lazy.full_clear_fraction;
  result.stats.candidates_checked = lazy.candidates_checked;
  result.stats.lazy_end = plan.end;
  result.stats.map_seconds = SecondsSince(t0);
  plan.found = std::move(result);
  return plan;
}

// The single-parabola answer (steps 1-5).
absl::StatusOr<PlanResult> PlanParabola(const Scene& scene, Point2 start, Point2 goal,
                                        const PlanOptions& options, ThreadPool* pool,
                                        const StopToken& stop) {
  if (options.start_heading.has_value() || options.goal_heading.has_value()) {
    RETURN_IF_ERROR(ValidateQuery(scene, start, goal, options));
    return PlanWithHeadings(scene, start, goal, options, stop);
  }
  auto t0 = std::chrono::steady_clock::now();
  absl::StatusOr<Cps> cps = absl::UnknownError("not mapped");
  LazyShortestEnd lazy_end = LazyShortestEnd::kNotRun;
  if (options.objective == Objective::kFirstFound) {
    absl::StatusOr<std::variant<PlanResult, Cps>> ff =
        FirstFound(scene, start, goal, options, pool, stop);
    if (!ff.ok()) return ff.status();
    if (PlanResult* found = std::get_if<PlanResult>(&*ff)) return std::move(*found);
    // Nothing accepted: the full CPS, on which SHORTEST's ranking (the same
    // candidates) gives the usual answer: NO_PARABOLIC_PATH or the errors.
    cps = std::get<Cps>(*std::move(ff));
  } else if (options.objective == Objective::kShortest && !options.full_cps) {
    ASSIGN_OR_RETURN(LazyShortestPlan lazy,
                     LazyShortest(scene, start, goal, options, pool, stop));
    if (lazy.found.has_value()) return *std::move(lazy.found);
    // Nothing accepted: the full CPS, bit for bit MapQuery's.
    cps = *std::move(lazy.cps);
    lazy_end = lazy.end;
  } else {
    cps = MapQuery(scene, start, goal, options, pool, stop);
  }
  if (!cps.ok()) return cps.status();
  if (options.max_curvature.has_value())
    *cps = BoundCurvature(*cps, *options.max_curvature);
  const EdgeArrays& edges = scene.edges();
  PlanResult result{PlanStatus::kNoParabolicPath, std::nullopt, *std::move(cps), {}};
  const QueryFrame& frame = result.cps.frame();
  result.stats.theta_slices = options.theta_slices;
  result.stats.slices_mapped = options.theta_slices;
  result.stats.scene_edges = edges.num_edges();
  result.stats.kernel_edges = options.robot_radius > 0.0
                                  ? scene.GrownEdges(options.robot_radius)->num_edges()
                                  : edges.num_edges();
  result.stats.edge_slices_mapped =
      static_cast<uint64_t>(options.theta_slices) * result.stats.kernel_edges;
  result.stats.lazy_end = lazy_end;
  result.stats.clear_fraction = result.cps.ClearFraction();
  result.stats.map_seconds = SecondsSince(t0);

  t0 = std::chrono::steady_clock::now();
  CandidateRanking ranking(result.cps, options.objective, edges);
  const double required = RequiredClearance(options.robot_radius, frame.r_star());
  CpsPoint c;
  // The best rejected candidate, for the error below.
  CurveCheck closest_rejected;
  closest_rejected.clearance = -1.0;
  // Candidates free of the edges but over max_curvature (the cut of
  // BoundCurvature is exact up to rounding at the cap).
  uint32_t curvature_rejected = 0;
  while (ranking.Next(&c)) {
    RETURN_IF_ERROR(stop.Check());
    ++result.stats.candidates_checked;
    const QuadraticBezier curve(start, frame.ControlPoint(c.theta, c.rho), goal);
    const CurveCheck check = CheckCurve(curve, edges);
    const CandidateVerdict verdict =
        JudgeCandidate(curve, check, required, options.max_curvature);
    if (verdict == CandidateVerdict::kTooClose) {
      if (check.clearance > closest_rejected.clearance) closest_rejected = check;
      continue;
    }
    if (verdict == CandidateVerdict::kOverCurvature) {
      ++curvature_rejected;
      continue;
    }
    result.path = MakePath(curve, c, check, options);
    result.status = PlanStatus::kFound;
    break;
  }
  result.stats.select_seconds = SecondsSince(t0);
  if (!result.path.has_value() && !result.cps.IsFull()) {
    // NO_PARABOLIC_PATH is a proof that rests on a full CPS. With clear area
    // left but no candidate accepted, say why instead of claiming that no
    // parabola exists.
    const std::string clear = absl::StrCat("planner: the CPS has clear area (fraction ",
                                           result.stats.clear_fraction, ") but ");
    const std::string not_a_proof = "; this is not a proof that no parabola exists";
    if (result.stats.candidates_checked == 0) {
      return absl::InternalError(
          absl::StrCat(clear, "no candidate curve to offer", not_a_proof));
    }
    if (curvature_rejected == result.stats.candidates_checked) {
      return absl::FailedPreconditionError(absl::StrCat(
          clear, "every one of its ", curvature_rejected,
          " candidate curves exceeds options.max_curvature (", *options.max_curvature,
          ") within rounding of the curvature cap", not_a_proof));
    }
    const std::string nearest = EdgeOwner(scene, closest_rejected.nearest_edge);
    const double margin = RequiredClearance(0.0, frame.r_star());
    // Finding F3 (docs/reliability.md): passages too narrow to verify. Either
    // every clear rho-interval is narrower than the kernel can resolve (two
    // edges meeting at a vertex may leave a gap of a few ulps between their
    // intervals), or every candidate is collision-free but closer to an edge
    // than the rounding margin. Neither proves or disproves a parabola.
    double widest = 0.0;
    for (const CpsSlice& slice : result.cps.slices()) {
      for (const Interval& iv : slice.clear.intervals()) {
        widest = std::max(widest, iv.length());
      }
    }
    if (widest < kResolvableClearWidth) {
      return absl::FailedPreconditionError(absl::StrCat(
          clear, "its widest clear rho-interval (", widest,
          ") is narrower than the kernel resolves (", kResolvableClearWidth,
          "), and none of its ", result.stats.candidates_checked,
          " candidate curves passed the closed-form check: the only passages are too "
          "narrow to verify",
          not_a_proof));
    }
    if (!closest_rejected.collides && closest_rejected.clearance < margin) {
      return absl::FailedPreconditionError(absl::StrCat(
          clear, "every one of its ", result.stats.candidates_checked,
          " candidate curves passes closer to an edge than the rounding margin ", margin,
          " (1e-12 of R*; the best: ", closest_rejected.clearance, " from scene.",
          nearest, "): the only passages are too narrow to verify", not_a_proof));
    }
    // A candidate of the clear area meets an edge, or keeps a clearance above
    // the margin but below the robot radius: the kernel (or the robot offset)
    // and the verifier disagree, which is a bug.
    return absl::InternalError(absl::StrCat(
        clear, "none of its ", result.stats.candidates_checked,
        " candidate curves passed the closed-form check (the best: ",
        closest_rejected.collides
            ? absl::StrCat("meets scene.", nearest)
            : absl::StrCat("clearance ", closest_rejected.clearance, " from scene.",
                           nearest, " < required ", required),
        ")", not_a_proof));
  }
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
  ASSIGN_OR_RETURN(ChainResult chain, PlanChain(scene, start, goal, options, stop));
  result->stats.route_lower_bound = chain.lower_bound;
  result->stats.chain_seconds = SecondsSince(t0);
  if (chain.path.has_value()) {
    result->status = PlanStatus::kFoundChain;
    result->path = *std::move(chain.path);
  }
  return result;
}

}  // namespace parapath
