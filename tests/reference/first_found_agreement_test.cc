// FIRST_FOUND (core/first_found.h) against SHORTEST and against the
// brute-force reference (brute_force_mapper.h, which shares no code with the
// kernel):
//  - on fixed-seed random queries and on every shared query of OMPL's planar
//    worlds (../shared/scenes/ompl; skipped when absent), FIRST_FOUND is FOUND
//    exactly when SHORTEST is FOUND at the same N (the same clear set, the
//    same candidates), and its length is never below SHORTEST's (SHORTEST is
//    the least over those candidates);
//  - every FIRST_FOUND path is checked with CheckCurve and, independently,
//    rebuilt from the reference's own d(theta) and sampled densely: strictly
//    inside the workspace, outside every obstacle, its sampled distance to the
//    edges never below the reported clearance, and its rho inside a clear
//    interval of the reference's own map of that slice.

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <limits>
#include <numbers>
#include <string>

#include "core/path_verifier.h"
#include "core/planner.h"
#include "core/quadratic_bezier.h"
#include "gtest/gtest.h"
#include "tests/ompl_world.h"
#include "tests/reference/brute_force_mapper.h"
#include "tests/reference/random_scene.h"

namespace parapath::reference {
namespace {

// The independent check of one FOUND path of an n-slice plan.
// `check_slice`: also map the path's slice by brute force (slow on big scenes).
void ExpectVerifiedByReference(const Scene& scene, const PlannedPath& path, uint32_t n,
                               bool check_slice) {
  // Closed form.
  const CurveCheck check =
      CheckCurve(QuadraticBezier(path.start, path.control, path.goal), scene.edges());
  EXPECT_FALSE(check.collides);
  EXPECT_GT(check.clearance, 0.0);
  EXPECT_EQ(check.clearance, path.clearance);

  // The curve rebuilt from the reference's own frame.
  const BruteForceMapper bf(path.start, path.goal, scene);
  const auto index =
      static_cast<uint32_t>(std::lround(path.theta / (2.0 * std::numbers::pi) * n)) % n;
  const Point2 d = bf.Direction(index, n);
  const Point2 c = 0.5 * (path.start + path.goal);
  const Point2 q = c + path.rho * d;
  const double scale = bf.r_star();
  EXPECT_NEAR(q.x, path.control.x, 1e-9 * scale);
  EXPECT_NEAR(q.y, path.control.y, 1e-9 * scale);
  const std::vector<Segment2> edges = SceneSegments(scene);
  constexpr int kSamples = 4000;
  double min_dist = std::numeric_limits<double>::infinity();
  for (int i = 0; i <= kSamples; ++i) {
    const double s = static_cast<double>(i) / kSamples;
    const Point2 p =
        (1 - s) * (1 - s) * path.start + 2 * s * (1 - s) * q + s * s * path.goal;
    ASSERT_TRUE(PointInRing(scene.workspace().points, p)) << "sample " << i;
    for (const Polygon2& o : scene.obstacles()) {
      ASSERT_FALSE(PointInRing(o.points, p)) << "sample " << i;
    }
    for (const Segment2& e : edges)
      min_dist = std::min(min_dist, DistanceToSegment(p, e.a, e.b));
  }
  EXPECT_GE(min_dist, path.clearance - 1e-9 * scale);

  if (path.rho == 0.0) {
    // The straight segment: exact orientation tests against every edge.
    EXPECT_FALSE(bf.PolylineTouchesEdges(d, 0.0, 1));
    return;
  }
  if (!check_slice) return;
  bool inside = false;
  for (const Interval& iv : bf.ClearIntervals(index, n)) {
    inside = inside || (iv.lo < path.rho && path.rho < iv.hi);
  }
  EXPECT_TRUE(inside) << "rho " << path.rho << " of slice " << index
                      << " is not clear in the reference";
}

PlanOptions Options(Objective objective, uint32_t n) {
  PlanOptions options;
  options.objective = objective;
  options.theta_slices = n;
  return options;
}

TEST(FirstFoundAgreement, RandomQueries) {
  int found = 0;
  int none = 0;
  ThreadPool pool(2);
  for (uint32_t seed = 1; seed <= 80; ++seed) {
    SCOPED_TRACE(testing::Message() << "seed " << seed);
    const RandomQuery q = MakeRandomQuery(seed);
    for (const uint32_t n : {16u, 64u}) {
      SCOPED_TRACE(n);
      const absl::StatusOr<PlanResult> s =
          Plan(q.scene, q.start, q.goal, Options(Objective::kShortest, n), &pool);
      const absl::StatusOr<PlanResult> f =
          Plan(q.scene, q.start, q.goal, Options(Objective::kFirstFound, n), &pool);
      ASSERT_EQ(s.status().code(), f.status().code())
          << s.status() << " / " << f.status();
      if (!s.ok()) {
        EXPECT_EQ(s.status().message(), f.status().message());
        continue;
      }
      ASSERT_EQ(s->status, f->status);
      if (f->status != PlanStatus::kFound) {
        ++none;
        EXPECT_TRUE(f->cps == s->cps) << "NO_PARABOLIC_PATH on the same full CPS";
        continue;
      }
      ++found;
      EXPECT_GE(f->path->length, s->path->length);
      EXPECT_LE(f->stats.slices_mapped, n);
      ExpectVerifiedByReference(q.scene, *f->path, n, /*check_slice=*/true);
    }
  }
  std::printf("random queries: %d FOUND, %d NO_PARABOLIC_PATH (both objectives)\n", found,
              none);
  EXPECT_GT(found, 20);
  EXPECT_GT(none, 0);
}

TEST(FirstFoundAgreement, OmplWorldsSharedQueries) {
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
    double slices_mapped = 0.0;
    double length_ratio = 0.0;
    for (int i = 0; i < num_queries; ++i) {
      SCOPED_TRACE(i);
      const PlanOptions shortest_options = Options(Objective::kShortest, 360);
      const Endpoints* const q = &world->queries[static_cast<size_t>(i)];
      const absl::StatusOr<PlanResult> s =
          Plan(*scene, q->start, q->goal, shortest_options, &pool);
      const absl::StatusOr<PlanResult> f =
          Plan(*scene, q->start, q->goal, Options(Objective::kFirstFound, 360), &pool);
      ASSERT_TRUE(s.ok()) << s.status();
      ASSERT_TRUE(f.ok()) << f.status();
      ASSERT_EQ(f->status, s->status);
      if (f->status != PlanStatus::kFound) {
        EXPECT_TRUE(f->cps == s->cps);
        EXPECT_EQ(f->stats.slices_mapped, 360u);
        continue;
      }
      ++found;
      slices_mapped += f->stats.slices_mapped;
      length_ratio += f->path->length / s->path->length;
      EXPECT_GE(f->path->length, s->path->length);
      // The brute-force slice map costs about 10 ms a slice on these scenes:
      // every fourth path gets it, all get the rest.
      ExpectVerifiedByReference(*scene, *f->path, 360, /*check_slice=*/i % 4 == 0);
    }
    std::printf(
        "%-20s FOUND %2d / %d (FIRST_FOUND = SHORTEST); FIRST_FOUND mean slices "
        "mapped %.1f, mean length / SHORTEST's %.4f\n",
        name, found, num_queries, found > 0 ? slices_mapped / found : 0.0,
        found > 0 ? length_ratio / found : 0.0);
    found_total += found;
    queries_total += num_queries;
  }
  std::printf("all worlds: FOUND %d / %d queries at N = 360\n", found_total,
              queries_total);
  EXPECT_EQ(queries_total, 160);
  EXPECT_GT(found_total, 0);
}

}  // namespace
}  // namespace parapath::reference
