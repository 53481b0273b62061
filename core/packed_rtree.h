// A static R-tree of axis-aligned boxes, bulk-loaded once ("packed"): the
// items are sorted along a Hilbert curve of their boxes' centres and grouped
// kNodeSize at a time, level by level, up to one root (Kamel & Faloutsos,
// "Hilbert R-tree: an improved R-tree using fractals", VLDB 1994; the flat
// layout of Agafonkin's Flatbush). Every level is one array of boxes, so the
// tree is two flat vectors and costs about 38 bytes per item (34 for the boxes of all
// levels, 4 for the item ids) (ByteSize).
//
// Why a packed R-tree and not a uniform grid or Boost.Geometry's rtree:
//  - scenes are static once built, so a bulk load beats incremental insertion
//    and leaves no slack in the nodes;
//  - scenes are far from uniform (a map is dense along its walls and empty in
//    its rooms; a big synthetic scene has a dense room and a sparse far
//    field), which a grid of one cell size serves badly, and a grid's memory
//    grows with the extent rather than with the edges;
//  - the queries here are not only boxes: a segment with a distance, a
//    triangle, an ellipse, and nearest-first iteration under a caller's lower
//    bound (the verifier's union of the boxes of a curve's pieces). Those
//    need a traversal that prunes nodes with the caller's own test;
//    Boost.Geometry's rtree prunes nodes only for its built-in predicates
//    (satisfies() filters values, never nodes) and its nearest queries
//    measure distance to a point or box only. Its memory per node is also
//    its own allocator's, where this one is two vectors that ByteSize counts
//    exactly.
//
// Results never depend on the tree's shape: a query visits a superset of the
// items its test accepts, and callers that need an order (nearest-first) get
// it from the keys they supply.
//
// An immutable value once built; const methods may be called from many
// threads without synchronisation.

#ifndef PARAPATH_CORE_PACKED_RTREE_H_
#define PARAPATH_CORE_PACKED_RTREE_H_

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <queue>
#include <type_traits>
#include <utility>
#include <vector>

#include "core/geometry.h"

namespace parapath {

// A closed axis-aligned box [x0, x1] x [y0, y1]; Empty() has x0 > x1.
struct Box2 {
  double x0 = std::numeric_limits<double>::infinity();
  double y0 = std::numeric_limits<double>::infinity();
  double x1 = -std::numeric_limits<double>::infinity();
  double y1 = -std::numeric_limits<double>::infinity();

  [[nodiscard]] static Box2 Empty() { return {}; }
  [[nodiscard]] static Box2 Of(const Segment2& s) {
    return {std::min(s.a.x, s.b.x), std::min(s.a.y, s.b.y), std::max(s.a.x, s.b.x),
            std::max(s.a.y, s.b.y)};
  }
  [[nodiscard]] static Box2 Of(Point2 p) { return {p.x, p.y, p.x, p.y}; }
  [[nodiscard]] bool empty() const { return !(x0 <= x1 && y0 <= y1); }
  // Closed boxes: touching counts.
  [[nodiscard]] bool Intersects(const Box2& b) const {
    return x0 <= b.x1 && b.x0 <= x1 && y0 <= b.y1 && b.y0 <= y1;
  }
  [[nodiscard]] bool Contains(Point2 p) const {
    return x0 <= p.x && p.x <= x1 && y0 <= p.y && p.y <= y1;
  }
  void Extend(const Box2& b) {
    x0 = std::min(x0, b.x0);
    y0 = std::min(y0, b.y0);
    x1 = std::max(x1, b.x1);
    y1 = std::max(y1, b.y1);
  }
  void Extend(Point2 p) { Extend(Of(p)); }
  // Grown by d >= 0 on every side.
  [[nodiscard]] Box2 Grown(double d) const { return {x0 - d, y0 - d, x1 + d, y1 + d}; }
  // The largest magnitude of its coordinates (0 for an empty box).
  [[nodiscard]] double Magnitude() const {
    if (empty()) return 0.0;
    return std::max({std::abs(x0), std::abs(y0), std::abs(x1), std::abs(y1)});
  }
};

// The square of the distance between the closest points of two boxes (0 when
// they meet), as computed in doubles: the gaps are differences of the boxes'
// coordinates, each rounded once.
[[nodiscard]] inline double BoxGapSquared(const Box2& a, const Box2& b) {
  const double dx = std::max({0.0, a.x0 - b.x1, b.x0 - a.x1});
  const double dy = std::max({0.0, a.y0 - b.y1, b.y0 - a.y1});
  return dx * dx + dy * dy;
}

// Distance from p to the nearest point of box b (0 inside), rounded.
[[nodiscard]] inline double PointBoxDistance(Point2 p, const Box2& b) {
  const double dx = std::max({0.0, b.x0 - p.x, p.x - b.x1});
  const double dy = std::max({0.0, b.y0 - p.y, p.y - b.y1});
  return std::hypot(dx, dy);
}

class PackedRTree {
 public:
  static constexpr uint32_t kNodeSize = 16;

