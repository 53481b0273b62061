#include "core/heading_planner.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <numbers>
#include <utility>
#include <vector>

#include "core/query_frame.h"
#include "core/robot_offset.h"
#include "core/status_macros.h"

namespace parapath {
namespace {

double SecondsSince(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

struct Candidate {
  double mu = 0.0;
  double score = 0.0;  // Smaller is better.
};

}  // namespace

double LegMaxCurvature(const QuadraticBezier& curve) {
  const Point2 a = curve.p1() - curve.p0();
  const Point2 b = curve.p2() - curve.p1();
  if (std::abs(Cross(a, b)) <= 1e-12 * Norm(a) * Norm(b) && Dot(a, b) > 0.0) return 0.0;
  return curve.MaxCurvature();
}

bool MeetsRequirements(const QuadraticBezier& curve, const CurveCheck& check,
                       const CurveRequirements& req) {
  if (check.collides || !(check.clearance >= req.clearance)) return false;
  if (req.max_curvature.has_value() && !(LegMaxCurvature(curve) <= *req.max_curvature)) {
    return false;
  }
  return true;
}

std::optional<QuadraticBezier> BestOnRay(const HeadingRay& ray, const IntervalSet& clear,
                                         const EdgeArrays& check_edges,
                                         const CurveRequirements& req,
                                         Objective objective, uint32_t* checked) {
  auto curve_at = [&](double mu) {
    return QuadraticBezier(ray.start(), ray.ControlPoint(mu * ray.lambda_max()),
                           ray.goal());
  };
  std::vector<Candidate> candidates;
  for (const Interval& iv : clear.intervals()) {
    const double inset = std::min(1e-5, 0.25 * iv.length());
    const double lo = iv.lo + inset;
    const double hi = iv.hi - inset;
    if (!(lo < hi)) continue;
    for (int i = 0; i < kHeadingCandidatesPerInterval; ++i) {
      const double mu = lo + (hi - lo) * i / (kHeadingCandidatesPerInterval - 1);
      Candidate c{mu, 0.0};
      switch (objective) {
        case Objective::kShortest:
        case Objective::kFirstFound:  // The ray is mapped at once: its shortest.
          c.score = curve_at(mu).ArcLength();
          break;
        case Objective::kSafest:
          c.score = -CheckCurve(curve_at(mu), check_edges).clearance;
          break;
        case Objective::kCpsCenter:
        case Objective::kWidestRange:
          // The widest interval's middle first, then by distance from it.
          c.score = -iv.length() + 1e-3 * std::abs(mu - iv.mid());
          break;
      }
      candidates.push_back(c);
    }
  }
  std::stable_sort(
      candidates.begin(), candidates.end(),
      [](const Candidate& a, const Candidate& b) { return a.score < b.score; });
  for (const Candidate& c : candidates) {
    if (checked != nullptr) ++*checked;
    const QuadraticBezier curve = curve_at(c.mu);
    if (MeetsRequirements(curve, CheckCurve(curve, check_edges), req)) return curve;
  }
  return std::nullopt;
}

PlannedPath PathOfCurve(const QuadraticBezier& curve, const CurveCheck& check,
                        uint32_t samples) {
  PlannedPath path;
  path.start = curve.p0();
  path.control = curve.p1();
  path.goal = curve.p2();
  path.length = curve.ArcLength();
  path.clearance = check.clearance;
  path.max_curvature = LegMaxCurvature(curve);
  if (samples >= 2) path.samples = curve.Sample(static_cast<int>(samples));
  return path;
}

absl::StatusOr<PlanResult> PlanWithHeadings(const Scene& scene, Point2 start, Point2 goal,
                                            const PlanOptions& options,
                                            const StopToken& stop) {
  const auto t0 = std::chrono::steady_clock::now();
  const EdgeArrays& edges = scene.edges();
  const QueryFrame frame = QueryFrame::Create(start, goal, scene.workspace());
  PlanResult result{
      PlanStatus::kNoParabolicPath, std::nullopt, Cps(frame, {}, false), {}};
  result.stats.scene_edges = edges.num_edges();
  const CurveRequirements req{RequiredClearance(options.robot_radius, frame.r_star()),
                              options.max_curvature};
  auto finish = [&](const QuadraticBezier& curve, double theta, double rho) {
    const CurveCheck check = CheckCurve(curve, edges);
    PlannedPath path = PathOfCurve(curve, check, options.path_samples);
    // The goal-heading-only search runs from T: give the curve S -> T.
    path.start = start;
    path.goal = goal;
    if (options.path_samples >= 2) {
      path.samples = QuadraticBezier(start, curve.p1(), goal)
                         .Sample(static_cast<int>(options.path_samples));
    }
    path.theta = theta;
    path.rho = rho;
    result.path = std::move(path);
    result.status = PlanStatus::kFound;
  };

  if (options.start_heading.has_value() && options.goal_heading.has_value()) {
    // Both headings fix Q: one exact check.
    const Point2 u{std::cos(*options.start_heading), std::sin(*options.start_heading)};
    const Point2 g{std::cos(*options.goal_heading), std::sin(*options.goal_heading)};
    const Point2 l = goal - start;
    const double det = Cross(u, g);
    std::optional<Point2> q;
    if (std::abs(det) > 1e-12) {
      const double lambda = Cross(l, g) / det;
      const double nu = Cross(u, l) / det;
      if (lambda > 0.0 && nu > 0.0) q = start + lambda * u;
    } else if (std::abs(Cross(u, l)) <= 1e-12 * Norm(l) && Dot(u, l) > 0.0 &&
               Dot(g, l) > 0.0) {
      q = 0.5 * (start + goal);  // Both along ST: the straight segment.
    }
    result.stats.kernel_edges = edges.num_edges();
    if (q.has_value()) {
      ++result.stats.candidates_checked;
      const QuadraticBezier curve(start, *q, goal);
      if (MeetsRequirements(curve, CheckCurve(curve, edges), req)) {
        finish(curve, *options.start_heading, 0.0);
      }
    }
    result.stats.select_seconds = SecondsSince(t0);
    return result;
  }

  const bool from_start = options.start_heading.has_value();
  const Point2 from = from_start ? start : goal;
  const Point2 to = from_start ? goal : start;
  const double heading =
      from_start ? *options.start_heading : *options.goal_heading + std::numbers::pi;
  const HeadingRay ray = HeadingRay::Create(from, to, heading, frame.r_star());
  const std::shared_ptr<const EdgeArrays> grown =
      options.robot_radius > 0.0 ? scene.GrownEdges(options.robot_radius) : nullptr;
  const EdgeArrays& kernel_edges = grown != nullptr ? *grown : edges;
  const IntervalSet clear = ray.ClearSet(kernel_edges);
  result.stats.kernel_edges = kernel_edges.num_edges();
  result.stats.clear_fraction = clear.Measure();
  result.stats.map_seconds = SecondsSince(t0);
  RETURN_IF_ERROR(stop.Check());
  const auto t1 = std::chrono::steady_clock::now();
  std::optional<QuadraticBezier> curve = BestOnRay(
      ray, clear, edges, req, options.objective, &result.stats.candidates_checked);
  if (curve.has_value()) {
    finish(*curve, heading, Norm(curve->p1() - from) / ray.lambda_max());
  }
  result.stats.select_seconds = SecondsSince(t1);
  return result;
}

}  // namespace parapath
