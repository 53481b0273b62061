#include "core/chain_planner.h"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "core/heading_kernel.h"
#include "core/path_verifier.h"
#include "core/planner.h"
#include "core/quadratic_bezier.h"
#include "core/visibility_graph.h"
#include "gtest/gtest.h"

namespace parapath {
namespace {

constexpr double kPi = std::numbers::pi;

// Two walls that force an S-bend: no single parabola joins S and T.
Scene SBend() {
  return Scene::Build(Polygon2{{{0, 0}, {20, 0}, {20, 10}, {0, 10}}}, {},
                      {Polyline2{{{7, 0}, {7, 8}}}, Polyline2{{{13, 2}, {13, 10}}}});
}
constexpr Point2 kS{3, 5};
constexpr Point2 kT{17, 5};

// Sampled, so that a straight leg reads 0.
double SampledCurvature(const PathSegment& leg) {
  const QuadraticBezier c(leg.start, leg.control, leg.goal);
  double worst = 0.0;
  for (int i = 0; i <= 2000; ++i) {
    const Point2 d = c.Derivative(i / 2000.0);
    const double speed = Norm(d);
    worst = std::max(worst,
                     std::abs(Cross(d, c.SecondDerivative())) / (speed * speed * speed));
  }
  return worst;
}

double Angle(Point2 d) { return std::atan2(d.y, d.x); }

double AngleDiff(double a, double b) {
  return std::abs(std::remainder(a - b, 2.0 * kPi));
}

void ExpectChain(const Scene& scene, const PlanResult& r, double clearance) {
  ASSERT_EQ(r.status, PlanStatus::kFoundChain);
  const auto& legs = r.path->segments;
  ASSERT_GE(legs.size(), 2u);
  EXPECT_EQ(legs.front().start, kS);
  EXPECT_EQ(legs.back().goal, kT);
  for (size_t i = 0; i < legs.size(); ++i) {
    if (i + 1 < legs.size()) {
      EXPECT_EQ(legs[i].goal, legs[i + 1].start);
    }
    const CurveCheck c = CheckCurve(
        QuadraticBezier(legs[i].start, legs[i].control, legs[i].goal), scene.edges());
    EXPECT_FALSE(c.collides);
    EXPECT_GE(c.clearance, clearance);
  }
  EXPECT_LT(MaxTangentJump(legs), 1e-9);
  EXPECT_GE(r.path->length, r.stats.route_lower_bound);
}

TEST(VisibilityGraph, BoundIsTheShortestPathAroundABox) {
  const Scene scene = Scene::Build(Polygon2{{{0, 0}, {10, 0}, {10, 10}, {0, 10}}},
                                   {Polygon2{{{4, 3}, {6, 3}, {6, 7}, {4, 7}}}}, {});
  const VisibilityGraph g = VisibilityGraph::Build(scene.edges(), 0.0, 0.0);
  const std::optional<Route> route = g.ShortestRoute({2, 5}, {8, 5});
  ASSERT_TRUE(route.has_value());
  EXPECT_NEAR(route->length, 2.0 * std::sqrt(8.0) + 2.0, 1e-12);
  EXPECT_EQ(route->points.size(), 4u);
}

TEST(VisibilityGraph, RouteModeKeepsItsClearance) {
  const Scene scene = SBend();
  const VisibilityGraph g = VisibilityGraph::Build(scene.edges(), 0.5, 0.2);
  const std::optional<Route> route = g.ShortestRoute(kS, kT);
  ASSERT_TRUE(route.has_value());
  const double need = VisibilityGraph::RouteClearance(0.5, 0.2);
  for (size_t i = 0; i + 1 < route->points.size(); ++i) {
    for (size_t e = 0; e < scene.num_edges(); ++e) {
      const Segment2 edge = scene.edges().edge(e);
      const Segment2 link{route->points[i], route->points[i + 1]};
      EXPECT_FALSE(SegmentsIntersect(link, edge));
      EXPECT_GE(PointSegmentDistance(link.a, edge), need);
    }
  }
}

TEST(ChainPlanner, SBendNeedsAChain) {
  const Scene scene = SBend();
  PlanOptions options;
  absl::StatusOr<PlanResult> single = Plan(scene, kS, kT, options, nullptr);
  ASSERT_TRUE(single.ok());
  EXPECT_EQ(single->status, PlanStatus::kNoParabolicPath);
  options.allow_chain = true;
  absl::StatusOr<PlanResult> r = Plan(scene, kS, kT, options, nullptr);
  ASSERT_TRUE(r.ok());
  ExpectChain(scene, *r, 1e-12);
  EXPECT_LT(r->path->length, 1.10 * r->stats.route_lower_bound);
}

TEST(ChainPlanner, RobotRadiusIsRespected) {
  const Scene scene = SBend();
  PlanOptions options;
  options.allow_chain = true;
  options.robot_radius = 0.4;
  absl::StatusOr<PlanResult> r = Plan(scene, kS, kT, options, nullptr);
  ASSERT_TRUE(r.ok());
  ExpectChain(scene, *r, 0.4);
  EXPECT_GE(r->path->clearance, 0.4);
}

TEST(ChainPlanner, HeadingsAreHonoured) {
  const Scene scene = SBend();
  PlanOptions options;
  options.allow_chain = true;
  options.start_heading = -kPi / 2;  // Leave S downwards.
  options.goal_heading = kPi / 2;    // Arrive at T upwards.
  absl::StatusOr<PlanResult> r = Plan(scene, kS, kT, options, nullptr);
  ASSERT_TRUE(r.ok());
  ExpectChain(scene, *r, 1e-12);
  ASSERT_EQ(r->status, PlanStatus::kFoundChain);
  const auto& legs = r->path->segments;
  EXPECT_LT(AngleDiff(Angle(legs.front().control - legs.front().start), -kPi / 2), 1e-12);
  EXPECT_LT(AngleDiff(Angle(legs.back().goal - legs.back().control), kPi / 2), 1e-12);
}

TEST(ChainPlanner, CurvatureBoundIsRespected) {
  const Scene scene = SBend();
  PlanOptions options;
  options.allow_chain = true;
  options.max_curvature = 2.0;
  absl::StatusOr<PlanResult> r = Plan(scene, kS, kT, options, nullptr);
  ASSERT_TRUE(r.ok());
  ExpectChain(scene, *r, 1e-12);
  ASSERT_EQ(r->status, PlanStatus::kFoundChain);
  for (const PathSegment& leg : r->path->segments) {
    EXPECT_LE(SampledCurvature(leg), 2.0);
  }
}

TEST(ChainPlanner, SeparateRegionsHaveNoChain) {
  const Scene scene = Scene::Build(Polygon2{{{0, 0}, {10, 0}, {10, 10}, {0, 10}}}, {},
                                   {Polyline2{{{5, 0}, {5, 10}}}});
  PlanOptions options;
  options.allow_chain = true;
  absl::StatusOr<PlanResult> r = Plan(scene, {2, 5}, {8, 5}, options, nullptr);
  ASSERT_TRUE(r.ok());
  EXPECT_EQ(r->status, PlanStatus::kNoParabolicPath);
  EXPECT_EQ(r->stats.route_lower_bound, 0.0);
}

TEST(HeadingPlanner, StartHeadingFixesTheStartTangent) {
  const Scene scene = Scene::Build(Polygon2{{{0, 0}, {10, 0}, {10, 10}, {0, 10}}},
                                   {Polygon2{{{4, 4}, {6, 4}, {6, 6}, {4, 6}}}}, {});
  PlanOptions options;
  options.start_heading = 1.0;
  absl::StatusOr<PlanResult> r = Plan(scene, {1, 5}, {9, 5}, options, nullptr);
  ASSERT_TRUE(r.ok());
  ASSERT_EQ(r->status, PlanStatus::kFound);
  EXPECT_LT(AngleDiff(Angle(r->path->control - r->path->start), 1.0), 1e-12);
  EXPECT_GT(r->path->clearance, 0.0);
  options.start_heading.reset();
  options.goal_heading = -0.7;
  r = Plan(scene, {1, 5}, {9, 5}, options, nullptr);
  ASSERT_TRUE(r.ok());
  ASSERT_EQ(r->status, PlanStatus::kFound);
  EXPECT_LT(AngleDiff(Angle(r->path->goal - r->path->control), -0.7), 1e-12);
}

TEST(HeadingKernel, HeadingTowardGoalIsTheStraightSegment) {
  const Scene scene =
      Scene::Build(Polygon2{{{0, 0}, {10, 0}, {10, 10}, {0, 10}}}, {}, {});
  const HeadingRay ray = HeadingRay::Create({1, 5}, {9, 5}, 0.0, 8.0);
  ASSERT_TRUE(ray.degenerate());
  const IntervalSet clear = ray.ClearSet(scene.edges());
  ASSERT_EQ(clear.size(), 1u);
  EXPECT_EQ(clear.intervals()[0].lo, 0.0);
  EXPECT_NEAR(clear.intervals()[0].hi * ray.lambda_max(), 8.0, 1e-12);
  // Away from the goal every curve turns back through a cusp.
  EXPECT_TRUE(
      HeadingRay::Create({1, 5}, {9, 5}, kPi, 8.0).ClearSet(scene.edges()).empty());
}

TEST(PlanOptions, HeadingsAndCurvatureAreValidated) {
  const Scene scene = SBend();
  PlanOptions options;
  options.max_curvature = 0.0;
  EXPECT_EQ(ValidateQuery(scene, kS, kT, options).message(),
            "options.max_curvature: must be a finite number > 0, got 0");
  options.max_curvature.reset();
  options.goal_heading = std::nan("");
  EXPECT_EQ(ValidateQuery(scene, kS, kT, options).message(),
            "options.goal_heading: must be a finite number of radians, got nan");
}

}  // namespace
}  // namespace parapath
