// Unit tests of core/slice_kernel.h on hand-solvable cases. The kernel's
// agreement with an independent brute force, with the paper's formulas, and
// on degenerate geometry is in tests/reference/.

#include "core/slice_kernel.h"

#include <algorithm>
#include <array>
#include <bit>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <limits>
#include <numbers>
#include <random>
#include <vector>

#include "core/query_frame.h"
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

// Random edges in the frame: lone segments of many lengths, open chains and
// rings, denser as the seed grows (from a few edges, where most slices keep
// clear ranges, to a few hundred), and for every fourth seed walls meeting end
// to end and edges through S, through T and along ST.
EdgeArrays RandomFrameEdges(uint32_t seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> pos(-2.0, 3.0);
  std::uniform_real_distribution<double> len(-0.3, 0.3);
  EdgeArrays e;
  const int segments = 2 + 6 * static_cast<int>(seed);
  for (int i = 0; i < segments; ++i) {
    const Point2 a{pos(rng), pos(rng)};
    const double scale = (i % 3 == 0) ? 8.0 : 1.0;
    e.AppendSegment(a, {a.x + scale * len(rng), a.y + scale * len(rng)});
  }
  for (uint32_t c = 0; c < seed / 2; ++c) {
    std::vector<Point2> pts{{pos(rng), pos(rng)}};
    for (int i = 0; i < 6; ++i) {
      pts.push_back({pts.back().x + len(rng), pts.back().y + len(rng)});
    }
    if (c % 2 == 0) {
      e.AppendRing(pts);
    } else {
      e.AppendChain(pts);
    }
  }
  if (seed % 4 == 0) {
    e.AppendSegment({0.2, 0.3}, {0.4, 0.5});
    e.AppendSegment({0.4, 0.5}, {0.7, 0.2});
    e.AppendSegment({0.7, 0.2}, {0.4, 0.5});
    e.AppendSegment({-0.5, -0.5}, {0.5, 0.5});  // Through S.
    e.AppendSegment({1.0, -0.2}, {1.0, 0.2});   // Through T.
    e.AppendSegment({0.25, 0.0}, {0.75, 0.0});  // On ST.
  }
  return e;
}

// True when some end of the clear set lies strictly inside (0, 1): the slice
// tells wrong interval ends apart.
bool HasInteriorEnd(const IntervalSet& clear) {
  for (const Interval& i : clear.intervals()) {
    if ((i.lo > 0.0 && i.lo < 1.0) || (i.hi > 0.0 && i.hi < 1.0)) return true;
  }
  return false;
}

// The reference way of mapping a slice: every edge's interval on its own.
IntervalSet ClearSetOfEveryEdge(const EdgeArrays& e, const SliceParams& p) {
  ClearSetBuilder b;
  b.Reset();
  for (size_t i = 0; i < e.num_edges(); ++i) {
    const Segment2 s = e.edge(i);
    b.Add(EdgeBlockedInterval(s.a, s.b, p));
  }
  return b.ClearSet();
}

TEST(EdgeChains, WalksEveryEdgeOnceInItsOwnDirection) {
  const EdgeArrays e = RandomFrameEdges(7);
  const EdgeChains c = EdgeChains::Build(e);
  ASSERT_EQ(c.vertex.size(), c.link.size());
  std::vector<int> seen(e.num_edges(), 0);
  size_t links = 0;
  for (size_t j = 0; j + 1 < c.size(); ++j) {
    if (c.link[j] == 0) continue;
    ++links;
    const Point2 a{e.x[c.vertex[j]], e.y[c.vertex[j]]};
    const Point2 b{e.x[c.vertex[j + 1]], e.y[c.vertex[j + 1]]};
    // Find the edge with exactly these ends, in this direction.
    bool found = false;
    for (size_t i = 0; i < e.num_edges() && !found; ++i) {
      const Segment2 s = e.edge(i);
      if (seen[i] == 0 && s.a.x == a.x && s.a.y == a.y && s.b.x == b.x && s.b.y == b.y) {
        seen[i] = 1;
        found = true;
      }
    }
    EXPECT_TRUE(found) << "link " << j;
  }
  EXPECT_EQ(links, e.num_edges());
  EXPECT_EQ(c.link.back(), 0);
  // Rings and welded walls share vertices: fewer stream slots than 2 per edge.
  EXPECT_LT(c.size(), 2 * e.num_edges());
}

TEST(MapSlice, EqualsTheClearSetOfEveryEdgeBitForBit) {
  int interior = 0;
  for (uint32_t seed = 1; seed <= 20; ++seed) {
    const EdgeArrays e = RandomFrameEdges(seed);
    const SliceEdges se = SliceEdges::Build(e);
    EXPECT_EQ(se.num_edges, e.num_edges());
    SliceScratch scratch;
    for (uint32_t i = 0; i < 720; ++i) {
      const SliceParams p = SliceParams::ForIndex(i, 720, 1.0 + seed * 0.37);
      const IntervalSet clear = MapSlice(se, p, &scratch);
      EXPECT_TRUE(clear == ClearSetOfEveryEdge(e, p))
          << "seed " << seed << " slice " << i;
      interior += HasInteriorEnd(clear) ? 1 : 0;
    }
  }
  // Many slices (a quarter here) must have ends inside (0, 1), or the
  // comparison proves little.
  EXPECT_GT(interior, 20 * 720 / 5);
}

