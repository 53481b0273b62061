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

// A layout of some of the edges (each as a lone segment, no welding, in any
// order: what the lazy SHORTEST builds) maps every slice as the mapper maps
// those edges, and its clear set contains the one of every edge.
TEST(QuerySlices, ALayoutOfASubsetMapsAsTheSubsetDoes) {
  EdgeArrays all;
  all.AppendRing({{0, 0}, {10, 0}, {10, 10}, {0, 10}});
  all.AppendRing({{4, 4}, {6, 4}, {6, 6}, {4, 6}});
  all.AppendChain({{2, 1}, {3, 8}, {8, 7}});
  all.AppendRing({{7, 2}, {8, 2.5}, {7.5, 3.5}});
  const QueryFrame frame = QueryFrame::Create(
      {1, 5}, {9, 5.5}, Polygon2{{{0, 0}, {10, 0}, {10, 10}, {0, 10}}});
  const std::vector<uint32_t> kept = {9, 1, 4, 6, 7, 12, 11};
  EdgeChains lone;
  EdgeArrays subset;
  for (uint32_t i : kept) {
    lone.vertex.push_back(all.from[i]);
    lone.vertex.push_back(all.to[i]);
    lone.link.push_back(1);
    lone.link.push_back(0);
    subset.AppendSegment(all.edge(i).a, all.edge(i).b);
  }
  const uint32_t n = 90;
  const QuerySlices layout(SliceEdges::Build(all, lone, frame), frame, n);
  const QuerySlices direct(subset, frame, n);
  const QuerySlices every(all, frame, n);
  SliceScratch scratch;
  for (uint32_t k = 0; k < n; ++k) {
    const CpsSlice a = layout.Map(k, &scratch);
    const CpsSlice b = direct.Map(k, &scratch);
    EXPECT_EQ(a.theta, layout.theta(k));
    EXPECT_EQ(a.theta, b.theta);
    EXPECT_TRUE(a.clear == b.clear) << "slice " << k;
    const CpsSlice full = every.Map(k, &scratch);
    for (const Interval& iv : full.clear.intervals()) {
      bool inside = false;
      for (const Interval& jv : a.clear.intervals()) {
        inside = inside || (jv.lo <= iv.lo && iv.hi <= jv.hi);
      }
      EXPECT_TRUE(inside) << "slice " << k;
    }
  }
  EXPECT_EQ(layout.straight_clear(), direct.straight_clear());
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
