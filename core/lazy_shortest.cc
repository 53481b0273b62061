#include "core/lazy_shortest.h"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <memory>
#include <utility>
#include <vector>

#include "core/blocker_bound.h"
#include "core/cps_mapper.h"
#include "core/curvature_bound.h"
#include "core/ellipse_filter.h"
#include "core/first_found.h"
#include "core/quadratic_bezier.h"
#include "core/shortest_merge.h"
#include "core/slice_kernel.h"
#include "core/status_macros.h"

namespace parapath {
namespace {

// The probe's levels, batch by batch: exact for curves up to these many
// times |L| (a candidate that long bounds the answer; the last is every
// edge).
constexpr double kProbeStretch[] = {1.05, 1.25, 2.0, kUnbounded};

// The edges `kept` of `edges` as chains of one edge each, in their own
// direction (EdgeChains without welding: SliceEdges lays them out as lone
// segments, each vertex transformed as in any other layout).
EdgeChains LoneEdges(const EdgeArrays& edges, const std::vector<uint32_t>& kept) {
  EdgeChains chains;
  chains.vertex.reserve(2 * kept.size());
  chains.link.reserve(2 * kept.size());
  for (uint32_t i : kept) {
    chains.vertex.push_back(edges.from[i]);
    chains.vertex.push_back(edges.to[i]);
    chains.link.push_back(1);
    chains.link.push_back(0);
  }
  return chains;
}

class PlanarSource final : public MergeSource {
 public:
  PlanarSource(const EdgeArrays& kernel_edges, const EdgeArrays& scene_edges,
               const QueryFrame& frame, const LazyShortestOptions& options,
               ThreadPool* pool, const StopToken& stop)
      : kernel_edges_(kernel_edges),
        scene_edges_(scene_edges),
        frame_(frame),
        options_(options),
        pool_(pool),
        stop_(stop),
        filter_(kernel_edges, frame.start(), frame.goal()),
        have_full_(options.theta_slices, 0),
        seen_(options.theta_slices, 0) {
    const Point2 s = frame.start();
    const Point2 t = frame.goal();
    magnitude_ = std::max({std::abs(s.x), std::abs(s.y), std::abs(t.x), std::abs(t.y)}) +
                 2.0 * frame.r_star();
  }

  [[nodiscard]] double magnitude() const { return magnitude_; }

  // The least level exact for curves of length <= `length` (built on
  // first use).
  struct Level {
    double exact = 0.0;  // kUnbounded for the full level.
    std::unique_ptr<QuerySlices> slices;
    size_t edges = 0;
    // A subset level's kernel edges: `kept` of the kernel edges.
    std::vector<uint32_t> kept;
    std::unique_ptr<BlockerBound> blockers;  // Built on first use.
  };
  const Level& LevelFor(double length) {
    // An existing level serves when it reaches `length` without twice its
    // excess over |L| (a wider one maps needless edges).
    const double base = frame_.length();
    const double enough =
        length == kUnbounded ? kUnbounded : base + 2.0 * (length - base);
    for (const std::unique_ptr<Level>& level : levels_) {
      if (level->exact >= length && level->exact <= enough) return *level;
    }
    auto level = std::make_unique<Level>();
    const size_t total = kernel_edges_.num_edges();
    std::vector<uint32_t> kept;
    bool full = length == kUnbounded;
    if (!full) {
      const double eta = kLevelMargin * (magnitude_ + length);
      const double x = length + 2.0 * eta;
      full =
          static_cast<double>(filter_.CountCandidates(x)) >= kFullLevelFraction * total;
      if (!full) {
        filter_.Select(x, &kept);
        full = static_cast<double>(kept.size()) >= kFullLevelFraction * total;
      }
      if (!full) {
        level->exact = length;
        level->edges = kept.size();
        level->slices = std::make_unique<QuerySlices>(
            SliceEdges::Build(kernel_edges_, LoneEdges(kernel_edges_, kept), frame_),
            frame_, options_.theta_slices);
        level->kept = std::move(kept);
      }
    }
    if (full) {
      for (const std::unique_ptr<Level>& l : levels_) {
        if (l->exact == kUnbounded) return *l;
      }
      level->exact = kUnbounded;
      level->edges = total;
      level->slices =
          std::make_unique<QuerySlices>(kernel_edges_, frame_, options_.theta_slices);
    }
    widest_level_edges_ = std::max(widest_level_edges_, level->edges);
    levels_.push_back(std::move(level));
    std::sort(levels_.begin(), levels_.end(),
              [](const std::unique_ptr<Level>& a, const std::unique_ptr<Level>& b) {
                return a->exact < b->exact;
              });
    for (const std::unique_ptr<Level>& l : levels_) {
      if (l->exact >= length && (l->exact <= enough || l->exact == kUnbounded)) return *l;
    }
    return *levels_.back();
  }

