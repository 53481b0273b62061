// Proves that the slice kernel's clear rho-intervals are exact, against two
// independent checks that share no code with it.
//
// 1. MatchesBruteForceOnRandomConcaveScenes: over 240 fixed-seed random scenes
//    (star-shaped workspace, concave star obstacles and polyline walls; start
//    and goal free by the reference's own point-in-ring and distance tests) and
//    all 36 slices of each (so theta = 0 and theta = pi exactly, indices 0 and
//    18), the kernel -- called as core/cps_mapper.cc calls it: QueryFrame,
//    ToFrame, SliceParams::ForIndex, MapSlice -- gives the same number of clear
//    intervals as the brute-force sampler of brute_force_mapper.h, with every
//    end within 1e-6 in rho. Prints the largest end error seen. The same again
//    at N = 360 on 24 more scenes (MatchesBruteForceAtOneDegreeSlices).
// 2. PolylineSamplingAgreesAwayFromIntervalEnds: a cruder check that does not
//    look for interval ends at all. It samples (theta_k, rho) points, draws the
//    curve as a 2048-chord polyline and tests the chords against every edge by
//    exact orientation tests; for every point farther than 1e-4 from every end
//    of the kernel's clear set, "inside a clear interval" must equal "the
//    polyline touches nothing".

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <vector>

#include "core/interval_set.h"
#include "core/scene_validation.h"
#include "gtest/gtest.h"
#include "tests/reference/brute_force_mapper.h"
#include "tests/reference/kernel_slices.h"
#include "tests/reference/random_scene.h"

