// A bounding-volume hierarchy over a scene's triangles: axis-aligned boxes,
// split at the median centroid of the longest axis, a few triangles a leaf.
//
// Built once per 3D scene (scene3.h) and kept with it, so that a cutting plane
// (plane_cut.h) visits only the triangles whose boxes straddle it, and the
// verifier (path_verifier3.h) only those whose boxes may be nearer to a curve
// than the best distance so far. Pruning is by exact box tests, so it never
// changes a result; it only skips work.
//
// An immutable value after Build; const methods are thread-safe.

#ifndef PARAPATH_CORE_TRIANGLE_BVH_H_
#define PARAPATH_CORE_TRIANGLE_BVH_H_

#include <cstddef>
#include <cstdint>
#include <vector>

#include "core/geometry3.h"

namespace parapath {

class TriangleBvh {
 public:
  struct Node {
    Aabb3 box;
    uint32_t first = 0;  // Leaf: first index into order(); inner: left child.
    uint32_t count = 0;  // Leaf: number of triangles; inner: 0 (right = left + 1).
  };

  static constexpr uint32_t kLeafSize = 4;

  [[nodiscard]] static TriangleBvh Build(const std::vector<Triangle3>& triangles);

  [[nodiscard]] const std::vector<Node>& nodes() const { return nodes_; }
  // Triangle indices in leaf order.
  [[nodiscard]] const std::vector<uint32_t>& order() const { return order_; }

  // Depth-first walk: descends into a node when keep(node.box) is true and
  // calls leaf(triangle_index) for each triangle of a kept leaf. keep may
  // tighten its own criterion as leaves report (e.g. a shrinking best
  // distance).
  template <typename Keep, typename Leaf>
  void Visit(Keep&& keep, Leaf&& leaf) const {
    if (nodes_.empty()) return;
    uint32_t stack[128];
    int top = 0;
    stack[top++] = 0;
    while (top > 0) {
      const Node& node = nodes_[stack[--top]];
      if (!keep(node.box)) continue;
      if (node.count > 0) {
        for (uint32_t i = node.first; i < node.first + node.count; ++i) leaf(order_[i]);
      } else {
        stack[top++] = node.first + 1;
        stack[top++] = node.first;
      }
    }
  }

  [[nodiscard]] size_t ByteSize() const {
    return nodes_.size() * sizeof(Node) + order_.size() * sizeof(uint32_t);
  }

 private:
  std::vector<Node> nodes_;
  std::vector<uint32_t> order_;
};

}  // namespace parapath

#endif  // PARAPATH_CORE_TRIANGLE_BVH_H_
