// Geometry Mapping along a heading ray: the curves S -> T whose start tangent
// points along a given unit vector u (a start heading).
//
// A quadratic Bezier leaves S along Q - S (the paper's Fig. 1: the line R0 R1
// is the tangent at R0), so a start heading puts Q on the ray
//
//   Q(lambda) = S + lambda u,   lambda > 0 (world units),
//
// and the curve (paper eq. 2 with this Q) is
//
//   R(s; lambda) = S + s^2 L + 2 lambda s (1 - s) u,   L = T - S.
//
// Derivation of the blocked set (it adapts the paper's eqs. 7-8 and 10-13).
// Write a point in the oblique frame of L and u: P = S + a L + b u, with
// det = L x u != 0 (u not parallel to L),
//
//   a = ((P - S) x u) / det,   b = (L x (P - S)) / det.
//
// The curve's points have a = s^2 and b = 2 lambda s (1 - s). So a point with
// 0 < a < 1 lies on exactly one curve of the ray, with s = sqrt(a) (the
// analogue of eq. 7, where s was linear in P) and
//
//   lambda(P) = b / (2 (sqrt(a) - a)) = b (1 + sqrt(a)) / (2 sqrt(a) (1 - a))
//                                                        (the analogue of eq. 8;
// the second form does not cancel near a = 1). Along an edge's line,
// b = alpha + (gamma - alpha) a, where alpha is b where the line crosses a = 0
// (the line through S along u) and gamma is b where it crosses a = 1 (the line
// through T along u). With sigma = sqrt(a) the curve parameter,
//
//   lambda(sigma) = N / (2 D),  N = alpha + (gamma - alpha) sigma^2,
//                               D = sigma (1 - sigma),
//
// and N' D - N D' = 0 is the quadratic
//
//   (gamma - alpha) sigma^2 + 2 alpha sigma - alpha = 0,
//
// the same quadratic as the tangency contact of the theta-slices
// (slice_kernel.h, eqs. 10-13 in another form), now in sigma. Its value is
// -alpha at sigma = 0 and gamma at sigma = 1, so it has a root in (0, 1) iff
// alpha gamma > 0 (for alpha gamma < 0 its extreme value, -alpha gamma /
// (gamma - alpha), has the sign of its values at the ends: no root). The root
// and the value there (from N / D = N' / D' at the root) are
//
//   sigma* = sqrt|alpha| / (sqrt|alpha| + sqrt|gamma|),
//   lambda* = sign(alpha) (|alpha| + sqrt(alpha gamma)),
//
// the analogue of eq. 12's larger root. The part of an edge inside the strip
// 0 < a < 1 is connected and lambda is continuous on it, so each edge blocks
// exactly one closed lambda-interval: [min, max] of lambda over the piece's
// ends inside the strip and, when a* = sigma*^2 lies on the piece, lambda*.
// A piece reaching a = 0 (or a = 1) where b > 0 runs off to +infinity (b < 0:
// -infinity; b = 0 is S or T itself: everything, conservatively).
//
// u parallel to L (|det| tiny) is solved on its own: the curves lie on line
// ST. Toward T, R = S + (s^2 + 2 m s (1 - s)) L with m = lambda / |L|; for
// m <= 1 it runs along ST once, and for m > 1 it overshoots T and turns back
// through a cusp (zero speed), which is no path: an edge meeting segment ST
// blocks every lambda, and lambda >= |L| is always blocked. Away from T every
// curve turns back through a cusp: all blocked.
//
// The ray is bounded like the CPS (paper eq. 3): Q stays within 2 R* of
// C = (S + T) / 2, lambda <= lambda_max. Clear sets are kept in
// mu = lambda / lambda_max in [0, 1] (interval_set.h).
//
// Pure functions and plain values; thread-safe.

#ifndef PARAPATH_CORE_HEADING_KERNEL_H_
#define PARAPATH_CORE_HEADING_KERNEL_H_

#include "core/geometry.h"
#include "core/interval_set.h"
#include "core/scene.h"

namespace parapath {

// The curves S -> T with start tangent along u.
class HeadingRay {
 public:
  // `heading` in radians (counter-clockwise from +x); r_star as in
  // query_frame.h (R* of the workspace about C), which bounds the ray.
  // REQUIRES: start != goal, r_star >= |start - C|, heading finite.
  [[nodiscard]] static HeadingRay Create(Point2 start, Point2 goal, double heading,
                                         double r_star);

  [[nodiscard]] Point2 start() const { return start_; }
  [[nodiscard]] Point2 goal() const { return goal_; }
  [[nodiscard]] Point2 direction() const { return u_; }  // Unit.
  [[nodiscard]] double lambda_max() const { return lambda_max_; }
  // True when u is parallel to L (to rounding): the curves lie on line ST.
  [[nodiscard]] bool degenerate() const { return degenerate_; }
  // Q(lambda) = S + lambda u.
  [[nodiscard]] Point2 ControlPoint(double lambda) const { return start_ + lambda * u_; }

  // The lambda-interval (world units, before clipping; ends may be
  // +-infinity) that the closed edge a-b blocks; Interval::Empty() when it
  // blocks no curve of the ray.
  [[nodiscard]] Interval EdgeBlockedLambda(Point2 a, Point2 b) const;

  // The clear set in mu = lambda / lambda_max: [0, 1] minus every edge's
  // blocked interval.
  [[nodiscard]] IntervalSet ClearSet(const EdgeArrays& edges) const;

 private:
  Point2 start_;
  Point2 goal_;
  Point2 u_;
  Point2 l_;
  double det_ = 0.0;
  double lambda_max_ = 1.0;
  bool degenerate_ = false;
};

}  // namespace parapath

#endif  // PARAPATH_CORE_HEADING_KERNEL_H_
