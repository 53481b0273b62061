#include "core/blocker_bound.h"

#include <algorithm>
#include <bit>
#include <cmath>
#include <utility>

#include "core/shortest_merge.h"
#include "core/slice_kernel.h"

namespace parapath {

BlockerBound::BlockerBound(const EdgeArrays& edges, const std::vector<uint32_t>& kept,
                           const QueryFrame& frame)
    : frame_(frame) {
  // Weld the ends by their exact coordinates (the same bits are the same
  // vertex of the kernel: the same transform).
  struct End {
    uint64_t x, y;
    uint32_t slot;
  };
  std::vector<End> ends;
  ends.reserve(2 * kept.size());
  for (size_t i = 0; i < kept.size(); ++i) {
    for (const uint32_t v : {edges.from[kept[i]], edges.to[kept[i]]}) {
      ends.push_back({std::bit_cast<uint64_t>(edges.x[v]),
                      std::bit_cast<uint64_t>(edges.y[v]),
                      static_cast<uint32_t>(ends.size())});
    }
  }
  std::sort(ends.begin(), ends.end(), [](const End& a, const End& b) {
    return a.x < b.x || (a.x == b.x && (a.y < b.y || (a.y == b.y && a.slot < b.slot)));
  });
  std::vector<uint32_t> id(ends.size());
  for (size_t j = 0; j < ends.size(); ++j) {
    if (j == 0 || ends[j].x != ends[j - 1].x || ends[j].y != ends[j - 1].y) {
      vertex_.push_back(frame.ToFrame(
          {std::bit_cast<double>(ends[j].x), std::bit_cast<double>(ends[j].y)}));
    }
    id[ends[j].slot] = static_cast<uint32_t>(vertex_.size() - 1);
  }
  // The graph's edges, each once (scenes often hold an edge in both
  // directions, e.g. the walls cut from a mesh).
  std::vector<std::pair<uint32_t, uint32_t>> pairs;
  pairs.reserve(kept.size());
  for (size_t i = 0; i < kept.size(); ++i) {
    const uint32_t a = id[2 * i];
    const uint32_t b = id[2 * i + 1];
    if (a != b) pairs.emplace_back(std::min(a, b), std::max(a, b));
  }
  std::sort(pairs.begin(), pairs.end());
  pairs.erase(std::unique(pairs.begin(), pairs.end()), pairs.end());
  const size_t n = vertex_.size();
  start_.assign(n + 1, 0);
  for (const auto& [a, b] : pairs) {
    ++start_[a + 1];
    ++start_[b + 1];
    const double ya = vertex_[a].y;
    const double yb = vertex_[b].y;
    if ((ya > 0.0 && yb < 0.0) || (ya < 0.0 && yb > 0.0)) crossing_.emplace_back(a, b);
  }
  for (size_t v = 0; v < n; ++v) start_[v + 1] += start_[v];
  neighbour_.resize(start_[n]);
  std::vector<uint32_t> fill(start_.begin(), start_.end() - 1);
  for (const auto& [a, b] : pairs) {
    neighbour_[fill[a]++] = b;
    neighbour_[fill[b]++] = a;
  }
  stamp_.assign(n, 0);
  rho_.assign(n, 0.0);
}

double BlockerBound::LowerBound(double theta, double sin_theta, double cos_theta,
                                double enough, double magnitude) {
  if (crossing_.empty()) return -kUnbounded;
  const SliceParams p = SliceParams::FromTrig(theta, sin_theta, cos_theta, frame_.k());
  if (p.kind != SliceKind::kRegular) return -kUnbounded;
  if (++generation_ == 0) {
    std::fill(stamp_.begin(), stamp_.end(), 0);
    generation_ = 1;
  }
  const bool upper = p.g > 0.0;
  // Marks v seen and returns whether it lies in the strip; its rho, as the
  // kernel computes it, goes to rho_[v].
  auto in_strip = [&](uint32_t v) {
    const Point2 q = vertex_[v];
    const double s = q.x - q.y * p.cot;
    if (!(s > 0.0 && s < 1.0)) return false;
    rho_[v] = p.g * (q.y / (s * (1.0 - s)));
    return true;
  };
  queue_.clear();
  double best = 0.0;
  bool any = false;
  for (const auto& [a, b] : crossing_) {
    if (!in_strip(a) || !in_strip(b)) continue;
    any = true;
    best = std::max({best, rho_[a], rho_[b]});
    for (const uint32_t v : {a, b}) {
      if (stamp_[v] != generation_) {
        stamp_[v] = generation_;
        queue_.push_back(v);
      }
    }
  }
  if (!any) return -kUnbounded;
  if (best >= 1.0) return kUnbounded;  // [0, 1] is blocked: no candidate.
  const double k = frame_.k();
  const double base = frame_.length();
  auto bound_at = [&](double rho) {
    const double length = LengthBelow(sin_theta, cos_theta, k, base, rho);
    return length - MergeSlack(length, magnitude);
  };
  // The bound is checked again whenever the best rho has grown by a tenth.
  double checked = best;
  if (best > 0.0 && best < 1.0 && bound_at(best) >= enough) return bound_at(best);
  auto far_side = [&](double y) { return upper ? y < 0.0 : y > 0.0; };
  for (size_t head = 0; head < queue_.size() && head < kMaxBlockerVisits; ++head) {
    const uint32_t v = queue_[head];
    const Point2 qv = vertex_[v];
    const double rho_v = rho_[v];
    for (uint32_t j = start_[v]; j < start_[v + 1]; ++j) {
      const uint32_t w = neighbour_[j];
      const Point2 qw = vertex_[w];
      if (!in_strip(w)) {
        // The edge v - w leaves the strip: with both ends well on the
        // slice's side it runs off to rho = +infinity.
        const double margin = 1e-6 * (1.0 + std::max({std::abs(qv.x), std::abs(qv.y),
                                                      std::abs(qw.x), std::abs(qw.y)}));
        const bool same_side =
            upper ? (qv.y > margin && qw.y > margin) : (qv.y < -margin && qw.y < -margin);
        if (same_side && rho_v <= 0.9) return kUnbounded;
        continue;
      }
      // Kept by the kernel: not both on the far side, not both beyond 0.9.
      if (far_side(qv.y) && far_side(qw.y)) continue;
      if (rho_v > 0.9 && rho_[w] > 0.9) continue;
      if (rho_[w] > best) {
        best = rho_[w];
        if (best >= 1.0) return kUnbounded;
        if (best > 1.1 * checked) {
          checked = best;
          if (bound_at(best) >= enough) return bound_at(best);
        }
      }
      if (stamp_[w] != generation_) {
        stamp_[w] = generation_;
        queue_.push_back(w);
      }
    }
  }
  if (!(best > 0.0)) return -kUnbounded;
  if (best >= 1.0) return kUnbounded;  // [0, 1] is blocked: no candidate.
  return bound_at(best);
}

}  // namespace parapath
