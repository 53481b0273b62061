// Tests of the planner entry point (core/planner.h) and of path selection
// (core/path_selection.h) on small scenes: every objective returns a path that
// an independent dense-sampling check finds free, with the promised clearance;
// blocked scenes return NO_PARABOLIC_PATH with a full CPS; stop tokens stop.

#include "core/planner.h"

#include <atomic>
#include <chrono>
#include <cmath>
#include <limits>
#include <numbers>

#include "core/path_selection.h"
#include "core/quadratic_bezier.h"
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

// Independent check by dense sampling, the sampled least distance also close
// to the reported clearance.
void ExpectFreeBySampling(const Scene& scene, const PlannedPath& path) {
  test::ExpectFreeBySampling(scene, path, /*max_overshoot=*/1e-3);
}

TEST(Planner, EveryObjectiveFindsAVerifiedPathAroundTwoBoxes) {
  const Scene scene = TwoBoxes();
  ThreadPool pool(2);
  for (Objective objective : {Objective::kShortest, Objective::kSafest,
                              Objective::kCpsCenter, Objective::kWidestRange}) {
    SCOPED_TRACE(static_cast<int>(objective));
    PlanOptions options;
    options.objective = objective;
    absl::StatusOr<PlanResult> r = Plan(scene, {1, 5}, {9, 5}, options, &pool);
    ASSERT_TRUE(r.ok()) << r.status();
    ASSERT_EQ(r->status, PlanStatus::kFound);
    ASSERT_TRUE(r->path.has_value());
    // SHORTEST maps lazily and returns no slices unless asked for the CPS.
    EXPECT_EQ(r->cps.theta_slices(), objective == Objective::kShortest ? 0u : 360u);
    ExpectFreeBySampling(scene, *r->path);
    const QuadraticBezier curve(r->path->start, r->path->control, r->path->goal);
    EXPECT_DOUBLE_EQ(r->path->length, curve.ArcLength());
    EXPECT_DOUBLE_EQ(r->path->max_curvature, curve.MaxCurvature());
  }
}

TEST(Planner, StraightSegmentIsShortestWhenClear) {
  const Scene scene = TwoBoxes();
  absl::StatusOr<PlanResult> r = Plan(scene, {1, 2}, {9, 2}, PlanOptions(), nullptr);
  ASSERT_TRUE(r.ok()) << r.status();
  ASSERT_EQ(r->status, PlanStatus::kFound);
  EXPECT_EQ(r->path->rho, 0.0);
  EXPECT_NEAR(r->path->length, 8.0, 1e-12);
  EXPECT_NEAR(r->path->clearance, 1.0, 1e-12);  // From S to the workspace side x = 0.
}

TEST(Planner, ShortestIsNoLongerThanAnySampledClearPoint) {
  const Scene scene = TwoBoxes();
  PlanOptions options;
  options.full_cps = true;  // The CPS, for the sampling below.
  absl::StatusOr<PlanResult> r = Plan(scene, {1, 5}, {9, 5}, options, nullptr);
  ASSERT_TRUE(r.ok()) << r.status();
  ASSERT_EQ(r->status, PlanStatus::kFound);
  ASSERT_EQ(r->cps.theta_slices(), 360u);
  // Mapped lazily (without the CPS), the same path, bit for bit.
  absl::StatusOr<PlanResult> lazy = Plan(scene, {1, 5}, {9, 5}, PlanOptions(), nullptr);
  ASSERT_TRUE(lazy.ok()) << lazy.status();
  EXPECT_EQ(lazy->path->theta, r->path->theta);
  EXPECT_EQ(lazy->path->rho, r->path->rho);
  EXPECT_EQ(lazy->path->length, r->path->length);
  const QueryFrame& frame = r->cps.frame();
  double best = std::numeric_limits<double>::infinity();
  for (const CpsSlice& s : r->cps.slices()) {
    if (s.theta == 0.0 || s.theta == std::numbers::pi) continue;
    for (const Interval& iv : s.clear.intervals()) {
      for (int j = 1; j < 20; ++j) {
        const double rho = iv.lo + iv.length() * j / 20.0;
        best = std::min(
            best,
            QuadraticBezier(frame.start(), frame.ControlPoint(s.theta, rho), frame.goal())
                .ArcLength());
      }
    }
  }
  EXPECT_LE(r->path->length, best);
  // The chosen point sits kEndInset inside a blocked end, so it is nearly tight.
  EXPECT_GT(r->path->length, best * (1.0 - 1e-2));
}

