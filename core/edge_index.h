// A spatial index of a scene's edges: a packed R-tree of the edges' bounding
// boxes (packed_rtree.h says why that structure), built once per scene by
// Scene::Build and kept by a stored scene (EdgeArrays::index).
//
// Queries name the edges whose boxes pass a test against a shape: a box, a
// segment grown by a distance, a triangle, or the ellipse |PF1| + |PF2| <= L
// (every curve of length at most L from F1 to F2 lies inside it, docs/design.md's
// "big scenes" note), plus nearest-first iteration under a caller's lower
// bound (tree().NearestFirst). Each test is conservative: it never rejects a
// box that meets the shape, and may accept one that misses it by rounding
// (a relative 1e-12 of the coordinates' magnitude), so callers test the
// segments themselves and get exactly the answer of a scan over every edge.
// The order in which edges are named is unspecified.
//
// An immutable value once built; const methods may be called from many
// threads without synchronisation.

#ifndef PARAPATH_CORE_EDGE_INDEX_H_
#define PARAPATH_CORE_EDGE_INDEX_H_

#include <cstddef>
#include <cstdint>

#include "core/geometry.h"
#include "core/packed_rtree.h"

namespace parapath {

struct EdgeArrays;

// The relative slack of the conservative tests below.
inline constexpr double kIndexRelativeSlack = 1e-12;

// True when the segment a-b meets `box` grown by `distance` on every side (so
// whenever the segment comes within `distance` of the box; callers add their
// rounding slack to `distance`).
[[nodiscard]] bool SegmentNearBox(Point2 a, Point2 b, const Box2& box, double distance);

// True unless the closed triangle a, b, c provably misses `box` (separating
// axes: the coordinate axes and the triangle's edge normals, each with
// `slack` of room).
[[nodiscard]] bool TriangleMeetsBox(Point2 a, Point2 b, Point2 c, const Box2& box,
                                    double slack);

// A lower bound of |P - f1| + |P - f2| over the points P of `box`.
[[nodiscard]] inline double EllipseSumLowerBound(Point2 f1, Point2 f2, const Box2& box) {
  return PointBoxDistance(f1, box) + PointBoxDistance(f2, box);
}

// Exact distance queries over an EdgeArrays, through its index when it has
// one (EdgeArrays::has_index) and by a scan otherwise, with the same result.
//
// True when every edge is at least `clearance` (> 0) from the closed segment
// a-b (SegmentDistance in geometry.h).
[[nodiscard]] bool SegmentClearOfEdges(const EdgeArrays& edges, Point2 a, Point2 b,
                                       double clearance);
// The least distance from p to an edge; with `skip_touching`, edges that hold
// p (distance 0) are left out. +infinity when no edge counts.
[[nodiscard]] double DistanceToEdges(const EdgeArrays& edges, Point2 p,
                                     bool skip_touching = false);

class EdgeIndex {
 public:
  // Indexes every edge of `edges` (edge i is item i).
  [[nodiscard]] static EdgeIndex Build(const EdgeArrays& edges);

  [[nodiscard]] bool empty() const { return tree_.empty(); }
  // Edges indexed: an index is valid for an EdgeArrays with this many edges
  // (and the same coordinates) only.
  [[nodiscard]] size_t size() const { return tree_.size(); }
  [[nodiscard]] const PackedRTree& tree() const { return tree_; }
  // The absolute slack of the conservative tests for a query whose own
  // coordinates are at most `magnitude`.
  [[nodiscard]] double Slack(double magnitude) const {
    return kIndexRelativeSlack * std::max(magnitude, magnitude_) + 1e-300;
  }

  // fn(uint32_t edge) for every edge whose box meets the closed box.
  template <typename Fn>
  void ForEachInBox(const Box2& box, Fn&& fn) const {
    tree_.SearchBox(box, fn);
  }

  // Every edge whose box may come within `distance` (>= 0) of the segment a-b.
  template <typename Fn>
  void ForEachNearSegment(Point2 a, Point2 b, double distance, Fn&& fn) const {
    const double d = distance * (1.0 + kIndexRelativeSlack) +
                     Slack(std::max({std::abs(a.x), std::abs(a.y), std::abs(b.x),
                                     std::abs(b.y), distance}));
    tree_.Search([&](const Box2& box) { return SegmentNearBox(a, b, box, d); }, fn);
  }

  // Every edge whose box may meet the closed triangle a, b, c.
  template <typename Fn>
  void ForEachInTriangle(Point2 a, Point2 b, Point2 c, Fn&& fn) const {
    Box2 t = Box2::Of(a);
    t.Extend(b);
    t.Extend(c);
    const double slack = Slack(t.Magnitude());
    tree_.Search([&](const Box2& box) { return TriangleMeetsBox(a, b, c, box, slack); },
                 fn);
  }

  // Every edge whose box may meet the ellipse |P - f1| + |P - f2| <= length
  // (callers refine with ellipse_filter.h's DistanceSum).
  template <typename Fn>
  void ForEachInEllipse(Point2 f1, Point2 f2, double length, Fn&& fn) const {
    const double limit = length * (1.0 + kIndexRelativeSlack) +
                         Slack(std::max({std::abs(f1.x), std::abs(f1.y), std::abs(f2.x),
                                         std::abs(f2.y), length}));
    tree_.Search(
        [&](const Box2& box) { return EllipseSumLowerBound(f1, f2, box) <= limit; }, fn);
  }

  [[nodiscard]] size_t ByteSize() const {
    return tree_.ByteSize() - sizeof(PackedRTree) + sizeof(EdgeIndex);
  }

 private:
  PackedRTree tree_;
  double magnitude_ = 0.0;  // Largest coordinate magnitude of the edges.
};

}  // namespace parapath

#endif  // PARAPATH_CORE_EDGE_INDEX_H_
