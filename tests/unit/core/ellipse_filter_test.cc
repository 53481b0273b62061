// The edges that meet an ellipse (core/ellipse_filter.h): DistanceSum against
// dense sampling with a golden-section refinement written here, and the two
// filters never drop an edge with a point inside the ellipse.

#include "core/ellipse_filter.h"

#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

#include "core/edge_index.h"
#include "core/scene.h"
#include "gtest/gtest.h"

namespace parapath {
namespace {

double SumAt(Point2 p, Point2 s, Point2 t) {
  return std::hypot(p.x - s.x, p.y - s.y) + std::hypot(p.x - t.x, p.y - t.y);
}

// min over the segment of |PS| + |PT| by sampling, then golden-section
// search around the best sample (the function is convex along the segment).
double SampledSum(const Segment2& e, Point2 s, Point2 t) {
  auto at = [&](double u) { return SumAt(e.a + u * (e.b - e.a), s, t); };
  constexpr int kSamples = 2000;
  int best = 0;
  for (int i = 1; i <= kSamples; ++i) {
    if (at(static_cast<double>(i) / kSamples) < at(static_cast<double>(best) / kSamples))
      best = i;
  }
  double lo = std::max(0.0, (best - 1.0) / kSamples);
  double hi = std::min(1.0, (best + 1.0) / kSamples);
  for (int i = 0; i < 200; ++i) {
    const double m1 = lo + (hi - lo) / 3.0;
    const double m2 = hi - (hi - lo) / 3.0;
    (at(m1) < at(m2) ? hi : lo) = at(m1) < at(m2) ? m2 : m1;
  }
  return std::min({at(0.0), at(1.0), at(0.5 * (lo + hi))});
}

TEST(EllipseFilter, DistanceSumIsTheLeastSumOverTheSegment) {
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> c(-10.0, 10.0);
  for (int trial = 0; trial < 5000; ++trial) {
    const Point2 s{c(rng), c(rng)};
    const Point2 t{c(rng), c(rng)};
    Segment2 e{{c(rng), c(rng)}, {c(rng), c(rng)}};
    if (trial % 5 == 0) e.b = e.a + 0.01 * (e.b - e.a);              // Short.
    if (trial % 7 == 0) e = {s + 0.3 * (t - s), s + 1.7 * (t - s)};  // On ST's line.
    if (trial % 11 == 0) e = {{c(rng), c(rng)}, s};                  // Through S.
    const double exact = DistanceSum(e, s, t);
    const double sampled = SampledSum(e, s, t);
    EXPECT_NEAR(exact, sampled, 1e-9 * (1.0 + sampled)) << trial;
    EXPECT_GE(exact, std::hypot(t.x - s.x, t.y - s.y) * (1.0 - 1e-15));
  }
}

TEST(EllipseFilter, NoEdgeWithAPointInsideIsDropped) {
  std::mt19937 rng(6);
  std::uniform_real_distribution<double> c(-10.0, 10.0);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  for (int trial = 0; trial < 200; ++trial) {
    EdgeArrays edges;
    for (int i = 0; i < 300; ++i) {
      const Point2 a{c(rng), c(rng)};
      edges.AppendSegment(a, {a.x + 0.1 * c(rng), a.y + 0.1 * c(rng)});
    }
    const Point2 s{c(rng), c(rng)};
    const Point2 t{c(rng), c(rng)};
    const double length =
        std::hypot(t.x - s.x, t.y - s.y) * (1.0 + 0.5 * unit(rng) * unit(rng));
    std::vector<uint32_t> kept;
    EdgesMeetingEllipse(edges, s, t, length, &kept);
    EllipseEdgeFilter filter(edges, s, t);
    std::vector<uint32_t> selected;
    filter.Select(length, &selected);
    EXPECT_GE(filter.CountCandidates(length), selected.size());
    for (size_t i = 0; i < edges.num_edges(); ++i) {
      const bool inside = SampledSum(edges.edge(i), s, t) <= length * (1.0 - 1e-9);
      const bool outside = SampledSum(edges.edge(i), s, t) > length * (1.0 + 1e-6);
      const bool in_kept = std::binary_search(kept.begin(), kept.end(), i);
      const bool in_selected = std::binary_search(selected.begin(), selected.end(), i);
      if (inside) {
        EXPECT_TRUE(in_kept) << "edge " << i;
        EXPECT_TRUE(in_selected) << "edge " << i;
      }
      if (outside) {
        EXPECT_FALSE(in_kept) << "edge " << i;
        EXPECT_FALSE(in_selected) << "edge " << i;
      }
    }
  }
}

// With an index (EdgeArrays::has_index) the filters ask it instead of reading
// every edge: the same edges, in the same order, as the scan of a copy that
// has no index, on scenes of every size and lengths from |ST| to far beyond.
TEST(EllipseFilter, TheIndexGivesTheScansEdges) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  size_t compared = 0;
  size_t kept_total = 0;
  for (int trial = 0; trial < 120; ++trial) {
    const double extent = trial % 3 == 0 ? 1e3 : 20.0;
    std::uniform_real_distribution<double> c(-extent, extent);
    EdgeArrays indexed;
    const int n = 50 + static_cast<int>(unit(rng) * 4000);
    for (int i = 0; i < n; ++i) {
      const Point2 a{c(rng), c(rng)};
      const double reach = trial % 5 == 0 ? 0.3 * extent : 0.02 * extent;
      indexed.AppendSegment(
          a, {a.x + reach * (2 * unit(rng) - 1), a.y + reach * (2 * unit(rng) - 1)});
    }
    indexed.index = EdgeIndex::Build(indexed);
    ASSERT_TRUE(indexed.has_index());
    EdgeArrays plain = indexed;
    plain.index = EdgeIndex{};
    ASSERT_FALSE(plain.has_index());
    const Point2 s{c(rng), c(rng)};
    const Point2 t = trial % 7 == 0 ? s : Point2{s.x + 0.2 * c(rng), s.y + 0.2 * c(rng)};
    EllipseEdgeFilter with_index(indexed, s, t);
    EllipseEdgeFilter by_scan(plain, s, t);
    for (const double grow : {1.0, 1.001, 1.05, 1.3, 2.0, 10.0}) {
      const double length =
          std::hypot(t.x - s.x, t.y - s.y) * grow + 1e-3 * extent * (grow - 1);
      std::vector<uint32_t> a;
      std::vector<uint32_t> b;
      EdgesMeetingEllipse(indexed, s, t, length, &a);
      EdgesMeetingEllipse(plain, s, t, length, &b);
      EXPECT_EQ(a, b) << "trial " << trial << " length " << length;
      std::vector<uint32_t> x;
      std::vector<uint32_t> y;
      with_index.Select(length, &x);
      by_scan.Select(length, &y);
      EXPECT_EQ(x, y) << "trial " << trial << " length " << length;
      EXPECT_EQ(x, b);
      EXPECT_GE(with_index.CountCandidates(length), x.size());
      ++compared;
      kept_total += x.size();
    }
  }
  EXPECT_EQ(compared, 720u);
  EXPECT_GT(kept_total, 10000u);  // Not only empty selections.
}

}  // namespace
}  // namespace parapath
