// The bound from the obstacles crossing ST (core/blocker_bound.h) never
// exceeds a candidate's length, checked against the full CPS (CpsMapper, every
// slice with every edge) on seeded scenes with an obstacle across ST: star
// polygons (rings joined by vertex index) and the same drawn as loose walls
// in both directions (joined by their coordinates only), with and without a
// robot radius's octagons.

#include "core/blocker_bound.h"

#include <cmath>
#include <numbers>
#include <random>
#include <vector>

#include "core/cps_mapper.h"
#include "core/path_selection.h"
#include "core/query_frame.h"
#include "core/robot_offset.h"
#include "core/scene.h"
#include "core/shortest_merge.h"
#include "gtest/gtest.h"

namespace parapath {
namespace {

constexpr double kPi = std::numbers::pi;

std::vector<Point2> Star(std::mt19937& rng, Point2 c, double r, int n) {
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  std::vector<Point2> ring;
  const double phase = 2 * kPi * unit(rng);
  for (int i = 0; i < n; ++i) {
    const double a = phase + 2 * kPi * (i + 0.1 + 0.8 * unit(rng)) / n;
    const double rr = r * (0.4 + 0.6 * unit(rng));
    ring.push_back({c.x + rr * std::cos(a), c.y + rr * std::sin(a)});
  }
  return ring;
}

TEST(BlockerBound, NeverAboveACandidate) {
  std::mt19937 rng(31);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  int informative = 0;
  int full_slices = 0;
  int checked = 0;
  for (int trial = 0; trial < 120; ++trial) {
    const Point2 s{-5.0 - 3 * unit(rng), 4 * unit(rng) - 2};
    const Point2 t{5.0 + 3 * unit(rng), 4 * unit(rng) - 2};
    EdgeArrays edges;
    edges.AppendRing({{-12, -10}, {12, -10}, {12, 10}, {-12, 10}});
    const Point2 mid = 0.5 * (s + t);
    const std::vector<Point2> ring = Star(rng, mid, 0.5 + 4 * unit(rng), 3 + trial % 9);
    const bool loose = trial % 2 == 1;
    if (loose) {
      // Walls in both directions, as OMPL's worlds come.
      for (size_t i = 0; i < ring.size(); ++i) {
        edges.AppendSegment(ring[i], ring[(i + 1) % ring.size()]);
        edges.AppendSegment(ring[(i + 1) % ring.size()], ring[i]);
      }
    } else {
      edges.AppendRing(ring);
    }
    for (int i = 0; i < 3; ++i) {
      edges.AppendRing(Star(rng, {20 * unit(rng) - 10, 16 * unit(rng) - 8}, 1.5, 5));
    }
    if (trial % 3 == 2) edges = GrowEdges(edges, 0.05);
    const QueryFrame frame = QueryFrame::WithRStar(s, t, 16.0);
    std::vector<uint32_t> all(edges.num_edges());
    for (uint32_t i = 0; i < all.size(); ++i) all[i] = i;
    BlockerBound bound(edges, all, frame);
    const uint32_t n = 180;
    const QuerySlices slices(edges, frame, n);
    SliceScratch scratch;
    const double magnitude = 20.0 + 32.0;
    for (uint32_t k = 1; k < n; ++k) {
      if (2 * k == n) continue;
      const CpsSlice slice = slices.Map(k, &scratch);
      const double lb = bound.LowerBound(slices.theta(k), slices.sin(k), slices.cos(k),
                                         kUnbounded, magnitude);
      if (lb == kUnbounded) ++full_slices;
      if (lb > frame.length()) ++informative;
      for (const Interval& iv : slice.clear.intervals()) {
        double rho = 0.0;
        if (!ShortestCandidateRho(iv, slices.straight_clear(), &rho)) continue;
        ++checked;
        EXPECT_LT(lb, CandidateLength(frame, slice.theta, rho))
            << "trial " << trial << " slice " << k << " rho " << rho;
      }
    }
  }
  std::printf(
      "%d candidates checked; the bound was above |L| in %d slices, infinite in %d\n",
      checked, informative, full_slices);
  EXPECT_GT(checked, 1000);
  EXPECT_GT(informative, 1000);
  EXPECT_GT(full_slices, 100);
}

}  // namespace
}  // namespace parapath
