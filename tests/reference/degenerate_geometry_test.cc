// Proves that the kernel stays exact on the geometry where closed forms are
// most fragile, by comparing every slice with the brute-force reference
// (brute_force_mapper.h; 1e-6 in rho, the same number of clear intervals) and,
// where the answer is easy to derive by hand, with that answer (1e-12):
//   - an edge parallel to ST, an edge parallel to d(theta_k) of one slice;
//   - a vertex exactly on line ST beyond T, before S, and between S and T;
//   - walls collinear with ST beyond T (or before S), walls touching the
//     workspace boundary, slivers 1e-9 wide, 2,000-gons (regular and star);
//   - theta = 0 and theta = pi exactly (N = 36: indices 0 and 18) in every
//     case, slices next to them at the largest N, and a sweep of every slice of
//     many random scenes.
// Every clear set produced anywhere in this file, by the kernel or the
// reference, must be well formed: every end finite and in [0, 1], intervals
// sorted and disjoint (no NaN anywhere).
//
// Frame of the hand-made cases: S = (0, 0), T = (4, 0), workspace the square
// [-10, 10]^2, so C = (2, 0), R* = |(-10, 10) - C| = sqrt(244), |L| = 4 and
// k = 2 R* / |L| = sqrt(244) / 2. In the normalised frame x' = x / 4, y' = y / 4.
//
// Hand formulas used below.
//  * theta = pi / 2: s = x', rho = y' / (2 k s (1 - s)).
//  * theta = 0: the curve is x'(s) = s + m s (1 - s) on line ST, m = 2 k rho;
//    its largest x' is 1 for m <= 1 and (m + 1)^2 / (4 m) for m >= 1 (at
//    s = (m + 1) / (2 m)). It reaches x' = 1 + tau (tau > 0) exactly when
//    m >= 1 + 2 tau + 2 sqrt(tau (1 + tau)), so a point of line ST at distance
//    tau |L| beyond T blocks rho >= ReachRho(tau) = that m / (2 k). theta = pi
//    is the mirror image (points before S).

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <numbers>
#include <string>
#include <utility>
#include <vector>

#include "core/cps.h"
#include "core/cps_mapper.h"
#include "core/geometry.h"
#include "core/interval_set.h"
#include "core/query_frame.h"
#include "core/scene.h"
#include "core/scene_validation.h"
#include "core/slice_kernel.h"
#include "core/thread_pool.h"
#include "gtest/gtest.h"
#include "tests/reference/brute_force_mapper.h"
#include "tests/reference/kernel_slices.h"
#include "tests/reference/random_scene.h"

