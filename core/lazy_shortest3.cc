#include "core/lazy_shortest3.h"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <memory>
#include <utility>
#include <vector>

#include "core/blocker_bound.h"
#include "core/cps_mapper.h"
#include "core/first_found.h"
#include "core/shortest_merge.h"
#include "core/slice_kernel.h"
#include "core/status_macros.h"

namespace parapath {
namespace {

// The probe's levels, batch by batch, in times |L| (shortest_merge.h, 5),
// and the planes it probes: every level is a cut of each plane probed, so the
// probe keeps to a few planes spread over [0, pi).
constexpr double kProbeStretch3[] = {1.1, 1.5, 3.0, kUnbounded};
constexpr uint32_t kProbePlanes = 4;

// A near level that would keep more than this fraction of the plane's full
// cut (when that is known) takes the full one.
constexpr double kFullLevelFraction3 = 0.6;

class PlanesSource final : public MergeSource {
 public:
  PlanesSource(const Scene3& scene, Point3 start, Point3 goal,
               const std::vector<CuttingPlane>& planes, const QueryFrame& frame,
               const LazyShortest3Options& options, ThreadPool* pool,
               const StopToken& stop)
      : scene_(scene),
        start_(start),
        goal_(goal),
        planes_(planes),
        frame_(frame),
        options_(options),
        pool_(pool),
        stop_(stop),
        levels_(planes.size()),
        seen_(planes.size() * options.theta_slices, 0) {
    magnitude_ = 0.5 * frame.length() + 2.0 * frame.r_star();
  }

  [[nodiscard]] double magnitude() const { return magnitude_; }

  struct Level {
    double exact = 0.0;  // kUnbounded: the full cut.
    PlaneSection section;
    std::unique_ptr<QuerySlices> slices;
    std::vector<uint32_t> all;  // 0 .. edges - 1, for the blocker bound.
    std::unique_ptr<BlockerBound> blockers;
  };

  // The level of plane j that Map would use for `length`, if it exists.
  Level* Find(uint32_t j, double length) {
    const double base = frame_.length();
    const double enough =
        length == kUnbounded ? kUnbounded : base + 2.0 * (length - base);
    for (const std::unique_ptr<Level>& level : levels_[j]) {
      if (level->exact >= length &&
          (level->exact <= enough || level->exact == kUnbounded)) {
        return level.get();
      }
    }
    return nullptr;
  }

  // Builds plane j's level for `length` (thread-safe across planes).
  Level* Build(uint32_t j, double length) {
    auto level = std::make_unique<Level>();
    const CuttingPlane& plane = planes_[j];
    bool full = length == kUnbounded;
    if (!full) {
      const double eta = kLevelMargin * (magnitude_ + length);
      level->section = CutSceneNear(scene_, plane, options_.robot_radius, start_, goal_,
                                    0.5 * frame_.length(), length + 2.0 * eta);
      level->exact = length;
      for (const std::unique_ptr<Level>& l : levels_[j]) {
        if (l->exact == kUnbounded &&
            static_cast<double>(level->section.edges.num_edges()) >=
                kFullLevelFraction3 * static_cast<double>(l->section.edges.num_edges())) {
          return l.get();
        }
      }
    }
    if (full) {
      level->section = CutScene(scene_, plane, options_.robot_radius);
      level->exact = kUnbounded;
    }
    if (full) {
      level->slices = std::make_unique<QuerySlices>(level->section.edges, frame_,
                                                    options_.theta_slices);
    } else {
      // A near level's edges as lone segments (no welding: few edges).
      const EdgeArrays& e = level->section.edges;
      EdgeChains lone;
      lone.vertex.reserve(2 * e.num_edges());
      lone.link.reserve(2 * e.num_edges());
      for (size_t i = 0; i < e.num_edges(); ++i) {
        lone.vertex.push_back(e.from[i]);
        lone.vertex.push_back(e.to[i]);
        lone.link.push_back(1);
        lone.link.push_back(0);
      }
      level->slices = std::make_unique<QuerySlices>(SliceEdges::Build(e, lone, frame_),
                                                    frame_, options_.theta_slices);
    }
    triangles_visited_[j] += level->section.triangles_visited;
    triangles_cut_[j] += level->section.triangles_cut;
    widest_[j] = std::max(widest_[j], level->section.edges.num_edges());
    Level* out = level.get();
    levels_[j].push_back(std::move(level));
    std::sort(levels_[j].begin(), levels_[j].end(),
              [](const std::unique_ptr<Level>& a, const std::unique_ptr<Level>& b) {
                return a->exact < b->exact;
              });
    return out;
  }

