// Planar points, segments, polygons and polylines: small copyable values.
//
// Coordinates are world units (whatever the caller's scene uses, e.g. metres).
// All functions are pure; values may be shared freely between threads.

#ifndef PARAPATH_CORE_GEOMETRY_H_
#define PARAPATH_CORE_GEOMETRY_H_

#include <cmath>
#include <vector>

namespace parapath {

struct Point2 {
  double x = 0.0;
  double y = 0.0;

  friend Point2 operator+(Point2 a, Point2 b) { return {a.x + b.x, a.y + b.y}; }
  friend Point2 operator-(Point2 a, Point2 b) { return {a.x - b.x, a.y - b.y}; }
  friend Point2 operator*(double k, Point2 a) { return {k * a.x, k * a.y}; }
  friend bool operator==(Point2 a, Point2 b) { return a.x == b.x && a.y == b.y; }
};

[[nodiscard]] inline double Dot(Point2 a, Point2 b) { return a.x * b.x + a.y * b.y; }
// The z component of a x b: positive when b is counter-clockwise of a.
[[nodiscard]] inline double Cross(Point2 a, Point2 b) { return a.x * b.y - a.y * b.x; }
[[nodiscard]] inline double Norm(Point2 a) { return std::hypot(a.x, a.y); }
[[nodiscard]] inline bool IsFinite(Point2 a) {
  return std::isfinite(a.x) && std::isfinite(a.y);
}

// A closed segment from `a` to `b`.
struct Segment2 {
  Point2 a;
  Point2 b;
};

// Distance from p to the closed segment s.
[[nodiscard]] double PointSegmentDistance(Point2 p, const Segment2& s);

// True when p lies on the closed segment s (exact orientation test).
[[nodiscard]] bool PointOnSegment(Point2 p, const Segment2& s);

// True when the closed segments share at least one point (touching counts).
// Exact sign tests on the inputs' doubles (no tolerance).
[[nodiscard]] bool SegmentsIntersect(const Segment2& s, const Segment2& t);

// Least distance between two closed segments: 0 when they meet, else the
// least of the four end-to-segment distances.
[[nodiscard]] double SegmentDistance(const Segment2& s, const Segment2& t);

// A closed ring of points, either orientation; the last point joins the first.
struct Polygon2 {
  std::vector<Point2> points;

  [[nodiscard]] size_t num_edges() const { return points.size(); }
  [[nodiscard]] Segment2 edge(size_t i) const {
    return {points[i], points[(i + 1) % points.size()]};
  }
};

// An open chain of points: points.size() - 1 segments.
struct Polyline2 {
  std::vector<Point2> points;

  [[nodiscard]] size_t num_edges() const {
    return points.empty() ? 0 : points.size() - 1;
  }
  [[nodiscard]] Segment2 edge(size_t i) const { return {points[i], points[i + 1]}; }
};

// Where a point lies relative to a ring (even-odd rule).
enum class RingSide { kInside, kOutside, kOnBoundary };

// Classifies p against the ring. kOnBoundary when p lies on an edge exactly.
[[nodiscard]] RingSide ClassifyPoint(const Polygon2& ring, Point2 p);

// One edge a -> b of a ring, as ClassifyPoint sees it (the ring's verdict is
// kOnBoundary when some edge has p on it, else kInside when an odd number of
// edges cross the ray from p towards +x). An edge that does neither has p.y
// outside its closed y-range or lies wholly left of p.
struct EdgeVerdict {
  bool on_edge = false;
  bool crosses = false;
};
[[nodiscard]] EdgeVerdict ClassifyAgainstEdge(Point2 a, Point2 b, Point2 p);

// Signed area (positive for counter-clockwise rings).
[[nodiscard]] double SignedArea(const Polygon2& ring);

// Index pair of two non-adjacent edges of `ring` that intersect, or adjacent
// edges that overlap beyond their shared vertex. Returns false when the ring is
// simple. O(n log n + k) typical (sweep by x), O(n^2) worst case.
[[nodiscard]] bool FindSelfIntersection(const Polygon2& ring, size_t* first,
                                        size_t* second);

}  // namespace parapath

#endif  // PARAPATH_CORE_GEOMETRY_H_