TEST(Planner, SafestBeatsEveryIntervalMiddle) {
  const Scene scene = TwoBoxes();
  PlanOptions options;
  options.objective = Objective::kSafest;
  absl::StatusOr<PlanResult> r = Plan(scene, {2, 5}, {8, 5}, options, nullptr);
  ASSERT_TRUE(r.ok()) << r.status();
  ASSERT_EQ(r->status, PlanStatus::kFound);
  const QueryFrame& frame = r->cps.frame();
  for (const CpsSlice& s : r->cps.slices()) {
    if (s.theta == 0.0 || s.theta == std::numbers::pi) continue;
    for (const Interval& iv : s.clear.intervals()) {
      const QuadraticBezier c(frame.start(), frame.ControlPoint(s.theta, iv.mid()),
                              frame.goal());
      double d = std::numeric_limits<double>::infinity();
      for (size_t e = 0; e < scene.edges().num_edges(); ++e) {
        d = std::min(d, c.DistanceToSegment(scene.edges().edge(e)));
      }
      EXPECT_GE(r->path->clearance, d - 1e-12) << "theta " << s.theta;
    }
  }
}

TEST(Planner, WidestRangePicksTheMiddleOfTheWidestInterval) {
  const Scene scene = TwoBoxes();
  PlanOptions options;
  options.objective = Objective::kWidestRange;
  absl::StatusOr<PlanResult> r = Plan(scene, {1, 5}, {9, 5}, options, nullptr);
  ASSERT_TRUE(r.ok()) << r.status();
  ASSERT_EQ(r->status, PlanStatus::kFound);
  double widest = 0.0;
  Interval best;
  double best_theta = 0.0;
  for (const CpsSlice& s : r->cps.slices()) {
    if (s.theta == 0.0 || s.theta == std::numbers::pi) continue;
    for (const Interval& iv : s.clear.intervals()) {
      if (iv.length() > widest) {
        widest = iv.length();
        best = iv;
        best_theta = s.theta;
      }
    }
  }
  EXPECT_EQ(r->path->theta, best_theta);
  EXPECT_DOUBLE_EQ(r->path->rho, best.mid());
}

TEST(Planner, BlockedSceneHasNoParabolicPathAndAFullCps) {
  absl::StatusOr<PlanResult> r = Plan(Blocked(), {2, 5}, {8, 5}, PlanOptions(), nullptr);
  ASSERT_TRUE(r.ok()) << r.status();
  EXPECT_EQ(r->status, PlanStatus::kNoParabolicPath);
  EXPECT_FALSE(r->path.has_value());
  EXPECT_TRUE(r->cps.IsFull());
  EXPECT_EQ(r->cps.theta_slices(), 360u);
}

TEST(Planner, RobotRadiusIsKept) {
  const Scene scene = TwoBoxes();
  for (double radius : {0.05, 0.3, 0.6}) {
    SCOPED_TRACE(radius);
    PlanOptions options;
    options.robot_radius = radius;
    absl::StatusOr<PlanResult> r = Plan(scene, {1, 5}, {9, 5}, options, nullptr);
    ASSERT_TRUE(r.ok()) << r.status();
    ASSERT_EQ(r->status, PlanStatus::kFound);
    EXPECT_GE(r->path->clearance, radius);
    EXPECT_EQ(r->stats.kernel_edges, GrowEdges(scene.edges(), radius).num_edges());
    ExpectFreeBySampling(scene, *r->path);
  }
}