  absl::Status Map(double length, const std::vector<MergeList>& lists,
                   std::vector<Mapped>* out) override {
    const Level& level = LevelFor(length);
    const bool full = level.exact == kUnbounded;
    if (full) full_slices_.resize(options_.theta_slices);
    out->resize(lists.size());
    auto body = [&](size_t b, size_t e) {
      thread_local SliceScratch scratch;
      for (size_t i = b; i < e; ++i) {
        const uint32_t k = lists[i].slice;
        CpsSlice slice = level.slices->Map(k, &scratch);
        if (full) {
          full_slices_[k] = slice;
          have_full_[k] = 1;
        }
        (*out)[i].exact_length = level.exact;
        (*out)[i].sin = level.slices->sin(k);
        (*out)[i].cos = level.slices->cos(k);
        (*out)[i].slice =
            options_.max_curvature.has_value()
                ? BoundSliceCurvature(slice, frame_, *options_.max_curvature)
                : std::move(slice);
      }
    };
    RETURN_IF_ERROR(MapInParallel(lists.size(), level.edges, body));
    for (const MergeList& l : lists) {
      if (!seen_[l.slice]) {
        seen_[l.slice] = 1;
        ++slices_mapped_;
      }
    }
    edge_slices_ += static_cast<uint64_t>(level.edges) * lists.size();
    return absl::OkStatus();
  }

  bool LevelIsEmpty(double length) override { return LevelFor(length).edges == 0; }

  bool Accept(uint32_t /*plane*/, double theta, double rho) override {
    const QuadraticBezier curve(frame_.start(), frame_.ControlPoint(theta, rho),
                                frame_.goal());
    const CurveCheck check = CheckCurve(curve, scene_edges_);
    if (JudgeCandidate(curve, check, options_.required_clearance,
                       options_.max_curvature) != CandidateVerdict::kAccepted) {
      return false;
    }
    accepted_check_ = check;
    return true;
  }

  // From the obstacles crossing ST (blocker_bound.h), over the edges of the
  // level it would be mapped at (or of the widest subset level below the
  // full one).
  double SliceLowerBound(const MergeList& list, double length, double enough) override {
    Level* level = const_cast<Level*>(&LevelFor(length));
    if (level->exact == kUnbounded) {
      level = nullptr;
      for (const std::unique_ptr<Level>& l : levels_) {
        if (l->exact != kUnbounded) level = l.get();
      }
      if (level == nullptr) return -kUnbounded;
    }
    if (level->blockers == nullptr) {
      level->blockers =
          std::make_unique<BlockerBound>(kernel_edges_, level->kept, frame_);
    }
    if (level->blockers->empty()) return -kUnbounded;
    const QuerySlices& q = *level->slices;
    const uint32_t k = list.slice;
    return level->blockers->LowerBound(q.theta(k), q.sin(k), q.cos(k), enough,
                                       magnitude_);
  }

  [[nodiscard]] const CurveCheck& accepted_check() const { return accepted_check_; }

