// Tests of FIRST_FOUND (core/first_found.h and its use in core/planner.h): the
// slice order, the straight segment first, early stopping with an honest
// (empty) CPS, the full-CPS fallback bit for bit the mapper's, the same answer
// for any thread count, clearance with a robot radius, the curvature bound,
// and stopping on a stop token. Paths are checked by CheckCurve and by dense
// sampling; the brute-force reference agreement is in
// tests/reference/first_found_agreement_test.cc.

#include "core/first_found.h"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <limits>
#include <numbers>
#include <set>

#include "core/cps_mapper.h"
#include "core/path_verifier.h"
#include "core/planner.h"
#include "core/quadratic_bezier.h"
#include "core/query_frame.h"
#include "core/robot_offset.h"
#include "gtest/gtest.h"
#include "tests/unit/core/sampled_path_check.h"

namespace parapath {
namespace {

// The 10 x 10 box with two boxes inside (examples/two_boxes.request.json).
Scene TwoBoxes() {
  return Scene::Build(Polygon2{{{0, 0}, {10, 0}, {10, 10}, {0, 10}}},
                      {Polygon2{{{4, 4}, {6, 4}, {6, 6}, {4, 6}}},
                       Polygon2{{{2, 7}, {3, 7}, {3, 8.5}, {2, 8.5}}}},
                      {});
}

// A wall across the whole workspace: no path of any kind.
Scene Blocked() {
  return Scene::Build(Polygon2{{{0, 0}, {10, 0}, {10, 10}, {0, 10}}}, {},
                      {Polyline2{{{5, 0}, {5, 10}}}});
}

// A comb: walls from the bottom and the top leave only bent passages, so the
// first slices of the order (pi/2, 3 pi/2) are mostly blocked.
Scene Comb() {
  std::vector<Polyline2> walls;
  for (int i = 1; i <= 4; ++i) {
    const double x = 2.0 * i;
    walls.push_back(Polyline2{{{x, 0}, {x, i % 2 == 0 ? 6.5 : 3.0}}});
    walls.push_back(Polyline2{{{x + 0.5, 10}, {x + 0.5, i % 2 == 0 ? 8.0 : 4.5}}});
  }
  return Scene::Build(Polygon2{{{0, 0}, {11, 0}, {11, 10}, {0, 10}}}, {}, walls);
}

// A 4 x 4 grid of small square pillars: many clear intervals a slice.
Scene Pillars() {
  std::vector<Polygon2> pillars;
  for (int i = 0; i < 4; ++i) {
    for (int j = 0; j < 4; ++j) {
      const double x = 2.0 + 2.0 * i;
      const double y = 2.0 + 2.0 * j;
      pillars.push_back(
          Polygon2{{{x, y}, {x + 0.3, y}, {x + 0.3, y + 0.3}, {x, y + 0.3}}});
    }
  }
  return Scene::Build(Polygon2{{{0, 0}, {10, 0}, {10, 10}, {0, 10}}}, pillars, {});
}

PlanOptions FirstFound() {
  PlanOptions options;
  options.objective = Objective::kFirstFound;
  return options;
}

using test::ExpectFreeBySampling;  // Independent of the verifier.

void ExpectVerified(const Scene& scene, const PlannedPath& path) {
  const QuadraticBezier curve(path.start, path.control, path.goal);
  const CurveCheck check = CheckCurve(curve, scene.edges());
  EXPECT_FALSE(check.collides);
  EXPECT_EQ(check.clearance, path.clearance);
  EXPECT_EQ(path.length, curve.ArcLength());
  ExpectFreeBySampling(scene, path);
}

TEST(FirstFoundSliceOrder, IsAPermutationWithTheDegenerateSlicesLast) {
  for (const uint32_t n : {4u, 5u, 6u, 7u, 90u, 360u, 361u, 1000u, 4096u}) {
    SCOPED_TRACE(n);
    const std::vector<uint32_t> order = FirstFoundSliceOrder(n);
    ASSERT_EQ(order.size(), n);
    EXPECT_EQ(std::set<uint32_t>(order.begin(), order.end()).size(), n);
    EXPECT_LT(*std::max_element(order.begin(), order.end()), n);
    const size_t degenerate = n % 2 == 0 ? 2 : 1;
    EXPECT_EQ(order[n - degenerate], 0u);
    if (n % 2 == 0) {
      EXPECT_EQ(order[n - 1], n / 2);
    }
  }
}

TEST(FirstFoundSliceOrder, PrefixIsTheOrdersFirstEntries) {
  for (const uint32_t n : {4u, 5u, 12u, 17u, 360u, 1000u, 65537u}) {
    const std::vector<uint32_t> order = FirstFoundSliceOrder(n);
    for (const size_t count : {0u, 1u, 3u, 15u, 400u}) {
      const std::vector<uint32_t> prefix = FirstFoundSliceOrderPrefix(n, count);
      ASSERT_EQ(prefix.size(), std::min<size_t>(count, n)) << n << " " << count;
      EXPECT_TRUE(std::equal(prefix.begin(), prefix.end(), order.begin()))
          << n << " " << count;
    }
  }
}

TEST(FirstFoundSliceOrder, StartsAtTheTwoSidesOfStAndSpreads) {
  const std::vector<uint32_t> order = FirstFoundSliceOrder(360);
  EXPECT_EQ(order[0], 90u);   // theta = pi/2
  EXPECT_EQ(order[1], 270u);  // theta = 3 pi/2
  EXPECT_EQ(order[2], 135u);  // 3 pi/4
  EXPECT_EQ(order[3], 315u);  // 7 pi/4
  // Every prefix of 16 leaves no gap wider than a quarter turn... in fact the
  // first 16 regular slices leave no gap wider than 2 pi / 8.
  std::vector<uint32_t> first(order.begin(), order.begin() + 16);
  std::sort(first.begin(), first.end());
  uint32_t widest = 360 - first.back() + first.front();
  for (size_t i = 1; i < first.size(); ++i)
    widest = std::max(widest, first[i] - first[i - 1]);
  EXPECT_LE(widest, 45u);
}

TEST(FirstFound, ReturnsTheStraightSegmentAtOnceWhenClear) {
  const Scene scene = TwoBoxes();
  absl::StatusOr<PlanResult> r = Plan(scene, {1, 2}, {9, 2}, FirstFound(), nullptr);
  ASSERT_TRUE(r.ok()) << r.status();
  ASSERT_EQ(r->status, PlanStatus::kFound);
  EXPECT_EQ(r->path->rho, 0.0);
  EXPECT_EQ(r->path->theta, 0.0);
  EXPECT_NEAR(r->path->length, 8.0, 1e-12);
  EXPECT_NEAR(r->path->clearance, 1.0, 1e-12);
  EXPECT_EQ(r->stats.slices_mapped, 0u);
  EXPECT_EQ(r->stats.candidates_checked, 1u);
  EXPECT_EQ(r->cps.theta_slices(), 0u) << "no slice was mapped, none is claimed";
  EXPECT_TRUE(r->cps.straight_clear());
  ExpectVerified(scene, *r->path);
}

TEST(FirstFound, StopsEarlyWithAVerifiedPathAndAnEmptyCps) {
  const Scene scene = TwoBoxes();
  absl::StatusOr<PlanResult> r = Plan(scene, {1, 5}, {9, 5}, FirstFound(), nullptr);
  ASSERT_TRUE(r.ok()) << r.status();
  ASSERT_EQ(r->status, PlanStatus::kFound);
  ExpectVerified(scene, *r->path);
  EXPECT_GT(r->stats.slices_mapped, 0u);
  EXPECT_LT(r->stats.slices_mapped, 360u);
  EXPECT_EQ(r->stats.theta_slices, 360u);
  EXPECT_EQ(r->cps.theta_slices(), 0u);
  EXPECT_EQ(r->cps.ClearFraction(), 0.0);   // Defined on an empty Cps.
  EXPECT_GT(r->stats.clear_fraction, 0.0);  // Over the slices mapped.
  EXPECT_LE(r->stats.clear_fraction, 1.0);
  // Not shorter than SHORTEST, which ranks the same candidates over all slices.
  absl::StatusOr<PlanResult> shortest =
      Plan(scene, {1, 5}, {9, 5}, PlanOptions(), nullptr);
  ASSERT_TRUE(shortest.ok()) << shortest.status();
  ASSERT_EQ(shortest->status, PlanStatus::kFound);
  EXPECT_GE(r->path->length, shortest->path->length);
}

TEST(FirstFound, FullCpsGivesTheSamePathAndTheMappersCps) {
  const Scene scene = TwoBoxes();
  PlanOptions options = FirstFound();
  absl::StatusOr<PlanResult> early = Plan(scene, {1, 5}, {9, 5}, options, nullptr);
  options.full_cps = true;
  ThreadPool pool(2);
  absl::StatusOr<PlanResult> full = Plan(scene, {1, 5}, {9, 5}, options, &pool);
  ASSERT_TRUE(early.ok() && full.ok());
  ASSERT_EQ(full->status, PlanStatus::kFound);
  EXPECT_EQ(full->path->control, early->path->control);
  EXPECT_EQ(full->path->rho, early->path->rho);
  EXPECT_EQ(full->stats.candidates_checked, early->stats.candidates_checked);
  EXPECT_EQ(full->stats.slices_mapped, 360u);
  absl::StatusOr<Cps> mapped = MapQuery(scene, {1, 5}, {9, 5}, options, nullptr);
  ASSERT_TRUE(mapped.ok());
  EXPECT_TRUE(full->cps == *mapped);
  EXPECT_EQ(full->stats.clear_fraction, mapped->ClearFraction());
}

TEST(FirstFound, MapsEverySliceAsTheMapperDoes) {
  // Nothing can be accepted (an infinite clearance is required): every slice
  // is mapped, bit for bit as CpsMapper::Map maps it.
  for (const uint32_t n : {7u, 64u, 360u}) {
    SCOPED_TRACE(n);
    const Scene scene = Pillars();
    const QueryFrame frame = QueryFrame::Create({1, 5}, {9, 5}, scene.workspace());
    FirstFoundOptions options;
    options.theta_slices = n;
    options.required_clearance = std::numeric_limits<double>::infinity();  // None passes.
    ThreadPool pool(2);
    absl::StatusOr<FirstFoundResult> ff =
        FindFirstPath(scene.edges(), scene.edges(), frame, options, &pool);
    ASSERT_TRUE(ff.ok()) << ff.status();
    EXPECT_FALSE(ff->found);
    EXPECT_EQ(ff->slices_mapped, n);
    ASSERT_TRUE(ff->cps.has_value());
    CpsMapperOptions mapper_options;
    mapper_options.theta_slices = n;
    absl::StatusOr<Cps> mapped =
        CpsMapper(nullptr).Map(scene.edges(), frame, mapper_options);
    ASSERT_TRUE(mapped.ok());
    EXPECT_TRUE(*ff->cps == *mapped);
    // Every one of SHORTEST's candidates was verified (and rejected): ST when
    // clear, and one per non-empty clear interval of every regular slice
    // (not one starting at rho = 0 when ST is clear).
    uint32_t candidates = mapped->straight_clear() ? 1 : 0;
    for (const CpsSlice& slice : mapped->slices()) {
      if (slice.theta == 0.0 || slice.theta == std::numbers::pi) continue;
      for (const Interval& iv : slice.clear.intervals()) {
        if (iv.length() > 0.0 && !(mapped->straight_clear() && iv.lo == 0.0)) {
          ++candidates;
        }
      }
    }
    EXPECT_GT(candidates, n);  // Several clear intervals in many slices.
    EXPECT_EQ(ff->candidates_checked, candidates);
  }
}

TEST(FirstFound, BlockedSceneIsNoParabolicPathWithAFullCps) {
  const Scene scene = Blocked();
  absl::StatusOr<PlanResult> r = Plan(scene, {2, 5}, {8, 5}, FirstFound(), nullptr);
  ASSERT_TRUE(r.ok()) << r.status();
  EXPECT_EQ(r->status, PlanStatus::kNoParabolicPath);
  EXPECT_FALSE(r->path.has_value());
  EXPECT_EQ(r->cps.theta_slices(), 360u);
  EXPECT_TRUE(r->cps.IsFull());
  EXPECT_EQ(r->stats.slices_mapped, 360u);
}

TEST(FirstFound, SameAnswerForAnyThreadCount) {
  const Scene scenes[] = {TwoBoxes(), Comb(), Pillars()};
  const std::pair<Point2, Point2> queries[] = {
      {{1, 5}, {9, 5}}, {{1, 1}, {9, 9}}, {{3, 4.5}, {7, 5.5}}, {{1, 5}, {10, 5}}};
  ThreadPool pool1(1);
  ThreadPool pool2(2);
  ThreadPool pool8(8);
  int found = 0;
  for (const Scene& scene : scenes) {
    for (const auto& [start, goal] : queries) {
      if (!ValidateQuery(scene, start, goal, FirstFound()).ok()) continue;
      for (const double radius : {0.0, 0.1}) {
        SCOPED_TRACE(testing::Message() << start.x << "," << start.y << " r " << radius);
        PlanOptions options = FirstFound();
        options.robot_radius = radius;
        absl::StatusOr<PlanResult> a = Plan(scene, start, goal, options, nullptr);
        ASSERT_TRUE(a.ok()) << a.status();
        for (ThreadPool* pool : {&pool1, &pool2, &pool8}) {
          absl::StatusOr<PlanResult> b = Plan(scene, start, goal, options, pool);
          ASSERT_TRUE(b.ok()) << b.status();
          ASSERT_EQ(a->status, b->status);
          EXPECT_EQ(a->stats.slices_mapped, b->stats.slices_mapped);
          EXPECT_EQ(a->stats.candidates_checked, b->stats.candidates_checked);
          EXPECT_EQ(a->stats.clear_fraction, b->stats.clear_fraction);
          if (a->status != PlanStatus::kFound) continue;
          EXPECT_EQ(a->path->control, b->path->control);
          EXPECT_EQ(a->path->theta, b->path->theta);
          EXPECT_EQ(a->path->rho, b->path->rho);
          EXPECT_EQ(a->path->length, b->path->length);
          EXPECT_EQ(a->path->clearance, b->path->clearance);
        }
        if (a->status == PlanStatus::kFound) {
          ++found;
          ExpectVerified(scene, *a->path);
        }
      }
    }
  }
  EXPECT_GE(found, 6);
}

TEST(FirstFound, FoundExactlyWhenShortestIsAndNeverShorter) {
  int found = 0;
  int none = 0;
  for (const Scene& scene : {TwoBoxes(), Comb(), Pillars()}) {
    for (int i = 0; i < 12; ++i) {
      for (int j = 0; j < 12; ++j) {
        // Starts down the left side, goals down the right side.
        const Point2 start{0.7 + 0.1 * j, 0.4 + 0.8 * i};
        const Point2 goal{9.4 + 0.1 * i, 0.5 + 0.8 * j};
        if (!ValidateQuery(scene, start, goal, FirstFound()).ok()) continue;
        SCOPED_TRACE(testing::Message() << i << " " << j);
        PlanOptions shortest_options;
        shortest_options.theta_slices = 90;
        PlanOptions ff_options = FirstFound();
        ff_options.theta_slices = 90;
        absl::StatusOr<PlanResult> s =
            Plan(scene, start, goal, shortest_options, nullptr);
        absl::StatusOr<PlanResult> f = Plan(scene, start, goal, ff_options, nullptr);
        ASSERT_EQ(s.status().code(), f.status().code())
            << s.status() << " / " << f.status();
        if (!s.ok()) continue;
        ASSERT_EQ(s->status, f->status);
        if (f->status == PlanStatus::kFound) {
          ++found;
          ExpectVerified(scene, *f->path);
          EXPECT_GE(f->path->length, s->path->length);
        } else {
          ++none;
          EXPECT_TRUE(f->cps == s->cps);
        }
      }
    }
  }
  EXPECT_GT(found, 20);
  EXPECT_GT(none, 5);
}

TEST(FirstFound, RobotRadiusGivesClearanceAtLeastTheRadius) {
  const Scene scene = TwoBoxes();
  for (const double r : {0.05, 0.3, 0.6}) {
    SCOPED_TRACE(r);
    PlanOptions options = FirstFound();
    options.robot_radius = r;
    absl::StatusOr<PlanResult> res = Plan(scene, {1, 5}, {9, 5}, options, nullptr);
    ASSERT_TRUE(res.ok()) << res.status();
    ASSERT_EQ(res->status, PlanStatus::kFound);
    EXPECT_GE(res->path->clearance, r);
    EXPECT_EQ(res->stats.kernel_edges, GrowEdges(scene.edges(), r).num_edges());
    ExpectVerified(scene, *res->path);
  }
}

TEST(FirstFound, HonoursMaxCurvature) {
  const Scene scene = TwoBoxes();
  int found = 0;
  for (const double kappa : {0.05, 0.2, 1.0}) {
    SCOPED_TRACE(kappa);
    PlanOptions options = FirstFound();
    options.max_curvature = kappa;
    absl::StatusOr<PlanResult> f = Plan(scene, {1, 5}, {9, 5}, options, nullptr);
    options.objective = Objective::kShortest;
    absl::StatusOr<PlanResult> s = Plan(scene, {1, 5}, {9, 5}, options, nullptr);
    ASSERT_TRUE(f.ok()) << f.status();
    ASSERT_TRUE(s.ok()) << s.status();
    ASSERT_EQ(f->status, s->status);
    if (f->status != PlanStatus::kFound) continue;
    ++found;
    EXPECT_LE(f->path->max_curvature, kappa);
    EXPECT_GE(f->path->length, s->path->length);
    ExpectVerified(scene, *f->path);
  }
  EXPECT_GE(found, 2);
}

TEST(FirstFound, HeadingsRankAsShortest) {
  const Scene scene = TwoBoxes();
  PlanOptions options = FirstFound();
  options.start_heading = std::numbers::pi / 4;
  absl::StatusOr<PlanResult> f = Plan(scene, {1, 5}, {9, 5}, options, nullptr);
  options.objective = Objective::kShortest;
  absl::StatusOr<PlanResult> s = Plan(scene, {1, 5}, {9, 5}, options, nullptr);
  ASSERT_TRUE(f.ok() && s.ok());
  ASSERT_EQ(f->status, s->status);
  if (f->status == PlanStatus::kFound) {
    EXPECT_EQ(f->path->control, s->path->control);
  }
}

TEST(FirstFound, StopsOnCancelAndDeadline) {
  const Scene scene = Blocked();  // Maps every slice: many batches.
  ThreadPool pool(2);
  std::atomic<bool> cancelled{true};
  const StopToken cancel(StopToken::Clock::time_point::max(), &cancelled);
  absl::StatusOr<PlanResult> r = Plan(scene, {2, 5}, {8, 5}, FirstFound(), &pool, cancel);
  EXPECT_EQ(r.status().code(), absl::StatusCode::kCancelled) << r.status();
  const StopToken past = StopToken::WithDeadline(StopToken::Clock::now());
  r = Plan(scene, {2, 5}, {8, 5}, FirstFound(), &pool, past);
  EXPECT_EQ(r.status().code(), absl::StatusCode::kDeadlineExceeded) << r.status();
  // Also when set between batches: a stop token whose deadline passes while
  // mapping a large CPS.
  PlanOptions options = FirstFound();
  options.theta_slices = kMaxThetaSlices;
  const StopToken soon =
      StopToken::WithDeadline(StopToken::Clock::now() + std::chrono::milliseconds(5));
  r = Plan(scene, {2, 5}, {8, 5}, options, &pool, soon);
  EXPECT_EQ(r.status().code(), absl::StatusCode::kDeadlineExceeded) << r.status();
}

TEST(FirstFound, RejectsBadInputLikeEveryObjective) {
  const Scene scene = TwoBoxes();
  PlanOptions options = FirstFound();
  options.theta_slices = 2;
  EXPECT_EQ(Plan(scene, {1, 5}, {9, 5}, options, nullptr).status().code(),
            absl::StatusCode::kInvalidArgument);
  EXPECT_EQ(Plan(scene, {5, 5}, {9, 5}, FirstFound(), nullptr).status().code(),
            absl::StatusCode::kInvalidArgument);  // Start inside an obstacle.
}

}  // namespace
}  // namespace parapath
