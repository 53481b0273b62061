#include "core/packed_rtree.h"

#include <algorithm>
#include <numeric>

namespace parapath {
namespace {

// The index of (x, y) on the Hilbert curve of order 16 (x, y < 2^16).
uint32_t HilbertIndex(uint32_t x, uint32_t y) {
  uint32_t d = 0;
  for (uint32_t s = 1u << 15; s > 0; s >>= 1) {
    const uint32_t rx = (x & s) > 0 ? 1 : 0;
    const uint32_t ry = (y & s) > 0 ? 1 : 0;
    d += s * s * ((3 * rx) ^ ry);
    // Rotate the quadrant so that the curve's pieces join.
    if (ry == 0) {
      if (rx == 1) {
        x = s - 1 - (x & (s - 1));
        y = s - 1 - (y & (s - 1));
      }
      std::swap(x, y);
    }
    x &= s - 1;
    y &= s - 1;
  }
  return d;
}

}  // namespace

PackedRTree PackedRTree::Build(const std::vector<Box2>& boxes) {
  PackedRTree t;
  const auto n = static_cast<uint32_t>(boxes.size());
  t.num_items_ = n;
  if (n == 0) return t;
  Box2 all;
  for (const Box2& b : boxes) all.Extend(b);
  const double cx0 = all.x0;
  const double cy0 = all.y0;
  const double w = all.x1 - all.x0;
  const double h = all.y1 - all.y0;
  const double sx = w > 0.0 ? 65535.0 / w : 0.0;
  const double sy = h > 0.0 ? 65535.0 / h : 0.0;
  std::vector<std::pair<uint32_t, uint32_t>> order(n);  // (Hilbert index, id)
  for (uint32_t i = 0; i < n; ++i) {
    const double mx = 0.5 * (boxes[i].x0 + boxes[i].x1);
    const double my = 0.5 * (boxes[i].y0 + boxes[i].y1);
    const auto qx = static_cast<uint32_t>(std::clamp((mx - cx0) * sx, 0.0, 65535.0));
    const auto qy = static_cast<uint32_t>(std::clamp((my - cy0) * sy, 0.0, 65535.0));
    order[i] = {HilbertIndex(qx, qy), i};
  }
  std::sort(order.begin(), order.end());
  // Levels: n items, then ceil(n / kNodeSize) nodes, ... up to one root.
  std::vector<uint32_t> counts{n};
  while (counts.back() > 1) counts.push_back((counts.back() + kNodeSize - 1) / kNodeSize);
  if (counts.size() == 1) counts.push_back(1);  // One item: a root above it.
  uint32_t total = 0;
  t.level_begin_.clear();
  for (uint32_t c : counts) {
    t.level_begin_.push_back(total);
    total += c;
  }
  t.level_begin_.push_back(total);
  t.boxes_.resize(total);
  t.ids_.resize(n);
  for (uint32_t k = 0; k < n; ++k) {
    t.ids_[k] = order[k].second;
    t.boxes_[k] = boxes[order[k].second];
  }
  for (uint32_t level = 1; level + 1 < t.level_begin_.size(); ++level) {
    for (uint32_t slot = t.level_begin_[level]; slot < t.level_begin_[level + 1];
         ++slot) {
      uint32_t first = 0;
      uint32_t last = 0;
      t.Children(level, slot, &first, &last);
      Box2 b;
      for (uint32_t c = first; c < last; ++c) b.Extend(t.boxes_[c]);
      t.boxes_[slot] = b;
    }
  }
  t.boxes_.shrink_to_fit();
  t.ids_.shrink_to_fit();
  return t;
}

size_t PackedRTree::ByteSize() const {
  return sizeof(PackedRTree) + boxes_.capacity() * sizeof(Box2) +
         ids_.capacity() * sizeof(uint32_t) + level_begin_.capacity() * sizeof(uint32_t);
}

}  // namespace parapath