TEST(SliceEdges, BuildFromWorldEdgesIsTheLayoutOfTheFrameEdges) {
  // Build(world, chains, frame) transforms each vertex as it lays it out; it
  // must give bit for bit the layout of Build(frame.ToFrame(world), chains),
  // every edge exactly once, and the straight test of every edge.
  const Polygon2 workspace{{{-10, -10}, {10, -10}, {10, 10}, {-10, 10}}};
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> pos(-1.5, 2.5);
  int straight_clear = 0, straight_blocked = 0;
  for (uint32_t seed = 1; seed <= 40; ++seed) {
    const EdgeArrays world = RandomFrameEdges(seed);
    const EdgeChains chains = EdgeChains::Build(world);
    // Half the frames along the x axis (the seed-%-4 scenes' edges through S,
    // T and on ST stay so), half random.
    const Point2 start = seed % 2 == 0 ? Point2{0, 0} : Point2{pos(rng), pos(rng)};
    // Every third random frame is short, so that ST is often clear.
    const Point2 goal = seed % 2 == 0   ? Point2{1, 0}
                        : seed % 3 == 0 ? start + Point2{0.02, 0.01}
                                        : Point2{pos(rng), pos(rng)};
    const QueryFrame frame = QueryFrame::Create(start, goal, workspace);
    const EdgeArrays local = frame.ToFrame(world);
    const SliceEdges want = SliceEdges::Build(local, chains);
    const SliceEdges got = SliceEdges::Build(world, chains, frame);
    SCOPED_TRACE(seed);
    ASSERT_EQ(got.x.size(), want.x.size());
    for (size_t i = 0; i < got.x.size(); ++i) {
      ASSERT_EQ(std::bit_cast<uint64_t>(got.x[i]), std::bit_cast<uint64_t>(want.x[i]))
          << i;
      ASSERT_EQ(std::bit_cast<uint64_t>(got.y[i]), std::bit_cast<uint64_t>(want.y[i]))
          << i;
    }
    EXPECT_EQ(got.link, want.link);
    EXPECT_EQ(got.boxes, want.boxes);
    EXPECT_EQ(got.chain_pairs, want.chain_pairs);
    EXPECT_EQ(got.seg_begin, want.seg_begin);
    EXPECT_EQ(got.seg_pairs, want.seg_pairs);
    EXPECT_EQ(got.num_edges, local.num_edges());
    // Every edge once: the linked pairs, as segments, are the frame's edges.
    std::vector<std::array<double, 4>> pairs, edges;
    for (size_t j = 0; j < got.link.size(); ++j) {
      if (got.link[j] == 0) continue;
      const size_t k = got.far_end(j);
      pairs.push_back({got.x[j], got.y[j], got.x[k], got.y[k]});
    }
    for (size_t i = 0; i < local.num_edges(); ++i) {
      const Segment2 e = local.edge(i);
      edges.push_back({e.a.x, e.a.y, e.b.x, e.b.y});
    }
    std::sort(pairs.begin(), pairs.end());
    std::sort(edges.begin(), edges.end());
    EXPECT_EQ(pairs, edges);
    bool clear = true;
    for (size_t i = 0; i < local.num_edges(); ++i) {
      clear = clear && !SegmentsIntersect({{0.0, 0.0}, {1.0, 0.0}}, local.edge(i));
    }
    EXPECT_EQ(got.StraightClear(), clear);
    (clear ? straight_clear : straight_blocked) += 1;
  }
  EXPECT_GT(straight_clear, 3);
  EXPECT_GT(straight_blocked, 3);
}

TEST(MapSlice, ScalarAndVectorCodeAgreeBitForBit) {
  using internal::KernelIsa;
  for (const KernelIsa isa : {KernelIsa::kAvx2, KernelIsa::kAvx512}) {
    SCOPED_TRACE(isa == KernelIsa::kAvx2 ? "AVX2" : "AVX-512");
    if (!internal::KernelIsaSupported(isa)) {
      std::printf("this CPU lacks %s: not compared\n",
                  isa == KernelIsa::kAvx2 ? "AVX2" : "AVX-512");
      continue;
    }
    int interior = 0;
    for (uint32_t seed = 1; seed <= 20; ++seed) {
      const SliceEdges se = SliceEdges::Build(RandomFrameEdges(seed));
      SliceScratch a;
      SliceScratch b;
      for (uint32_t i = 0; i < 720; ++i) {
        const SliceParams p = SliceParams::ForIndex(i, 720, 1.0 + seed * 0.37);
        const IntervalSet scalar = internal::MapSliceWith(KernelIsa::kScalar, se, p, &a);
        EXPECT_TRUE(scalar == internal::MapSliceWith(isa, se, p, &b))
            << "seed " << seed << " slice " << i;
        interior += HasInteriorEnd(scalar) ? 1 : 0;
      }
    }
    EXPECT_GT(interior, 20 * 720 / 5);
  }
}

}  // namespace
}  // namespace parapath
