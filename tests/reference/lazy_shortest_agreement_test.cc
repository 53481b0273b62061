// Exact lazy SHORTEST (core/lazy_shortest.h, core/shortest_merge.h) against
// SHORTEST on the full CPS (PlanOptions::full_cps, the reference: every
// slice mapped with every edge, then CandidateRanking and verification).
// For every query both must give the same answer:
//  - the same status code and, for errors, the same message (the
//    FAILED_PRECONDITION and INTERNAL cases of planner.h among them);
//  - the same PlanStatus; for FOUND the same theta, rho, control point,
//    length, clearance, curvature and samples, bit for bit, and the same
//    number of candidates checked (the replay verifies exactly SHORTEST's
//    candidates, in its order);
//  - for NO_PARABOLIC_PATH the same full CPS (Cps::operator==, every
//    interval end compared with ==).
// Queries: several thousand fixed-seed random scenes of several kinds (star
// polygons with walls, mazes of axis-aligned walls, clutter of short walls,
// an obstacle across ST, near misses of ST, narrow gaps, far offsets and tiny
// scales), with robot radii, curvature bounds, headings and several theta
// resolutions; every shared query of OMPL's planar worlds
// (../shared/scenes/ompl; skipped when absent), also with a robot radius and
// a curvature bound; and big synthetic scenes (10k and 50k edges). The
// counts are printed.

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <functional>
#include <numbers>
#include <optional>
#include <random>
#include <string>
#include <vector>

#include "core/planner.h"
#include "core/scene.h"
#include "core/scene_validation.h"
#include "core/thread_pool.h"
#include "gtest/gtest.h"
#include "tests/ompl_world.h"
#include "tests/reference/random_scene.h"

