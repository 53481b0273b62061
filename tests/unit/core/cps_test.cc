// Tests of core/cps.h: fullness, clear fraction, rasterisation and equality
// of a Control Point Space built by hand.

#include "core/cps.h"

#include <cmath>
#include <cstdint>
#include <numbers>
#include <vector>

#include "absl/strings/str_cat.h"
#include "core/interval_set.h"
#include "core/query_frame.h"
#include "gtest/gtest.h"

namespace parapath {
namespace {

QueryFrame Frame() {
  return QueryFrame::Create({1, 1}, {3, 1},
                            Polygon2{{{0, 0}, {10, 0}, {10, 10}, {0, 10}}});
}

IntervalSet Set(std::vector<Interval> v) { return IntervalSet::UnionOf(&v); }

double Theta(uint32_t k, uint32_t n) { return 2 * std::numbers::pi * k / n; }

// N slices with the given clear sets, theta_k = 2 pi k / N.
Cps Make(const std::vector<IntervalSet>& clear) {
  std::vector<CpsSlice> slices;
  const auto n = static_cast<uint32_t>(clear.size());
  for (uint32_t k = 0; k < n; ++k) slices.push_back({Theta(k, n), clear[k]});
  return Cps(Frame(), slices, /*straight_clear=*/false);
}

TEST(Cps, ThetaSlicesAndFrame) {
  const Cps cps = Make({IntervalSet::Unit(), IntervalSet::Empty(), IntervalSet::Unit()});
  EXPECT_EQ(cps.theta_slices(), 3u);
  EXPECT_EQ(cps.frame().start(), (Point2{1, 1}));
  EXPECT_EQ(cps.frame().goal(), (Point2{3, 1}));
  EXPECT_DOUBLE_EQ(cps.slices()[1].theta, 2 * std::numbers::pi / 3);
}

TEST(Cps, IsFullOnlyWhenNoSliceHasClearRho) {
  EXPECT_TRUE(Make({IntervalSet::Empty(), IntervalSet::Empty()}).IsFull());
  EXPECT_TRUE(Make({}).IsFull()) << "no slices: nothing clear";
  EXPECT_FALSE(Make({IntervalSet::Empty(), Set({{0.5, 0.6}})}).IsFull());
  EXPECT_FALSE(Make({IntervalSet::Unit()}).IsFull());
  // A zero-length clear component still counts as clear.
  EXPECT_FALSE(Make({IntervalSet::Empty(), Set({{0.5, 0.5}})}).IsFull());
}

TEST(Cps, ClearFractionIsTheMeanClearMeasure) {
  struct Case {
    const char* name;
    std::vector<IntervalSet> clear;
    double fraction;
  };
  const Case cases[] = {
      {"all clear", {IntervalSet::Unit(), IntervalSet::Unit()}, 1.0},
      {"all blocked",
       {IntervalSet::Empty(), IntervalSet::Empty(), IntervalSet::Empty()},
       0.0},
      {"half the slices", {IntervalSet::Unit(), IntervalSet::Empty()}, 0.5},
      {"mixed",
       {Set({{0.0, 0.25}}), Set({{0.5, 1.0}}), Set({{0.1, 0.2}, {0.3, 0.4}}),
        IntervalSet::Empty()},
       (0.25 + 0.5 + 0.2 + 0.0) / 4},
      {"no slices", {}, 0.0},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.name);
    EXPECT_NEAR(Make(c.clear).ClearFraction(), c.fraction, 1e-15);
  }
}

TEST(Cps, RasterDimensionsAndCellCentres) {
  // Slice 0: clear (0.2, 0.45); slice 1: clear everywhere; slice 2: nothing;
  // slice 3: clear (0, 0.5) and (0.5, 1) (a single blocked rho at 0.5).
  const Cps cps = Make({Set({{0.2, 0.45}}), IntervalSet::Unit(), IntervalSet::Empty(),
                        Set({{0.5, 0.5}}).ComplementInUnit()});
  ASSERT_EQ(cps.slices()[3].clear.size(), 2u);
  const uint32_t rho_cells = 10;
  const CpsRaster r = cps.Raster(rho_cells);
  EXPECT_EQ(r.theta_cells, 4u);
  EXPECT_EQ(r.rho_cells, rho_cells);
  ASSERT_EQ(r.clear.size(), 40u);
  auto cell = [&](uint32_t i, uint32_t j) { return r.clear[i * rho_cells + j]; };
  // Cell j has its centre at (j + 0.5) / 10.
  for (uint32_t j = 0; j < rho_cells; ++j) {
    SCOPED_TRACE(j);
    const double centre = (j + 0.5) / rho_cells;
    EXPECT_EQ(cell(0, j), (centre > 0.2 && centre < 0.45) ? 1 : 0);
    EXPECT_EQ(cell(1, j), 1);
    EXPECT_EQ(cell(2, j), 0);
    EXPECT_EQ(cell(3, j), 1);
  }
}

TEST(Cps, RasterCentreOnABlockedEndIsBlocked) {
  // Clear components are open at their blocked ends: with 4 cells the centres
  // are 0.125, 0.375, 0.625, 0.875.
  struct Case {
    const char* name;
    IntervalSet clear;
    std::vector<uint8_t> cells;
  };
  const Case cases[] = {
      {"ends exactly on two centres", Set({{0.375, 0.875}}), {0, 0, 1, 0}},
      {"just around a centre", Set({{0.3749, 0.3751}}), {0, 1, 0, 0}},
      {"a clear point on a centre", Set({{0.625, 0.625}}), {0, 0, 0, 0}},
      {"blocked point on a centre",
       Set({{0.375, 0.375}}).ComplementInUnit(),
       {1, 0, 1, 1}},
      {"everything", IntervalSet::Unit(), {1, 1, 1, 1}},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.name);
    const CpsRaster r = Make({c.clear}).Raster(4);
    ASSERT_EQ(r.clear.size(), 4u);
    for (size_t j = 0; j < 4; ++j) EXPECT_EQ(r.clear[j], c.cells[j]) << "cell " << j;
  }
}

