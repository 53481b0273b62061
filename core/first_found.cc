#include "core/first_found.h"

#include <algorithm>
#include <atomic>
#include <cstddef>
#include <limits>
#include <memory>
#include <mutex>
#include <optional>
#include <utility>

#include "core/cps_mapper.h"
#include "core/curvature_bound.h"
#include "core/quadratic_bezier.h"
#include "core/slice_kernel.h"
#include "core/status_macros.h"

namespace parapath {
namespace {

// Reverses the low `bits` bits of j.
uint64_t ReverseBits(uint64_t j, int bits) {
  uint64_t r = 0;
  for (int b = 0; b < bits; ++b) {
    r = (r << 1) | (j & 1);
    j >>= 1;
  }
  return r;
}

bool IsDegenerateIndex(uint32_t index, uint32_t n) {
  return index == 0 || 2 * static_cast<uint64_t>(index) == n;
}

// What one slice gave: its first accepted candidate, if any, and how many
// candidates were verified (all of them when none was accepted).
struct SliceOutcome {
  bool accepted = false;
  double rho = 0.0;
  CurveCheck check;
  uint32_t checked = 0;
  double clear_measure = 0.0;  // After the curvature cut.
};

std::shared_ptr<const std::vector<uint32_t>> CachedOrder(uint32_t n);

}  // namespace

namespace {

// Calls visit(index) for the regular slices in FIRST_FOUND's order, each
// once, until visit returns false; seen(index) says whether index was
// visited already.
template <typename Seen, typename Visit>
void ForRegularSlicesInOrder(uint32_t n, Seen&& seen, Visit&& visit) {
  int bits = 0;
  while ((uint64_t{1} << bits) < n) ++bits;
  const uint64_t m = uint64_t{1} << bits;
  const uint64_t quarter = n / 4;
  // floor(r n / m) over r = 0..m-1 takes every value 0..n-1 (n <= m), so the
  // regular slices are all met; the first visit of each is kept. As m < 2 n,
  // each value comes at most twice.
  for (uint64_t j = 0; j < m; ++j) {
    const auto index =
        static_cast<uint32_t>((ReverseBits(j, bits) * n / m + quarter) % n);
    if (IsDegenerateIndex(index, n) || seen(index)) continue;
    if (!visit(index)) return;
  }
}

}  // namespace

std::vector<uint32_t> FirstFoundSliceOrder(uint32_t n) {
  std::vector<uint32_t> order;
  order.reserve(n);
  std::vector<bool> seen(n, false);
  ForRegularSlicesInOrder(
      n, [&](uint32_t index) { return static_cast<bool>(seen[index]); },
      [&](uint32_t index) {
        seen[index] = true;
        order.push_back(index);
        return true;
      });
  order.push_back(0);
  if (n % 2 == 0) order.push_back(n / 2);
  return order;
}

std::vector<uint32_t> FirstFoundSliceOrderPrefix(uint32_t n, size_t count) {
  std::vector<uint32_t> order;
  if (count == 0) return order;
  ForRegularSlicesInOrder(
      n,
      [&](uint32_t index) {
        return std::find(order.begin(), order.end(), index) != order.end();
      },
      [&](uint32_t index) {
        order.push_back(index);
        return order.size() < count;
      });
  if (order.size() < count) order.push_back(0);
  if (order.size() < count && n % 2 == 0) order.push_back(n / 2);
  return order;
}

namespace {

// The order depends on n alone: computed once per n and shared by every query
// (a few n kept, most recently used first; thread-safe).
std::shared_ptr<const std::vector<uint32_t>> CachedOrder(uint32_t n) {
  static std::mutex mu;
  static std::vector<std::pair<uint32_t, std::shared_ptr<const std::vector<uint32_t>>>>
      cache;  // GUARDED_BY(mu)
  std::lock_guard<std::mutex> lock(mu);
  for (size_t i = 0; i < cache.size(); ++i) {
    if (cache[i].first == n) {
      std::rotate(cache.begin(), cache.begin() + static_cast<long>(i),
                  cache.begin() + static_cast<long>(i) + 1);
      return cache.front().second;
    }
  }
  auto order = std::make_shared<const std::vector<uint32_t>>(FirstFoundSliceOrder(n));
  cache.insert(cache.begin(), {n, order});
  if (cache.size() > 4) cache.pop_back();
  return order;
}

}  // namespace

absl::StatusOr<FirstFoundResult> FindFirstPath(const EdgeArrays& kernel_edges,
                                               const EdgeArrays& check_edges,
                                               const QueryFrame& frame,
                                               const FirstFoundOptions& options,
                                               ThreadPool* pool, const StopToken& stop) {
  const uint32_t n = options.theta_slices;
  FirstFoundResult result;
  RETURN_IF_ERROR(stop.Check());
  const QuerySlices query(kernel_edges, frame, n);
  result.straight_clear = query.straight_clear();
  const Point2 start = frame.start();
  const Point2 goal = frame.goal();

  // ST first: SHORTEST's best candidate whenever it is clear (the least
  // length of any curve), and one check.
  if (result.straight_clear) {
    const QuadraticBezier curve(start, frame.ControlPoint(0.0, 0.0), goal);
    const CurveCheck check = CheckCurve(curve, check_edges);
    ++result.candidates_checked;
    if (JudgeCandidate(curve, check, options.required_clearance, options.max_curvature) ==
        CandidateVerdict::kAccepted) {
      result.found = true;
      result.point = {0.0, 0.0, -curve.ArcLength()};
      result.check = check;
      if (!options.map_every_slice) return result;
    }
  }

  const std::shared_ptr<const std::vector<uint32_t>> order_ptr = CachedOrder(n);
  const std::vector<uint32_t>& order = *order_ptr;
  std::vector<CpsSlice> slices(n);
  std::vector<SliceOutcome> outcomes;  // The batch's, by position in it.
  // The least position with an accepted candidate so far: positions after it
  // need not verify theirs. Only a speed-up: the answer is taken below from
  // the outcomes in order, and every position before the final value has
  // verified all its candidates.
  std::atomic<size_t> best_position{std::numeric_limits<size_t>::max()};
  const size_t chunk = std::max<size_t>(
      1, kEdgeSlicesPerChunk / std::max<size_t>(1, kernel_edges.num_edges()));
  double clear_sum = 0.0;

  size_t done = 0;  // Positions mapped so far.
  size_t batch = 1;
  while (done < n) {
    RETURN_IF_ERROR(stop.Check());
    const size_t begin = done;
    const size_t end = std::min<size_t>(n, begin + batch);
    const bool verify = !result.found;
    outcomes.assign(end - begin, SliceOutcome());
    auto body = [&](size_t b, size_t e) {
      thread_local SliceScratch scratch;
      for (size_t pos = begin + b; pos < begin + e; ++pos) {
        const uint32_t index = order[pos];
        slices[index] = query.Map(index, &scratch);
        SliceOutcome& out = outcomes[pos - begin];
        // The slice as SHORTEST's ranking sees it: cut at the curvature cap
        // when there is a bound (the mapped slice itself is kept uncut).
        std::optional<CpsSlice> bounded;
        if (options.max_curvature.has_value()) {
          bounded = BoundSliceCurvature(slices[index], frame, *options.max_curvature);
        }
        const CpsSlice& cut = bounded.has_value() ? *bounded : slices[index];
        out.clear_measure = cut.clear.Measure();
        if (!verify || !IsOfferedSlice(cut)) continue;
        for (const Interval& iv : cut.clear.intervals()) {
          if (pos > best_position.load(std::memory_order_relaxed)) break;
          double rho = 0.0;
          if (!ShortestCandidateRho(iv, result.straight_clear, &rho)) continue;
          const QuadraticBezier curve(start, frame.ControlPoint(cut.theta, rho), goal);
          const CurveCheck check = CheckCurve(curve, check_edges);
          ++out.checked;
          if (JudgeCandidate(curve, check, options.required_clearance,
                             options.max_curvature) != CandidateVerdict::kAccepted) {
            continue;
          }
          out.accepted = true;
          out.rho = rho;
          out.check = check;
          size_t seen = best_position.load(std::memory_order_relaxed);
          while (pos < seen && !best_position.compare_exchange_weak(
                                   seen, pos, std::memory_order_relaxed)) {
          }
          break;
        }
      }
    };
    if (pool != nullptr) {
      pool->ParallelFor(end - begin, chunk, body);
    } else {
      for (size_t b = 0; b < end - begin; b += chunk) {
        body(b, std::min(end - begin, b + chunk));
      }
    }
    done = end;
    // The earliest accepted position of the batch, in order.
    for (size_t pos = begin; pos < end; ++pos) {
      const SliceOutcome& out = outcomes[pos - begin];
      clear_sum += out.clear_measure;
      if (!verify || result.found) continue;
      result.candidates_checked += out.checked;
      if (!out.accepted) continue;
      const double theta = slices[order[pos]].theta;
      const QuadraticBezier curve(start, frame.ControlPoint(theta, out.rho), goal);
      result.found = true;
      result.point = {theta, out.rho, -curve.ArcLength()};
      result.check = out.check;
    }
    result.slices_mapped = static_cast<uint32_t>(done);
    result.mapped_clear_fraction = clear_sum / static_cast<double>(done);
    if (result.found && !options.map_every_slice) return result;
    batch = std::min<size_t>(2 * batch, kMaxFirstFoundBatch);
  }
  result.cps.emplace(frame, std::move(slices), result.straight_clear);
  return result;
}

}  // namespace parapath