namespace parapath::reference {
namespace {

constexpr uint32_t kSlices = 36;
constexpr double kReferenceTol = 1e-6;
constexpr double kHandTol = 1e-12;
const double kK = std::sqrt(244.0) / 2.0;  // k of the hand-made frame.

double ReachRho(double tau) {
  return (1.0 + 2.0 * tau + 2.0 * std::sqrt(tau * (1.0 + tau))) / (2.0 * kK);
}

struct Case {
  std::string name;
  std::vector<Polygon2> obstacles;
  std::vector<Polyline2> walls;
  Polygon2 workspace{{{-10, -10}, {10, -10}, {10, 10}, {-10, 10}}};
  Point2 start{0, 0};
  Point2 goal{4, 0};
};

// A case in the hand-made frame.
Case MakeCase(std::string name, std::vector<Polygon2> obstacles = {},
              std::vector<Polyline2> walls = {}) {
  Case c;
  c.name = std::move(name);
  c.obstacles = std::move(obstacles);
  c.walls = std::move(walls);
  return c;
}

// The same case turned by 0.7 rad about (1, 1) and moved by (13, -7): no
// coordinate is special any more.
Case Moved(const Case& c) {
  auto f = [](Point2 p) {
    const double cs = std::cos(0.7);
    const double sn = std::sin(0.7);
    const double x = p.x - 1;
    const double y = p.y - 1;
    return Point2{1 + cs * x - sn * y + 13, 1 + sn * x + cs * y - 7};
  };
  Case m = c;
  m.name += " (moved)";
  for (Point2& p : m.workspace.points) p = f(p);
  for (Polygon2& o : m.obstacles) {
    for (Point2& p : o.points) p = f(p);
  }
  for (Polyline2& w : m.walls) {
    for (Point2& p : w.points) p = f(p);
  }
  m.start = f(m.start);
  m.goal = f(m.goal);
  return m;
}

Scene Build(const Case& c) { return Scene::Build(c.workspace, c.obstacles, c.walls); }

// Kernel against reference on every slice; every set well formed. Returns the
// kernel's clear sets.
std::vector<IntervalSet> CheckAgainstReference(const Case& c, uint32_t n = kSlices) {
  SCOPED_TRACE(c.name);
  EXPECT_TRUE(ValidateScene(c.workspace, c.obstacles, c.walls).ok());
  const Scene scene = Build(c);
  EXPECT_TRUE(ValidateEndpoint(scene, c.start, "start", 0.0).ok());
  EXPECT_TRUE(ValidateEndpoint(scene, c.goal, "goal", 0.0).ok());
  const std::vector<IntervalSet> kernel = KernelClearSets(scene, c.start, c.goal, n);
  const BruteForceMapper brute(c.start, c.goal, scene);
  for (uint32_t i = 0; i < n; ++i) {
    SCOPED_TRACE(testing::Message() << "slice " << i);
    const std::vector<Interval> r = brute.ClearIntervals(i, n);
    EXPECT_TRUE(WellFormedClearSet(kernel[i].intervals()));
    EXPECT_TRUE(WellFormedClearSet(r));
    EXPECT_TRUE(IntervalsAgree(kernel[i].intervals(), r, kReferenceTol));
  }
  return kernel;
}

void ExpectHand(const IntervalSet& kernel, const std::vector<Interval>& expected) {
  EXPECT_TRUE(IntervalsAgree(kernel.intervals(), expected, kHandTol));
}

TEST(DegenerateGeometry, EdgeParallelToStMatchesReferenceAndHandValues) {
  Case c = MakeCase("wall and rectangle sides parallel to ST");
  c.walls = {Polyline2{{{1, 1}, {3, 1}}}};
  c.obstacles = {Polygon2{{{0.5, -2}, {3.5, -2}, {3.5, -1.5}, {0.5, -1.5}}}};
  const std::vector<IntervalSet> kernel = CheckAgainstReference(c);
  // theta = pi / 2 (slice 9): the wall (y' = 1/4, s in [1/4, 3/4]) blocks
  // rho in [1 / (2k), 2 / (3k)] (f = y' / (s (1 - s)) from 1 at s = 1/2 to 4/3
  // at the ends); the workspace's top (y' = 5/2) blocks rho >= 5 / k.
  ExpectHand(kernel[9], {{0, 1 / (2 * kK)}, {2 / (3 * kK), 5 / kK}});
  // theta = 3 pi / 2 (slice 27): the rectangle (y' in [-1/2, -3/8], s in
  // [1/8, 7/8]) blocks [(3/8) * 4 / (2k), (1/2) / (7/64) / (2k)]
  // = [3 / (4k), 16 / (7k)]; the workspace's bottom blocks rho >= 5 / k.
  ExpectHand(kernel[27], {{0, 3 / (4 * kK)}, {16 / (7 * kK), 5 / kK}});
  // theta = 0: neither crosses line ST; only the workspace side x = 10
  // (x' = 5/2, tau = 3/2) limits the overshoot.
  ExpectHand(kernel[0], {{0, ReachRho(1.5)}});
  ExpectHand(kernel[18], {{0, ReachRho(2.5)}});
  CheckAgainstReference(Moved(c));
}

TEST(DegenerateGeometry, EdgeParallelToDirectionBlocksTheVertexContactRange) {
  for (uint32_t m : {2u, 5u, 9u, 13u, 23u, 30u, 34u}) {
    const Case base = MakeCase("base");
    const BruteForceMapper frame_only(base.start, base.goal, Build(base));
    const Point2 d = frame_only.Direction(m, kSlices);
    // From (1.5, 0) + 0.05 d to (1.5, 0) + 0.15 d: every point has s = 3/8, and
    // u from 0.05 to 0.15, so the edge blocks exactly
    // rho in [0.05, 0.15] / (2 (3/8) (5/8)) in slice m.
    Case c = MakeCase("edge along d of slice " + std::to_string(m));
    c.walls = {
        Polyline2{{{1.5 + 0.05 * d.x, 0.05 * d.y}, {1.5 + 0.15 * d.x, 0.15 * d.y}}}};
    SCOPED_TRACE(c.name);
    const std::vector<IntervalSet> kernel = CheckAgainstReference(c);
    const std::vector<Interval>& k = kernel[m].intervals();
    ASSERT_EQ(k.size(), 2u) << FormatIntervals(k);
    const double denom = 2 * (3.0 / 8) * (5.0 / 8);
    EXPECT_EQ(k[0].lo, 0.0);
    EXPECT_NEAR(k[0].hi, 0.05 / denom, kHandTol);
    EXPECT_NEAR(k[1].lo, 0.15 / denom, kHandTol);
    CheckAgainstReference(Moved(c));
  }
}

TEST(DegenerateGeometry, VertexOnLineStBeyondTOrBeforeSBlocksOnlyTheOvershoot) {
  {
    Case c = MakeCase("vertex on line ST beyond T");
    c.obstacles = {Polygon2{{{6, 0}, {7, 1.5}, {5, 1.5}}}};
    const std::vector<IntervalSet> kernel = CheckAgainstReference(c);
    // x' = 3/2: tau = 1/2 beyond T. theta = pi only meets the workspace side.
    ExpectHand(kernel[0], {{0, ReachRho(0.5)}});
    ExpectHand(kernel[18], {{0, ReachRho(2.5)}});
  }
  {
    Case c = MakeCase("vertex on line ST before S");
    c.obstacles = {Polygon2{{{-2, 0}, {-1, 1.5}, {-3, 1.5}}}};
    const std::vector<IntervalSet> kernel = CheckAgainstReference(c);
    // x' = -1/2: tau = 1/2 before S.
    ExpectHand(kernel[0], {{0, ReachRho(1.5)}});
    ExpectHand(kernel[18], {{0, ReachRho(0.5)}});
  }
}

// A vertex of an obstacle on the segment ST (or a wall lying on it) touches the
// straight curve rho = 0, which is the same curve in every slice, so rho = 0 is
// blocked in every slice. The CPS says so once (Cps::straight_clear, false);
// a slice whose only contact at rho = 0 is that touch keeps a clear interval
// starting at 0, open there (cps.h). No end is ever -0.
TEST(DegenerateGeometry, VertexOnSegmentStBlocksRhoZeroInEverySlice) {
  Case vertex = MakeCase("vertex on segment ST, obstacle above");
  vertex.obstacles = {Polygon2{{{2, 0}, {3, 1.5}, {1, 1.5}}}};
  Case wall = MakeCase("wall lying on segment ST");
  wall.walls = {Polyline2{{{1, 0}, {3, 0}}}};
  Case free = MakeCase("obstacle above, clear of ST");
  free.obstacles = {Polygon2{{{2, 0.1}, {3, 1.5}, {1, 1.5}}}};
  for (const Case& c : {vertex, wall, free}) {
    SCOPED_TRACE(c.name);
    const std::vector<IntervalSet> kernel = CheckAgainstReference(c);
    for (uint32_t i = 0; i < kSlices; ++i) {
      for (const Interval& iv : kernel[i].intervals()) {
        EXPECT_FALSE(std::signbit(iv.lo)) << "slice " << i << ": " << iv.lo;
      }
    }
    const Scene scene = Build(c);
    const QueryFrame frame = QueryFrame::Create(c.start, c.goal, scene.workspace());
    CpsMapperOptions options;
    options.theta_slices = kSlices;
    absl::StatusOr<Cps> cps = CpsMapper(nullptr).Map(scene.edges(), frame, options);
    ASSERT_TRUE(cps.ok()) << cps.status();
    const bool touches = c.name != free.name;
    EXPECT_EQ(cps->straight_clear(), !touches);
    if (!touches) continue;
    // theta = 0 and pi: the contact is inside [0, 1] on line ST, so every
    // curve of those slices touches it.
    EXPECT_TRUE(kernel[0].empty());
    EXPECT_TRUE(kernel[18].empty());
  }
}

TEST(DegenerateGeometry, WallsCollinearWithStBlockOnlyTheDegenerateSlice) {
  const Case base = MakeCase("no wall");
  const std::vector<IntervalSet> plain = CheckAgainstReference(base);
  struct Row {
    Case c;
    uint32_t slice;  // The one slice it may change.
    double tau;      // Its distance beyond T (slice 0) or before S (slice 18).
  };
  Case beyond = MakeCase("wall on line ST beyond T");
  beyond.walls = {Polyline2{{{5, 0}, {7, 0}}}};
  Case before = MakeCase("wall on line ST before S");
  before.walls = {Polyline2{{{-3, 0}, {-1, 0}}}};
  Case chain = MakeCase("two-segment wall on line ST beyond T");
  chain.walls = {Polyline2{{{4.5, 0}, {6, 0}, {9, 0}}}};
  for (const Row& row :
       {Row{beyond, 0, 0.25}, Row{before, 18, 0.25}, Row{chain, 0, 0.125}}) {
    SCOPED_TRACE(row.c.name);
    const std::vector<IntervalSet> kernel = CheckAgainstReference(row.c);
    ExpectHand(kernel[row.slice], {{0, ReachRho(row.tau)}});
    for (uint32_t i = 0; i < kSlices; ++i) {
      if (i != row.slice) {
        EXPECT_TRUE(kernel[i] == plain[i]) << "slice " << i;
      }
    }
  }
}

TEST(DegenerateGeometry, WallsTouchingTheWorkspaceBoundaryMatchReference) {
  Case c = MakeCase("walls touching the workspace boundary");
  c.walls = {Polyline2{{{3, 10}, {3, 4}}},                // From inside the top side.
             Polyline2{{{-10, -5}, {-4, -2}, {-4, -6}}},  // From the left side.
             Polyline2{{{10, 10}, {6, 6}}},               // From a corner.
             Polyline2{{{10, -10}, {10, -3}}}};           // Along the right side.
  CheckAgainstReference(c);
  CheckAgainstReference(Moved(c));
  // On line ST, from the right side. Only in exact coordinates: moved, the
  // wall is rounded ~1e-15 |L| off line ST, where theta = 0's exact answer
  // jumps (the kernel then rightly finds it missed, the reference's 1e-12 R*
  // touch tolerance finds it touched).
  c.walls.push_back(Polyline2{{{10, 0}, {7, 0}}});
  const std::vector<IntervalSet> kernel = CheckAgainstReference(c);
  ExpectHand(kernel[0], {{0, ReachRho(0.75)}});
}

TEST(DegenerateGeometry, SliversMatchReference) {
  std::vector<Case> cases = {
      MakeCase("sliver above ST", {Polygon2{{{1, 1}, {3, 1}, {2, 1 + 1e-9}}}}),
      MakeCase("sliver across ST", {Polygon2{{{2, -1}, {2 + 1e-9, 1}, {2 - 1e-9, 1}}}}),
      MakeCase("needle on line ST beyond T", {Polygon2{{{5, -1e-9}, {8, 0}, {5, 1e-9}}}}),
      MakeCase("needle pointing at S",
               {Polygon2{{{-3, 0.5}, {-0.5, 0.1}, {-3, 0.5 + 1e-9}}}}),
      MakeCase("needle close to ST",
               {Polygon2{{{0.5, 1e-3}, {3.5, 1e-3}, {2, 1e-3 + 1e-9}}}}),
  };
  Rng rng(4242);
  for (int i = 0; i < 6; ++i) {
    const Point2 a{rng.Uniform(-6, 6), rng.Uniform(-6, 6)};
    const double dir = rng.Uniform(0, 2 * std::numbers::pi);
    const double len = rng.Uniform(1, 5);
    const Point2 b{a.x + len * std::cos(dir), a.y + len * std::sin(dir)};
    const Point2 m{0.5 * (a.x + b.x) - 1e-9 * std::sin(dir),
                   0.5 * (a.y + b.y) + 1e-9 * std::cos(dir)};
    Case c = MakeCase("random sliver " + std::to_string(i), {Polygon2{{a, b, m}}});
    if (IsFreeEndpoint(Build(c), c.start, 0.01) &&
        IsFreeEndpoint(Build(c), c.goal, 0.01)) {
      cases.push_back(c);
    }
  }
  ASSERT_GE(cases.size(), 9u);
  for (const Case& c : cases) {
    CheckAgainstReference(c);
    CheckAgainstReference(Moved(c));
  }
}

Polygon2 RegularGon(Point2 c, double r, int n, double inner) {
  Polygon2 p;
  for (int i = 0; i < n; ++i) {
    const double a = 2 * std::numbers::pi * i / n;
    const double ri = i % 2 == 0 ? r : inner * r;
    p.points.push_back({c.x + ri * std::cos(a), c.y + ri * std::sin(a)});
  }
  return p;
}

TEST(DegenerateGeometry, TwoThousandGonsMatchReference) {
  const std::vector<Case> cases = {
      MakeCase("regular 2000-gon above ST", {RegularGon({2, 2.5}, 1.2, 2000, 1.0)}),
      MakeCase("star 2000-gon below ST", {RegularGon({2, -2.5}, 1.2, 2000, 0.75)}),
      MakeCase("regular 2000-gon across ST", {RegularGon({2, 0.2}, 1.0, 2000, 1.0)}),
  };
  for (const Case& c : cases) CheckAgainstReference(c);
}

TEST(DegenerateGeometry, NoNanInAnySliceOfRandomScenes) {
  ThreadPool pool(2);
  const CpsMapper mapper(&pool);
  size_t slices = 0;
  for (uint32_t seed = 0; seed < 300; ++seed) {
    const RandomQuery q = MakeRandomQuery(9000 + seed);
    for (uint32_t n : {36u, 360u, 1001u}) {
      CpsMapperOptions options;
      options.theta_slices = n;
      const absl::StatusOr<Cps> cps =
          mapper.Map(q.scene.edges(),
                     QueryFrame::Create(q.start, q.goal, q.scene.workspace()), options);
      ASSERT_TRUE(cps.ok()) << cps.status();
      for (uint32_t i = 0; i < n; ++i) {
        const CpsSlice& s = cps->slices()[i];
        ASSERT_TRUE(std::isfinite(s.theta));
        ASSERT_TRUE(WellFormedClearSet(s.clear.intervals()))
            << "seed " << 9000 + seed << " N " << n << " slice " << i;
        ++slices;
      }
    }
  }
  EXPECT_EQ(slices, 300u * (36 + 360 + 1001));
}

// The slices nearest theta = 0 and pi that SliceParams::ForIndex can make
// (N = 2^32 - 2, theta = 2 pi / N ~ 1.5e-9): regular slices, as sharp as a
// CPS can have, still agree with the reference.
TEST(DegenerateGeometry, SlicesNextToThetaZeroAndPiAtTheLargestNMatchReference) {
  constexpr uint32_t n = 4294967294u;
  double max_error = 0.0;
  for (uint32_t seed = 0; seed < 60; ++seed) {
    const RandomQuery q = MakeRandomQuery(500 + seed);
    const QueryFrame frame = QueryFrame::Create(q.start, q.goal, q.scene.workspace());
    const EdgeArrays local = frame.ToFrame(q.scene.edges());
    const BruteForceMapper brute(q.start, q.goal, q.scene);
    SliceScratch scratch;
    for (uint32_t i : {1u, n / 2 - 1, n / 2 + 1, n - 1}) {
      SCOPED_TRACE(testing::Message() << "seed " << 500 + seed << " slice " << i);
      const IntervalSet k =
          MapSlice(local, SliceParams::ForIndex(i, n, frame.k()), &scratch);
      const std::vector<Interval> r = brute.ClearIntervals(i, n);
      EXPECT_TRUE(WellFormedClearSet(k.intervals()));
      EXPECT_TRUE(WellFormedClearSet(r));
      EXPECT_TRUE(IntervalsAgree(k.intervals(), r, kReferenceTol));
      const double e = MaxEndError(k.intervals(), r);
      if (std::isfinite(e)) max_error = std::max(max_error, e);
    }
  }
  std::printf("[slices next to theta = 0, pi at N = %u] max end error %.3g\n", n,
              max_error);
}

// SliceParams::ForTheta takes any theta; as theta -> 0 (or pi) the curves
// converge on line ST and the answer converges on the degenerate slice's.
// Minimal scene: S = (0, 0), T = (1, 0), workspace [-3, 3]^2, one wall from
// (2, -1) to (2, 1) across line ST at x' = 2. At theta = 0 it blocks
// rho >= 0.316090841133 (tau = 1); the reference gives the same for every
// theta below (its mirror image, a wall at x = -1, for theta near pi).
//
// This test once failed: with s = x' - y' cot(theta) the edge's crossings of
// the strip's sides were extrapolated from far-away ends, an error growing like
// eps / theta (wrong outright below ~1e-15). The kernel now computes them from
// the ends' coordinates (alpha = lambda sin(theta)), which stays accurate.
TEST(DegenerateGeometry, ForThetaCloseToZeroOrPiMatchesReference) {
  const Polygon2 workspace{{{-3, -3}, {3, -3}, {3, 3}, {-3, 3}}};
  const Point2 start{0, 0};
  const Point2 goal{1, 0};
  const Segment2 beyond_t{{2, -1}, {2, 1}};
  const Segment2 before_s{{-1, -1}, {-1, 1}};
  const QueryFrame frame = QueryFrame::Create(start, goal, workspace);
  const BruteForceMapper brute(start, goal, workspace, {beyond_t, before_s});
  EdgeArrays edges;
  edges.AppendRing(workspace.points);
  edges.AppendSegment(beyond_t.a, beyond_t.b);
  edges.AppendSegment(before_s.a, before_s.b);
  const EdgeArrays local = frame.ToFrame(edges);
  const double pi = std::numbers::pi;
  struct Row {
    double theta;
    Segment2 wall;
  };
  for (const Row& row : {Row{1e-9, beyond_t}, Row{1e-12, beyond_t}, Row{1e-15, beyond_t},
                         Row{1e-16, beyond_t}, Row{1e-18, beyond_t}, Row{1e-20, beyond_t},
                         Row{2 * pi - 1e-15, beyond_t}, Row{pi - 1e-15, before_s},
                         Row{pi + 1e-15, before_s}}) {
    SCOPED_TRACE(testing::Message() << "theta " << row.theta);
    const SliceParams p = SliceParams::ForTheta(row.theta, frame.k());
    const Interval k =
        EdgeBlockedInterval(frame.ToFrame(row.wall.a), frame.ToFrame(row.wall.b), p);
    const std::vector<Interval> r = brute.EdgeBlocked(
        row.wall, brute.DirectionFromCosSin(std::cos(row.theta), std::sin(row.theta)));
    // Whatever its accuracy, the slice's clear set stays well formed.
    SliceScratch scratch;
    EXPECT_TRUE(WellFormedClearSet(MapSlice(local, p, &scratch).intervals()));
    ASSERT_EQ(r.size(), 1u);
    EXPECT_EQ(k.hi, r[0].hi);
    EXPECT_NEAR(k.lo, r[0].lo, kReferenceTol)
        << "kernel [" << k.lo << ", " << k.hi << "], reference [" << r[0].lo << ", "
        << r[0].hi << "]";
  }
}

}  // namespace
}  // namespace parapath::reference
