#include "core/cps_mapper.h"

#include <algorithm>
#include <atomic>
#include <memory>
#include <mutex>
#include <utility>
#include <vector>

#include "core/slice_kernel.h"

namespace parapath {

// theta_k, sin and cos of every slice of an n-slice CPS, as
// SliceParams::ForIndex computes them.
struct QuerySlices::Trig {
  double theta;
  double sin;
  double cos;
};

namespace {

using SliceTrig = QuerySlices::Trig;

// The trigonometry of n slices depends on n alone, so it is computed once per
// n and shared by every query (a few n kept; thread-safe).
std::shared_ptr<const std::vector<SliceTrig>> TrigTable(uint32_t n) {
  static std::mutex mu;
  static std::vector<std::pair<uint32_t, std::shared_ptr<const std::vector<SliceTrig>>>>
      cache;  // GUARDED_BY(mu): most recently used first.
  std::lock_guard<std::mutex> lock(mu);
  for (size_t i = 0; i < cache.size(); ++i) {
    if (cache[i].first == n) {
      std::rotate(cache.begin(), cache.begin() + static_cast<long>(i),
                  cache.begin() + static_cast<long>(i) + 1);
      return cache.front().second;
    }
  }
  auto table = std::make_shared<std::vector<SliceTrig>>(n);
  for (uint32_t i = 0; i < n; ++i) {
    const SliceParams p = SliceParams::ForIndex(i, n, 1.0);
    (*table)[i] = {p.theta, p.sin, p.cos};
  }
  cache.insert(cache.begin(), {n, table});
  if (cache.size() > 8) cache.pop_back();
  return table;
}

}  // namespace

QuerySlices::QuerySlices(const EdgeArrays& edges, const QueryFrame& frame,
                         uint32_t theta_slices)
    : n_(theta_slices), k_(frame.k()), trig_(TrigTable(theta_slices)) {
  // The kernel's layout, once per query: the chains are frame-independent
  // (a stored scene carries them), only the coordinates are the frame's.
  slice_edges_ = edges.chains.vertex.empty() && edges.num_edges() > 0
                     ? SliceEdges::Build(edges, EdgeChains::Build(edges), frame)
                     : SliceEdges::Build(edges, edges.chains, frame);
  // rho = 0 is the segment ST in every slice.
  straight_clear_ = slice_edges_.StraightClear();
}

QuerySlices::QuerySlices(SliceEdges layout, const QueryFrame& frame,
                         uint32_t theta_slices)
    : n_(theta_slices),
      k_(frame.k()),
      slice_edges_(std::move(layout)),
      trig_(TrigTable(theta_slices)) {
  straight_clear_ = slice_edges_.StraightClear();
}

double QuerySlices::theta(uint32_t index) const { return (*trig_)[index].theta; }
double QuerySlices::sin(uint32_t index) const { return (*trig_)[index].sin; }
double QuerySlices::cos(uint32_t index) const { return (*trig_)[index].cos; }

CpsSlice QuerySlices::Map(uint32_t index, SliceScratch* scratch) const {
  const Trig& t = (*trig_)[index];
  const SliceParams p = SliceParams::FromTrig(t.theta, t.sin, t.cos, k_);
  return {p.theta, MapSlice(slice_edges_, p, scratch)};
}

absl::StatusOr<Cps> CpsMapper::Map(const EdgeArrays& edges, const QueryFrame& frame,
                                   const CpsMapperOptions& options,
                                   const StopToken& stop) const {
  const uint32_t n = options.theta_slices;
  const QuerySlices query(edges, frame, n);
  std::vector<CpsSlice> slices(n);
  std::atomic<bool> stopped{false};

  auto map_range = [&](size_t begin, size_t end) {
    if (stopped.load(std::memory_order_relaxed)) return;
    if (!stop.Check().ok()) {
      stopped.store(true, std::memory_order_relaxed);
      return;
    }
    // One scratch per thread, kept between calls: its buffers grow to the
    // largest scene seen and are not reallocated (or page-faulted) per chunk.
    thread_local SliceScratch scratch;
    for (size_t i = begin; i < end; ++i) {
      slices[i] = query.Map(static_cast<uint32_t>(i), &scratch);
    }
    if (options.on_slices) options.on_slices(slices.data(), begin, end);
  };
  const size_t chunk =
      options.slices_per_chunk > 0
          ? options.slices_per_chunk
          : std::max<size_t>(
                1, kEdgeSlicesPerChunk / std::max<size_t>(1, edges.num_edges()));
  if (pool_ != nullptr) {
    pool_->ParallelFor(n, chunk, map_range);
  } else {
    for (size_t b = 0; b < n; b += chunk) map_range(b, std::min<size_t>(n, b + chunk));
  }
  if (stopped.load()) {
    absl::Status s = stop.Check();
    return s.ok() ? absl::CancelledError("mapping stopped") : s;
  }
  return Cps(frame, std::move(slices), query.straight_clear());
}

}  // namespace parapath