TEST(Cps, RasterOfOneCell) {
  EXPECT_EQ(Make({Set({{0.4, 0.6}})}).Raster(1).clear, std::vector<uint8_t>{1});
  EXPECT_EQ(Make({Set({{0.0, 0.5}})}).Raster(1).clear, std::vector<uint8_t>{0});
}

TEST(Cps, RasterMatchesIntervalMembershipOnRandomSets) {
  // The raster cell is clear iff its centre lies strictly inside a clear
  // component; checked against the components directly.
  std::vector<IntervalSet> slices;
  uint64_t state = 12345;
  auto next = [&] {
    state = state * 6364136223846793005ULL + 1442695040888963407ULL;
    return static_cast<double>(state >> 11) / static_cast<double>(1ULL << 53);
  };
  for (int k = 0; k < 36; ++k) {
    std::vector<Interval> blocked;
    for (int i = 0; i < 4; ++i) {
      const double a = next(), w = 0.2 * next();
      blocked.push_back({a, a + w});
    }
    slices.push_back(IntervalSet::UnionOf(&blocked).ComplementInUnit());
  }
  const Cps cps = Make(slices);
  const uint32_t rho_cells = 97;
  const CpsRaster r = cps.Raster(rho_cells);
  for (uint32_t i = 0; i < 36; ++i) {
    for (uint32_t j = 0; j < rho_cells; ++j) {
      const double centre = (j + 0.5) / rho_cells;
      bool inside = false;
      for (const Interval& iv : slices[i].intervals()) {
        inside = inside || (iv.lo < centre && centre < iv.hi);
      }
      ASSERT_EQ(r.clear[i * rho_cells + j], inside ? 1 : 0) << i << " " << j;
    }
  }
}

TEST(Cps, EqualityComparesThetasAndClearSets) {
  const std::vector<IntervalSet> base = {Set({{0.1, 0.2}}), IntervalSet::Unit()};
  const Cps a = Make(base);
  EXPECT_TRUE(a == Make(base));
  EXPECT_FALSE(a == Make({Set({{0.1, 0.2}}), Set({{0.0, 0.999}})}))
      << "different clear set";
  EXPECT_FALSE(a == Make({Set({{0.1, 0.2 + 1e-16}}), IntervalSet::Unit()})) << "exact";
  EXPECT_FALSE(a == Make({Set({{0.1, 0.2}})})) << "different slice count";
  std::vector<CpsSlice> shifted = a.slices();
  shifted[1].theta += 1e-12;
  EXPECT_FALSE(a == Cps(Frame(), shifted, false)) << "different theta";
  EXPECT_TRUE(Make({}) == Make({}));
}

TEST(Cps, StraightClearIsKeptAndCompared) {
  const std::vector<CpsSlice> slices = {{0.0, IntervalSet::Unit()}};
  EXPECT_TRUE(Cps(Frame(), slices, true).straight_clear());
  EXPECT_FALSE(Cps(Frame(), slices, false).straight_clear());
  EXPECT_FALSE(Cps(Frame(), slices, true) == Cps(Frame(), slices, false));
}

}  // namespace
}  // namespace parapath
