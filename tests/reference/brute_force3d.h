// A brute-force reference for 3D planning by phi-plane slicing, sharing no
// code with the kernel, the plane cut or the 3D verifier (it includes only
// the plain value types of core/geometry3.h and uses none of their
// functions).
//
// From the documented definitions (plan3.proto, core/plane_cut.h):
//   u = L / |L|, n0 = the reference normal made perpendicular to u,
//   n(phi) = cos(phi) n0 + sin(phi) (u x n0), v = n x u,
//   R* = max over the workspace box's corners of |corner - C|,
//   Q(phi, theta, rho) = C + 2 R* rho (cos(theta) u + sin(theta) v).
// A curve is drawn as a polyline of `pieces` chords, denser towards S and T
// (s_j = (1 - cos(pi j / pieces)) / 2), and it "touches" when a chord meets a
// triangle (segment-triangle test by signed volumes, touching counts) or a
// polyline vertex is not strictly inside the workspace box. The clearance is
// sampled: the least distance from the polyline's vertices to the triangles
// (closest point by projection and edges, written here again) and the box.

#ifndef PARAPATH_TESTS_REFERENCE_BRUTE_FORCE3D_H_
#define PARAPATH_TESTS_REFERENCE_BRUTE_FORCE3D_H_

#include <array>
#include <vector>

#include "core/geometry3.h"

namespace parapath::reference {

struct World3 {
  Point3 box_center;
  std::array<Point3, 3> box_axis;  // Orthonormal.
  std::array<double, 3> box_half;
  std::vector<std::array<Point3, 3>> triangles;
};

struct RefCurve {
  Point3 p0, p1, p2;
};

// The control point of (phi, theta, rho) from the documented formulas.
[[nodiscard]] Point3 RefControlPoint(const World3& w, Point3 start, Point3 goal,
                                     Point3 reference_normal, double phi, double theta,
                                     double rho);

// True when the polyline of the curve touches a triangle or leaves the box.
[[nodiscard]] bool RefTouches(const World3& w, const RefCurve& c, int pieces);

// Sampled least distance of the curve to the triangles and the box boundary.
[[nodiscard]] double RefSampledClearance(const World3& w, const RefCurve& c, int samples);

// Distance from p to a closed triangle, independent of core.
[[nodiscard]] double RefPointTriangleDistance(Point3 p, const std::array<Point3, 3>& t);

}  // namespace parapath::reference

#endif  // PARAPATH_TESTS_REFERENCE_BRUTE_FORCE3D_H_
