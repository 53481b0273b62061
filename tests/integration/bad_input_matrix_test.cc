// The bad-input matrix: one real PlannerServer in-process on 127.0.0.1:0 with
// the default limits, and a table of spoiled requests sent over gRPC. Each
// case must end with its documented code (INVALID_ARGUMENT, or
// RESOURCE_EXHAUSTED for a size over a limit, NOT_FOUND for an unknown scene
// id, DEADLINE_EXCEEDED for a 1 us deadline) and a message that starts with
// the path of the offending field (or, for gRPC's own message size check,
// names the limit); and after every case the same server must still answer a
// good PlanPath with FOUND. Each case goes through PlanPath (unary) and
// StreamCps (the streaming error path).
//
// service_test.cc's BadInputsAreInvalidArgumentNamingTheField checks a few of
// these cases on every rpc; this matrix covers every numeric field and every
// shape rule, on two rpcs.

#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <functional>
#include <limits>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "absl/strings/match.h"
#include "absl/strings/str_cat.h"
#include "grpcpp/grpcpp.h"
#include "gtest/gtest.h"
#include "parapath/v1/planner.grpc.pb.h"
#include "proto/convert.h"
#include "server/server.h"
#include "tests/integration/server_test_util.h"

namespace parapath {
namespace {

using integration::HealthCheck;
using integration::HttpGet;
using integration::MetricValue;
using integration::StatusText;
using integration::WaitFor;
using HealthResponse = grpc::health::v1::HealthCheckResponse;
using Code = grpc::StatusCode;

constexpr double kNan = std::numeric_limits<double>::quiet_NaN();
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

// The base request every case spoils: a 10 x 10 room, a square obstacle
// [4, 6]^2, a wall (2, 8)-(3, 9), from (1, 5) to (9, 5). Valid.
v1::PlanPathRequest BaseRequest() {
  v1::PlanPathRequest r;
  SetPoints(r.mutable_scene()->mutable_workspace()->mutable_points(),
            {{0, 0}, {10, 0}, {10, 10}, {0, 10}});
  SetPoints(r.mutable_scene()->add_obstacles()->mutable_points(),
            {{4, 4}, {6, 4}, {6, 6}, {4, 6}});
  SetPoints(r.mutable_scene()->add_walls()->mutable_points(), {{2, 8}, {3, 9}});
  *r.mutable_start() = P(1, 5);
  *r.mutable_goal() = P(9, 5);
  r.mutable_options()->set_theta_slices(90);
  return r;
}

// The good call made after every case: an empty room, FOUND.
v1::PlanPathRequest GoodRequest() {
  v1::PlanPathRequest r;
  SetPoints(r.mutable_scene()->mutable_workspace()->mutable_points(),
            {{0, 0}, {10, 0}, {10, 10}, {0, 10}});
  *r.mutable_start() = P(1, 1);
  *r.mutable_goal() = P(9, 9);
  r.mutable_options()->set_theta_slices(90);
  return r;
}

// `squares` 0.5 x 0.5 squares on a grid in the workspace [0, side]^2 (4 edges
// each), start and goal in the free margin below them.
v1::Scene ManySquares(int squares) {
  v1::Scene scene;
  int side = 1;
  while (side * side < squares) ++side;
  SetPoints(
      scene.mutable_workspace()->mutable_points(),
      {{0, -2}, {double(side), -2}, {double(side), double(side)}, {0, double(side)}});
  for (int k = 0; k < squares; ++k) {
    const double x = k % side + 0.25;
    const double y = k / side + 0.25;
    SetPoints(scene.add_obstacles()->mutable_points(),
              {{x, y}, {x + 0.5, y}, {x + 0.5, y + 0.5}, {x, y + 0.5}});
  }
  return scene;
}

struct Case {
  std::string name;
  std::function<void(v1::PlanPathRequest*)> spoil;
  Code code;
  std::string field;  // The message starts with it (contains, for gRPC's own).
  // The call's deadline; the default gives large requests time to travel.
  std::chrono::microseconds deadline = std::chrono::seconds(60);
  bool message_contains = false;  // `field` may appear anywhere in the message.
};

// Every numeric field of the base request, with how to set it and its name
// in messages.
struct NumericField {
  std::string name;
  std::function<void(v1::PlanPathRequest*, double)> set;
  std::string field;
};

std::vector<NumericField> NumericFields() {
  return {
      {"start.x", [](v1::PlanPathRequest* r, double v) { r->mutable_start()->set_x(v); },
       "start"},
      {"start.y", [](v1::PlanPathRequest* r, double v) { r->mutable_start()->set_y(v); },
       "start"},
      {"goal.x", [](v1::PlanPathRequest* r, double v) { r->mutable_goal()->set_x(v); },
       "goal"},
      {"goal.y", [](v1::PlanPathRequest* r, double v) { r->mutable_goal()->set_y(v); },
       "goal"},
      {"workspace x",
       [](v1::PlanPathRequest* r, double v) {
         r->mutable_scene()->mutable_workspace()->mutable_points(1)->set_x(v);
       },
       "scene.workspace.points[1]"},
      {"workspace y",
       [](v1::PlanPathRequest* r, double v) {
         r->mutable_scene()->mutable_workspace()->mutable_points(2)->set_y(v);
       },
       "scene.workspace.points[2]"},
      {"obstacle x",
       [](v1::PlanPathRequest* r, double v) {
         r->mutable_scene()->mutable_obstacles(0)->mutable_points(3)->set_x(v);
       },
       "scene.obstacles[0].points[3]"},
      {"obstacle y",
       [](v1::PlanPathRequest* r, double v) {
         r->mutable_scene()->mutable_obstacles(0)->mutable_points(0)->set_y(v);
       },
       "scene.obstacles[0].points[0]"},
      {"wall x",
       [](v1::PlanPathRequest* r, double v) {
         r->mutable_scene()->mutable_walls(0)->mutable_points(0)->set_x(v);
       },
       "scene.walls[0].points[0]"},
      {"wall y",
       [](v1::PlanPathRequest* r, double v) {
         r->mutable_scene()->mutable_walls(0)->mutable_points(1)->set_y(v);
       },
       "scene.walls[0].points[1]"},
      {"robot_radius",
       [](v1::PlanPathRequest* r, double v) {
         r->mutable_options()->set_robot_radius(v);
       },
       "options.robot_radius"},
  };
}

std::vector<Case> Cases() {
  std::vector<Case> cases;
  const Code kInvalid = Code::INVALID_ARGUMENT;
  const Code kExhausted = Code::RESOURCE_EXHAUSTED;

  // NaN and +-Inf in every numeric field.
  for (const NumericField& f : NumericFields()) {
    for (const auto& [label, value] :
         {std::pair{"NaN", kNan}, {"+Inf", kInf}, {"-Inf", -kInf}}) {
      cases.push_back(
          {absl::StrCat(label, " in ", f.name),
           [set = f.set, value = value](v1::PlanPathRequest* r) { set(r, value); },
           kInvalid, f.field});
    }
  }
  cases.push_back({"coordinate 1e300 (finite, over the magnitude limit)",
                   [](v1::PlanPathRequest* r) {
                     r->mutable_scene()->mutable_obstacles(0)->mutable_points(1)->set_x(
                         1e300);
                   },
                   kInvalid, "scene.obstacles[0].points[1]"});

  // Rings and chains with too few points.
  auto workspace = [](v1::PlanPathRequest* r) {
    return r->mutable_scene()->mutable_workspace()->mutable_points();
  };
  auto obstacle = [](v1::PlanPathRequest* r) {
    return r->mutable_scene()->mutable_obstacles(0)->mutable_points();
  };
  auto wall = [](v1::PlanPathRequest* r) {
    return r->mutable_scene()->mutable_walls(0)->mutable_points();
  };
  cases.push_back({"no workspace",
                   [](v1::PlanPathRequest* r) { r->mutable_scene()->clear_workspace(); },
                   kInvalid, "scene.workspace.points"});
  cases.push_back({"empty workspace ring",
                   [=](v1::PlanPathRequest* r) { workspace(r)->Clear(); }, kInvalid,
                   "scene.workspace.points"});
  cases.push_back({"1-point workspace ring",
                   [=](v1::PlanPathRequest* r) {
                     SetPoints(workspace(r), {{0, 0}});
                   },
                   kInvalid, "scene.workspace.points"});
  cases.push_back({"2-point workspace ring",
                   [=](v1::PlanPathRequest* r) {
                     SetPoints(workspace(r), {{0, 0}, {10, 0}});
                   },
                   kInvalid, "scene.workspace.points"});
  cases.push_back({"empty obstacle ring",
                   [=](v1::PlanPathRequest* r) { obstacle(r)->Clear(); }, kInvalid,
                   "scene.obstacles[0].points"});
  cases.push_back({"1-point obstacle ring",
                   [=](v1::PlanPathRequest* r) {
                     SetPoints(obstacle(r), {{5, 5}});
                   },
                   kInvalid, "scene.obstacles[0].points"});
  cases.push_back({"2-point obstacle ring",
                   [=](v1::PlanPathRequest* r) {
                     SetPoints(obstacle(r), {{4, 4}, {6, 6}});
                   },
                   kInvalid, "scene.obstacles[0].points"});
  cases.push_back({"empty wall", [=](v1::PlanPathRequest* r) { wall(r)->Clear(); },
                   kInvalid, "scene.walls[0].points"});
  cases.push_back({"1-point wall",
                   [=](v1::PlanPathRequest* r) {
                     SetPoints(wall(r), {{2, 8}});
                   },
                   kInvalid, "scene.walls[0].points"});
  cases.push_back({"zero-area workspace (collinear points)",
                   [=](v1::PlanPathRequest* r) {
                     SetPoints(workspace(r), {{0, 0}, {5, 0}, {10, 0}});
                   },
                   kInvalid, "scene.workspace"});

  // Shapes.
  cases.push_back({"self-intersecting workspace (a bow tie)",
                   [=](v1::PlanPathRequest* r) {
                     SetPoints(workspace(r), {{0, 0}, {10, 10}, {10, 0}, {0, 10}});
                   },
                   kInvalid, "scene.workspace"});
  cases.push_back(
      {"duplicate consecutive workspace points",
       [=](v1::PlanPathRequest* r) {
         SetPoints(workspace(r), {{0, 0}, {10, 0}, {10, 0}, {10, 10}, {0, 10}});
       },
       kInvalid, "scene.workspace.points[2]"});
  cases.push_back({"duplicate consecutive obstacle points",
                   [=](v1::PlanPathRequest* r) {
                     SetPoints(obstacle(r), {{4, 4}, {6, 4}, {6, 6}, {6, 6}, {4, 6}});
                   },
                   kInvalid, "scene.obstacles[0].points[3]"});
  cases.push_back({"obstacle ring closed by repeating its first point",
                   [=](v1::PlanPathRequest* r) {
                     SetPoints(obstacle(r), {{4, 4}, {6, 4}, {6, 6}, {4, 6}, {4, 4}});
                   },
                   kInvalid, "scene.obstacles[0].points[4]"});
  cases.push_back({"zero-length wall (two equal points)",
                   [=](v1::PlanPathRequest* r) {
                     SetPoints(wall(r), {{2, 8}, {2, 8}});
                   },
                   kInvalid, "scene.walls[0].points[1]"});
  cases.push_back({"wall with a zero-length segment in the middle",
                   [=](v1::PlanPathRequest* r) {
                     SetPoints(wall(r), {{2, 8}, {3, 9}, {3, 9}, {4, 9}});
                   },
                   kInvalid, "scene.walls[0].points[2]"});

  // Endpoints.
  cases.push_back({"S = T",
                   [](v1::PlanPathRequest* r) { *r->mutable_goal() = r->start(); },
                   kInvalid, "goal"});
  cases.push_back(
      {"no start", [](v1::PlanPathRequest* r) { r->clear_start(); }, kInvalid, "start"});
  cases.push_back(
      {"no goal", [](v1::PlanPathRequest* r) { r->clear_goal(); }, kInvalid, "goal"});
  cases.push_back({"S outside the workspace",
                   [](v1::PlanPathRequest* r) { *r->mutable_start() = P(-1, 5); },
                   kInvalid, "start"});
  cases.push_back({"T outside the workspace",
                   [](v1::PlanPathRequest* r) { *r->mutable_goal() = P(11, 5); },
                   kInvalid, "goal"});
  cases.push_back({"S inside an obstacle",
                   [](v1::PlanPathRequest* r) { *r->mutable_start() = P(5, 5); },
                   kInvalid, "start"});
  cases.push_back({"T inside an obstacle",
                   [](v1::PlanPathRequest* r) { *r->mutable_goal() = P(4.5, 5.5); },
                   kInvalid, "goal"});
  cases.push_back({"S on an obstacle's edge",
                   [](v1::PlanPathRequest* r) { *r->mutable_start() = P(4, 5); },
                   kInvalid, "start"});
  cases.push_back({"T on an obstacle's vertex",
                   [](v1::PlanPathRequest* r) { *r->mutable_goal() = P(6, 6); }, kInvalid,
                   "goal"});
  cases.push_back({"S on the workspace's edge",
                   [](v1::PlanPathRequest* r) { *r->mutable_start() = P(0, 5); },
                   kInvalid, "start"});
  cases.push_back({"T on a wall",
                   [](v1::PlanPathRequest* r) { *r->mutable_goal() = P(2.5, 8.5); },
                   kInvalid, "goal"});

  // Options.
  cases.push_back(
      {"theta_slices 1",
       [](v1::PlanPathRequest* r) { r->mutable_options()->set_theta_slices(1); },
       kInvalid, "options.theta_slices"});
  cases.push_back({"theta_slices 10^8",
                   [](v1::PlanPathRequest* r) {
                     r->mutable_options()->set_theta_slices(100'000'000);
                   },
                   kInvalid, "options.theta_slices"});
  cases.push_back(
      {"theta_slices over the server's --max-slices (36,000)",
       [](v1::PlanPathRequest* r) { r->mutable_options()->set_theta_slices(36'001); },
       kExhausted, "options.theta_slices"});
  cases.push_back(
      {"negative robot_radius",
       [](v1::PlanPathRequest* r) { r->mutable_options()->set_robot_radius(-0.1); },
       kInvalid, "options.robot_radius"});
  cases.push_back({"unknown objective 99",
                   [](v1::PlanPathRequest* r) {
                     r->mutable_options()->set_objective(static_cast<v1::Objective>(99));
                   },
                   kInvalid, "options.objective"});
  cases.push_back({"unknown objective -1",
                   [](v1::PlanPathRequest* r) {
                     r->mutable_options()->set_objective(static_cast<v1::Objective>(-1));
                   },
                   kInvalid, "options.objective"});

  // Sizes over the limits (the server's defaults: 200,000 edges, 64 MiB).
  cases.push_back({"10^6 obstacle edges (250,000 squares)",
                   [](v1::PlanPathRequest* r) {
                     *r->mutable_scene() = ManySquares(250'000);
                     *r->mutable_start() = P(0.5, -1);
                     *r->mutable_goal() = P(5, -1);
                   },
                   kExhausted, "scene"});
  cases.push_back({"10^6 edges in one wall",
                   [](v1::PlanPathRequest* r) {
                     auto* points =
                         r->mutable_scene()->mutable_walls(0)->mutable_points();
                     points->Clear();
                     points->Reserve(1'000'001);
                     for (int i = 0; i <= 1'000'000; ++i) {
                       *points->Add() = P(2 + 1e-6 * i, 8 + (i % 2) * 0.5);
                     }
                   },
                   kExhausted, "scene"});
  cases.push_back({"10^6-point workspace ring",
                   [](v1::PlanPathRequest* r) {
                     auto* points =
                         r->mutable_scene()->mutable_workspace()->mutable_points();
                     points->Clear();
                     points->Reserve(1'000'000);
                     for (int i = 0; i < 1'000'000; ++i) {
                       const double a = 2 * 3.14159265358979 * i / 1'000'000;
                       *points->Add() = P(5 + 5 * std::cos(a), 5 + 5 * std::sin(a));
                     }
                   },
                   kExhausted, "scene"});
  Case too_big{
      "a message over --max-message-bytes (65 MiB)",
      [](v1::PlanPathRequest* r) { r->set_scene_id(std::string(65 << 20, 'a')); },
      kExhausted, "larger than max"};
  too_big.message_contains = true;  // gRPC's message, before any handler runs.
  cases.push_back(too_big);

  // Unknown scene id and a deadline that cannot be met.
  cases.push_back(
      {"unknown scene id",
       [](v1::PlanPathRequest* r) { r->set_scene_id("sha256:" + std::string(64, '0')); },
       Code::NOT_FOUND, "scene_id"});
  // A deadline that passed before the call started: DEADLINE_EXCEEDED
  // whatever the machine's speed. (A 1 us deadline is rounded up by gRPC's
  // millisecond clock, and a fast enough machine answers within it.)
  Case deadline{"a deadline already passed", [](v1::PlanPathRequest* /*r*/) {},
                Code::DEADLINE_EXCEEDED, ""};
  deadline.deadline = std::chrono::microseconds(-1'000'000);
  cases.push_back(deadline);
  return cases;
}

class BadInputMatrix : public ::testing::Test {
 protected:
  void SetUp() override {
    ServerConfig config;  // The default limits.
    config.listen = "127.0.0.1:0";
    config.threads = 2;
    config.metrics_listen = "127.0.0.1:0";
    absl::StatusOr<std::unique_ptr<PlannerServer>> server = PlannerServer::Start(config);
    ASSERT_TRUE(server.ok()) << server.status();
    server_ = *std::move(server);
    channel_ = integration::LocalChannel(server_->port());
    stub_ = v1::PlannerService::NewStub(channel_);
  }

  grpc::Status PlanPath(const v1::PlanPathRequest& request,
                        v1::PlanPathResponse* response,
                        std::chrono::microseconds deadline = std::chrono::seconds(60)) {
    grpc::ClientContext context;
    context.set_deadline(std::chrono::system_clock::now() + deadline);
    return stub_->PlanPath(&context, request, response);
  }

  grpc::Status StreamCps(const v1::PlanPathRequest& request, int* chunks,
                         std::chrono::microseconds deadline) {
    grpc::ClientContext context;
    context.set_deadline(std::chrono::system_clock::now() + deadline);
    auto reader = stub_->StreamCps(&context, ToStreamCpsRequest(request));
    v1::StreamCpsResponse chunk;
    while (reader->Read(&chunk)) ++*chunks;
    return reader->Finish();
  }

  // The server still serves: a good PlanPath is FOUND.
  void ExpectServes() {
    v1::PlanPathResponse response;
    const grpc::Status s = PlanPath(GoodRequest(), &response, std::chrono::seconds(10));
    ASSERT_TRUE(s.ok()) << "the server stopped serving: " << StatusText(s);
    EXPECT_EQ(response.status(), v1::PLAN_STATUS_FOUND);
  }

  std::unique_ptr<PlannerServer> server_;
  std::shared_ptr<grpc::Channel> channel_;
  std::unique_ptr<v1::PlannerService::Stub> stub_;
};

TEST_F(BadInputMatrix, EveryCaseGetsItsCodeNamingTheFieldAndTheServerKeepsServing) {
  {
    SCOPED_TRACE("the base request itself");
    v1::PlanPathResponse response;
    const grpc::Status s = PlanPath(BaseRequest(), &response);
    ASSERT_TRUE(s.ok()) << StatusText(s);
  }
  const std::vector<Case> cases = Cases();
  for (const Case& c : cases) {
    SCOPED_TRACE(c.name);
    v1::PlanPathRequest request = BaseRequest();
    c.spoil(&request);
    auto expect = [&](const char* rpc, const grpc::Status& s) {
      SCOPED_TRACE(rpc);
      EXPECT_EQ(s.error_code(), c.code) << StatusText(s);
      if (c.message_contains) {
        EXPECT_TRUE(absl::StrContains(s.error_message(), c.field)) << s.error_message();
      } else {
        EXPECT_TRUE(absl::StartsWith(s.error_message(), c.field))
            << "\"" << s.error_message() << "\" does not start with \"" << c.field
            << "\"";
      }
    };
    v1::PlanPathResponse response;
    expect("PlanPath", PlanPath(request, &response, c.deadline));
    int chunks = 0;
    expect("StreamCps", StreamCps(request, &chunks, c.deadline));
    // A rejected request yields no chunk. Under a deadline, slices mapped
    // before it passed may legitimately arrive first (the client's timer
    // fires late on a busy machine), so only the status is checked there.
    if (c.code != Code::DEADLINE_EXCEEDED) {
      EXPECT_EQ(chunks, 0);
    }
    ASSERT_NO_FATAL_FAILURE(ExpectServes());
  }
  // Every call has finished, and health is SERVING.
  EXPECT_TRUE(WaitFor(
      [&] {
        absl::StatusOr<std::string> text = HttpGet(server_->metrics_port(), "/metrics");
        return text.ok() && MetricValue(*text, "parapath_calls_in_flight") == 0.0 &&
               MetricValue(*text, "parapath_mapper_queue_depth") == 0.0;
      },
      std::chrono::seconds(5)));
  HealthResponse::ServingStatus serving = HealthResponse::UNKNOWN;
  const grpc::Status s = HealthCheck(channel_, "parapath.v1.PlannerService", &serving);
  ASSERT_TRUE(s.ok()) << StatusText(s);
  EXPECT_EQ(serving, HealthResponse::SERVING);
  std::printf("%zu bad-input cases, each on PlanPath and StreamCps\n", cases.size());
}

// theta_slices 0 is not bad input: docs/design.md section 3 and PlanOptions
// document 0 as "the default, 360 slices" (proto3 cannot tell 0 from unset),
// so the matrix asserts that it is accepted and planned at 360 slices.
TEST_F(BadInputMatrix, ThetaSlicesZeroMeansTheDefault360) {
  v1::PlanPathRequest request = BaseRequest();
  request.mutable_options()->set_theta_slices(0);
  v1::PlanPathResponse response;
  const grpc::Status s = PlanPath(request, &response);
  ASSERT_TRUE(s.ok()) << StatusText(s);
  EXPECT_EQ(response.stats().theta_slices(), kDefaultThetaSlices);
  EXPECT_EQ(kDefaultThetaSlices, 360u);
}

}  // namespace
}  // namespace parapath
