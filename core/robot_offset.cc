#include "core/robot_offset.h"

#include <cmath>
#include <numbers>
#include <vector>

namespace parapath {

EdgeArrays GrowEdges(const EdgeArrays& edges, double r) {
  EdgeArrays out;
  const double radius = r / std::cos(std::numbers::pi / 8.0);  // Octagon vertex radius.
  // Vertex directions relative to the edge direction u (angle 0) around the
  // far end b, then around the near end a.
  constexpr double kDeg = std::numbers::pi / 180.0;
  const double b_angles[4] = {67.5 * kDeg, 22.5 * kDeg, -22.5 * kDeg, -67.5 * kDeg};
  const double a_angles[4] = {-112.5 * kDeg, -157.5 * kDeg, 157.5 * kDeg, 112.5 * kDeg};
  std::vector<Point2> ring(8);
  for (size_t i = 0; i < edges.num_edges(); ++i) {
    const Segment2 e = edges.edge(i);
    const Point2 d = e.b - e.a;
    const Point2 u = (1.0 / Norm(d)) * d;
    const Point2 n{-u.y, u.x};
    auto at = [&](Point2 c, double angle) {
      return c + (radius * std::cos(angle)) * u + (radius * std::sin(angle)) * n;
    };
    for (int j = 0; j < 4; ++j) ring[j] = at(e.b, b_angles[j]);
    for (int j = 0; j < 4; ++j) ring[4 + j] = at(e.a, a_angles[j]);
    out.AppendRing(ring);
  }
  return out;
}

}  // namespace parapath
