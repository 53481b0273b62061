#include "proto/convert.h"

#include <cmath>
#include <functional>
#include <limits>
#include <string>
#include <utility>
#include <vector>

#include "absl/strings/match.h"
#include "core/planner.h"
#include "core/thread_pool.h"
#include "google/protobuf/util/message_differencer.h"
#include "gtest/gtest.h"

namespace parapath {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

v1::Point2 P(double x, double y) {
  v1::Point2 p;
  p.set_x(x);
  p.set_y(y);
  return p;
}

void SetPoints(google::protobuf::RepeatedPtrField<v1::Point2>* points,
               const std::vector<std::pair<double, double>>& xy) {
  points->Clear();
  for (const auto& [x, y] : xy) *points->Add() = P(x, y);
}

// A 10 x 10 square workspace, a box obstacle [4, 6]^2, a wall from (2, 8) to
// (8, 8); start (1, 1), goal (9, 1): the straight segment is clear.
v1::PlanPathRequest BaseRequest() {
  v1::PlanPathRequest r;
  v1::Scene* scene = r.mutable_scene();
  SetPoints(scene->mutable_workspace()->mutable_points(),
            {{0, 0}, {10, 0}, {10, 10}, {0, 10}});
  SetPoints(scene->add_obstacles()->mutable_points(), {{4, 4}, {6, 4}, {6, 6}, {4, 6}});
  SetPoints(scene->add_walls()->mutable_points(), {{2, 8}, {8, 8}});
  *r.mutable_start() = P(1, 1);
  *r.mutable_goal() = P(9, 1);
  return r;
}

v1::Point2* WorkspacePoint(v1::PlanPathRequest* r, int i) {
  return r->mutable_scene()->mutable_workspace()->mutable_points(i);
}
v1::Point2* ObstaclePoint(v1::PlanPathRequest* r, int i) {
  return r->mutable_scene()->mutable_obstacles(0)->mutable_points(i);
}
v1::Point2* WallPoint(v1::PlanPathRequest* r, int i) {
  return r->mutable_scene()->mutable_walls(0)->mutable_points(i);
}

struct BadCase {
  std::string name;
  std::function<void(v1::PlanPathRequest*)> mutate;
  absl::StatusCode code;
  std::string prefix;  // The message must start with this (the field path).
  SceneLimits limits = SceneLimits();
};

std::vector<BadCase> BadCases() {
  using C = absl::StatusCode;
  const C kInvalid = C::kInvalidArgument;
  std::vector<BadCase> cases = {
      // Endpoints against the workspace.
      {"start outside the workspace", [](auto* r) { *r->mutable_start() = P(-1, 5); },
       kInvalid, "start: outside scene.workspace"},
      {"goal outside the workspace", [](auto* r) { *r->mutable_goal() = P(11, 5); },
       kInvalid, "goal: outside scene.workspace"},
      {"start on the workspace boundary", [](auto* r) { *r->mutable_start() = P(0, 5); },
       kInvalid, "start: on the boundary of scene.workspace"},
      {"goal on a workspace corner", [](auto* r) { *r->mutable_goal() = P(10, 10); },
       kInvalid, "goal: on the boundary of scene.workspace"},
      // Endpoints against obstacles and walls.
      {"start inside an obstacle", [](auto* r) { *r->mutable_start() = P(5, 5); },
       kInvalid, "start: inside scene.obstacles[0]"},
      {"goal inside an obstacle", [](auto* r) { *r->mutable_goal() = P(4.5, 5.5); },
       kInvalid, "goal: inside scene.obstacles[0]"},
      {"start on an obstacle edge", [](auto* r) { *r->mutable_start() = P(4, 5); },
       kInvalid, "start: lies on an edge of scene.obstacles[0]"},
      {"start on a wall", [](auto* r) { *r->mutable_start() = P(5, 8); }, kInvalid,
       "start: lies on an edge of scene.walls[0]"},
      {"goal on a wall's end", [](auto* r) { *r->mutable_goal() = P(8, 8); }, kInvalid,
       "goal: lies on an edge of scene.walls[0]"},
      {"goal equals start", [](auto* r) { *r->mutable_goal() = P(1, 1); }, kInvalid,
       "goal: coincides with start"},
      {"start missing", [](auto* r) { r->clear_start(); }, kInvalid, "start: missing"},
      {"goal missing", [](auto* r) { r->clear_goal(); }, kInvalid, "goal: missing"},
      // Non-finite numbers.
      {"NaN in the workspace", [](auto* r) { WorkspacePoint(r, 1)->set_x(kNaN); },
       kInvalid, "scene.workspace.points[1]: coordinate is not a finite number"},
      {"+Inf in the workspace", [](auto* r) { WorkspacePoint(r, 2)->set_y(kInf); },
       kInvalid, "scene.workspace.points[2]: coordinate is not a finite number"},
      {"-Inf in the workspace", [](auto* r) { WorkspacePoint(r, 0)->set_x(-kInf); },
       kInvalid, "scene.workspace.points[0]: coordinate is not a finite number"},
      {"NaN in an obstacle", [](auto* r) { ObstaclePoint(r, 3)->set_y(kNaN); }, kInvalid,
       "scene.obstacles[0].points[3]: coordinate is not a finite number"},
      {"+Inf in an obstacle", [](auto* r) { ObstaclePoint(r, 2)->set_x(kInf); }, kInvalid,
       "scene.obstacles[0].points[2]: coordinate is not a finite number"},
      {"-Inf in an obstacle", [](auto* r) { ObstaclePoint(r, 0)->set_y(-kInf); },
       kInvalid, "scene.obstacles[0].points[0]: coordinate is not a finite number"},
      {"NaN in a wall", [](auto* r) { WallPoint(r, 1)->set_x(kNaN); }, kInvalid,
       "scene.walls[0].points[1]: coordinate is not a finite number"},
      {"+Inf in a wall", [](auto* r) { WallPoint(r, 0)->set_y(kInf); }, kInvalid,
       "scene.walls[0].points[0]: coordinate is not a finite number"},
      {"-Inf in a wall", [](auto* r) { WallPoint(r, 1)->set_y(-kInf); }, kInvalid,
       "scene.walls[0].points[1]: coordinate is not a finite number"},
      {"NaN in start", [](auto* r) { r->mutable_start()->set_x(kNaN); }, kInvalid,
       "start: coordinate is not a finite number"},
      {"+Inf in start", [](auto* r) { r->mutable_start()->set_y(kInf); }, kInvalid,
       "start: coordinate is not a finite number"},
      {"-Inf in goal", [](auto* r) { r->mutable_goal()->set_x(-kInf); }, kInvalid,
       "goal: coordinate is not a finite number"},
      {"NaN in goal", [](auto* r) { r->mutable_goal()->set_y(kNaN); }, kInvalid,
       "goal: coordinate is not a finite number"},
      {"NaN robot_radius", [](auto* r) { r->mutable_options()->set_robot_radius(kNaN); },
       kInvalid, "options.robot_radius: "},
      {"+Inf robot_radius", [](auto* r) { r->mutable_options()->set_robot_radius(kInf); },
       kInvalid, "options.robot_radius: "},
      {"-Inf robot_radius",
       [](auto* r) { r->mutable_options()->set_robot_radius(-kInf); }, kInvalid,
       "options.robot_radius: "},
      {"negative robot_radius",
       [](auto* r) { r->mutable_options()->set_robot_radius(-0.1); }, kInvalid,
       "options.robot_radius: "},
      {"start within robot_radius of an obstacle",
       [](auto* r) {
         *r->mutable_start() = P(3.5, 5);
         r->mutable_options()->set_robot_radius(1.0);
       },
       kInvalid, "start: 0.5 from scene.obstacles[0]"},
      {"goal within robot_radius of a wall",
       [](auto* r) {
         *r->mutable_goal() = P(5, 7.5);
         r->mutable_options()->set_robot_radius(0.5);
       },
       kInvalid, "goal: 0.5 from scene.walls[0]"},
      // Rings and chains with too few points.
      {"workspace with 0 points",
       [](auto* r) { r->mutable_scene()->mutable_workspace()->clear_points(); }, kInvalid,
       "scene.workspace.points: has 0 points, fewer than 3"},
      {"workspace missing", [](auto* r) { r->mutable_scene()->clear_workspace(); },
       kInvalid, "scene.workspace.points: has 0 points, fewer than 3"},
      {"workspace with 1 point",
       [](auto* r) {
         SetPoints(r->mutable_scene()->mutable_workspace()->mutable_points(), {{0, 0}});
       },
       kInvalid, "scene.workspace.points: has 1 point, fewer than 3"},
      {"workspace with 2 points",
       [](auto* r) {
         SetPoints(r->mutable_scene()->mutable_workspace()->mutable_points(),
                   {{0, 0}, {10, 0}});
       },
       kInvalid, "scene.workspace.points: has 2 points, fewer than 3"},
      {"obstacle with 0 points", [](auto* r) { r->mutable_scene()->add_obstacles(); },
       kInvalid, "scene.obstacles[1].points: has 0 points, fewer than 3"},
      {"obstacle with 1 point",
       [](auto* r) {
         SetPoints(r->mutable_scene()->mutable_obstacles(0)->mutable_points(), {{1, 1}});
       },
       kInvalid, "scene.obstacles[0].points: has 1 point, fewer than 3"},
      {"obstacle with 2 points",
       [](auto* r) {
         SetPoints(r->mutable_scene()->add_obstacles()->mutable_points(),
                   {{1, 1}, {2, 2}});
       },
       kInvalid, "scene.obstacles[1].points: has 2 points, fewer than 3"},
      {"wall with 0 points", [](auto* r) { r->mutable_scene()->add_walls(); }, kInvalid,
       "scene.walls[1].points: has 0 points, fewer than 2"},
      {"wall with 1 point",
       [](auto* r) {
         SetPoints(r->mutable_scene()->mutable_walls(0)->mutable_points(), {{3, 3}});
       },
       kInvalid, "scene.walls[0].points: has 1 point, fewer than 2"},
      // Repeated points.
      {"duplicate consecutive workspace points",
       [](auto* r) {
         SetPoints(r->mutable_scene()->mutable_workspace()->mutable_points(),
                   {{0, 0}, {10, 0}, {10, 0}, {10, 10}, {0, 10}});
       },
       kInvalid, "scene.workspace.points[2]: repeats the previous point"},
      {"duplicate consecutive obstacle points",
       [](auto* r) {
         SetPoints(r->mutable_scene()->mutable_obstacles(0)->mutable_points(),
                   {{4, 4}, {6, 4}, {6, 6}, {6, 6}, {4, 6}});
       },
       kInvalid, "scene.obstacles[0].points[3]: repeats the previous point"},
      {"obstacle ring closed explicitly",
       [](auto* r) {
         SetPoints(r->mutable_scene()->mutable_obstacles(0)->mutable_points(),
                   {{4, 4}, {6, 4}, {6, 6}, {4, 6}, {4, 4}});
       },
       kInvalid, "scene.obstacles[0].points[4]: repeats the first point"},
      {"duplicate consecutive wall points",
       [](auto* r) {
         SetPoints(r->mutable_scene()->mutable_walls(0)->mutable_points(),
                   {{2, 8}, {5, 8}, {5, 8}, {8, 8}});
       },
       kInvalid, "scene.walls[0].points[2]: repeats the previous point"},
      {"zero-length wall",
       [](auto* r) {
         SetPoints(r->mutable_scene()->add_walls()->mutable_points(), {{3, 3}, {3, 3}});
       },
       kInvalid, "scene.walls[1].points[1]: repeats the previous point"},
      // Bad workspace shapes.
      {"bow-tie workspace",
       [](auto* r) {
         SetPoints(r->mutable_scene()->mutable_workspace()->mutable_points(),
                   {{0, 0}, {10, 10}, {10, 0}, {0, 6}});
       },
       kInvalid, "scene.workspace.points: edges 0 and 2 intersect"},
      {"symmetric bow-tie workspace (zero signed area)",
       [](auto* r) {
         SetPoints(r->mutable_scene()->mutable_workspace()->mutable_points(),
                   {{0, 0}, {10, 10}, {10, 0}, {0, 10}});
       },
       kInvalid, "scene.workspace.points: "},
      {"zero-area workspace (a ring folding back on itself)",
       [](auto* r) {
         SetPoints(r->mutable_scene()->mutable_workspace()->mutable_points(),
                   {{0, 0}, {5, 0}, {10, 0}});
       },
       kInvalid, "scene.workspace.points: edges 1 and 2 intersect"},
      // Absurd sizes.
      {"workspace coordinate 1e300", [](auto* r) { WorkspacePoint(r, 2)->set_x(1e300); },
       kInvalid, "scene.workspace.points[2]: coordinate magnitude exceeds"},
      {"obstacle coordinate -1e300", [](auto* r) { ObstaclePoint(r, 1)->set_y(-1e300); },
       kInvalid, "scene.obstacles[0].points[1]: coordinate magnitude exceeds"},
      {"start coordinate 1e300", [](auto* r) { r->mutable_start()->set_x(1e300); },
       kInvalid, "start: outside scene.workspace"},
      {"theta_slices 10^8",
       [](auto* r) { r->mutable_options()->set_theta_slices(100'000'000); }, kInvalid,
       "options.theta_slices: 100000000 is outside"},
      {"theta_slices 3", [](auto* r) { r->mutable_options()->set_theta_slices(3); },
       kInvalid, "options.theta_slices: 3 is outside"},
      {"scene over max_edges", [](auto*) {}, C::kResourceExhausted,
       "scene: has 9 edges, over the limit of 5", SceneLimits{.max_edges = 5}},
      {"path_samples 1", [](auto* r) { r->mutable_options()->set_path_samples(1); },
       kInvalid, "options.path_samples: "},
      {"path_samples too many",
       [](auto* r) { r->mutable_options()->set_path_samples(kMaxPathSamples + 1); },
       kInvalid, "options.path_samples: "},
      {"raster rho cells over the limit",
       [](auto* r) {
         r->mutable_options()->set_cps_raster_rho_cells(kMaxCpsRasterRhoCells + 1);
       },
       kInvalid, "options.cps_raster_rho_cells: "},
      {"raster over the cell limit",
       [](auto* r) {
         r->mutable_options()->set_theta_slices(kMaxThetaSlices);
         r->mutable_options()->set_cps_raster_rho_cells(kMaxCpsRasterRhoCells);
       },
       C::kResourceExhausted, "options.cps_raster_rho_cells: "},
      // Headings and the curvature bound.
      {"max_curvature 0", [](auto* r) { r->mutable_options()->set_max_curvature(0.0); },
       kInvalid, "options.max_curvature: must be a finite number > 0, got 0"},
      {"max_curvature -1", [](auto* r) { r->mutable_options()->set_max_curvature(-1.0); },
       kInvalid, "options.max_curvature: "},
      {"max_curvature inf",
       [](auto* r) {
         r->mutable_options()->set_max_curvature(std::numeric_limits<double>::infinity());
       },
       kInvalid, "options.max_curvature: "},
      {"start_heading nan",
       [](auto* r) {
         r->mutable_options()->set_start_heading(
             std::numeric_limits<double>::quiet_NaN());
       },
       kInvalid, "options.start_heading: must be a finite number of radians"},
      {"goal_heading inf",
       [](auto* r) {
         r->mutable_options()->set_goal_heading(-std::numeric_limits<double>::infinity());
       },
       kInvalid, "options.goal_heading: must be a finite number of radians"},
      // Enum values outside the enum (proto3 enums are open).
      {"unknown objective 17",
       [](auto* r) {
         r->mutable_options()->set_objective(static_cast<v1::Objective>(17));
       },
       kInvalid, "options.objective: unknown value 17"},
      {"unknown objective -1",
       [](auto* r) {
         r->mutable_options()->set_objective(static_cast<v1::Objective>(-1));
       },
       kInvalid, "options.objective: "},
      // The scene source.
      {"no scene and no scene_id", [](auto* r) { r->clear_scene(); }, kInvalid,
       "scene: "},
      {"empty scene_id", [](auto* r) { r->set_scene_id(""); }, kInvalid, "scene_id: "},
      {"scene_id too long",
       [](auto* r) { r->set_scene_id(std::string(kMaxSceneIdBytes + 1, 'a')); }, kInvalid,
       "scene_id: "},
  };
  return cases;
}

TEST(PlanQueryFromProto, RejectsBadRequestsNamingTheField) {
  for (const BadCase& c : BadCases()) {
    SCOPED_TRACE(c.name);
    v1::PlanPathRequest request = BaseRequest();
    c.mutate(&request);
    const absl::StatusOr<PlanQuery> query = PlanQueryFromProto(request, c.limits);
    ASSERT_FALSE(query.ok());
    EXPECT_EQ(query.status().code(), c.code) << query.status();
    EXPECT_TRUE(absl::StartsWith(query.status().message(), c.prefix))
        << "message: " << query.status().message() << "\nexpected prefix: " << c.prefix;
  }
}

TEST(PlanQueryFromProto, ConvertsAValidRequest) {
  v1::PlanPathRequest request = BaseRequest();
  request.mutable_options()->set_objective(v1::OBJECTIVE_SAFEST);
  request.mutable_options()->set_robot_radius(0.25);
  request.mutable_options()->set_path_samples(16);
  request.mutable_options()->set_include_cps(true);
  request.mutable_options()->set_cps_raster_rho_cells(32);
  const absl::StatusOr<PlanQuery> query = PlanQueryFromProto(request);
  ASSERT_TRUE(query.ok()) << query.status();
  ASSERT_NE(query->scene, nullptr);
  EXPECT_TRUE(query->scene_id.empty());
  EXPECT_EQ(query->scene->workspace().points.size(), 4u);
  EXPECT_EQ(query->scene->obstacles().size(), 1u);
  EXPECT_EQ(query->scene->walls().size(), 1u);
  EXPECT_EQ(query->scene->num_edges(), 4u + 4u + 1u);
  EXPECT_EQ(query->start, (Point2{1, 1}));
  EXPECT_EQ(query->goal, (Point2{9, 1}));
  EXPECT_EQ(query->options.plan.theta_slices, kDefaultThetaSlices);
  EXPECT_EQ(query->options.plan.objective, Objective::kSafest);
  EXPECT_EQ(query->options.plan.robot_radius, 0.25);
  EXPECT_EQ(query->options.plan.path_samples, 16u);
  EXPECT_TRUE(query->options.include_cps);
  EXPECT_EQ(query->options.cps_raster_rho_cells, 32u);
}

TEST(PlanQueryFromProto, KeepsExplicitThetaSlices) {
  v1::PlanPathRequest request = BaseRequest();
  request.mutable_options()->set_theta_slices(kMinThetaSlices);
  const absl::StatusOr<PlanQuery> query = PlanQueryFromProto(request);
  ASSERT_TRUE(query.ok()) << query.status();
  EXPECT_EQ(query->options.plan.theta_slices, kMinThetaSlices);
}

TEST(ObjectiveFromProto, UnspecifiedIsShortest) {
  const absl::StatusOr<Objective> converted =
      ObjectiveFromProto(v1::OBJECTIVE_UNSPECIFIED);
  ASSERT_TRUE(converted.ok()) << converted.status();
  EXPECT_EQ(*converted, Objective::kShortest);
  EXPECT_EQ(ToProto(Objective::kShortest), v1::OBJECTIVE_SHORTEST);
}

TEST(ObjectiveFromProto, MapsEveryValueBothWays) {
  const std::vector<std::pair<v1::Objective, Objective>> pairs = {
      {v1::OBJECTIVE_SHORTEST, Objective::kShortest},
      {v1::OBJECTIVE_SAFEST, Objective::kSafest},
      {v1::OBJECTIVE_CPS_CENTER, Objective::kCpsCenter},
      {v1::OBJECTIVE_WIDEST_RANGE, Objective::kWidestRange},
      {v1::OBJECTIVE_FIRST_FOUND, Objective::kFirstFound}};
  for (const auto& [proto, core] : pairs) {
    SCOPED_TRACE(v1::Objective_Name(proto));
    const absl::StatusOr<Objective> converted = ObjectiveFromProto(proto);
    ASSERT_TRUE(converted.ok());
    EXPECT_EQ(*converted, core);
    EXPECT_EQ(ToProto(core), proto);
  }
}

TEST(PlanQueryFromProto, ReportsASceneIdForTheCallerToLookUp) {
  v1::PlanPathRequest request = BaseRequest();
  request.set_scene_id("sha256:abc");
  const absl::StatusOr<PlanQuery> query = PlanQueryFromProto(request);
  ASSERT_TRUE(query.ok()) << query.status();
  EXPECT_EQ(query->scene, nullptr);
  EXPECT_EQ(query->scene_id, "sha256:abc");
  EXPECT_EQ(query->start, (Point2{1, 1}));
}

TEST(InlinePlanQueryFromProto, RefusesASceneId) {
  v1::PlanPathRequest request = BaseRequest();
  request.set_scene_id("sha256:abc");
  const absl::StatusOr<PlanQuery> query = InlinePlanQueryFromProto(request);
  ASSERT_FALSE(query.ok());
  EXPECT_EQ(query.status().code(), absl::StatusCode::kInvalidArgument);
  EXPECT_TRUE(absl::StartsWith(query.status().message(), "scene_id: "))
      << query.status().message();

  const absl::StatusOr<PlanQuery> inline_query = InlinePlanQueryFromProto(BaseRequest());
  ASSERT_TRUE(inline_query.ok()) << inline_query.status();
  EXPECT_NE(inline_query->scene, nullptr);
}

TEST(AttachScene, ValidatesTheEndpointsAgainstTheStoredScene) {
  const absl::StatusOr<Scene> scene = SceneFromProto(BaseRequest().scene());
  ASSERT_TRUE(scene.ok()) << scene.status();
  auto stored = std::make_shared<const Scene>(*scene);

  v1::PlanPathRequest request = BaseRequest();
  request.set_scene_id("id");
  *request.mutable_start() = P(5, 5);
  absl::StatusOr<PlanQuery> query = PlanQueryFromProto(request);
  ASSERT_TRUE(query.ok()) << query.status();
  const absl::Status bad = AttachScene(stored, &*query);
  EXPECT_EQ(bad.code(), absl::StatusCode::kInvalidArgument);
  EXPECT_TRUE(absl::StartsWith(bad.message(), "start: inside scene.obstacles[0]"))
      << bad.message();
  EXPECT_EQ(query->scene, nullptr);

  *request.mutable_start() = P(1, 1);
  query = PlanQueryFromProto(request);
  ASSERT_TRUE(query.ok()) << query.status();
  ASSERT_TRUE(AttachScene(stored, &*query).ok());
  EXPECT_EQ(query->scene, stored);
}

TEST(QueryFromProto, PrefixesMessagesWithTheQuery) {
  const absl::StatusOr<Scene> scene = SceneFromProto(BaseRequest().scene());
  ASSERT_TRUE(scene.ok()) << scene.status();
  struct Case {
    std::string name;
    v1::Query query;
    std::string prefix;
  };
  v1::Query inside;
  *inside.mutable_start() = P(5, 5);
  *inside.mutable_goal() = P(9, 1);
  v1::Query nan = inside;
  *nan.mutable_start() = P(kNaN, 1);
  v1::Query no_goal;
  *no_goal.mutable_start() = P(1, 1);
  v1::Query same = no_goal;
  *same.mutable_goal() = P(1, 1);
  const std::vector<Case> cases = {
      {"start inside an obstacle", inside, "queries[3].start: inside scene.obstacles[0]"},
      {"NaN start", nan, "queries[3].start: coordinate is not a finite number"},
      {"goal missing", no_goal, "queries[3].goal: missing"},
      {"goal equals start", same, "queries[3].goal: coincides with start"},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.name);
    const absl::StatusOr<Endpoints> e =
        QueryFromProto(c.query, *scene, PlanOptions(), "queries[3]");
    ASSERT_FALSE(e.ok());
    EXPECT_EQ(e.status().code(), absl::StatusCode::kInvalidArgument);
    EXPECT_TRUE(absl::StartsWith(e.status().message(), c.prefix)) << e.status().message();
  }
  v1::Query good;
  *good.mutable_start() = P(1, 1);
  *good.mutable_goal() = P(9, 9);
  const absl::StatusOr<Endpoints> e =
      QueryFromProto(good, *scene, PlanOptions(), "queries[0]");
  ASSERT_TRUE(e.ok()) << e.status();
  EXPECT_EQ(e->start, (Point2{1, 1}));
  EXPECT_EQ(e->goal, (Point2{9, 9}));
}

