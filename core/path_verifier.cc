#include "core/path_verifier.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace parapath {
namespace {

// Pieces the curve is cut into for culling: piece k is the curve over
// t in [k / kPieces, (k + 1) / kPieces], a quadratic Bezier itself.
constexpr int kPieces = 8;

// The box of piece [a, b]'s control points, from the blossom
// P(u, v) = (1-u)(1-v) p0 + ((1-u) v + u (1-v)) p1 + u v p2: the piece's ends
// are P(a, a) and P(b, b), its control point P(a, b). Grown by `margin` on
// every side, which covers the rounding of these products many times over.
Box2 PieceBox(Point2 p0, Point2 p1, Point2 p2, double a, double b, double margin) {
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

// The culling boxes of a curve: its control triangle's box and its pieces'.
struct CurveBoxes {
  Box2 hull;
  Box2 pieces[kPieces];

  explicit CurveBoxes(const QuadraticBezier& curve) {
    const Point2 p0 = curve.p0();
    const Point2 p1 = curve.p1();
    const Point2 p2 = curve.p2();
    // Rounding in PieceBox and in the squared gaps is a few ulps of the
    // coordinates' magnitude; the margin is 1e-12 of it (and an absolute
    // floor for curves at the origin), so a skipped edge is always farther
    // than the best distance so far, by far more than rounding.
    const double magnitude = std::max({std::abs(p0.x), std::abs(p0.y), std::abs(p1.x),
                                       std::abs(p1.y), std::abs(p2.x), std::abs(p2.y)});
    const double margin = 1e-12 * magnitude + 1e-300;
    hull = {std::min({p0.x, p1.x, p2.x}) - margin, std::min({p0.y, p1.y, p2.y}) - margin,
            std::max({p0.x, p1.x, p2.x}) + margin, std::max({p0.y, p1.y, p2.y}) + margin};
    for (int k = 0; k < kPieces; ++k) {
      pieces[k] = PieceBox(p0, p1, p2, static_cast<double>(k) / kPieces,
                           static_cast<double>(k + 1) / kPieces, margin);
    }
  }

  // A lower bound of the squared distance from the curve to anything in b:
  // the curve lies in its control triangle, so in `hull`, and in the union
  // of the pieces' boxes.
  [[nodiscard]] double GapSquared(const Box2& b, double skip_squared) const {
    double gap = BoxGapSquared(hull, b);
    if (gap >= skip_squared) return gap;
    gap = skip_squared;
    for (const Box2& piece : pieces) gap = std::min(gap, BoxGapSquared(piece, b));
    return gap;
  }
};

}  // namespace

CurveCheck CheckCurveByScan(const QuadraticBezier& curve, const EdgeArrays& edges) {
  const CurveBoxes boxes(curve);
  CurveCheck out;
  out.clearance = std::numeric_limits<double>::infinity();
  // The skip bound: the best distance so far, squared, with a relative slack
  // of 1e-9 over the rounding of the squares.
  double skip_squared = out.clearance;
  for (size_t i = 0; i < edges.num_edges(); ++i) {
    const Segment2 e = edges.edge(i);
    if (boxes.GapSquared(Box2::Of(e), skip_squared) >= skip_squared) continue;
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

CurveCheck CheckCurve(const QuadraticBezier& curve, const EdgeArrays& edges) {
  if (!edges.has_index()) return CheckCurveByScan(curve, edges);
  // Nearest edges first (by the same lower bound as the scan's skip test),
  // until every edge left is provably farther than the best so far. The scan
  // keeps the least distance and, among edges at that distance, the first in
  // edge order (it stops at the first edge that meets the curve); so does
  // this, whatever order the tree gives: an edge at the least distance d has
  // a gap <= d, below the skip bound, so it is visited, and ties go to the
  // lower edge index. When the curve meets an edge (d = 0), edges at gap 0
  // are still visited for a lower index that meets it too.
  const CurveBoxes boxes(curve);
  CurveCheck out;
  out.clearance = std::numeric_limits<double>::infinity();
  double skip_squared = out.clearance;
  bool found = false;
  edges.index.tree().NearestFirst(
      [&](const Box2& b) { return boxes.GapSquared(b, skip_squared); },
      [&](uint32_t i, double gap_squared) {
        // The scan skips an edge at gap_squared >= skip_squared; a tie with a
        // lower index must still be looked at, which needs d <= best, so an
        // edge whose gap exceeds the best distance is done with here.
        if (gap_squared >= skip_squared && !(out.collides && gap_squared == 0.0)) {
          return skip_squared;
        }
        if (found && !(i < out.nearest_edge) && out.collides) return 0.0;
        const double d = curve.DistanceToSegment(edges.edge(i));
        if (d < out.clearance || (found && d == out.clearance && i < out.nearest_edge)) {
          out.clearance = d;
          out.nearest_edge = i;
          found = true;
          skip_squared = d * d * (1.0 + 1e-9);
        }
        if (d == 0.0) out.collides = true;
        // Keys are squared gaps: nodes above the skip bound cannot matter;
        // after a collision only gap-0 boxes (other edges meeting the curve,
        // for a lower index) can.
        return out.collides ? 0.0 : skip_squared;
      });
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
