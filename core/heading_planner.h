// Planning one parabola S -> T with a start heading, a goal heading or both
// (PlanOptions::start_heading, goal_heading), the curvature bound included.
//
//  - Start heading h: Q lies on the ray S + lambda u(h); the ray's clear set
//    is mapped in closed form (heading_kernel.h, on edges grown by the robot
//    radius when one is given), its candidates are ranked by the objective
//    and the first that passes the closed-form check (path_verifier.h) and
//    the curvature bound is returned.
//  - Goal heading g alone: the same from T along g + pi (the curve reversed
//    has the same control point).
//  - Both: Q is the meeting point of the ray S + lambda u(h) and the ray
//    T - nu u(g), lambda, nu > 0, so one exact check answers.
//
// Along a ray the objectives are met on a sample of each clear interval
// (kHeadingCandidatesPerInterval points, inset from the ends): SHORTEST by
// exact arc length, SAFEST by exact clearance; CPS_CENTER and WIDEST_RANGE
// take the middle of the widest interval first. FIRST_FOUND ranks as SHORTEST:
// a ray's clear set is mapped at once in closed form, nothing is left to skip.
//
// Pure functions; thread-safe.

#ifndef PARAPATH_CORE_HEADING_PLANNER_H_
#define PARAPATH_CORE_HEADING_PLANNER_H_

#include <cstdint>
#include <optional>

#include "absl/status/statusor.h"
#include "core/heading_kernel.h"
#include "core/path_verifier.h"
#include "core/planner.h"
#include "core/quadratic_bezier.h"
#include "core/stop_token.h"

namespace parapath {

inline constexpr int kHeadingCandidatesPerInterval = 9;

// What a returned curve must satisfy.
struct CurveRequirements {
  double clearance = 0.0;               // Exact clearance >= this (> 0).
  std::optional<double> max_curvature;  // MaxCurvature() <= this, when set.
};

// The curve's maximum curvature (QuadraticBezier::MaxCurvature), and 0 for a
// control point on the segment between the ends (to rounding): a straight leg
// of a chain, whose MaxCurvature would depend on rounding noise in
// P0 - 2 P1 + P2.
[[nodiscard]] double LegMaxCurvature(const QuadraticBezier& curve);

// True when `check` (of `curve` against the scene's own edges) and the
// curve's maximum curvature meet `req`.
[[nodiscard]] bool MeetsRequirements(const QuadraticBezier& curve,
                                     const CurveCheck& check,
                                     const CurveRequirements& req);

// The best verified curve of the ray among the candidates of `clear` (mu =
// lambda / lambda_max), checked against `check_edges`; `checked` counts the
// candidates tried. nullopt when none passes.
[[nodiscard]] std::optional<QuadraticBezier> BestOnRay(
    const HeadingRay& ray, const IntervalSet& clear, const EdgeArrays& check_edges,
    const CurveRequirements& req, Objective objective, uint32_t* checked);

// A PlannedPath for `curve` with its exact length, clearance (from `check`),
// maximum curvature and samples.
[[nodiscard]] PlannedPath PathOfCurve(const QuadraticBezier& curve,
                                      const CurveCheck& check, uint32_t samples);

// Plan() for options with start_heading and/or goal_heading set. The
// result's CPS has no slices (the ray is one-dimensional).
// REQUIRES: ValidateQuery passed; a heading is set.
[[nodiscard]] absl::StatusOr<PlanResult> PlanWithHeadings(const Scene& scene,
                                                          Point2 start, Point2 goal,
                                                          const PlanOptions& options,
                                                          const StopToken& stop);

}  // namespace parapath

#endif  // PARAPATH_CORE_HEADING_PLANNER_H_