TEST(SceneFromProto, RoundTripsThroughToProto) {
  const v1::Scene original = BaseRequest().scene();
  const absl::StatusOr<Scene> scene = SceneFromProto(original);
  ASSERT_TRUE(scene.ok()) << scene.status();
  EXPECT_TRUE(
      google::protobuf::util::MessageDifferencer::Equals(ToProto(*scene), original));
}

TEST(OptionsFromProto, HeadingsCurvatureAndChainsRoundTrip) {
  v1::PlanOptions original;
  original.set_theta_slices(360);
  // Unset (OBJECTIVE_UNSPECIFIED) reads as shortest and writes back named.
  original.set_objective(v1::OBJECTIVE_SHORTEST);
  original.set_start_heading(-0.5);
  original.set_goal_heading(2.0);
  original.set_max_curvature(0.25);
  original.set_allow_chain(true);
  const absl::StatusOr<RequestOptions> options = OptionsFromProto(original);
  ASSERT_TRUE(options.ok()) << options.status();
  EXPECT_EQ(options->plan.start_heading, -0.5);
  EXPECT_EQ(options->plan.goal_heading, 2.0);
  EXPECT_EQ(options->plan.max_curvature, 0.25);
  EXPECT_TRUE(options->plan.allow_chain);
  EXPECT_TRUE(
      google::protobuf::util::MessageDifferencer::Equals(ToProto(*options), original));
  // Unset stays unset.
  const absl::StatusOr<RequestOptions> plain = OptionsFromProto(v1::PlanOptions());
  ASSERT_TRUE(plain.ok());
  EXPECT_FALSE(plain->plan.start_heading.has_value());
  EXPECT_FALSE(plain->plan.max_curvature.has_value());
  EXPECT_FALSE(ToProto(*plain).has_max_curvature());
}

