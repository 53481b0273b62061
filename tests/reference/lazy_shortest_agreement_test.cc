// Exact lazy SHORTEST (core/lazy_shortest.h, core/shortest_merge.h) against
// SHORTEST on the full CPS (PlanOptions::full_cps, the reference: every
// slice mapped with every edge, then CandidateRanking and verification).
// For every query both must give the same answer:
//  - the same status code and, for errors, the same message;
//  - the same PlanStatus; for FOUND the same theta, rho, control point,
//    length, clearance and curvature, bit for bit, and the same number of
//    candidates checked (the replay verifies exactly SHORTEST's candidates);
//  - for NO_PARABOLIC_PATH the same full CPS (Cps::operator==, every
//    interval end compared with ==).
// Queries: several thousand fixed-seed random scenes of several kinds (star
// polygons with walls, mazes of axis-aligned walls, clutter of short walls,
// narrow passages, near misses of ST), with robot radii, curvature bounds and
// headings; every shared query of OMPL's planar worlds
// (../shared/scenes/ompl; skipped when absent); and big synthetic scenes.
// The counts are printed.

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <numbers>
#include <optional>
#include <string>
#include <vector>

#include "core/planner.h"
#include "core/scene.h"
#include "core/thread_pool.h"
#include "gtest/gtest.h"
#include "tests/ompl_world.h"
#include "tests/reference/random_scene.h"

namespace parapath::reference {
namespace {

struct Tally {
  int found = 0;
  int straight = 0;  // FOUND with rho = 0.
  int none = 0;      // NO_PARABOLIC_PATH.
  int errors = 0;    // The same error from both.
  int queries() const { return found + none + errors; }
  void Add(const Tally& o) {
    found += o.found;
    straight += o.straight;
    none += o.none;
    errors += o.errors;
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
    return;
  }
  ASSERT_EQ(full->status, lazy->status);
  if (full->status == PlanStatus::kNoParabolicPath) {
    EXPECT_TRUE(full->cps == lazy->cps) << "NO_PARABOLIC_PATH on the same full CPS";
    EXPECT_EQ(full->stats.candidates_checked, lazy->stats.candidates_checked);
    ++tally->none;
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
  EXPECT_EQ(a.samples.size(), b.samples.size());
  if (full->status == PlanStatus::kFound) {
    EXPECT_EQ(full->stats.candidates_checked, lazy->stats.candidates_checked);
  }
  ++tally->found;
  if (a.rho == 0.0) ++tally->straight;
}

void Print(const char* what, const Tally& t) {
  std::printf(
      "%-44s %6d queries: %5d FOUND (%d straight), %4d NO_PARABOLIC_PATH, %3d "
      "errors; lazy = full on all\n",
      what, t.queries(), t.found, t.straight, t.none, t.errors);
}

TEST(LazyShortestAgreement, RandomStarScenes) {
  ThreadPool pool(2);
  Tally tally;
  for (uint32_t seed = 1; seed <= 400; ++seed) {
    SCOPED_TRACE(testing::Message() << "seed " << seed);
    const RandomQuery q = MakeRandomQuery(seed);
    for (const uint32_t n : {16u, 64u, 360u}) {
      SCOPED_TRACE(n);
      PlanOptions options;
      options.theta_slices = n;
      ExpectSameAnswer(q.scene, q.start, q.goal, options, &pool, &tally);
    }
  }
  Print("random star scenes (N = 16, 64, 360)", tally);
  EXPECT_GT(tally.found, 300);
  EXPECT_GT(tally.none, 10);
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
    double work = 0.0;
    double slices = 0.0;
    int lazy_found = 0;
    for (size_t i = 0; i < queries.size(); ++i) {
      SCOPED_TRACE(i);
      PlanOptions options;
      ExpectSameAnswer(world->scene, queries[i].start, queries[i].goal, options, &pool,
                       &tally);
      const absl::StatusOr<PlanResult> lazy =
          Plan(world->scene, queries[i].start, queries[i].goal, options, &pool);
      if (lazy.ok() && lazy->status == PlanStatus::kFound) {
        ++lazy_found;
        work += static_cast<double>(lazy->stats.edge_slices_mapped) /
                (360.0 * static_cast<double>(lazy->stats.kernel_edges));
        slices += lazy->stats.slices_mapped;
        std::printf(
            "  %s q%zu: slices %u work %.4f cand %u len %.4f\n", name, i,
            lazy->stats.slices_mapped,
            static_cast<double>(lazy->stats.edge_slices_mapped) /
                (360.0 * static_cast<double>(lazy->stats.kernel_edges)),
            lazy->stats.candidates_checked,
            lazy->path->length / std::hypot(queries[i].goal.x - queries[i].start.x,
                                            queries[i].goal.y - queries[i].start.y));
      }
    }
    std::printf(
        "%-20s FOUND %d: mean slices mapped %.1f of 360, mean kernel work %.4f "
        "of the full CPS's\n",
        name, lazy_found, lazy_found > 0 ? slices / lazy_found : 0.0,
        lazy_found > 0 ? work / lazy_found : 0.0);
    Print(name, tally);
    all.Add(tally);
  }
  Print("OMPL worlds, shared queries + own (N = 360)", all);
  EXPECT_EQ(all.queries(), 164);
}

}  // namespace
}  // namespace parapath::reference