  // Item i has box boxes[i]. REQUIRES: every box non-empty and finite.
  [[nodiscard]] static PackedRTree Build(const std::vector<Box2>& boxes);

  [[nodiscard]] size_t size() const { return num_items_; }
  [[nodiscard]] bool empty() const { return num_items_ == 0; }
  // The box of every item (Empty() for an empty tree).
  [[nodiscard]] Box2 bounds() const { return empty() ? Box2::Empty() : boxes_.back(); }

  // Calls fn(id) (or fn(id, box), when fn takes the item's box too) for every
  // item whose box passes `test(const Box2&) -> bool`.
  // The test is also applied to nodes (a node's box contains its items'
  // boxes), so it must accept a box whenever it accepts a box inside it.
  // Order: unspecified.
  template <typename Test, typename Fn>
  void Search(Test&& test, Fn&& fn) const;

  // Items whose closed box meets the closed box q.
  template <typename Fn>
  void SearchBox(const Box2& q, Fn&& fn) const {
    Search([&q](const Box2& b) { return b.Intersects(q); }, fn);
  }

  // Best-first traversal: key(const Box2&) -> double is a lower bound of
  // something the caller measures (e.g. a squared distance) over everything in
  // the box; it must not decrease from a node to a box inside it. Items are
  // visited in nondecreasing key order by visit(id, key) -> double, which
  // returns the bound: items and nodes whose key exceeds the latest bound are
  // never visited (keys equal to it still are). The traversal ends when none
  // remain.
  template <typename Key, typename Visit>
  void NearestFirst(Key&& key, Visit&& visit) const;

  // Heap bytes held (the vectors' capacities) plus the object itself.
  [[nodiscard]] size_t ByteSize() const;

 private:
  // Children of the node at slot `slot` of level `level` (>= 1): slots
  // [first, last) of level - 1.
  void Children(uint32_t level, uint32_t slot, uint32_t* first, uint32_t* last) const {
    const uint32_t k = slot - level_begin_[level];
    *first = level_begin_[level - 1] + k * kNodeSize;
    *last = std::min(*first + kNodeSize, level_begin_[level]);
  }

  std::vector<Box2> boxes_;    // Items in tree order, then each level's nodes.
  std::vector<uint32_t> ids_;  // ids_[slot] = the item at slot (level 0).
  std::vector<uint32_t>
      level_begin_;  // Level l: slots [level_begin_[l], level_begin_[l + 1]).
  uint32_t num_items_ = 0;
};

template <typename Test, typename Fn>
void PackedRTree::Search(Test&& test, Fn&& fn) const {
  if (empty()) return;
  const uint32_t top = static_cast<uint32_t>(level_begin_.size()) - 2;
  // Depth-first; at most kNodeSize entries per level wait on the stack.
  struct Entry {
    uint32_t level;
    uint32_t slot;
  };
  Entry stack[kNodeSize * 32];
  int n = 0;
  const uint32_t root = level_begin_[top];
  if (!test(boxes_[root])) return;
  stack[n++] = {top, root};
  while (n > 0) {
    const Entry e = stack[--n];
    if (e.level == 0) {
      if constexpr (std::is_invocable_v<Fn, uint32_t, const Box2&>) {
        fn(ids_[e.slot], boxes_[e.slot]);
      } else {
        fn(ids_[e.slot]);
      }
      continue;
    }
    uint32_t first = 0;
    uint32_t last = 0;
    Children(e.level, e.slot, &first, &last);
    for (uint32_t c = first; c < last; ++c) {
      if (test(boxes_[c])) stack[n++] = {e.level - 1, c};
    }
  }
}

template <typename Key, typename Visit>
void PackedRTree::NearestFirst(Key&& key, Visit&& visit) const {
  if (empty()) return;
  struct Entry {
    double key;
    uint32_t level;
    uint32_t slot;
    bool operator>(const Entry& o) const { return key > o.key; }
  };
  std::priority_queue<Entry, std::vector<Entry>, std::greater<>> heap;
  const uint32_t top = static_cast<uint32_t>(level_begin_.size()) - 2;
  double bound = std::numeric_limits<double>::infinity();
  const uint32_t root = level_begin_[top];
  heap.push({key(boxes_[root]), top, root});
  while (!heap.empty()) {
    const Entry e = heap.top();
    heap.pop();
    if (e.key > bound) break;  // Every entry left has a key at least this.
    if (e.level == 0) {
      bound = visit(ids_[e.slot], e.key);
      continue;
    }
    uint32_t first = 0;
    uint32_t last = 0;
    Children(e.level, e.slot, &first, &last);
    for (uint32_t c = first; c < last; ++c) {
      const double k = key(boxes_[c]);
      if (!(k > bound)) heap.push({k, e.level - 1, c});
    }
  }
}

}  // namespace parapath

#endif  // PARAPATH_CORE_PACKED_RTREE_H_
