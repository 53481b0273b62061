// The frame of one start-goal query (docs/design.md section 1, paper eqs. 3-5).
//
//   C = (S + T) / 2,  L = T - S,  R* = max_i |W_i - C| over workspace vertices,
//   d(theta) = (2 R* / |L|) Rot(theta) L,   Q(theta, rho) = C + rho d(theta).
//
// The kernel works in the query's normalised frame: S at (0, 0), T at (1, 0),
// lengths divided by |L|. A point P maps to
//
//   x' = ((P - S) . L) / |L|^2,   y' = (L x (P - S)) / |L|^2,
//
// and d(theta) becomes k (cos theta, sin theta) with k = 2 R* / |L|. Rigid
// motions and uniform scaling of the whole scene leave x', y' and k unchanged
// (up to rounding), so the CPS does not depend on them.
//
// A plain value; safe to share between threads.

#ifndef PARAPATH_CORE_QUERY_FRAME_H_
#define PARAPATH_CORE_QUERY_FRAME_H_

#include "core/geometry.h"
#include "core/scene.h"

namespace parapath {

class QueryFrame {
 public:
  // REQUIRES: start != goal, workspace has at least one vertex.
  [[nodiscard]] static QueryFrame Create(Point2 start, Point2 goal,
                                         const Polygon2& workspace);
  // The same with R* given (3D planning: the farthest corner of the 3D
  // workspace from C, shared by every cutting plane). REQUIRES: start != goal,
  // r_star > 0.
  [[nodiscard]] static QueryFrame WithRStar(Point2 start, Point2 goal, double r_star);

  [[nodiscard]] Point2 start() const { return start_; }
  [[nodiscard]] Point2 goal() const { return goal_; }
  [[nodiscard]] Point2 center() const { return 0.5 * (start_ + goal_); }
  [[nodiscard]] double length() const { return length_; }  // |L|
  [[nodiscard]] double r_star() const { return r_star_; }  // R* (eq. 3)
  // |Q_max - C| / |L| = 2 R* / |L|: the length of d(theta) in the frame.
  [[nodiscard]] double k() const { return 2.0 * r_star_ / length_; }

  // d(theta) in world coordinates (eq. 4, with its y row corrected).
  [[nodiscard]] Point2 Direction(double theta) const;
  // Q(theta, rho) = C + rho d(theta) (eq. 5).
  [[nodiscard]] Point2 ControlPoint(double theta, double rho) const;

  // World point -> normalised frame (x', y').
  [[nodiscard]] Point2 ToFrame(Point2 p) const;
  // All vertices of `edges` in the normalised frame; same indices.
  [[nodiscard]] EdgeArrays ToFrame(const EdgeArrays& edges) const;

 private:
  Point2 start_;
  Point2 goal_;
  Point2 axis_;  // L / |L|^2
  double length_ = 1.0;
  double r_star_ = 1.0;
};

}  // namespace parapath

#endif  // PARAPATH_CORE_QUERY_FRAME_H_
