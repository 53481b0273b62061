// Maps a scene into the Control Point Space of one query, slices in parallel.
//
// Every slice is computed independently by the same deterministic code and
// written to its own slot, so the result is bit-identical for any thread count
// (a test pins 1, 2 and 8 threads).
//
// Thread-safe: Map may be called concurrently; each call shares only the pool.

#ifndef PARAPATH_CORE_CPS_MAPPER_H_
#define PARAPATH_CORE_CPS_MAPPER_H_

#include <cstddef>
#include <cstdint>
#include <functional>
#include <memory>
#include <vector>

#include "absl/status/statusor.h"
#include "core/cps.h"
#include "core/query_frame.h"
#include "core/scene.h"
#include "core/slice_kernel.h"
#include "core/stop_token.h"
#include "core/thread_pool.h"

namespace parapath {

struct CpsMapperOptions {
  uint32_t theta_slices = 360;
  // Slices per task on the pool; small enough to balance and to notice a stop
  // soon, large enough to amortise the hand-off. 0 picks about
  // kEdgeSlicesPerChunk edge-slices per chunk (one chunk, on the calling
  // thread, for a small scene).
  uint32_t slices_per_chunk = 0;
  // Called, when set, from the mapping threads as each chunk of slices
  // [begin, end) is done, with the whole slice array (only [begin, end) is
  // final). Calls for different chunks may overlap and come in any order;
  // the callee must be thread-safe and quick.
  std::function<void(const CpsSlice* slices, size_t begin, size_t end)> on_slices;
};

// Work per chunk when CpsMapperOptions::slices_per_chunk is 0: about 0.1 ms.
inline constexpr size_t kEdgeSlicesPerChunk = 16384;

// One query's edges laid out for the kernel (SliceEdges in the query's frame,
// built once) and the slice parameters of an N-slice CPS: maps any one slice
// on its own, bit for bit as CpsMapper::Map maps it (Map uses this class).
// For planners that map slices lazily (first_found.h).
// Immutable after construction; const methods are thread-safe (each thread
// passes its own scratch).
class QuerySlices {
 public:
  // `edges` in world coordinates. REQUIRES: theta_slices > 0.
  QuerySlices(const EdgeArrays& edges, const QueryFrame& frame, uint32_t theta_slices);
  // The same from a kernel layout already in `frame` (SliceEdges::Build of the
  // edges with that frame): a slice of a subset of the edges maps each of its
  // edges bit for bit as the whole set does (lazy_shortest.h).
  QuerySlices(SliceEdges layout, const QueryFrame& frame, uint32_t theta_slices);

  [[nodiscard]] uint32_t theta_slices() const { return n_; }
  // True when rho = 0, the segment ST, touches no edge (Cps::straight_clear).
  [[nodiscard]] bool straight_clear() const { return straight_clear_; }
  // Slice `index` (theta = 2 pi index / N) and its clear rho-set.
  // REQUIRES: index < theta_slices().
  [[nodiscard]] CpsSlice Map(uint32_t index, SliceScratch* scratch) const;
  // theta of slice `index`, exactly as Map gives it, and its sine and cosine
  // (std::sin and std::cos of it; 0 and 0 for the degenerate slices).
  // REQUIRES: index < theta_slices().
  [[nodiscard]] double theta(uint32_t index) const;
  [[nodiscard]] double sin(uint32_t index) const;
  [[nodiscard]] double cos(uint32_t index) const;
  // The kernel layout (its num_edges edges).
  [[nodiscard]] const SliceEdges& layout() const { return slice_edges_; }

  struct Trig;  // Per-slice theta, sin and cos (shared between queries).

 private:
  uint32_t n_;
  double k_;
  bool straight_clear_ = true;
  SliceEdges slice_edges_;
  std::shared_ptr<const std::vector<Trig>> trig_;
};

class CpsMapper {
 public:
  // `pool` may be null (map on the calling thread). Not owned; must outlive
  // the mapper.
  explicit CpsMapper(ThreadPool* pool) : pool_(pool) {}

  // Maps `edges` (world coordinates) for the query `frame`. Stops early with
  // CANCELLED or DEADLINE_EXCEEDED when `stop` says so.
  // REQUIRES: options.theta_slices > 0.
  [[nodiscard]] absl::StatusOr<Cps> Map(const EdgeArrays& edges, const QueryFrame& frame,
                                        const CpsMapperOptions& options,
                                        const StopToken& stop = StopToken()) const;

 private:
  ThreadPool* pool_;
};

}  // namespace parapath

#endif  // PARAPATH_CORE_CPS_MAPPER_H_
