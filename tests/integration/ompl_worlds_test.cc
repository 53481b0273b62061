// Real worlds: OMPL.app's planar benchmark worlds (../shared/scenes/ompl), read
// through the same JSON and conversion path as the CLI.
//
// For each world's 40 shared queries, plans at N = 360 (SHORTEST) and checks
// every FOUND path twice: with the closed-form checker against every edge, and
// independently by dense sampling (every sample strictly inside the workspace,
// sampled distance to the walls never below the reported clearance). Prints how
// many of the 160 queries are FOUND. The worlds' own start-goal pairs have no
// single parabola (docs/design.md section 3), which is checked too.
//
// Skips with a message when ../shared/scenes is absent.

#include <cstdio>
#include <filesystem>
#include <limits>
#include <string>

#include "core/path_verifier.h"
#include "core/planner.h"
#include "core/quadratic_bezier.h"
#include "gtest/gtest.h"
#include "parapath/v1/plan.pb.h"
#include "proto/convert.h"
#include "proto/json.h"
#include "tests/ompl_world.h"

namespace parapath {
namespace {

void ExpectFreeBySampling(const Scene& scene, const PlannedPath& path) {
  const QuadraticBezier curve(path.start, path.control, path.goal);
  constexpr int kSamples = 4000;
  double min_dist = std::numeric_limits<double>::infinity();
  for (int i = 0; i <= kSamples; ++i) {
    const Point2 p = curve.Eval(static_cast<double>(i) / kSamples);
    ASSERT_EQ(ClassifyPoint(scene.workspace(), p), RingSide::kInside) << "sample " << i;
    for (size_t e = 0; e < scene.edges().num_edges(); ++e) {
      min_dist = std::min(min_dist, PointSegmentDistance(p, scene.edges().edge(e)));
    }
  }
  EXPECT_GE(min_dist, path.clearance - 1e-9);
}

TEST(OmplWorlds, EveryFoundPathIsVerifiedFree) {
  if (!std::filesystem::exists(worlds::OmplDir())) {
    GTEST_SKIP() << worlds::OmplDir() << " is absent; the OMPL worlds are not bundled";
  }
  ThreadPool pool(ThreadPool::HardwareThreads());
  int found_total = 0;
  int queries_total = 0;
  for (const char* name : worlds::kOmplWorlds) {
    SCOPED_TRACE(name);
    absl::StatusOr<worlds::OmplWorld> world = worlds::LoadOmplWorld(name);
    ASSERT_TRUE(world.ok()) << world.status();
    const Scene* const scene = &world->scene;
    const int num_queries = static_cast<int>(world->queries.size());
    int found = 0;
    double map_seconds = 0.0;
    for (int i = 0; i < num_queries; ++i) {
      SCOPED_TRACE(i);
      PlanOptions options;
      options.theta_slices = 360;
      const Endpoints* const q = &world->queries[static_cast<size_t>(i)];
      absl::StatusOr<PlanResult> r = Plan(*scene, q->start, q->goal, options, &pool);
      ASSERT_TRUE(r.ok()) << r.status();
      map_seconds += r->stats.map_seconds;
      if (r->status != PlanStatus::kFound) {
        EXPECT_FALSE(r->path.has_value());
        continue;
      }
      ++found;
      ASSERT_TRUE(r->path.has_value());
      const QuadraticBezier curve(r->path->start, r->path->control, r->path->goal);
      const CurveCheck check = CheckCurve(curve, scene->edges());
      EXPECT_FALSE(check.collides);
      EXPECT_GT(check.clearance, 0.0);
      EXPECT_EQ(check.clearance, r->path->clearance);
      ExpectFreeBySampling(*scene, *r->path);
    }
    std::printf("%-20s FOUND %2d / %d   mean map time %.3f ms\n", name, found,
                num_queries, 1e3 * map_seconds / num_queries);
    found_total += found;
    queries_total += num_queries;
  }
  std::printf("all worlds: FOUND %d / %d queries at N = 360\n", found_total,
              queries_total);
  EXPECT_EQ(queries_total, 160);
}

TEST(OmplWorlds, OwnProblemsHaveNoSingleParabola) {
  if (!std::filesystem::exists(worlds::OmplDir())) {
    GTEST_SKIP() << worlds::OmplDir() << " is absent; the OMPL worlds are not bundled";
  }
  ThreadPool pool(ThreadPool::HardwareThreads());
  for (const char* world : worlds::kOmplWorlds) {
    SCOPED_TRACE(world);
    v1::PlanPathRequest request;
    ASSERT_TRUE(
        ReadJsonFile(worlds::OmplDir() + "/" + world + ".request.json", &request).ok());
    absl::StatusOr<PlanQuery> q = InlinePlanQueryFromProto(request);
    ASSERT_TRUE(q.ok()) << q.status();
    absl::StatusOr<PlanResult> r =
        Plan(*q->scene, q->start, q->goal, q->options.plan, &pool);
    ASSERT_TRUE(r.ok()) << r.status();
    EXPECT_EQ(r->status, PlanStatus::kNoParabolicPath);
    EXPECT_TRUE(r->cps.IsFull());
  }
}

}  // namespace
}  // namespace parapath