TEST(ToProto, FoundChainCarriesTheSegments) {
  PlanResult result{
      PlanStatus::kFoundChain,
      std::nullopt,
      Cps(QueryFrame::Create({1, 1}, {5, 1}, Polygon2{{{0, 0}, {6, 0}, {6, 3}}}), {},
          false),
      {}};
  PlannedPath path;
  path.start = {1, 1};
  path.goal = {5, 1};
  path.control = {2, 2};
  path.length = 4.5;
  path.segments = {{{1, 1}, {2, 2}, {3, 2}}, {{3, 2}, {4, 2}, {5, 1}}};
  result.path = path;
  result.stats.route_lower_bound = 4.25;
  const v1::PlanPathResponse out = ToProto(result, RequestOptions());
  EXPECT_EQ(out.status(), v1::PLAN_STATUS_FOUND_CHAIN);
  ASSERT_EQ(out.path().segments_size(), 2);
  EXPECT_EQ(out.path().segments(1).control().x(), 4.0);
  EXPECT_EQ(out.path().segments(1).goal().y(), 1.0);
  EXPECT_EQ(out.path().length(), 4.5);
  EXPECT_EQ(out.stats().route_lower_bound(), 4.25);
}

TEST(OptionsFromProto, RoundTripsThroughToProto) {
  v1::PlanOptions original;
  original.set_theta_slices(720);
  original.set_objective(v1::OBJECTIVE_CPS_CENTER);
  original.set_robot_radius(0.5);
  original.set_include_cps(true);
  original.set_path_samples(10);
  original.set_cps_raster_rho_cells(64);
  const absl::StatusOr<RequestOptions> options = OptionsFromProto(original);
  ASSERT_TRUE(options.ok()) << options.status();
  EXPECT_TRUE(
      google::protobuf::util::MessageDifferencer::Equals(ToProto(*options), original));
}

