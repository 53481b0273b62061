// Closed-form verification of a 3D parabola S-Q-T against a 3D scene.
//
// The curve R(s) = (1 - s)^2 P0 + 2 s (1 - s) P1 + s^2 P2 is checked against
// every triangle of the scene and against the workspace box; nothing is
// sampled.
//
// Triangles. The distance from the curve to a closed triangle is
// min_s D(s), D(s) = dist(R(s), triangle). At a minimiser s* either s* is an
// end (0 or 1), or the nearest point of the triangle is
//   - inside its face: then h(s) = n . (R(s) - V0), a quadratic, has
//     h(s*) = 0 (the curve crosses the face) or h'(s*) = 0 (linear);
//   - inside an edge A + tE: then s* is stationary for the perpendicular
//     distance |(R(s) - A) x E|^2 / |E|^2, a quartic (its derivative a cubic);
//   - a corner A: s* is stationary for |R(s) - A|^2, a quartic.
// So D is evaluated exactly (point-triangle distance by Voronoi regions) at
// the real roots in [0, 1] of those polynomials and at the ends, and the least
// value is the distance. The curve meets the triangle when that distance is 0;
// a root found with rounding error leaves a residue of the order of the
// rounding (about 1e-16 of the scene's size), which is why a returned path
// must have clearance >= RequiredClearance (path_verifier.h), a margin of
// 1e-12 of the scene's size above 0.
//
// Workspace. For each of the box's 6 faces, the signed distance of R(s) to
// the face plane is a quadratic in s; its minimum over [0, 1] (at an end or
// at the vertex) is exact, and the least over the faces is the curve's
// distance to the boundary when it stays inside (negative when it leaves).
//
// The BVH is walked best first: nodes by a lower bound of their distance to
// the curve (the least gap between the node's box and the boxes of the
// control points of the curve's eight pieces, grown by 1e-12 of the
// coordinates' magnitude for rounding: each piece lies in the hull of its own
// control points), until the nearest node left is no nearer than the best
// distance so far. Every triangle that could be nearer is measured, so the
// clearance is the least distance over all triangles whatever the order (in
// a tie, `nearest` is the one measured first).
//
// Pure functions; thread-safe.

#ifndef PARAPATH_CORE_PATH_VERIFIER3_H_
#define PARAPATH_CORE_PATH_VERIFIER3_H_

#include <cstddef>
#include <limits>

#include "core/geometry3.h"
#include "core/scene3.h"

namespace parapath {

// A 3D quadratic Bezier curve (planar: it lies in the plane of its control
// points).
struct Bezier3 {
  Point3 p0;
  Point3 p1;
  Point3 p2;

  [[nodiscard]] Point3 Eval(double s) const {
    const double a = (1.0 - s) * (1.0 - s);
    const double b = 2.0 * s * (1.0 - s);
    const double c = s * s;
    return a * p0 + b * p1 + c * p2;
  }
};

// Least distance between the curve (s in [0, 1]) and the closed triangle.
[[nodiscard]] double CurveTriangleDistance(const Bezier3& curve, const Triangle3& t);

// Least over s in [0, 1] of the box's InsideMargin at R(s): > 0 when the curve
// stays strictly inside, the distance to the boundary then.
[[nodiscard]] double CurveBoxMargin(const Bezier3& curve, const OrientedBox3& box);

struct CurveCheck3 {
  static constexpr size_t kWorkspace = std::numeric_limits<size_t>::max();

  bool collides = false;   // Meets a triangle or leaves or touches the box.
  double clearance = 0.0;  // Least distance to any triangle or the box boundary.
  size_t nearest = 0;      // Triangle index, or kWorkspace.
};

[[nodiscard]] CurveCheck3 CheckCurve3(const Bezier3& curve, const Scene3& scene);

}  // namespace parapath

#endif  // PARAPATH_CORE_PATH_VERIFIER3_H_
