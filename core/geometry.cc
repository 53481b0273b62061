#include "core/geometry.h"

#include <algorithm>
#include <numeric>

namespace parapath {
namespace {

// Sign of the turn a -> b -> c: +1 counter-clockwise, -1 clockwise, 0 collinear.
int Orientation(Point2 a, Point2 b, Point2 c) {
  const double v = Cross(b - a, c - a);
  return (v > 0) - (v < 0);
}

// REQUIRES: a, b, p collinear. True when p lies within the bounding box of ab.
bool OnCollinearSegment(Point2 a, Point2 b, Point2 p) {
  return std::min(a.x, b.x) <= p.x && p.x <= std::max(a.x, b.x) &&
         std::min(a.y, b.y) <= p.y && p.y <= std::max(a.y, b.y);
}

}  // namespace

double PointSegmentDistance(Point2 p, const Segment2& s) {
  const Point2 d = s.b - s.a;
  const double len2 = Dot(d, d);
  double t = len2 > 0 ? Dot(p - s.a, d) / len2 : 0.0;
  t = std::clamp(t, 0.0, 1.0);
  return Norm(p - (s.a + t * d));
}

bool PointOnSegment(Point2 p, const Segment2& s) {
  return Orientation(s.a, s.b, p) == 0 && OnCollinearSegment(s.a, s.b, p);
}

bool SegmentsIntersect(const Segment2& s, const Segment2& t) {
  const int o1 = Orientation(s.a, s.b, t.a);
  const int o2 = Orientation(s.a, s.b, t.b);
  const int o3 = Orientation(t.a, t.b, s.a);
  const int o4 = Orientation(t.a, t.b, s.b);
  if (o1 != o2 && o3 != o4) return true;
  if (o1 == 0 && OnCollinearSegment(s.a, s.b, t.a)) return true;
  if (o2 == 0 && OnCollinearSegment(s.a, s.b, t.b)) return true;
  if (o3 == 0 && OnCollinearSegment(t.a, t.b, s.a)) return true;
  if (o4 == 0 && OnCollinearSegment(t.a, t.b, s.b)) return true;
  return false;
}

EdgeVerdict ClassifyAgainstEdge(Point2 a, Point2 b, Point2 p) {
  EdgeVerdict v;
  // Half-open rule on y so that a vertex is counted once.
  const bool straddles = (a.y > p.y) != (b.y > p.y);
  // Only an edge whose y-range holds p.y can hold p or be crossed: the
  // common case skips both tests (the same answer, sooner).
  if (!straddles && p.y != a.y && p.y != b.y) return v;
  if (Orientation(a, b, p) == 0 && OnCollinearSegment(a, b, p)) {
    v.on_edge = true;
    return v;
  }
  if (straddles) {
    const double x_cross = a.x + (p.y - a.y) * (b.x - a.x) / (b.y - a.y);
    v.crosses = p.x < x_cross;
  }
  return v;
}

double SegmentDistance(const Segment2& s, const Segment2& t) {
  if (SegmentsIntersect(s, t)) return 0.0;
  return std::min({PointSegmentDistance(s.a, t), PointSegmentDistance(s.b, t),
                   PointSegmentDistance(t.a, s), PointSegmentDistance(t.b, s)});
}

RingSide ClassifyPoint(const Polygon2& ring, Point2 p) {
  bool inside = false;
  const size_t n = ring.points.size();
  for (size_t i = 0, j = n - 1; i < n; j = i++) {
    const EdgeVerdict v = ClassifyAgainstEdge(ring.points[j], ring.points[i], p);
    if (v.on_edge) return RingSide::kOnBoundary;
    if (v.crosses) inside = !inside;
  }
  return inside ? RingSide::kInside : RingSide::kOutside;
}

double SignedArea(const Polygon2& ring) {
  // Relative to the first point, so that rings far from the origin do not
  // cancel.
  double twice = 0.0;
  const size_t n = ring.points.size();
  if (n < 3) return 0.0;
  const Point2 o = ring.points[0];
  for (size_t i = 1; i + 1 < n; ++i) {
    twice += Cross(ring.points[i] - o, ring.points[i + 1] - o);
  }
  return 0.5 * twice;
}

bool FindSelfIntersection(const Polygon2& ring, size_t* first, size_t* second) {
  const size_t n = ring.points.size();
  if (n < 3) return false;
  // Adjacent edges share a vertex; they are a problem only if they fold back
  // onto each other (collinear with opposite directions).
  for (size_t i = 0; i < n; ++i) {
    const Segment2 e = ring.edge(i);
    const Segment2 f = ring.edge((i + 1) % n);
    const Point2 u = e.b - e.a;
    const Point2 v = f.b - f.a;
    if (Cross(u, v) == 0.0 && Dot(u, v) < 0.0) {
      *first = i;
      *second = (i + 1) % n;
      return true;
    }
  }
  // Non-adjacent pairs: sweep edges in order of their smallest x.
  std::vector<size_t> order(n);
  std::iota(order.begin(), order.end(), size_t{0});
  auto min_x = [&](size_t i) {
    const Segment2 e = ring.edge(i);
    return std::min(e.a.x, e.b.x);
  };
  auto max_x = [&](size_t i) {
    const Segment2 e = ring.edge(i);
    return std::max(e.a.x, e.b.x);
  };
  std::sort(order.begin(), order.end(),
            [&](size_t a, size_t b) { return min_x(a) < min_x(b); });
  std::vector<size_t> active;
  for (size_t idx : order) {
    const double lo = min_x(idx);
    active.erase(std::remove_if(active.begin(), active.end(),
                                [&](size_t j) { return max_x(j) < lo; }),
                 active.end());
    for (size_t j : active) {
      const bool adjacent = (j + 1) % n == idx || (idx + 1) % n == j;
      if (adjacent) continue;
      if (SegmentsIntersect(ring.edge(idx), ring.edge(j))) {
        *first = std::min(idx, j);
        *second = std::max(idx, j);
        return true;
      }
    }
    active.push_back(idx);
  }
  return false;
}

}  // namespace parapath
