// A quadratic Bezier curve (a parabola arc), the path shape Parapath plans:
//
//   R(s) = (1 - s)^2 P0 + 2 s (1 - s) P1 + s^2 P2,   s in [0, 1]
//
// (the seed paper's eq. 1 with R0 = start, R1 = control point, R2 = goal).
// Everything here is closed form: arc length, curvature and its maximum, the
// intersection with a segment (a quadratic), and the distance to a point (a
// cubic) or to a segment (the cubic plus a tangency that is linear in s).
//
// A plain copyable value; const methods are safe to share between threads.

#ifndef PARAPATH_CORE_QUADRATIC_BEZIER_H_
#define PARAPATH_CORE_QUADRATIC_BEZIER_H_

#include <vector>

#include "core/geometry.h"

namespace parapath {

class QuadraticBezier {
 public:
  QuadraticBezier(Point2 p0, Point2 p1, Point2 p2) : p0_(p0), p1_(p1), p2_(p2) {}

  [[nodiscard]] Point2 p0() const { return p0_; }
  [[nodiscard]] Point2 p1() const { return p1_; }
  [[nodiscard]] Point2 p2() const { return p2_; }

  // R(s). Also valid outside [0, 1] (the parabola continued).
  [[nodiscard]] Point2 Eval(double s) const;
  // R'(s) = 2 (1 - s)(P1 - P0) + 2 s (P2 - P1).
  [[nodiscard]] Point2 Derivative(double s) const;
  // R'' = 2 (P0 - 2 P1 + P2), constant.
  [[nodiscard]] Point2 SecondDerivative() const;

  // Exact arc length over s in [0, 1]: the closed form of
  // integral |R'(s)| ds = integral sqrt(a s^2 + b s + c) ds. For nearly straight
  // curves, where that form cancels, the integrand is a nearly constant smooth
  // function and a 16-point Gauss-Legendre rule is exact to rounding.
  [[nodiscard]] double ArcLength() const;

  // Signed-free curvature |R' x R''| / |R'|^3 at s.
  [[nodiscard]] double Curvature(double s) const;
  // Maximum curvature over [0, 1]. R' x R'' is constant, so the maximum sits
  // where the speed |R'| is least: at the parabola's vertex when it lies inside
  // [0, 1], else at an end. 0 for a straight curve; +inf for a cusp.
  [[nodiscard]] double MaxCurvature() const;

  // True when the curve (s in [0, 1]) and the closed segment share a point.
  [[nodiscard]] bool Intersects(const Segment2& seg) const;

  // Least distance from the curve (s in [0, 1]) to p, and where it is attained.
  [[nodiscard]] double DistanceToPoint(Point2 p, double* s_at = nullptr) const;

  // Least distance between the curve and the closed segment; 0 when they meet.
  [[nodiscard]] double DistanceToSegment(const Segment2& seg) const;

  // n >= 2 points at uniform s (ends included).
  [[nodiscard]] std::vector<Point2> Sample(int n) const;

 private:
  Point2 p0_;
  Point2 p1_;
  Point2 p2_;
};

}  // namespace parapath

#endif  // PARAPATH_CORE_QUADRATIC_BEZIER_H_
