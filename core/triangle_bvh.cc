#include "core/triangle_bvh.h"

#include <algorithm>
#include <numeric>

namespace parapath {
namespace {

struct Builder {
  const std::vector<Aabb3>& boxes;
  const std::vector<Point3>& centroids;
  std::vector<uint32_t>& order;
  std::vector<TriangleBvh::Node>& nodes;

  // Fills nodes[index] for order[begin, end).
  void Build(uint32_t index, uint32_t begin, uint32_t end) {
    Aabb3 box = Aabb3::Empty();
    Aabb3 cbox = Aabb3::Empty();
    for (uint32_t i = begin; i < end; ++i) {
      box.Extend(boxes[order[i]]);
      cbox.Extend(centroids[order[i]]);
    }
    nodes[index].box = box;
    if (end - begin <= TriangleBvh::kLeafSize) {
      nodes[index].first = begin;
      nodes[index].count = end - begin;
      return;
    }
    const Point3 ext = cbox.max - cbox.min;
    const int axis = ext.x >= ext.y && ext.x >= ext.z ? 0 : (ext.y >= ext.z ? 1 : 2);
    auto key = [&](uint32_t t) {
      const Point3 c = centroids[t];
      return axis == 0 ? c.x : (axis == 1 ? c.y : c.z);
    };
    const uint32_t mid = begin + (end - begin) / 2;
    // Ties broken by index so that the tree does not depend on the library's
    // nth_element.
    std::nth_element(order.begin() + begin, order.begin() + mid, order.begin() + end,
                     [&](uint32_t a, uint32_t b) {
                       const double ka = key(a);
                       const double kb = key(b);
                       return ka < kb || (ka == kb && a < b);
                     });
    const auto left = static_cast<uint32_t>(nodes.size());
    nodes.emplace_back();
    nodes.emplace_back();
    nodes[index].first = left;
    nodes[index].count = 0;
    Build(left, begin, mid);
    Build(left + 1, mid, end);
  }
};

}  // namespace

TriangleBvh TriangleBvh::Build(const std::vector<Triangle3>& triangles) {
  TriangleBvh bvh;
  const auto n = static_cast<uint32_t>(triangles.size());
  if (n == 0) return bvh;
  std::vector<Aabb3> boxes(n);
  std::vector<Point3> centroids(n);
  for (uint32_t i = 0; i < n; ++i) {
    boxes[i] = triangles[i].Bounds();
    centroids[i] = boxes[i].Center();
  }
  bvh.order_.resize(n);
  std::iota(bvh.order_.begin(), bvh.order_.end(), 0u);
  bvh.nodes_.reserve(2 * (size_t{n} / kLeafSize + 1));
  bvh.nodes_.emplace_back();
  Builder{boxes, centroids, bvh.order_, bvh.nodes_}.Build(0, 0, n);
  return bvh;
}

}  // namespace parapath