TEST(OptionsFromProto, IncludeCpsAsksFirstFoundForTheFullCps) {
  v1::PlanOptions options;
  options.set_theta_slices(360);
  options.set_objective(v1::OBJECTIVE_FIRST_FOUND);
  absl::StatusOr<RequestOptions> converted = OptionsFromProto(options);
  ASSERT_TRUE(converted.ok()) << converted.status();
  EXPECT_EQ(converted->plan.objective, Objective::kFirstFound);
  EXPECT_FALSE(converted->plan.full_cps);
  options.set_include_cps(true);
  converted = OptionsFromProto(options);
  ASSERT_TRUE(converted.ok()) << converted.status();
  EXPECT_TRUE(converted->plan.full_cps);
  EXPECT_TRUE(
      google::protobuf::util::MessageDifferencer::Equals(ToProto(*converted), options));
}

TEST(ObjectiveFromProto, UnknownValueListsFirstFound) {
  const absl::StatusOr<Objective> converted =
      ObjectiveFromProto(static_cast<v1::Objective>(6));
  ASSERT_FALSE(converted.ok());
  EXPECT_EQ(converted.status().message(),
            "options.objective: unknown value 6 (expected OBJECTIVE_SHORTEST, "
            "OBJECTIVE_SAFEST, OBJECTIVE_CPS_CENTER, OBJECTIVE_WIDEST_RANGE or "
            "OBJECTIVE_FIRST_FOUND)");
}

