// G1 chains of parabolas on OMPL.app's planar worlds (../shared/scenes/ompl).
//
// The worlds' own start-goal pairs have no single parabola; with allow_chain
// each must come back FOUND_CHAIN. So must every shared query whose start and
// goal lie in one free region (the visibility-graph bound exists) and that has
// no single parabola. Every chain is checked: legs joined end to end from S to
// T, tangent angle jump < 1e-9 at every joint with the joint between the two
// control points, each leg verified in closed form and by dense sampling, and
// the length no less than the visibility-graph lower bound (which would be
// wrong otherwise). Prints, per world, the length ratio to the bound, the leg
// count and the time per query, and the median ratio over all chains.
//
// Skips with a message when ../shared/scenes is absent.

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <limits>
#include <string>
#include <vector>

#include "core/chain_planner.h"
#include "core/path_verifier.h"
#include "core/planner.h"
#include "core/quadratic_bezier.h"
#include "gtest/gtest.h"
#include "parapath/v1/plan.pb.h"
#include "parapath/v1/queries.pb.h"
#include "proto/convert.h"
#include "proto/json.h"

namespace parapath {
namespace {

const char* const kWorlds[] = {"BugTrap", "Maze", "RandomPolygons", "UniqueSolutionMaze"};

std::string OmplDir() { return std::string(PARAPATH_SHARED_SCENES) + "/ompl"; }

double Median(std::vector<double> v) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  const size_t n = v.size();
  return n % 2 == 1 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

// Everything a chain must be; returns false (after failing expectations) when
// it is not.
void ExpectValidChain(const Scene& scene, Point2 start, Point2 goal,
                      const PlanResult& r) {
  ASSERT_EQ(r.status, PlanStatus::kFoundChain);
  ASSERT_TRUE(r.path.has_value());
  const std::vector<PathSegment>& legs = r.path->segments;
  ASSERT_GE(legs.size(), 2u);
  EXPECT_EQ(legs.front().start, start);
  EXPECT_EQ(legs.back().goal, goal);
  double length = 0.0;
  double clearance = std::numeric_limits<double>::infinity();
  for (size_t i = 0; i < legs.size(); ++i) {
    SCOPED_TRACE(i);
    if (i + 1 < legs.size()) {
      ASSERT_EQ(legs[i].goal, legs[i + 1].start);
      // W between Q_i and Q_{i+1}.
      EXPECT_GT(Dot(legs[i].goal - legs[i].control, legs[i + 1].control - legs[i].goal),
                0.0)
          << "legs (" << legs[i].start.x << ", " << legs[i].start.y << ") ("
          << legs[i].control.x << ", " << legs[i].control.y << ") (" << legs[i].goal.x
          << ", " << legs[i].goal.y << ") then (" << legs[i + 1].control.x << ", "
          << legs[i + 1].control.y << ") (" << legs[i + 1].goal.x << ", "
          << legs[i + 1].goal.y << ")";
    }
    const QuadraticBezier curve(legs[i].start, legs[i].control, legs[i].goal);
    const CurveCheck check = CheckCurve(curve, scene.edges());
    EXPECT_FALSE(check.collides);
    EXPECT_GT(check.clearance, 0.0);
    clearance = std::min(clearance, check.clearance);
    length += curve.ArcLength();
    // Independently, by sampling: inside the workspace and no nearer to an
    // edge than the exact clearance says.
    constexpr int kSamples = 200;
    for (int k = 0; k <= kSamples; ++k) {
      const Point2 p = curve.Eval(static_cast<double>(k) / kSamples);
      ASSERT_EQ(ClassifyPoint(scene.workspace(), p), RingSide::kInside);
      for (size_t e = 0; e < scene.edges().num_edges(); ++e) {
        ASSERT_GE(PointSegmentDistance(p, scene.edges().edge(e)), check.clearance - 1e-9);
      }
    }
  }
  EXPECT_LT(MaxTangentJump(legs), 1e-9);
  for (size_t i = 0; i + 1 < legs.size(); ++i) {
    const Point2 a = legs[i].goal - legs[i].control;
    const Point2 b = legs[i + 1].control - legs[i + 1].start;
    const double jump = std::atan2(std::abs(Cross(a, b)), Dot(a, b));
    if (jump >= 1e-9) {
      ADD_FAILURE() << "joint " << i << " jump " << jump << " |a| " << Norm(a) << " |b| "
                    << Norm(b) << " at (" << legs[i].goal.x << ", " << legs[i].goal.y
                    << ") of " << legs.size();
    }
  }
  EXPECT_NEAR(r.path->length, length, 1e-9 * length);
  EXPECT_EQ(r.path->clearance, clearance);
  EXPECT_GT(r.stats.route_lower_bound, 0.0);
  EXPECT_GE(r.path->length, r.stats.route_lower_bound * (1.0 - 1e-12));
}

struct Tally {
  std::vector<double> ratios;
  std::vector<double> legs;
  double seconds = 0.0;
  int chains = 0;
};

absl::StatusOr<PlanResult> PlanTimed(const Scene& scene, Point2 s, Point2 g,
                                     const PlanOptions& o, ThreadPool* pool,
                                     Tally* tally) {
  const auto t0 = std::chrono::steady_clock::now();
  absl::StatusOr<PlanResult> r = Plan(scene, s, g, o, pool);
  tally->seconds +=
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  if (r.ok() && r->status == PlanStatus::kFoundChain) {
    ++tally->chains;
    tally->ratios.push_back(r->path->length / r->stats.route_lower_bound);
    tally->legs.push_back(static_cast<double>(r->path->segments.size()));
  }
  return r;
}

TEST(ChainWorlds, OwnProblemsAreSolvedByG1Chains) {
  if (!std::filesystem::exists(OmplDir())) {
    GTEST_SKIP() << OmplDir() << " is absent; the OMPL worlds are not bundled";
  }
  ThreadPool pool(ThreadPool::HardwareThreads());
  std::vector<double> ratios;
  for (const char* world : kWorlds) {
    SCOPED_TRACE(world);
    v1::PlanPathRequest request;
    ASSERT_TRUE(ReadJsonFile(OmplDir() + "/" + world + ".request.json", &request).ok());
    request.mutable_options()->set_allow_chain(true);
    absl::StatusOr<PlanQuery> q = InlinePlanQueryFromProto(request);
    ASSERT_TRUE(q.ok()) << q.status();
    Tally tally;
    absl::StatusOr<PlanResult> r =
        PlanTimed(*q->scene, q->start, q->goal, q->options.plan, &pool, &tally);
    ASSERT_TRUE(r.ok()) << r.status();
    EXPECT_TRUE(r->cps.IsFull());
    ExpectValidChain(*q->scene, q->start, q->goal, *r);
    if (r->status != PlanStatus::kFoundChain) continue;
    ratios.push_back(tally.ratios[0]);
    std::printf(
        "%-20s chain %.3f / bound %.3f = %.4f, %zu legs, clearance %.4f, max curvature "
        "%.1f, %.1f ms\n",
        world, r->path->length, r->stats.route_lower_bound, tally.ratios[0],
        r->path->segments.size(), r->path->clearance, r->path->max_curvature,
        1e3 * tally.seconds);
  }
  std::printf("own problems: median length / bound %.4f\n", Median(ratios));
}

TEST(ChainWorlds, EverySharedQueryInOneFreeRegionIsSolved) {
  if (!std::filesystem::exists(OmplDir())) {
    GTEST_SKIP() << OmplDir() << " is absent; the OMPL worlds are not bundled";
  }
  ThreadPool pool(ThreadPool::HardwareThreads());
  std::vector<double> all_ratios;
  int separated_total = 0;
  for (const char* world : kWorlds) {
    SCOPED_TRACE(world);
    v1::Scene scene_proto;
    ASSERT_TRUE(ReadJsonFile(OmplDir() + "/" + world + ".scene.json", &scene_proto).ok());
    absl::StatusOr<Scene> scene = SceneFromProto(scene_proto);
    ASSERT_TRUE(scene.ok()) << scene.status();
    v1::QuerySet queries;
    ASSERT_TRUE(ReadJsonFile(OmplDir() + "/" + world + ".queries.json", &queries).ok());
    Tally tally;
    int parabolas = 0;
    int separated = 0;
    for (int i = 0; i < queries.queries_size(); ++i) {
      SCOPED_TRACE(i);
      PlanOptions options;
      options.allow_chain = true;
      absl::StatusOr<Endpoints> q = QueryFromProto(queries.queries(i), *scene, options,
                                                   "queries[" + std::to_string(i) + "]");
      ASSERT_TRUE(q.ok()) << q.status();
      absl::StatusOr<PlanResult> r =
          PlanTimed(*scene, q->start, q->goal, options, &pool, &tally);
      ASSERT_TRUE(r.ok()) << r.status();
      if (r->status == PlanStatus::kFound) {
        ++parabolas;
      } else if (r->status == PlanStatus::kNoParabolicPath) {
        // Only when S and T are in different free regions: no bound.
        EXPECT_EQ(r->stats.route_lower_bound, 0.0);
        ++separated;
      } else {
        ExpectValidChain(*scene, q->start, q->goal, *r);
      }
    }
    std::printf(
        "%-20s %2d parabolas, %2d chains (length / bound median %.4f, max %.4f; legs "
        "median %.0f, max %.0f), %d in separate regions, %.1f ms per query\n",
        world, parabolas, tally.chains, Median(tally.ratios),
        tally.ratios.empty()
            ? 0.0
            : *std::max_element(tally.ratios.begin(), tally.ratios.end()),
        Median(tally.legs),
        tally.legs.empty() ? 0.0
                           : *std::max_element(tally.legs.begin(), tally.legs.end()),
        separated, 1e3 * tally.seconds / queries.queries_size());
    all_ratios.insert(all_ratios.end(), tally.ratios.begin(), tally.ratios.end());
    separated_total += separated;
  }
  std::printf(
      "all worlds: %zu chains, median length / bound %.4f, %d in separate regions\n",
      all_ratios.size(), Median(all_ratios), separated_total);
  EXPECT_LE(Median(all_ratios), 1.10);
}

}  // namespace
}  // namespace parapath
