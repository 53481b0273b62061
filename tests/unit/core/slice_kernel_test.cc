// Unit tests of core/slice_kernel.h on hand-solvable cases. The kernel's
// agreement with an independent brute force, with the paper's formulas, and
// on degenerate geometry is in tests/reference/.

#include "core/slice_kernel.h"

#include <cmath>
#include <limits>
#include <numbers>

#include "gtest/gtest.h"

namespace parapath {
namespace {

constexpr double kPi = std::numbers::pi;
constexpr double kInf = std::numeric_limits<double>::infinity();

TEST(SliceParams, DegenerateSlicesAreChosenByIndex) {
  EXPECT_EQ(SliceParams::ForIndex(0, 360, 2.0).kind, SliceKind::kTowardGoal);
  EXPECT_EQ(SliceParams::ForIndex(180, 360, 2.0).kind, SliceKind::kTowardStart);
  EXPECT_EQ(SliceParams::ForIndex(180, 360, 2.0).theta, kPi);
  EXPECT_EQ(SliceParams::ForIndex(1, 360, 2.0).kind, SliceKind::kRegular);
  EXPECT_EQ(SliceParams::ForIndex(3, 7, 2.0).kind, SliceKind::kRegular);  // N odd.
  const SliceParams p = SliceParams::ForIndex(90, 360, 2.0);
  EXPECT_NEAR(p.theta, kPi / 2, 1e-15);
  EXPECT_NEAR(p.cot, 0.0, 1e-15);
  EXPECT_NEAR(p.g, 1.0 / (2.0 * 2.0), 1e-15);
  EXPECT_LT(SliceParams::ForIndex(270, 360, 2.0).g, 0.0);  // Below ST.
}

// theta = pi/2, k = 1: d = (0, 1), s = x', rho = y' / (2 s (1 - s)).
TEST(EdgeBlockedInterval, VertexAndTangencyContactsAtRightAngle) {
  const SliceParams p = SliceParams::ForTheta(kPi / 2, 1.0);
  // A horizontal edge y' = h over s in [0.2, 0.4]: f is y'/(s(1-s)), least at
  // the end nearest s = 1/2 and largest at the farthest end.
  const double h = 0.1;
  Interval r = EdgeBlockedInterval({0.2, h}, {0.4, h}, p);
  EXPECT_NEAR(r.lo, h / (2 * 0.4 * 0.6), 1e-15);
  EXPECT_NEAR(r.hi, h / (2 * 0.2 * 0.8), 1e-15);
  // Spanning s = 1/2, the tangency at s* = 1/2 gives the least rho, 2 h.
  r = EdgeBlockedInterval({0.3, h}, {0.6, h}, p);
  EXPECT_NEAR(r.lo, 2 * h, 1e-15);
  EXPECT_NEAR(r.hi, h / (2 * 0.3 * 0.7), 1e-15);
  // Crossing the side s = 1 above ST: unbounded above.
  r = EdgeBlockedInterval({0.8, h}, {1.5, h}, p);
  EXPECT_NEAR(r.lo, h / (2 * 0.8 * 0.2), 1e-15);
  EXPECT_EQ(r.hi, kInf);
  // Entirely beyond T: nothing.
  EXPECT_TRUE(EdgeBlockedInterval({1.2, h}, {1.5, h}, p).is_empty());
  // Crossing segment ST: blocks rho = 0 and, on the far side, below 0.
  r = EdgeBlockedInterval({0.5, -0.1}, {0.5, 0.1}, p);
  EXPECT_NEAR(r.lo, -0.2, 1e-15);
  EXPECT_NEAR(r.hi, 0.2, 1e-15);
}

// theta = 0: curves on line ST covering x' in [0, (m + 1)^2 / (4 m)], m = 2 k rho.
TEST(EdgeBlockedInterval, DegenerateSliceIsExact) {
  const double k = 1.5;
  const SliceParams p = SliceParams::ForTheta(0.0, k);
  // A wall across line ST at x' = 2 (tau = 1 beyond T).
  const Interval r = EdgeBlockedInterval({2, -1}, {2, 1}, p);
  const double m = 3.0 + 2.0 * std::sqrt(2.0);  // (m + 1)^2 / (4 m) = 2.
  EXPECT_NEAR(r.lo, m / (2 * k), 1e-14);
  EXPECT_EQ(r.hi, kInf);
  EXPECT_NEAR((m + 1) * (m + 1) / (4 * m), 2.0, 1e-14);
  // Behind S: untouched at theta = 0, reached at theta = pi.
  EXPECT_TRUE(EdgeBlockedInterval({-1, -1}, {-1, 1}, p).is_empty());
  const Interval back =
      EdgeBlockedInterval({-1, -1}, {-1, 1}, SliceParams::ForTheta(kPi, k));
  EXPECT_NEAR(back.lo, m / (2 * k), 1e-14);
  // Crossing segment ST: every curve of the slice touches it.
  const Interval all = EdgeBlockedInterval({0.5, -1}, {0.5, 1}, p);
  EXPECT_EQ(all.lo, -kInf);
  EXPECT_EQ(all.hi, kInf);
}

TEST(MapSlice, ComplementsTheUnionOfTheEdges) {
  // Two horizontal edges above ST at theta = pi/2, k = 1.
  EdgeArrays e;
  e.AppendSegment({0.3, 0.1}, {0.6, 0.1});    // Blocks [0.2, 0.2381].
  e.AppendSegment({0.45, 0.3}, {0.55, 0.3});  // Blocks [0.6, 0.6030].
  SliceScratch scratch;
  const IntervalSet clear = MapSlice(e, SliceParams::ForTheta(kPi / 2, 1.0), &scratch);
  ASSERT_EQ(clear.size(), 3u);
  EXPECT_EQ(clear.intervals()[0].lo, 0.0);
  EXPECT_NEAR(clear.intervals()[0].hi, 0.2, 1e-15);
  EXPECT_NEAR(clear.intervals()[1].lo, 0.1 / (2 * 0.3 * 0.7), 1e-15);
  EXPECT_NEAR(clear.intervals()[1].hi, 0.6, 1e-15);
  EXPECT_NEAR(clear.intervals()[2].lo, 0.3 / (2 * 0.45 * 0.55), 1e-15);
  EXPECT_EQ(clear.intervals()[2].hi, 1.0);
  // The same edges below ST block nothing of theta = 3 pi / 2's rho >= 0.
  const IntervalSet below =
      MapSlice(e, SliceParams::ForTheta(3 * kPi / 2, 1.0), &scratch);
  EXPECT_EQ(below, IntervalSet::Unit());
}

}  // namespace
}  // namespace parapath