// Plans the base request with `request_options`, in core.
PlanResult PlanBase(const v1::PlanPathRequest& request, PlanQuery* query_out) {
  absl::StatusOr<PlanQuery> query = PlanQueryFromProto(request);
  EXPECT_TRUE(query.ok()) << query.status();
  ThreadPool pool(2);
  absl::StatusOr<PlanResult> result =
      Plan(*query->scene, query->start, query->goal, query->options.plan, &pool);
  EXPECT_TRUE(result.ok()) << result.status();
  *query_out = *query;
  return *std::move(result);
}

void ExpectPoint(const v1::Point2& p, Point2 q) {
  EXPECT_EQ(p.x(), q.x);
  EXPECT_EQ(p.y(), q.y);
}

TEST(ToProto, PlanResponseKeepsTheNumbers) {
  v1::PlanPathRequest request = BaseRequest();
  *request.mutable_start() = P(1, 5);
  *request.mutable_goal() = P(9, 5);  // Through the obstacle: the path must bend.
  request.mutable_options()->set_include_cps(true);
  request.mutable_options()->set_cps_raster_rho_cells(16);
  request.mutable_options()->set_path_samples(5);
  request.mutable_options()->set_theta_slices(72);
  PlanQuery query;
  const PlanResult result = PlanBase(request, &query);
  ASSERT_EQ(result.status, PlanStatus::kFound);
  ASSERT_TRUE(result.path.has_value());

  const v1::PlanPathResponse response = ToProto(result, query.options);
  EXPECT_EQ(response.status(), v1::PLAN_STATUS_FOUND);
  const PlannedPath& path = *result.path;
  ASSERT_TRUE(response.has_path());
  ExpectPoint(response.path().start(), path.start);
  ExpectPoint(response.path().control(), path.control);
  ExpectPoint(response.path().goal(), path.goal);
  EXPECT_EQ(response.path().theta(), path.theta);
  EXPECT_EQ(response.path().rho(), path.rho);
  EXPECT_EQ(response.path().length(), path.length);
  EXPECT_EQ(response.path().clearance(), path.clearance);
  EXPECT_EQ(response.path().max_curvature(), path.max_curvature);
  ASSERT_EQ(response.path().samples_size(), 5);
  for (int i = 0; i < 5; ++i) ExpectPoint(response.path().samples(i), path.samples[i]);

  const v1::PlanStats& stats = response.stats();
  EXPECT_EQ(stats.theta_slices(), result.stats.theta_slices);
  EXPECT_EQ(stats.scene_edges(), result.stats.scene_edges);
  EXPECT_EQ(stats.kernel_edges(), result.stats.kernel_edges);
  EXPECT_EQ(stats.clear_fraction(), result.stats.clear_fraction);
  EXPECT_EQ(stats.candidates_checked(), result.stats.candidates_checked);
  EXPECT_EQ(stats.map_seconds(), result.stats.map_seconds);
  EXPECT_EQ(stats.select_seconds(), result.stats.select_seconds);
  EXPECT_EQ(stats.slices_mapped(), 72u);

  ASSERT_TRUE(response.has_cps());
  const v1::CpsGrid& grid = response.cps();
  const Cps& cps = result.cps;
  EXPECT_EQ(grid.theta_slices(), 72u);
  ASSERT_EQ(grid.slices_size(), 72);
  for (int k = 0; k < 72; ++k) {
    SCOPED_TRACE(k);
    const CpsSlice& slice = cps.slices()[k];
    EXPECT_EQ(grid.slices(k).theta(), slice.theta);
    ASSERT_EQ(grid.slices(k).clear_size(), static_cast<int>(slice.clear.size()));
    for (size_t i = 0; i < slice.clear.size(); ++i) {
      EXPECT_EQ(grid.slices(k).clear(i).lo(), slice.clear.intervals()[i].lo);
      EXPECT_EQ(grid.slices(k).clear(i).hi(), slice.clear.intervals()[i].hi);
    }
  }
  ExpectPoint(grid.start(), {1, 5});
  ExpectPoint(grid.goal(), {9, 5});
  ExpectPoint(grid.center(), {5, 5});
  EXPECT_EQ(grid.max_control_distance(), 2.0 * cps.frame().r_star());
  // The frame turns (theta, rho) into the path's control point.
  const double theta = response.path().theta();
  const double rho = response.path().rho();
  const double dx = grid.goal().x() - grid.start().x();
  const double dy = grid.goal().y() - grid.start().y();
  const double scale = grid.max_control_distance() / std::hypot(dx, dy);
  EXPECT_NEAR(
      grid.center().x() + rho * scale * (std::cos(theta) * dx - std::sin(theta) * dy),
      path.control.x, 1e-12);
  EXPECT_NEAR(
      grid.center().y() + rho * scale * (std::sin(theta) * dx + std::cos(theta) * dy),
      path.control.y, 1e-12);

  const CpsRaster raster = cps.Raster(16);
  EXPECT_EQ(grid.rho_cells(), 16u);
  EXPECT_EQ(grid.raster(), std::string(raster.clear.begin(), raster.clear.end()));
}