TEST(Planner, ReturnsTheRequestedSamples) {
  PlanOptions options;
  options.path_samples = 5;
  absl::StatusOr<PlanResult> r = Plan(TwoBoxes(), {1, 5}, {9, 5}, options, nullptr);
  ASSERT_TRUE(r.ok()) << r.status();
  ASSERT_EQ(r->path->samples.size(), 5u);
  EXPECT_EQ(r->path->samples.front(), (Point2{1, 5}));
  EXPECT_EQ(r->path->samples.back(), (Point2{9, 5}));
}

TEST(Planner, RefusesBadQueriesNamingTheField) {
  const Scene scene = TwoBoxes();
  struct Case {
    Point2 start;
    Point2 goal;
    PlanOptions options;
    std::string prefix;
  };
  PlanOptions few_slices;
  few_slices.theta_slices = 3;
  PlanOptions many_slices;
  many_slices.theta_slices = 100'000'000;
  PlanOptions negative_radius;
  negative_radius.robot_radius = -1.0;
  PlanOptions nan_radius;
  nan_radius.robot_radius = std::nan("");
  PlanOptions one_sample;
  one_sample.path_samples = 1;
  PlanOptions big_radius;
  big_radius.robot_radius = 1.5;
  const std::vector<Case> cases = {
      {{-1, 5}, {9, 5}, {}, "start: outside scene.workspace"},
      {{0, 5}, {9, 5}, {}, "start: on the boundary of scene.workspace"},
      {{1, 5}, {5, 5}, {}, "goal: inside scene.obstacles[0]"},
      {{1, 5}, {4, 5}, {}, "goal: lies on an edge of scene.obstacles[0]"},
      {{1, 5}, {1, 5}, {}, "goal: coincides with start"},
      {{std::nan(""), 5}, {9, 5}, {}, "start: coordinate is not a finite number"},
      {{1, 5}, {9, 5}, few_slices, "options.theta_slices:"},
      {{1, 5}, {9, 5}, many_slices, "options.theta_slices:"},
      {{1, 5}, {9, 5}, negative_radius, "options.robot_radius:"},
      {{1, 5}, {9, 5}, nan_radius, "options.robot_radius:"},
      {{1, 5}, {9, 5}, one_sample, "options.path_samples:"},
      {{1, 5}, {9, 5}, big_radius, "start: 1 from scene.workspace"},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.prefix);
    absl::StatusOr<PlanResult> r = Plan(scene, c.start, c.goal, c.options, nullptr);
    ASSERT_FALSE(r.ok());
    EXPECT_EQ(r.status().code(), absl::StatusCode::kInvalidArgument);
    EXPECT_EQ(r.status().message().substr(0, c.prefix.size()), c.prefix)
        << r.status().message();
  }
}

TEST(Planner, StopsOnAPassedDeadline) {
  const StopToken stop =
      StopToken::WithDeadline(std::chrono::steady_clock::now() - std::chrono::seconds(1));
  absl::StatusOr<PlanResult> r =
      Plan(TwoBoxes(), {1, 5}, {9, 5}, PlanOptions(), nullptr, stop);
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.status().code(), absl::StatusCode::kDeadlineExceeded);
}

TEST(Planner, StopsWhenCancelled) {
  std::atomic<bool> cancelled{true};
  const StopToken stop(StopToken::Clock::time_point::max(), &cancelled);
  ThreadPool pool(2);
  absl::StatusOr<PlanResult> r =
      Plan(TwoBoxes(), {1, 5}, {9, 5}, PlanOptions(), &pool, stop);
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.status().code(), absl::StatusCode::kCancelled);
}

}  // namespace
}  // namespace parapath
