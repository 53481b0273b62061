// Tests of core/cps_mapper.h: slices, frame and stopping. Bit-identity across
// thread counts is pinned in tests/reference/determinism_test.cc.

#include "core/cps_mapper.h"

#include <atomic>
#include <chrono>
#include <numbers>

#include "gtest/gtest.h"

namespace parapath {
namespace {

Scene Box() {
  return Scene::Build(Polygon2{{{0, 0}, {10, 0}, {10, 10}, {0, 10}}},
                      {Polygon2{{{4, 4}, {6, 4}, {6, 6}, {4, 6}}}}, {});
}

TEST(CpsMapper, MapsEverySliceInOrder) {
  const Scene scene = Box();
  const QueryFrame frame = QueryFrame::Create({1, 2}, {9, 2}, scene.workspace());
  CpsMapperOptions options;
  options.theta_slices = 12;
  absl::StatusOr<Cps> cps = CpsMapper(nullptr).Map(scene.edges(), frame, options);
  ASSERT_TRUE(cps.ok()) << cps.status();
  ASSERT_EQ(cps->theta_slices(), 12u);
  for (uint32_t k = 0; k < 12; ++k) {
    EXPECT_NEAR(cps->slices()[k].theta, 2 * std::numbers::pi * k / 12, 1e-15);
  }
  EXPECT_EQ(cps->slices()[6].theta, std::numbers::pi);
  EXPECT_TRUE(cps->straight_clear());  // y = 2 runs under the box.
  EXPECT_EQ(cps->frame().start(), (Point2{1, 2}));
}

TEST(CpsMapper, StraightClearIsFalseWhenStCrossesAnObstacle) {
  const Scene scene = Box();
  const QueryFrame frame = QueryFrame::Create({1, 5}, {9, 5}, scene.workspace());
  absl::StatusOr<Cps> cps = CpsMapper(nullptr).Map(scene.edges(), frame, {});
  ASSERT_TRUE(cps.ok()) << cps.status();
  EXPECT_FALSE(cps->straight_clear());
  for (const CpsSlice& s : cps->slices()) {
    EXPECT_TRUE(s.clear.empty() || s.clear.intervals().front().lo > 0.0);
  }
}

TEST(CpsMapper, PoolAndNoPoolAgree) {
  const Scene scene = Box();
  const QueryFrame frame = QueryFrame::Create({1, 5}, {9, 5}, scene.workspace());
  ThreadPool pool(3);
  absl::StatusOr<Cps> a = CpsMapper(nullptr).Map(scene.edges(), frame, {});
  absl::StatusOr<Cps> b = CpsMapper(&pool).Map(scene.edges(), frame, {});
  ASSERT_TRUE(a.ok() && b.ok());
  EXPECT_TRUE(*a == *b);
}

TEST(CpsMapper, StopsWithTheStopTokensCode) {
  const Scene scene = Box();
  const QueryFrame frame = QueryFrame::Create({1, 5}, {9, 5}, scene.workspace());
  ThreadPool pool(2);
  std::atomic<bool> cancelled{true};
  absl::StatusOr<Cps> c =
      CpsMapper(&pool).Map(scene.edges(), frame, {},
                           StopToken(StopToken::Clock::time_point::max(), &cancelled));
  EXPECT_EQ(c.status().code(), absl::StatusCode::kCancelled);
  absl::StatusOr<Cps> d = CpsMapper(&pool).Map(
      scene.edges(), frame, {},
      StopToken::WithDeadline(StopToken::Clock::now() - std::chrono::milliseconds(1)));
  EXPECT_EQ(d.status().code(), absl::StatusCode::kDeadlineExceeded);
}

}  // namespace
}  // namespace parapath