TEST(ToProto, PlanResponseOmitsTheCpsUnlessAsked) {
  PlanQuery query;
  const PlanResult result = PlanBase(BaseRequest(), &query);
  const v1::PlanPathResponse response = ToProto(result, query.options);
  EXPECT_FALSE(response.has_cps());
  EXPECT_TRUE(response.has_stats());
  EXPECT_EQ(response.status(), v1::PLAN_STATUS_FOUND);
}

TEST(ToProto, CpsGridHasNoRasterByDefault) {
  PlanQuery query;
  v1::PlanPathRequest request = BaseRequest();
  request.mutable_options()->set_include_cps(true);  // SHORTEST maps every slice.
  const PlanResult result = PlanBase(request, &query);
  const v1::CpsGrid grid = ToProto(result.cps);
  EXPECT_EQ(grid.rho_cells(), 0u);
  EXPECT_TRUE(grid.raster().empty());
  EXPECT_EQ(grid.slices_size(), 360);
}

TEST(ToProto, NoParabolicPathHasNoPath) {
  v1::PlanPathRequest request = BaseRequest();
  // A wall across the whole workspace between start and goal.
  SetPoints(request.mutable_scene()->add_walls()->mutable_points(), {{3, 0}, {3, 10}});
  PlanQuery query;
  const PlanResult result = PlanBase(request, &query);
  ASSERT_EQ(result.status, PlanStatus::kNoParabolicPath);
  const v1::PlanPathResponse response = ToProto(result, query.options);
  EXPECT_EQ(response.status(), v1::PLAN_STATUS_NO_PARABOLIC_PATH);
  EXPECT_FALSE(response.has_path());
  EXPECT_EQ(response.stats().clear_fraction(), 0.0);
}