  // Every slice with every edge (those not mapped so at once), bit for bit
  // CpsMapper::Map's. Call once, last.
  absl::StatusOr<Cps> FullCps(bool straight_clear) {
    const Level& level = LevelFor(kUnbounded);
    full_slices_.resize(options_.theta_slices);
    std::vector<uint32_t> missing;
    for (uint32_t k = 0; k < options_.theta_slices; ++k) {
      if (!have_full_[k]) missing.push_back(k);
    }
    absl::Status s = MapInParallel(missing.size(), level.edges, [&](size_t b, size_t e) {
      thread_local SliceScratch scratch;
      for (size_t i = b; i < e; ++i) {
        full_slices_[missing[i]] = level.slices->Map(missing[i], &scratch);
        have_full_[missing[i]] = 1;
      }
    });
    if (!s.ok()) return s;
    return Cps(frame_, std::move(full_slices_), straight_clear);
  }

  // The proof of NO_PARABOLIC_PATH from a subset of the edges: every slice
  // of the widest subset level mapped, and none with a clear point. Adding
  // edges only adds blocked intervals (each edge's are the same in any
  // layout, slice_kernel.h), so the full CPS's slices are then empty too,
  // and this is that CPS bit for bit (each slice's theta and no interval).
  // nullopt when there is no subset level or some slice has a clear point.
  absl::StatusOr<std::optional<Cps>> ProveEmpty() {
    const Level* level = nullptr;
    for (const std::unique_ptr<Level>& l : levels_) {
      if (l->exact != kUnbounded) level = l.get();
    }
    if (level == nullptr) return std::optional<Cps>();
    std::vector<CpsSlice> slices(options_.theta_slices);
    std::atomic<bool> clear{false};
    absl::Status s =
        MapInParallel(options_.theta_slices, level->edges, [&](size_t b, size_t e) {
          thread_local SliceScratch scratch;
          for (size_t k = b; k < e && !clear.load(std::memory_order_relaxed); ++k) {
            slices[k] = level->slices->Map(static_cast<uint32_t>(k), &scratch);
            if (!slices[k].clear.empty()) clear.store(true, std::memory_order_relaxed);
          }
        });
    if (!s.ok()) return s;
    edge_slices_ += static_cast<uint64_t>(level->edges) * options_.theta_slices;
    if (clear.load()) return std::optional<Cps>();
    for (uint32_t k = 0; k < options_.theta_slices; ++k) {
      if (!seen_[k]) {
        seen_[k] = 1;
        ++slices_mapped_;
      }
    }
    return std::optional<Cps>(Cps(frame_, std::move(slices), false));
  }

  // Stats, for LazyShortestResult.
  void Report(LazyShortestResult* r) const {
    r->slices_mapped = slices_mapped_;
    r->edge_slices = edge_slices_;
    r->levels = levels_.size();
    r->widest_level_edges = widest_level_edges_;
    double clear = 0.0;
    uint32_t full = 0;
    for (uint32_t k = 0; k < options_.theta_slices; ++k) {
      if (!have_full_[k]) continue;
      ++full;
      clear += options_.max_curvature.has_value()
                   ? BoundSliceCurvature(full_slices_[k], frame_, *options_.max_curvature)
                         .clear.Measure()
                   : full_slices_[k].clear.Measure();
    }
    r->slices_mapped_full = full;
    r->full_clear_fraction = full > 0 ? clear / full : 0.0;
  }

 private:
  // body(begin, end) over [0, count) in chunks (on the pool when there is
  // more than one), each chunk after a look at the stop token.
  template <typename Body>
  absl::Status MapInParallel(size_t count, size_t edges, Body&& body) {
    const size_t chunk =
        std::max<size_t>(1, kEdgeSlicesPerChunk / std::max<size_t>(1, edges));
    std::atomic<bool> stopped{false};
    auto run = [&](size_t b, size_t e) {
      if (stopped.load(std::memory_order_relaxed)) return;
      if (!stop_.Check().ok()) {
        stopped.store(true, std::memory_order_relaxed);
        return;
      }
      body(b, e);
    };
    if (pool_ != nullptr && count > chunk) {
      pool_->ParallelFor(count, chunk, run);
    } else {
      for (size_t b = 0; b < count; b += chunk) run(b, std::min(count, b + chunk));
    }
    if (stopped.load()) {
      absl::Status s = stop_.Check();
      return s.ok() ? absl::CancelledError("mapping stopped") : s;
    }
    return absl::OkStatus();
  }

