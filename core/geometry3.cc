#include "core/geometry3.h"

#include <algorithm>
#include <cmath>

namespace parapath {

double AabbGap(const Aabb3& a, const Aabb3& b) {
  const double dx = std::max({0.0, a.min.x - b.max.x, b.min.x - a.max.x});
  const double dy = std::max({0.0, a.min.y - b.max.y, b.min.y - a.max.y});
  const double dz = std::max({0.0, a.min.z - b.max.z, b.min.z - a.max.z});
  return std::sqrt(dx * dx + dy * dy + dz * dz);
}

Aabb3 Triangle3::Bounds() const {
  Aabb3 b = Aabb3::Empty();
  for (const Point3& p : v) b.Extend(p);
  return b;
}

double PointSegmentDistance3(Point3 p, Point3 a, Point3 b) {
  const Point3 ab = b - a;
  const double l2 = Dot(ab, ab);
  double t = l2 > 0.0 ? Dot(p - a, ab) / l2 : 0.0;
  t = std::clamp(t, 0.0, 1.0);
  return Norm(p - (a + t * ab));
}

double PointTriangleDistance(Point3 p, const Triangle3& t) {
  const Point3 a = t.v[0];
  const Point3 b = t.v[1];
  const Point3 c = t.v[2];
  const Point3 n = Cross(b - a, c - a);
  const double n2 = Dot(n, n);
  // Degenerate, or so thin that the barycentric solve below would lose its
  // accuracy: the closest point is on an edge unless p projects inside, and
  // the edges alone are exact for a degenerate triangle.
  const double edges =
      std::min({PointSegmentDistance3(p, a, b), PointSegmentDistance3(p, b, c),
                PointSegmentDistance3(p, c, a)});
  if (!(n2 > 0.0)) return edges;
  // p projects inside the triangle iff it is on the inner side of all three
  // edge planes (each containing an edge and the normal).
  const double ea = Dot(Cross(b - a, p - a), n);
  const double eb = Dot(Cross(c - b, p - b), n);
  const double ec = Dot(Cross(a - c, p - c), n);
  if (ea >= 0.0 && eb >= 0.0 && ec >= 0.0) {
    const double h = std::abs(Dot(p - a, n)) / std::sqrt(n2);
    return std::min(h, edges);
  }
  return edges;
}

OrientedBox3 OrientedBox3::FromAabb(Point3 min, Point3 max) {
  OrientedBox3 b;
  b.center = 0.5 * (min + max);
  const Point3 h = 0.5 * (max - min);
  b.half = {h.x, h.y, h.z};
  return b;
}

Point3 OrientedBox3::Corner(int i) const {
  Point3 p = center;
  for (int k = 0; k < 3; ++k) {
    p = p + (((i >> k) & 1) != 0 ? half[k] : -half[k]) * axis[k];
  }
  return p;
}

OrientedBox3 OrientedBox3::Shrunk(double r) const {
  OrientedBox3 b = *this;
  for (double& h : b.half) h -= r;
  return b;
}

double OrientedBox3::InsideMargin(Point3 p) const {
  const Point3 q = p - center;
  double m = HUGE_VAL;
  for (int k = 0; k < 3; ++k) m = std::min(m, half[k] - std::abs(Dot(q, axis[k])));
  return m;
}

Aabb3 OrientedBox3::Bounds() const {
  Aabb3 b = Aabb3::Empty();
  for (int i = 0; i < 8; ++i) b.Extend(Corner(i));
  return b;
}

}  // namespace parapath
