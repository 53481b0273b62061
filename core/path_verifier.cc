#include "core/path_verifier.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace parapath {
namespace {

struct Box {
  double x0, y0, x1, y1;
};

// Lower bound of the distance between any point of a and any point of b.
double BoxGap(const Box& a, const Box& b) {
  const double dx = std::max({0.0, a.x0 - b.x1, b.x0 - a.x1});
  const double dy = std::max({0.0, a.y0 - b.y1, b.y0 - a.y1});
  return std::hypot(dx, dy);
}

}  // namespace

CurveCheck CheckCurve(const QuadraticBezier& curve, const EdgeArrays& edges) {
  const Point2 p0 = curve.p0();
  const Point2 p1 = curve.p1();
  const Point2 p2 = curve.p2();
  const Box hull{std::min({p0.x, p1.x, p2.x}), std::min({p0.y, p1.y, p2.y}),
                 std::max({p0.x, p1.x, p2.x}), std::max({p0.y, p1.y, p2.y})};
  CurveCheck out;
  out.clearance = std::numeric_limits<double>::infinity();
  for (size_t i = 0; i < edges.num_edges(); ++i) {
    const Segment2 e = edges.edge(i);
    const Box eb{std::min(e.a.x, e.b.x), std::min(e.a.y, e.b.y), std::max(e.a.x, e.b.x),
                 std::max(e.a.y, e.b.y)};
    if (BoxGap(hull, eb) >= out.clearance) continue;
    const double d = curve.DistanceToSegment(e);
    if (d < out.clearance) {
      out.clearance = d;
      out.nearest_edge = i;
    }
    if (d == 0.0) {
      out.collides = true;
      return out;
    }
  }
  return out;
}

double RequiredClearance(double robot_radius, double scene_scale) {
  return std::max(robot_radius, 1e-12 * scene_scale);
}

CandidateVerdict JudgeCandidate(const QuadraticBezier& curve, const CurveCheck& check,
                                double required_clearance,
                                std::optional<double> max_curvature) {
  if (check.collides || check.clearance < required_clearance) {
    return CandidateVerdict::kTooClose;
  }
  if (max_curvature.has_value() && !(curve.MaxCurvature() <= *max_curvature)) {
    return CandidateVerdict::kOverCurvature;
  }
  return CandidateVerdict::kAccepted;
}

}  // namespace parapath