  // The levels of every plane in `planes` for `length`, built on the pool
  // where missing.
  std::vector<Level*> LevelsFor(const std::vector<uint32_t>& planes, double length) {
    std::vector<Level*> out(planes.size(), nullptr);
    std::vector<size_t> missing;
    for (size_t i = 0; i < planes.size(); ++i) {
      out[i] = Find(planes[i], length);
      if (out[i] == nullptr) missing.push_back(i);
    }
    auto build = [&](size_t b, size_t e) {
      for (size_t m = b; m < e; ++m) out[missing[m]] = Build(planes[missing[m]], length);
    };
    if (pool_ != nullptr && missing.size() > 1) {
      pool_->ParallelFor(missing.size(), 1, build);
    } else {
      build(0, missing.size());
    }
    return out;
  }

  absl::Status Map(double length, const std::vector<MergeList>& lists,
                   std::vector<Mapped>* out) override {
    std::vector<uint32_t> planes;
    planes.reserve(lists.size());
    for (const MergeList& l : lists) planes.push_back(l.plane);
    std::sort(planes.begin(), planes.end());
    planes.erase(std::unique(planes.begin(), planes.end()), planes.end());
    const std::vector<Level*> levels = LevelsFor(planes, length);
    std::vector<Level*> level_of(planes_.size(), nullptr);
    for (size_t i = 0; i < planes.size(); ++i) level_of[planes[i]] = levels[i];
    out->resize(lists.size());
    size_t edges = 0;
    for (const Level* l : levels) edges = std::max(edges, l->section.edges.num_edges());
    const size_t chunk =
        std::max<size_t>(1, kEdgeSlicesPerChunk / std::max<size_t>(1, edges));
    std::atomic<bool> stopped{false};
    auto body = [&](size_t b, size_t e) {
      if (stopped.load(std::memory_order_relaxed)) return;
      if (!stop_.Check().ok()) {
        stopped.store(true, std::memory_order_relaxed);
        return;
      }
      thread_local SliceScratch scratch;
      for (size_t i = b; i < e; ++i) {
        const Level& level = *level_of[lists[i].plane];
        const uint32_t k = lists[i].slice;
        (*out)[i].slice = level.slices->Map(k, &scratch);
        (*out)[i].exact_length = level.exact;
        (*out)[i].sin = level.slices->sin(k);
        (*out)[i].cos = level.slices->cos(k);
      }
    };
    if (pool_ != nullptr && lists.size() > chunk) {
      pool_->ParallelFor(lists.size(), chunk, body);
    } else {
      for (size_t b = 0; b < lists.size(); b += chunk) {
        body(b, std::min(lists.size(), b + chunk));
      }
    }
    if (stopped.load()) {
      absl::Status s = stop_.Check();
      return s.ok() ? absl::CancelledError("mapping stopped") : s;
    }
    for (const MergeList& l : lists) {
      uint8_t& seen =
          seen_[static_cast<size_t>(l.plane) * options_.theta_slices + l.slice];
      if (seen == 0) {
        seen = 1;
        ++slices_mapped_;
      }
    }
    return absl::OkStatus();
  }

  bool LevelIsEmpty(double length) override {
    std::vector<uint32_t> all(planes_.size());
    for (uint32_t j = 0; j < all.size(); ++j) all[j] = j;
    for (const Level* l : LevelsFor(all, length)) {
      if (l->section.edges.num_edges() > 0) return false;
    }
    return true;
  }

  double SliceLowerBound(const MergeList& list, double length, double enough) override {
    Level* level = Find(list.plane, length);
    if (level == nullptr) level = LevelsFor({list.plane}, length)[0];
    if (level->blockers == nullptr) {
      level->all.resize(level->section.edges.num_edges());
      for (uint32_t i = 0; i < level->all.size(); ++i) level->all[i] = i;
      level->blockers =
          std::make_unique<BlockerBound>(level->section.edges, level->all, frame_);
    }
    if (level->blockers->empty()) return -kUnbounded;
    const QuerySlices& q = *level->slices;
    const uint32_t k = list.slice;
    return level->blockers->LowerBound(q.theta(k), q.sin(k), q.cos(k), enough,
                                       magnitude_);
  }

  // Plan3's verdict (planner3.cc): in the plane, then clear of the scene.
  bool Accept(uint32_t plane, double theta, double rho) override {
    const CuttingPlane& p = planes_[plane];
    const Point2 q = frame_.ControlPoint(theta, rho);
    const Bezier3 curve{start_, p.FromPlane(q), goal_};
    const double residual = std::max({std::abs(p.SignedDistance(curve.p0)),
                                      std::abs(p.SignedDistance(curve.p1)),
                                      std::abs(p.SignedDistance(curve.p2))});
    if (!(residual <= options_.plane_tolerance)) return false;
    const CurveCheck3 check = CheckCurve3(curve, scene_);
    if (check.collides || check.clearance < options_.required_clearance) return false;
    accepted_check_ = check;
    accepted_residual_ = residual;
    return true;
  }