namespace parapath::reference {
namespace {

constexpr double kPi = std::numbers::pi;

struct Tally {
  int found = 0;
  int straight = 0;             // FOUND with rho = 0.
  int none = 0;                 // NO_PARABOLIC_PATH.
  int errors = 0;               // The same error from both.
  int failed_precondition = 0;  // Of which passages too narrow to verify.
  int internal = 0;             // Of which kernel-verifier disagreements.
  int lazy_answered = 0;        // FOUND by the replay itself, without the full CPS.
  int rejected = 0;             // FOUND after candidates failed verification.
  int proved_nearby = 0;        // NO_PARABOLIC_PATH proved by the edges near S, T.
  [[nodiscard]] int queries() const { return found + none + errors; }
  void Add(const Tally& o) {
    found += o.found;
    straight += o.straight;
    none += o.none;
    errors += o.errors;
    failed_precondition += o.failed_precondition;
    internal += o.internal;
    lazy_answered += o.lazy_answered;
    rejected += o.rejected;
    proved_nearby += o.proved_nearby;
  }
};

// Plans `options` lazily and on the full CPS and expects the same answer.
void ExpectSameAnswer(const Scene& scene, Point2 start, Point2 goal, PlanOptions options,
                      ThreadPool* pool, Tally* tally) {
  options.full_cps = true;
  const absl::StatusOr<PlanResult> full = Plan(scene, start, goal, options, pool);
  options.full_cps = false;
  const absl::StatusOr<PlanResult> lazy = Plan(scene, start, goal, options, pool);
  ASSERT_EQ(full.status().code(), lazy.status().code())
      << full.status() << " / " << lazy.status();
  if (!full.ok()) {
    EXPECT_EQ(full.status().message(), lazy.status().message());
    ++tally->errors;
    if (absl::IsFailedPrecondition(full.status())) ++tally->failed_precondition;
    if (absl::IsInternal(full.status())) ++tally->internal;
    return;
  }
  ASSERT_EQ(full->status, lazy->status);
  EXPECT_NE(lazy->stats.lazy_end, LazyShortestEnd::kInconsistent);
  if (full->status == PlanStatus::kNoParabolicPath) {
    EXPECT_TRUE(full->cps == lazy->cps) << "NO_PARABOLIC_PATH on the same full CPS";
    EXPECT_EQ(full->stats.candidates_checked, lazy->stats.candidates_checked);
    ++tally->none;
    if (lazy->stats.lazy_end == LazyShortestEnd::kProvedNearby) ++tally->proved_nearby;
    return;
  }
  ASSERT_TRUE(full->path.has_value());
  ASSERT_TRUE(lazy->path.has_value());
  const PlannedPath& a = *full->path;
  const PlannedPath& b = *lazy->path;
  EXPECT_EQ(a.theta, b.theta);
  EXPECT_EQ(a.rho, b.rho);
  EXPECT_EQ(a.control.x, b.control.x);
  EXPECT_EQ(a.control.y, b.control.y);
  EXPECT_EQ(a.length, b.length);
  EXPECT_EQ(a.clearance, b.clearance);
  EXPECT_EQ(a.max_curvature, b.max_curvature);
  ASSERT_EQ(a.samples.size(), b.samples.size());
  for (size_t i = 0; i < a.samples.size(); ++i) EXPECT_TRUE(a.samples[i] == b.samples[i]);
  if (full->status == PlanStatus::kFound && !options.start_heading.has_value() &&
      !options.goal_heading.has_value()) {
    EXPECT_EQ(full->stats.candidates_checked, lazy->stats.candidates_checked);
  }
  ++tally->found;
  if (a.rho == 0.0 && a.theta == 0.0) ++tally->straight;
  if (lazy->stats.lazy_end == LazyShortestEnd::kAccepted) ++tally->lazy_answered;
  if (full->stats.candidates_checked > 1) ++tally->rejected;
}

void Print(const char* what, const Tally& t) {
  std::printf(
      "%-46s %5d queries: %5d FOUND (%4d straight, %4d by the replay itself, %3d after "
      "rejected candidates), %4d NO_PARABOLIC_PATH (%d proved by the edges near S and "
      "T), "
      "%3d errors (%d FAILED_PRECONDITION, %d INTERNAL)\n",
      what, t.queries(), t.found, t.straight, t.lazy_answered, t.rejected, t.none,
      t.proved_nearby, t.errors, t.failed_precondition, t.internal);
  std::fflush(stdout);
}

// A free point of the scene drawn from the box [x0, x1] x [y0, y1].
std::optional<Point2> FreePoint(Rng& rng, const Scene& scene, double x0, double x1,
                                double y0, double y1, double margin) {
  for (int attempt = 0; attempt < 500; ++attempt) {
    const Point2 p{rng.Uniform(x0, x1), rng.Uniform(y0, y1)};
    if (IsFreeEndpoint(scene, p, margin)) return p;
  }
  return std::nullopt;
}

struct Case {
  Scene scene;
  Point2 start;
  Point2 goal;
};

Polygon2 Box(double x0, double y0, double x1, double y1) {
  return Polygon2{{{x0, y0}, {x1, y0}, {x1, y1}, {x0, y1}}};
}

// Axis-aligned walls on a grid of cells of size 1: each inner cell side is a
// wall with probability `density`.
std::optional<Case> MakeMaze(uint32_t seed) {
  Rng rng(seed * 31u + 7u);
  const int n = rng.UniformInt(4, 9);
  const double density = rng.Uniform(0.15, 0.45);
  std::vector<Polyline2> walls;
  for (int i = 0; i <= n; ++i) {
    for (int j = 0; j < n; ++j) {
      if (i > 0 && i < n && rng.Uniform(0.0, 1.0) < density) {
        walls.push_back(Polyline2{{{double(i), double(j)}, {double(i), double(j + 1)}}});
      }
      if (i > 0 && i < n && rng.Uniform(0.0, 1.0) < density) {
        walls.push_back(Polyline2{{{double(j), double(i)}, {double(j + 1), double(i)}}});
      }
    }
  }
  Scene scene = Scene::Build(Box(0, 0, n, n), {}, std::move(walls));
  const std::optional<Point2> s = FreePoint(rng, scene, 0, n, 0, n, 0.05);
  const std::optional<Point2> t = FreePoint(rng, scene, 0, n, 0, n, 0.05);
  if (!s || !t || Norm(*t - *s) < 1.0) return std::nullopt;
  return Case{std::move(scene), *s, *t};
}

// 30 to 300 short random walls in a box of side 20.
std::optional<Case> MakeClutter(uint32_t seed) {
  Rng rng(seed * 17u + 3u);
  const int count = rng.UniformInt(30, 300);
  const double len = rng.Uniform(0.3, 2.0);
  std::vector<Polyline2> walls;
  for (int i = 0; i < count; ++i) {
    const Point2 a{rng.Uniform(-10, 10), rng.Uniform(-10, 10)};
    const double t = rng.Uniform(0.0, 2 * kPi);
    walls.push_back(Polyline2{{a, {a.x + len * std::cos(t), a.y + len * std::sin(t)}}});
  }
  Scene scene = Scene::Build(Box(-11, -11, 11, 11), {}, std::move(walls));
  const std::optional<Point2> s = FreePoint(rng, scene, -10, 10, -10, 10, 0.02);
  const std::optional<Point2> t = FreePoint(rng, scene, -10, 10, -10, 10, 0.02);
  if (!s || !t || Norm(*t - *s) < 2.0) return std::nullopt;
  return Case{std::move(scene), *s, *t};
}

// An obstacle across the middle of ST (a star polygon or a wall), and a few
// others around.
std::optional<Case> MakeBlocked(uint32_t seed) {
  Rng rng(seed * 13u + 11u);
  const Point2 start{rng.Uniform(-9, -4), rng.Uniform(-2, 2)};
  const Point2 goal{rng.Uniform(4, 9), rng.Uniform(-2, 2)};
  const Point2 mid{0.5 * (start.x + goal.x) + rng.Uniform(-1, 1),
                   0.5 * (start.y + goal.y)};
  std::vector<Polygon2> obstacles;
  std::vector<Polyline2> walls;
  if (rng.UniformInt(0, 1) == 0) {
    obstacles.push_back(Polygon2{RandomStar(
        rng, mid, rng.Uniform(0.2, 3.0), rng.UniformInt(3, 10), rng.Uniform(0.3, 1.0))});
  } else {
    const double up = rng.Uniform(0.1, 5.0);
    const double down = rng.Uniform(0.1, 5.0);
    walls.push_back(
        Polyline2{{{mid.x, mid.y - down}, {mid.x + rng.Uniform(-1, 1), mid.y + up}}});
  }
  const int others = rng.UniformInt(0, 5);
  for (int i = 0; i < others; ++i) {
    const Point2 c{rng.Uniform(-9, 9), rng.Uniform(-7, 7)};
    obstacles.push_back(
        Polygon2{RandomStar(rng, c, rng.Uniform(0.3, 2.0), rng.UniformInt(3, 8), 0.5)});
  }
  Scene scene =
      Scene::Build(Box(-12, -10, 12, 10), std::move(obstacles), std::move(walls));
  if (!IsFreeEndpoint(scene, start, 0.02) || !IsFreeEndpoint(scene, goal, 0.02)) {
    return std::nullopt;
  }
  return Case{std::move(scene), start, goal};
}

// Walls that come within 1e-12 .. 1e-3 of ST without touching it, walls
// ending exactly on it or on its line beyond S and T, and a random star.
std::optional<Case> MakeNearMiss(uint32_t seed) {
  Rng rng(seed * 19u + 5u);
  const Point2 start{-5, 0};
  const Point2 goal{5, 0};
  std::vector<Polyline2> walls;
  const int count = rng.UniformInt(1, 6);
  for (int i = 0; i < count; ++i) {
    const double x = rng.Uniform(-4.5, 4.5);
    const double gap = std::pow(10.0, -rng.Uniform(3.0, 12.0));
    const double side = rng.UniformInt(0, 1) == 0 ? 1.0 : -1.0;
    switch (rng.UniformInt(0, 3)) {
      case 0:  // A wall pointing at ST, stopping short of it.
        walls.push_back(
            Polyline2{{{x, side * gap}, {x + rng.Uniform(-1, 1), side * 3.0}}});
        break;
      case 1:  // A wall parallel to ST, just off it.
        walls.push_back(
            Polyline2{{{x, side * gap}, {x + rng.Uniform(0.1, 2), side * gap}}});
        break;
      case 2:  // A wall ending exactly on ST.
        walls.push_back(Polyline2{{{x, 0.0}, {x + rng.Uniform(-1, 1), side * 2.0}}});
        break;
      default:  // On ST's line beyond S or T.
        walls.push_back(Polyline2{{{side * 6.0, 0.0}, {side * 8.0, 0.0}}});
        break;
    }
  }
  std::vector<Polygon2> obstacles;
  obstacles.push_back(Polygon2{RandomStar(rng, {rng.Uniform(-6, 6), rng.Uniform(-6, 6)},
                                          rng.Uniform(0.5, 2.0), 6, 0.5)});
  Scene scene =
      Scene::Build(Box(-10, -10, 10, 10), std::move(obstacles), std::move(walls));
  if (!IsFreeEndpoint(scene, start, 0.01) || !IsFreeEndpoint(scene, goal, 0.01)) {
    return std::nullopt;
  }
  return Case{std::move(scene), start, goal};
}

// A wall across the workspace at x = 0 with a gap of 1e-14 .. 1e-2 in it
// (and a second gap some of the time), so that the only curves through may be
// too narrow to verify (candidates rejected, FAILED_PRECONDITION), and a post
// behind the gap some of the time.
std::optional<Case> MakeNarrow(uint32_t seed) {
  Rng rng(seed * 23u + 9u);
  const double gap = std::pow(10.0, -rng.Uniform(2.0, 14.0));
  const double y = rng.Uniform(-3.0, 3.0);
  std::vector<Polyline2> walls = {Polyline2{{{0, -8}, {0, y - 0.5 * gap}}}};
  if (rng.UniformInt(0, 1) == 0) {
    walls.push_back(Polyline2{{{0, y + 0.5 * gap}, {0, 8}}});
  } else {
    const double y2 = rng.Uniform(y + 0.5, 5.0);
    const double gap2 = std::pow(10.0, -rng.Uniform(2.0, 14.0));
    walls.push_back(Polyline2{{{0, y + 0.5 * gap}, {0, y2 - 0.5 * gap2}}});
    walls.push_back(Polyline2{{{0, y2 + 0.5 * gap2}, {0, 8}}});
  }
  std::vector<Polygon2> obstacles;
  if (rng.UniformInt(0, 2) == 0) obstacles.push_back(Box(1.5, y - 0.2, 1.7, y + 0.2));
  Scene scene = Scene::Build(Box(-8, -8, 8, 8), std::move(obstacles), std::move(walls));
  const Point2 start{rng.Uniform(-7, -2), rng.Uniform(-3, 3)};
  const Point2 goal{rng.Uniform(2, 7), rng.Uniform(-3, 3)};
  if (!IsFreeEndpoint(scene, start, 0.01) || !IsFreeEndpoint(scene, goal, 0.01)) {
    return std::nullopt;
  }
  return Case{std::move(scene), start, goal};
}

// A query moved far from the origin or shrunk to tiny units.
Case Transformed(const RandomQuery& q, uint32_t seed) {
  const bool far = seed % 2 == 0;
  const RandomQuery t = TransformQuery(q, [&](Point2 p) {
    return far ? Point2{p.x + 1e6, p.y - 3e5} : Point2{1e-6 * p.x, 1e-6 * p.y};
  });
  return {t.scene, t.start, t.goal};
}

using MakeCase = std::function<std::optional<Case>(uint32_t)>;

// Every generated query of `make` for seeds 1..seeds at several
// resolutions, each also with a radius, a curvature bound or headings.
Tally RunKind(const MakeCase& make, uint32_t seeds, double scale, ThreadPool* pool) {
  Tally tally;
  for (uint32_t seed = 1; seed <= seeds; ++seed) {
    SCOPED_TRACE(testing::Message() << "seed " << seed);
    const std::optional<Case> c = make(seed);
    if (!c) continue;
    const uint32_t n = std::vector<uint32_t>{360, 64, 16, 1000, 45}[seed % 5];
    SCOPED_TRACE(testing::Message() << "N " << n);
    PlanOptions options;
    options.theta_slices = n;
    ExpectSameAnswer(c->scene, c->start, c->goal, options, pool, &tally);
    PlanOptions variant = options;
    switch (seed % 4) {
      case 0:
        variant.robot_radius = scale * std::vector<double>{0.003, 0.02, 0.08}[seed % 3];
        break;
      case 1:
        variant.max_curvature = std::vector<double>{0.3, 1.0, 3.0}[seed % 3] / scale;
        break;
      case 2:
        variant.robot_radius = 0.01 * scale;
        variant.max_curvature = 2.0 / scale;
        variant.path_samples = 17;
        break;
      default:
        variant.start_heading = 0.3 * static_cast<double>(seed % 7);
        if (seed % 8 == 3) variant.goal_heading = -0.2;
        break;
    }
    ExpectSameAnswer(c->scene, c->start, c->goal, variant, pool, &tally);
  }
  return tally;
}

TEST(LazyShortestAgreement, RandomScenesOfEveryKind) {
  ThreadPool pool(2);
  Tally all;
  const struct {
    const char* name;
    MakeCase make;
    uint32_t seeds;
    double scale;
  } kinds[] = {
      {"star polygons and walls",
       [](uint32_t seed) -> std::optional<Case> {
         RandomQuery q = MakeRandomQuery(seed);
         return Case{std::move(q.scene), q.start, q.goal};
       },
       500, 10.0},
      {"mazes of axis-aligned walls", MakeMaze, 500, 5.0},
      {"clutter of short walls", MakeClutter, 300, 20.0},
      {"an obstacle across ST", MakeBlocked, 500, 20.0},
      {"near misses of ST", MakeNearMiss, 300, 10.0},
      {"narrow gaps", MakeNarrow, 300, 10.0},
      {"far offsets and tiny scales",
       [](uint32_t seed) -> std::optional<Case> {
         return Transformed(MakeRandomQuery(seed + 1000), seed);
       },
       200, 10.0},
  };
  for (const auto& kind : kinds) {
    SCOPED_TRACE(kind.name);
    Tally t = RunKind(kind.make, kind.seeds, kind.scale, &pool);
    Print(kind.name, t);
    EXPECT_GT(t.queries(), static_cast<int>(kind.seeds));
    all.Add(t);
  }
  Print("random scenes, all kinds", all);
  EXPECT_GT(all.queries(), 4000);
  EXPECT_GT(all.found - all.straight, 1000);  // Curved answers.
  EXPECT_GT(all.none, 100);
  EXPECT_GT(all.errors, 10);
}

TEST(LazyShortestAgreement, OmplWorldsSharedQueries) {
  if (!std::filesystem::exists(worlds::OmplDir())) {
    GTEST_SKIP() << worlds::OmplDir() << " is absent; the OMPL worlds are not bundled";
  }
  ThreadPool pool(2);
  Tally all;
  for (const char* name : worlds::kOmplWorlds) {
    SCOPED_TRACE(name);
    absl::StatusOr<worlds::OmplWorld> world = worlds::LoadOmplWorld(name);
    ASSERT_TRUE(world.ok()) << world.status();
    std::vector<Endpoints> queries = world->queries;
    queries.push_back(world->own);
    Tally tally;
    double slices = 0.0;
    double work = 0.0;
    int plain_answered = 0;
    for (size_t i = 0; i < queries.size(); ++i) {
      SCOPED_TRACE(i);
      PlanOptions options;
      ExpectSameAnswer(world->scene, queries[i].start, queries[i].goal, options, &pool,
                       &tally);
      const absl::StatusOr<PlanResult> lazy =
          Plan(world->scene, queries[i].start, queries[i].goal, options, &pool);
      if (lazy.ok() && lazy->stats.lazy_end == LazyShortestEnd::kAccepted) {
        ++plain_answered;
        slices += lazy->stats.slices_mapped;
        work += static_cast<double>(lazy->stats.edge_slices_mapped) /
                (360.0 * static_cast<double>(lazy->stats.kernel_edges));
      }
      PlanOptions radius = options;
      radius.robot_radius = 0.4;
      ExpectSameAnswer(world->scene, queries[i].start, queries[i].goal, radius, &pool,
                       &tally);
      PlanOptions curvature = options;
      curvature.max_curvature = 0.05;
      ExpectSameAnswer(world->scene, queries[i].start, queries[i].goal, curvature, &pool,
                       &tally);
    }
    const int answered = std::max(1, plain_answered);
    std::printf(
        "%-20s lazy answers: mean %.1f of 360 slices mapped, mean kernel work "
        "%.4f of the full CPS's (radius 0)\n",
        name, slices / answered, work / answered);
    Print(name, tally);
    all.Add(tally);
  }
  Print("OMPL worlds: 164 queries x (plain, radius, curvature)", all);
  EXPECT_EQ(all.queries(), 3 * 164);
}

// Random walls at 0.1 a square unit in a square grown with the edge count,
// and local queries around a wall across their middle.
TEST(LazyShortestAgreement, BigSyntheticScenes) {
  ThreadPool pool(2);
  Tally all;
  for (const size_t edges : {10'000u, 50'000u}) {
    const double half = 50.0 * std::sqrt(static_cast<double>(edges) / 1000.0);
    std::mt19937 rng(static_cast<uint32_t>(edges));
    std::uniform_real_distribution<double> pos(-half + 1.0, half - 1.0);
    std::uniform_real_distribution<double> off(-0.5, 0.5);
    std::vector<Polyline2> walls;
    walls.push_back(Polyline2{{{0.0, -2.0}, {0.0, 2.0}}});
    while (walls.size() + 4 < edges) {
      const Point2 a{pos(rng), pos(rng)};
      walls.push_back(Polyline2{{a, {a.x + off(rng), a.y + off(rng)}}});
    }
    const Scene scene = Scene::Build(Box(-half, -half, half, half), {}, std::move(walls));
    Tally tally;
    Rng qrng(static_cast<uint32_t>(edges) + 1);
    for (int i = 0; i < 12; ++i) {
      const std::optional<Point2> s = FreePoint(qrng, scene, -15, -3, -8, 8, 0.01);
      const std::optional<Point2> t = FreePoint(qrng, scene, 3, 15, -8, 8, 0.01);
      if (!s || !t) continue;
      PlanOptions options;
      if (i % 3 == 1) options.robot_radius = 0.05;
      if (i % 3 == 2) options.max_curvature = 0.2;
      ExpectSameAnswer(scene, *s, *t, options, &pool, &tally);
    }
    const std::string what = "big synthetic scene, " + std::to_string(edges) + " edges";
    Print(what.c_str(), tally);
    EXPECT_GE(tally.queries(), 10);
    all.Add(tally);
  }
  EXPECT_GT(all.found, 0);
}

}  // namespace
}  // namespace parapath::reference