namespace parapath::reference {
namespace {

constexpr uint32_t kScenes = 240;
constexpr uint32_t kSlices = 36;  // Indices 0 and 18 are theta = 0 and pi exactly.
constexpr double kMaxError = 1e-6;

TEST(KernelAgreement, RandomScenesAreValidQueries) {
  for (uint32_t seed = 0; seed < kScenes; ++seed) {
    const RandomQuery q = MakeRandomQuery(seed);
    const Scene& s = q.scene;
    ASSERT_TRUE(ValidateScene(s.workspace(), s.obstacles(), s.walls()).ok()) << seed;
    ASSERT_TRUE(ValidateEndpoint(s, q.start, "start", 0.0).ok()) << seed;
    ASSERT_TRUE(ValidateEndpoint(s, q.goal, "goal", 0.0).ok()) << seed;
  }
}

TEST(KernelAgreement, MatchesBruteForceOnRandomConcaveScenes) {
  const auto t0 = std::chrono::steady_clock::now();
  double max_error = 0.0;
  size_t slices = 0;
  size_t ends = 0;           // Clear-interval ends compared.
  size_t interior_ends = 0;  // ... of them strictly inside (0, 1).
  size_t multi = 0;          // Slices with two or more clear intervals.
  size_t full = 0;           // Slices with no clear interval.
  for (uint32_t seed = 0; seed < kScenes; ++seed) {
    const RandomQuery q = MakeRandomQuery(seed);
    const std::vector<IntervalSet> kernel =
        KernelClearSets(q.scene, q.start, q.goal, kSlices);
    const BruteForceMapper brute(q.start, q.goal, q.scene);
    for (uint32_t i = 0; i < kSlices; ++i) {
      const std::vector<Interval>& k = kernel[i].intervals();
      const std::vector<Interval> r = brute.ClearIntervals(i, kSlices);
      EXPECT_TRUE(IntervalsAgree(k, r, kMaxError)) << "seed " << seed << " slice " << i;
      const double e = MaxEndError(k, r);
      if (std::isfinite(e)) max_error = std::max(max_error, e);
      ++slices;
      ends += 2 * k.size();
      for (const Interval& c : k) interior_ends += (c.lo > 0.0) + (c.hi < 1.0);
      multi += k.size() >= 2;
      full += k.empty();
    }
  }
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::printf(
      "[kernel vs brute force] %u scenes, %zu slices, %zu ends (%zu interior); "
      "%zu slices with >= 2 clear intervals, %zu full; max end error %.3g; %.1f s\n",
      kScenes, slices, ends, interior_ends, multi, full, max_error, seconds);
  // The comparison must not be vacuous.
  EXPECT_GT(interior_ends, slices);
  EXPECT_GT(multi, slices / 20);
  EXPECT_GT(full, 0u);
}

// The same at N = 360 on fewer scenes: ten times as many distinct thetas,
// including the sharp slices one degree from theta = 0 and pi.
TEST(KernelAgreement, MatchesBruteForceAtOneDegreeSlices) {
  constexpr uint32_t kFineScenes = 24;
  constexpr uint32_t kFineSlices = 360;
  const auto t0 = std::chrono::steady_clock::now();
  double max_error = 0.0;
  size_t slices = 0;
  for (uint32_t seed = 2000; seed < 2000 + kFineScenes; ++seed) {
    const RandomQuery q = MakeRandomQuery(seed);
    const std::vector<IntervalSet> kernel =
        KernelClearSets(q.scene, q.start, q.goal, kFineSlices);
    const BruteForceMapper brute(q.start, q.goal, q.scene);
    for (uint32_t i = 0; i < kFineSlices; ++i) {
      const std::vector<Interval>& k = kernel[i].intervals();
      const std::vector<Interval> r = brute.ClearIntervals(i, kFineSlices);
      EXPECT_TRUE(IntervalsAgree(k, r, kMaxError)) << "seed " << seed << " slice " << i;
      const double e = MaxEndError(k, r);
      if (std::isfinite(e)) max_error = std::max(max_error, e);
      ++slices;
    }
  }
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::printf(
      "[kernel vs brute force, N = %u] %u scenes, %zu slices; max end error %.3g; "
      "%.1f s\n",
      kFineSlices, kFineScenes, slices, max_error, seconds);
}

TEST(KernelAgreement, PolylineSamplingAgreesAwayFromIntervalEnds) {
  constexpr uint32_t kCrudeScenes = 60;
  constexpr int kRhoSamples = 12;
  constexpr double kEndMargin = 1e-4;
  constexpr int kChords = 2048;
  const auto t0 = std::chrono::steady_clock::now();
  size_t checked = 0;
  size_t clear_points = 0;
  for (uint32_t seed = 1000; seed < 1000 + kCrudeScenes; ++seed) {
    const RandomQuery q = MakeRandomQuery(seed);
    const std::vector<IntervalSet> kernel =
        KernelClearSets(q.scene, q.start, q.goal, kSlices);
    const BruteForceMapper brute(q.start, q.goal, q.scene);
    Rng rng(seed);
    for (uint32_t i = 0; i < kSlices; ++i) {
      const std::vector<Interval>& k = kernel[i].intervals();
      const Point2 d = brute.Direction(i, kSlices);
      for (int j = 0; j < kRhoSamples; ++j) {
        const double rho = rng.Uniform(kEndMargin, 1.0 - kEndMargin);
        bool near_end = false;
        bool clear = false;
        for (const Interval& c : k) {
          near_end |=
              std::abs(rho - c.lo) <= kEndMargin || std::abs(rho - c.hi) <= kEndMargin;
          clear |= c.lo < rho && rho < c.hi;
        }
        if (near_end) continue;
        const bool touches = brute.PolylineTouchesEdges(d, rho, kChords);
        EXPECT_EQ(clear, !touches) << "seed " << seed << " slice " << i << " rho " << rho
                                   << " kernel clear set " << FormatIntervals(k);
        ++checked;
        clear_points += clear;
      }
    }
  }
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::printf(
      "[kernel vs polyline] %u scenes, %zu (theta, rho) points (%zu clear); %.1f s\n",
      kCrudeScenes, checked, clear_points, seconds);
  EXPECT_GT(clear_points, checked / 10);
  EXPECT_GT(checked - clear_points, checked / 10);
}

}  // namespace
}  // namespace parapath::reference