  [[nodiscard]] const CurveCheck3& accepted_check() const { return accepted_check_; }
  [[nodiscard]] double accepted_residual() const { return accepted_residual_; }

  // Plane j's straight test: any level holds every edge near ST.
  // REQUIRES: BuildFirstLevels ran.
  bool StraightClear(uint32_t j) { return levels_[j].front()->slices->straight_clear(); }

  void BuildFirstLevels(double length) {
    std::vector<uint32_t> all(planes_.size());
    for (uint32_t j = 0; j < all.size(); ++j) all[j] = j;
    (void)LevelsFor(all, length);
  }

  // Every plane with everything, bit for bit MapQuery3's planes.
  absl::StatusOr<std::vector<PlaneCps>> FullPlanes() {
    std::vector<uint32_t> all(planes_.size());
    for (uint32_t j = 0; j < all.size(); ++j) all[j] = j;
    const std::vector<Level*> levels = LevelsFor(all, kUnbounded);
    std::vector<PlaneCps> out(planes_.size());
    CpsMapperOptions mapper_options;
    mapper_options.theta_slices = options_.theta_slices;
    for (uint32_t j = 0; j < all.size(); ++j) {
      const Level& level = *levels[j];
      PlaneCps& p = out[j];
      p.plane = planes_[j];
      p.workspace = level.section.workspace;
      p.edges = level.section.edges;
      p.triangles_visited = level.section.triangles_visited;
      p.triangles_cut = level.section.triangles_cut;
      ASSIGN_OR_RETURN(p.cps,
                       CpsMapper(pool_).Map(p.edges, frame_, mapper_options, stop_));
    }
    return out;
  }

  void Report(LazyShortest3Result* r) const {
    r->slices_mapped = slices_mapped_;
    for (size_t j = 0; j < planes_.size(); ++j) {
      r->triangles_visited += triangles_visited_[j];
      r->triangles_cut += triangles_cut_[j];
      r->kernel_edges += widest_[j];
    }
  }

 private:
  const Scene3& scene_;
  Point3 start_;
  Point3 goal_;
  const std::vector<CuttingPlane>& planes_;
  const QueryFrame& frame_;
  const LazyShortest3Options& options_;
  ThreadPool* pool_;
  const StopToken& stop_;
  double magnitude_ = 1.0;
  std::vector<std::vector<std::unique_ptr<Level>>> levels_;  // Per plane, by exact.
  std::vector<size_t> triangles_visited_ = std::vector<size_t>(planes_.size(), 0);
  std::vector<size_t> triangles_cut_ = std::vector<size_t>(planes_.size(), 0);
  std::vector<size_t> widest_ = std::vector<size_t>(planes_.size(), 0);
  std::vector<uint8_t> seen_;
  uint32_t slices_mapped_ = 0;
  CurveCheck3 accepted_check_;
  double accepted_residual_ = 0.0;
};

}  // namespace

absl::StatusOr<LazyShortest3Result> FindShortestPath3(
    const Scene3& scene, Point3 start, Point3 goal,
    const std::vector<CuttingPlane>& planes, const QueryFrame& frame,
    const LazyShortest3Options& options, ThreadPool* pool, const StopToken& stop) {
  RETURN_IF_ERROR(stop.Check());
  PlanesSource source(scene, start, goal, planes, frame, options, pool, stop);
  const double base = frame.length();
  const auto m = static_cast<uint32_t>(planes.size());
  MergeConfig config;
  config.frame = &frame;
  config.planes = m;
  config.theta_slices = options.theta_slices;
  config.magnitude = source.magnitude();
  source.BuildFirstLevels(LevelLengthFor(base, base, source.magnitude()));
  config.straight_clear.resize(m);
  for (uint32_t j = 0; j < m; ++j) {
    config.straight_clear[j] = source.StraightClear(j) ? 1 : 0;
  }
  config.probe_order = FirstFoundSliceOrderPrefix(options.theta_slices, kMaxProbeSlices);
  config.probe_lengths.clear();
  for (const double stretch : kProbeStretch3)
    config.probe_lengths.push_back(stretch * base);
  for (uint32_t i = 0; i < std::min(m, kProbePlanes); ++i) {
    config.probe_planes.push_back(i * m / std::min(m, kProbePlanes));
  }
  ASSIGN_OR_RETURN(MergeOutcome outcome, RunShortestMerge(config, &source, stop));
  LazyShortest3Result result;
  result.candidates_checked = outcome.candidates_checked;
  if (outcome.kind == MergeOutcome::Kind::kAccepted) {
    result.found = true;
    result.plane = outcome.plane;
    result.point = {outcome.theta, outcome.rho, -outcome.length};
    result.check = source.accepted_check();
    result.residual = source.accepted_residual();
    source.Report(&result);
    return result;
  }
  source.Report(&result);
  ASSIGN_OR_RETURN(result.planes, source.FullPlanes());
  return result;
}

}  // namespace parapath