  const EdgeArrays& kernel_edges_;  // Mapped: the scene's, or grown by the radius.
  const EdgeArrays& scene_edges_;   // Checked against.
  const QueryFrame& frame_;
  const LazyShortestOptions& options_;
  ThreadPool* pool_;
  const StopToken& stop_;
  double magnitude_ = 1.0;
  EllipseEdgeFilter filter_;
  std::vector<std::unique_ptr<Level>> levels_;  // By exact, increasing.
  std::vector<CpsSlice> full_slices_;
  std::vector<uint8_t> have_full_;
  std::vector<uint8_t> seen_;
  uint32_t slices_mapped_ = 0;
  uint64_t edge_slices_ = 0;
  size_t widest_level_edges_ = 0;
  CurveCheck accepted_check_;
};

}  // namespace

absl::StatusOr<LazyShortestResult> FindShortestPath(const EdgeArrays& kernel_edges,
                                                    const EdgeArrays& scene_edges,
                                                    const QueryFrame& frame,
                                                    const LazyShortestOptions& options,
                                                    ThreadPool* pool,
                                                    const StopToken& stop) {
  RETURN_IF_ERROR(stop.Check());
  PlanarSource source(kernel_edges, scene_edges, frame, options, pool, stop);
  const double base = frame.length();
  LazyShortestResult result;
  // Any level holds every edge near ST (they meet every ellipse), so its
  // straight test is the full one; this is the level ST's own case asks for.
  result.straight_clear = source.LevelFor(LevelLengthFor(base, base, source.magnitude()))
                              .slices->straight_clear();
  MergeConfig config;
  config.frame = &frame;
  config.planes = 1;
  config.theta_slices = options.theta_slices;
  config.straight_clear = {static_cast<uint8_t>(result.straight_clear ? 1 : 0)};
  config.magnitude = source.magnitude();
  config.probe_order = FirstFoundSliceOrderPrefix(options.theta_slices, kMaxProbeSlices);
  config.probe_lengths.clear();
  for (const double stretch : kProbeStretch)
    config.probe_lengths.push_back(stretch * base);
  ASSIGN_OR_RETURN(MergeOutcome outcome, RunShortestMerge(config, &source, stop));
  result.candidates_checked = outcome.candidates_checked;
  switch (outcome.kind) {
    case MergeOutcome::Kind::kAccepted:
      result.outcome = LazyOutcome::kAccepted;
      break;
    case MergeOutcome::Kind::kExhausted:
      result.outcome = LazyOutcome::kExhausted;
      break;
    case MergeOutcome::Kind::kNoCandidate:
      result.outcome = LazyOutcome::kNoCandidate;
      break;
    case MergeOutcome::Kind::kInconsistent:
      result.outcome = LazyOutcome::kInconsistent;
      break;
  }
  if (outcome.kind == MergeOutcome::Kind::kAccepted) {
    result.found = true;
    result.point = {outcome.theta, outcome.rho, -outcome.length};
    result.check = source.accepted_check();
    source.Report(&result);
    return result;
  }
  // No candidate, and ST blocked: the proof that no slice has a clear point,
  // each slice with only the edges it takes (ProveEmpty).
  if (outcome.kind == MergeOutcome::Kind::kNoCandidate && !result.straight_clear) {
    ASSIGN_OR_RETURN(std::optional<Cps> empty, source.ProveEmpty());
    if (empty.has_value()) {
      source.Report(&result);
      result.outcome = LazyOutcome::kProvedNearby;
      result.cps = *std::move(empty);
      return result;
    }
  }
  // Nothing accepted, no candidate in the probe, or (against 3 of
  // shortest_merge.h) two levels disagreed: the full CPS, on which the
  // planner runs SHORTEST's usual selection.
  source.Report(&result);
  ASSIGN_OR_RETURN(result.cps, source.FullCps(result.straight_clear));
  return result;
}

}  // namespace parapath
