#include "core/edge_index.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include "core/scene.h"

namespace parapath {

bool SegmentNearBox(Point2 a, Point2 b, const Box2& box, double distance) {
  // Liang-Barsky clipping of a + t (b - a), t in [0, 1], by the grown box.
  double t0 = 0.0;
  double t1 = 1.0;
  auto clip = [&](double p, double dp, double lo, double hi) {
    if (dp == 0.0) return lo <= p && p <= hi;
    double ta = (lo - p) / dp;
    double tb = (hi - p) / dp;
    if (ta > tb) std::swap(ta, tb);
    t0 = std::max(t0, ta);
    t1 = std::min(t1, tb);
    return t0 <= t1;
  };
  return clip(a.x, b.x - a.x, box.x0 - distance, box.x1 + distance) &&
         clip(a.y, b.y - a.y, box.y0 - distance, box.y1 + distance);
}

bool TriangleMeetsBox(Point2 a, Point2 b, Point2 c, const Box2& box, double slack) {
  Box2 t = Box2::Of(a);
  t.Extend(b);
  t.Extend(c);
  if (!t.Grown(slack).Intersects(box)) return false;
  const Point2 corners[4] = {
      {box.x0, box.y0}, {box.x1, box.y0}, {box.x1, box.y1}, {box.x0, box.y1}};
  const Point2 v[3] = {a, b, c};
  for (int i = 0; i < 3; ++i) {
    const Point2 p = v[i];
    const Point2 q = v[(i + 1) % 3];
    const Point2 r = v[(i + 2) % 3];
    const Point2 e = q - p;
    const double side = Cross(e, r - p);
    if (side == 0.0) continue;  // Degenerate: no axis from this edge.
    const double sign = side > 0.0 ? 1.0 : -1.0;
    // The box lies wholly outside this edge's half-plane when every corner
    // does, by more than the slack.
    const double room = -slack * (std::abs(e.x) + std::abs(e.y));
    bool outside = true;
    for (const Point2& k : corners) {
      if (!(sign * Cross(e, k - p) < room)) {
        outside = false;
        break;
      }
    }
    if (outside) return false;
  }
  return true;
}

bool SegmentClearOfEdges(const EdgeArrays& edges, Point2 a, Point2 b, double clearance) {
  bool clear = true;
  auto test = [&](uint32_t e) {
    if (clear && SegmentDistance({a, b}, edges.edge(e)) < clearance) clear = false;
  };
  if (edges.has_index()) {
    edges.index.ForEachNearSegment(a, b, clearance, test);
  } else {
    for (size_t e = 0; e < edges.num_edges() && clear; ++e)
      test(static_cast<uint32_t>(e));
  }
  return clear;
}

double DistanceToEdges(const EdgeArrays& edges, Point2 p, bool skip_touching) {
  double best = std::numeric_limits<double>::infinity();
  auto visit = [&](uint32_t e) {
    const double d = PointSegmentDistance(p, edges.edge(e));
    if (skip_touching && d == 0.0) return;
    best = std::min(best, d);
  };
  if (!edges.has_index()) {
    for (size_t e = 0; e < edges.num_edges(); ++e) visit(static_cast<uint32_t>(e));
    return best;
  }
  // Nearest boxes first; a box farther than the best distance so far (with
  // a relative slack for the rounding of both) cannot hold a nearer edge.
  edges.index.tree().NearestFirst([&](const Box2& b) { return PointBoxDistance(p, b); },
                                  [&](uint32_t e, double) {
                                    visit(e);
                                    return best * (1.0 + 1e-9) + 1e-300;
                                  });
  return best;
}

EdgeIndex EdgeIndex::Build(const EdgeArrays& edges) {
  EdgeIndex index;
  std::vector<Box2> boxes(edges.num_edges());
  for (size_t i = 0; i < boxes.size(); ++i) boxes[i] = Box2::Of(edges.edge(i));
  index.tree_ = PackedRTree::Build(boxes);
  index.magnitude_ = index.tree_.bounds().Magnitude();
  return index;
}

}  // namespace parapath
