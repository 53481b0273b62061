// Cutting planes through S and T and the 2D obstacles they cut from a 3D
// scene (the seed paper's sec. 3, last paragraph: "This plane can be treated
// as a cutting plane of obstacles and the images on the cutting plane are used
// for 2D Geometry Mapping").
//
// Planes. With u = L / |L| and a reference normal n_ref (any vector not
// parallel to L; by default world +z, or world +x when |u_z| > 0.9, i.e. when
// L is within about 25.8 degrees of the z axis), let
//
//   n0 = (n_ref - (n_ref . u) u) / |...|        (the reference normal),
//   n(phi) = cos(phi) n0 + sin(phi) (u x n0)     (n0 turned by phi about L),
//   v(phi) = n(phi) x u.
//
// Plane phi contains S, T and C = (S + T) / 2 and has normal n(phi); phi in
// [0, pi) gives every plane through line ST once (phi + pi is the same plane).
// Its 2D coordinates are P -> ((P - C) . u, (P - C) . v): S = (-|L|/2, 0),
// T = (|L|/2, 0), and a 2D control point q lifts to C + q.x u + q.y v.
// Slices: phi_j = pi j / M for j = 0 .. M-1.
//
// Cuts. A triangle meets the plane in a segment; a triangle with one corner
// on the plane and the others on one side meets it in that point (a segment
// of zero length); a triangle lying in the plane gives its three edges. The
// box workspace's cross-section is a convex polygon (the plane passes through
// C, inside the box).
//
// With a robot radius r > 0 each triangle within r of the plane is clipped to
// the slab |n . (P - C)| <= r, projected onto the plane and its outline grown
// by r (robot_offset.h). A point X of the plane within r of the triangle is
// within r of that projection, so a curve of the plane touching no grown edge
// (and not inside the projection, which S cannot be) keeps 3D
// distance > r from the triangle. The workspace section is that of the box
// shrunk by r.
//
// Pure functions; thread-safe.

#ifndef PARAPATH_CORE_PLANE_CUT_H_
#define PARAPATH_CORE_PLANE_CUT_H_

#include <cstddef>
#include <cstdint>
#include <vector>

#include "core/geometry.h"
#include "core/geometry3.h"
#include "core/scene.h"
#include "core/scene3.h"

namespace parapath {

struct CuttingPlane {
  double phi = 0.0;  // Radians, in [0, pi).
  Point3 origin;     // C.
  Point3 u;          // L / |L|.
  Point3 v;          // In-plane unit vector perpendicular to u.
  Point3 normal;     // u x v.

  [[nodiscard]] Point2 ToPlane(Point3 p) const {
    const Point3 d = p - origin;
    return {Dot(d, u), Dot(d, v)};
  }
  [[nodiscard]] Point3 FromPlane(Point2 q) const { return origin + q.x * u + q.y * v; }
  [[nodiscard]] double SignedDistance(Point3 p) const { return Dot(p - origin, normal); }
};

// World +z, or world +x when |L_z| > 0.9 |L|. REQUIRES: start != goal.
[[nodiscard]] Point3 DefaultReferenceNormal(Point3 start, Point3 goal);

// True when n_ref can serve as a reference normal for the query: finite and
// its part perpendicular to L is not negligible (> 1e-9 |n_ref|).
[[nodiscard]] bool IsUsableReferenceNormal(Point3 start, Point3 goal, Point3 n_ref);

// Plane phi. REQUIRES: start != goal, IsUsableReferenceNormal.
[[nodiscard]] CuttingPlane PlaneForPhi(Point3 start, Point3 goal, Point3 n_ref,
                                       double phi);

// phi_j = pi j / m, j < m.
[[nodiscard]] double PhiForIndex(uint32_t j, uint32_t m);

// The cross-section of a box with the plane, counter-clockwise in plane
// coordinates; empty when they do not meet in a region.
[[nodiscard]] Polygon2 BoxSection(const OrientedBox3& box, const CuttingPlane& plane);

// The part of triangle t on the plane, in plane coordinates: returns the
// number of segments written (0; 1; or 3 for a triangle lying in the plane).
int CutTriangle(const Triangle3& t, const CuttingPlane& plane, Segment2 out[3]);

struct PlaneSection {
  Polygon2 workspace;  // The section of the (shrunk) workspace box.
  // Workspace ring first, then the obstacles' segments (or octagons).
  EdgeArrays edges;
  size_t triangles_visited = 0;  // Triangles whose boxes straddle the slab.
  size_t triangles_cut = 0;      // Triangles that gave edges.
};

// Everything plane `plane` cuts from `scene` for a robot of radius r >= 0.
// Visits only the triangles whose BVH boxes straddle the plane (or the slab).
[[nodiscard]] PlaneSection CutScene(const Scene3& scene, const CuttingPlane& plane,
                                    double robot_radius);

// The part of CutScene's edges that can meet the ellipse |PS| + |PT| <= length
// of the plane, S = (-half, 0) and T = (half, 0) in plane coordinates (the
// query's ends; every plane holds them): each edge kept is bit for bit one of
// CutScene's, and every edge of CutScene that meets the ellipse is kept
// (ellipse_filter.h; a few within rounding of it may be too). The BVH walk
// visits only boxes that straddle the slab and whose distances to S and T
// (3D) sum to at most length plus the reach of the cut (6 r: a grown edge lies
// within 2 r of the projected outline, which lies within r of the triangle)
// plus a rounding slack: no point of such a box is nearer. `world_start` and
// `world_goal` are S and T in world coordinates. triangles_visited and
// triangles_cut count the triangles this walk visited and cut.
[[nodiscard]] PlaneSection CutSceneNear(const Scene3& scene, const CuttingPlane& plane,
                                        double robot_radius, Point3 world_start,
                                        Point3 world_goal, double half, double length);

}  // namespace parapath

#endif  // PARAPATH_CORE_PLANE_CUT_H_
