// Spatial points, triangles and boxes for 3D planning: small copyable values.
//
// Coordinates are world units. All functions are pure; values may be shared
// freely between threads.

#ifndef PARAPATH_CORE_GEOMETRY3_H_
#define PARAPATH_CORE_GEOMETRY3_H_

#include <algorithm>
#include <array>
#include <cmath>

namespace parapath {

struct Point3 {
  double x = 0.0;
  double y = 0.0;
  double z = 0.0;

  friend Point3 operator+(Point3 a, Point3 b) {
    return {a.x + b.x, a.y + b.y, a.z + b.z};
  }
  friend Point3 operator-(Point3 a, Point3 b) {
    return {a.x - b.x, a.y - b.y, a.z - b.z};
  }
  friend Point3 operator*(double k, Point3 a) { return {k * a.x, k * a.y, k * a.z}; }
  friend bool operator==(Point3 a, Point3 b) {
    return a.x == b.x && a.y == b.y && a.z == b.z;
  }
};

[[nodiscard]] inline double Dot(Point3 a, Point3 b) {
  return a.x * b.x + a.y * b.y + a.z * b.z;
}
[[nodiscard]] inline Point3 Cross(Point3 a, Point3 b) {
  return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x};
}
[[nodiscard]] inline double Norm(Point3 a) { return std::sqrt(Dot(a, a)); }
[[nodiscard]] inline bool IsFinite(Point3 a) {
  return std::isfinite(a.x) && std::isfinite(a.y) && std::isfinite(a.z);
}
// a / |a|. REQUIRES: a != 0.
[[nodiscard]] inline Point3 Normalized(Point3 a) { return (1.0 / Norm(a)) * a; }

// An axis-aligned box [min, max] (closed).
struct Aabb3 {
  Point3 min;
  Point3 max;

  [[nodiscard]] static Aabb3 Empty() {
    constexpr double kInf = HUGE_VAL;
    return {{kInf, kInf, kInf}, {-kInf, -kInf, -kInf}};
  }
  void Extend(Point3 p) {
    min = {std::min(min.x, p.x), std::min(min.y, p.y), std::min(min.z, p.z)};
    max = {std::max(max.x, p.x), std::max(max.y, p.y), std::max(max.z, p.z)};
  }
  void Extend(const Aabb3& b) {
    Extend(b.min);
    Extend(b.max);
  }
  [[nodiscard]] Point3 Center() const { return 0.5 * (min + max); }
  [[nodiscard]] Point3 HalfExtent() const { return 0.5 * (max - min); }
};

// Lower bound of the distance between any point of a and any point of b
// (exact for the boxes; 0 when they overlap).
[[nodiscard]] double AabbGap(const Aabb3& a, const Aabb3& b);

// A closed triangle. It may be degenerate (collinear corners): then it is the
// segment (or point) they span, and every function below treats it as such.
struct Triangle3 {
  std::array<Point3, 3> v;

  [[nodiscard]] Aabb3 Bounds() const;
  // (v1 - v0) x (v2 - v0); zero for a degenerate triangle.
  [[nodiscard]] Point3 AreaNormal() const { return Cross(v[1] - v[0], v[2] - v[0]); }
};

// Distance from p to the closed segment ab (a == b allowed).
[[nodiscard]] double PointSegmentDistance3(Point3 p, Point3 a, Point3 b);

// Distance from p to the closed triangle (closest point by Voronoi regions,
// Ericson, "Real-Time Collision Detection", sec. 5.1.5; the three edges for a
// degenerate triangle).
[[nodiscard]] double PointTriangleDistance(Point3 p, const Triangle3& t);

// An oriented box: centre, three orthonormal axes and the half-extents along
// them. The 3D workspace (an axis-aligned Box3 in the API; oriented so that
// rigid motions of a whole scene stay representable).
struct OrientedBox3 {
  Point3 center;
  std::array<Point3, 3> axis{Point3{1, 0, 0}, Point3{0, 1, 0}, Point3{0, 0, 1}};
  std::array<double, 3> half{0.0, 0.0, 0.0};

  // REQUIRES: min < max on every axis.
  [[nodiscard]] static OrientedBox3 FromAabb(Point3 min, Point3 max);
  // Corner i (bit k of i picks +half[k] or -half[k]), i in [0, 8).
  [[nodiscard]] Point3 Corner(int i) const;
  // The same box with every half-extent reduced by r (may become empty).
  [[nodiscard]] OrientedBox3 Shrunk(double r) const;
  // Signed distance to the boundary: > 0 inside (the distance to the nearest
  // face), < 0 outside (minus the largest face-plane excess).
  [[nodiscard]] double InsideMargin(Point3 p) const;
  [[nodiscard]] Aabb3 Bounds() const;
};

}  // namespace parapath

#endif  // PARAPATH_CORE_GEOMETRY3_H_
