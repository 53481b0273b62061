#include "core/path_verifier.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace parapath {
namespace {

struct Box {
  double x0, y0, x1, y1;
};

// The square of a lower bound of the distance between any point of a and any
// point of b (no square root: the caller compares squares).
double BoxGapSquared(const Box& a, const Box& b) {
  const double dx = std::max({0.0, a.x0 - b.x1, b.x0 - a.x1});
  const double dy = std::max({0.0, a.y0 - b.y1, b.y0 - a.y1});
  return dx * dx + dy * dy;
}

// Pieces the curve is cut into for culling: piece k is the curve over
// t in [k / kPieces, (k + 1) / kPieces], a quadratic Bezier itself.
constexpr int kPieces = 8;

// The box of piece [a, b]'s control points, from the blossom
// P(u, v) = (1-u)(1-v) p0 + ((1-u) v + u (1-v)) p1 + u v p2: the piece's ends
// are P(a, a) and P(b, b), its control point P(a, b). Grown by `margin` on
// every side, which covers the rounding of these products many times over.
Box PieceBox(Point2 p0, Point2 p1, Point2 p2, double a, double b, double margin) {
  auto blossom = [&](double u, double v) {
    const double w0 = (1.0 - u) * (1.0 - v);
    const double w1 = (1.0 - u) * v + u * (1.0 - v);
    const double w2 = u * v;
    return Point2{w0 * p0.x + w1 * p1.x + w2 * p2.x, w0 * p0.y + w1 * p1.y + w2 * p2.y};
  };
  const Point2 q0 = blossom(a, a);
  const Point2 q1 = blossom(a, b);
  const Point2 q2 = blossom(b, b);
  return {std::min({q0.x, q1.x, q2.x}) - margin, std::min({q0.y, q1.y, q2.y}) - margin,
          std::max({q0.x, q1.x, q2.x}) + margin, std::max({q0.y, q1.y, q2.y}) + margin};
}

}  // namespace

CurveCheck CheckCurve(const QuadraticBezier& curve, const EdgeArrays& edges) {
  const Point2 p0 = curve.p0();
  const Point2 p1 = curve.p1();
  const Point2 p2 = curve.p2();
  // Rounding in PieceBox and in the squared gaps is a few ulps of the
  // coordinates' magnitude; the margin is 1e-12 of it (and an absolute floor
  // for curves at the origin), so a skipped edge is always farther than the
  // best distance so far, by far more than rounding.
  const double magnitude = std::max({std::abs(p0.x), std::abs(p0.y), std::abs(p1.x),
                                     std::abs(p1.y), std::abs(p2.x), std::abs(p2.y)});
  const double margin = 1e-12 * magnitude + 1e-300;
  const Box hull{
      std::min({p0.x, p1.x, p2.x}) - margin, std::min({p0.y, p1.y, p2.y}) - margin,
      std::max({p0.x, p1.x, p2.x}) + margin, std::max({p0.y, p1.y, p2.y}) + margin};
  Box pieces[kPieces];
  for (int k = 0; k < kPieces; ++k) {
    pieces[k] = PieceBox(p0, p1, p2, static_cast<double>(k) / kPieces,
                         static_cast<double>(k + 1) / kPieces, margin);
  }
  CurveCheck out;
  out.clearance = std::numeric_limits<double>::infinity();
  // The skip bound: the best distance so far, squared, with a relative slack
  // of 1e-9 over the rounding of the squares.
  double skip_squared = out.clearance;
  for (size_t i = 0; i < edges.num_edges(); ++i) {
    const Segment2 e = edges.edge(i);
    const Box eb{std::min(e.a.x, e.b.x), std::min(e.a.y, e.b.y), std::max(e.a.x, e.b.x),
                 std::max(e.a.y, e.b.y)};
    // The curve lies in its control triangle, and so in `hull`; it lies in the
    // union of the pieces' boxes too, a tighter bound for the edges near it.
    if (BoxGapSquared(hull, eb) >= skip_squared) continue;
    double gap_squared = skip_squared;
    for (const Box& piece : pieces) {
      gap_squared = std::min(gap_squared, BoxGapSquared(piece, eb));
    }
    if (gap_squared >= skip_squared) continue;
    const double d = curve.DistanceToSegment(e);
    if (d < out.clearance) {
      out.clearance = d;
      skip_squared = d * d * (1.0 + 1e-9);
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