TEST(ToProto, FirstFoundCarriesSlicesMappedAndTheCpsOnlyWhenAsked) {
  v1::PlanPathRequest request = BaseRequest();
  *request.mutable_start() = P(1, 5);
  *request.mutable_goal() = P(9, 5);  // Through the obstacle: the path must bend.
  request.mutable_options()->set_objective(v1::OBJECTIVE_FIRST_FOUND);
  PlanQuery query;
  const PlanResult early = PlanBase(request, &query);
  ASSERT_EQ(early.status, PlanStatus::kFound);
  v1::PlanPathResponse response = ToProto(early, query.options);
  EXPECT_EQ(response.status(), v1::PLAN_STATUS_FOUND);
  EXPECT_FALSE(response.has_cps());
  EXPECT_GT(response.stats().slices_mapped(), 0u);
  EXPECT_LT(response.stats().slices_mapped(), 360u);
  EXPECT_EQ(response.stats().theta_slices(), 360u);
  // Even when asked for (a caller that builds its options by hand), an early
  // stop's CPS converts to a grid with no slices, not to blocked ones.
  RequestOptions with_cps = query.options;
  with_cps.include_cps = true;
  with_cps.cps_raster_rho_cells = 8;
  response = ToProto(early, with_cps);
  ASSERT_TRUE(response.has_cps());
  EXPECT_EQ(response.cps().slices_size(), 0);
  EXPECT_EQ(response.cps().theta_slices(), 0u);
  EXPECT_TRUE(response.cps().raster().empty());

  // include_cps through the conversion: every slice is mapped, the same path.
  request.mutable_options()->set_include_cps(true);
  request.mutable_options()->set_cps_raster_rho_cells(8);
  const PlanResult full = PlanBase(request, &query);
  ASSERT_EQ(full.status, PlanStatus::kFound);
  response = ToProto(full, query.options);
  EXPECT_EQ(response.stats().slices_mapped(), 360u);
  ASSERT_TRUE(response.has_cps());
  EXPECT_EQ(response.cps().slices_size(), 360);
  EXPECT_EQ(response.cps().raster().size(), 360u * 8u);
  EXPECT_EQ(response.path().control().x(), early.path->control.x);
  EXPECT_EQ(response.path().control().y(), early.path->control.y);
}

TEST(ToProto, PlanStatsSaturatesHugeCounts) {
  PlanStats stats;
  stats.scene_edges = size_t{1} << 40;
  EXPECT_EQ(ToProto(stats).scene_edges(), std::numeric_limits<uint32_t>::max());
}

}  // namespace
}  // namespace parapath
