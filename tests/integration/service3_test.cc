// The 3D calls of parapath.v1.PlannerService (PlanPath3, ComputeCps3, PutScene3,
// PlanBatch3) on a real server on 127.0.0.1:0 with the generated stub:
// answers match the in-process planner, stored scenes work by id, bad fields
// are named, deadlines stop a call.

#include <algorithm>
#include <chrono>
#include <cstdint>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "absl/strings/match.h"
#include "absl/strings/str_cat.h"
#include "core/planner3.h"
#include "grpcpp/grpcpp.h"
#include "gtest/gtest.h"
#include "parapath/v1/planner.grpc.pb.h"
#include "proto/convert3.h"
#include "server/server.h"
#include "tests/integration/server_test_util.h"

namespace parapath {
namespace {

constexpr auto kTimeout = std::chrono::seconds(30);

v1::Point3 P(double x, double y, double z) {
  v1::Point3 p;
  p.set_x(x);
  p.set_y(y);
  p.set_z(z);
  return p;
}

// A 10^3 room with a cube in the middle, start and goal on either side.
v1::PlanPath3Request CubeRequest() {
  v1::PlanPath3Request r;
  *r.mutable_scene()->mutable_workspace()->mutable_min() = P(0, 0, 0);
  *r.mutable_scene()->mutable_workspace()->mutable_max() = P(10, 10, 10);
  v1::Box3* box = r.mutable_scene()->add_boxes();
  *box->mutable_min() = P(4, 4, 4);
  *box->mutable_max() = P(6, 6, 6);
  *r.mutable_start() = P(1, 5, 5);
  *r.mutable_goal() = P(9, 5, 5);
  r.mutable_options()->set_phi_slices(8);
  r.mutable_options()->mutable_plan()->set_theta_slices(90);
  return r;
}

class PlannerService3Test : public ::testing::Test {
 protected:
  void SetUp() override {
    ServerConfig config;
    config.listen = "127.0.0.1:0";
    config.threads = 2;
    config.call_threads = 4;
    config.metrics_listen = "127.0.0.1:0";
    config.shutdown_grace = std::chrono::milliseconds(2000);
    absl::StatusOr<std::unique_ptr<PlannerServer>> server = PlannerServer::Start(config);
    ASSERT_TRUE(server.ok()) << server.status();
    server_ = *std::move(server);
    stub_ = v1::PlannerService::NewStub(integration::LocalChannel(server_->port()));
  }

  static std::unique_ptr<grpc::ClientContext> Context() {
    auto c = std::make_unique<grpc::ClientContext>();
    c->set_deadline(std::chrono::system_clock::now() + kTimeout);
    return c;
  }

  std::unique_ptr<PlannerServer> server_;
  std::unique_ptr<v1::PlannerService::Stub> stub_;
};

TEST_F(PlannerService3Test, PlanPath3MatchesTheInProcessPlanner) {
  const v1::PlanPath3Request request = CubeRequest();
  v1::PlanPath3Response response;
  ASSERT_TRUE(stub_->PlanPath3(Context().get(), request, &response).ok());
  ASSERT_EQ(response.status(), v1::PLAN_STATUS_FOUND);
  absl::StatusOr<PlanQuery3> q = InlinePlanQuery3FromProto(request);
  ASSERT_TRUE(q.ok());
  absl::StatusOr<Plan3Result> local =
      Plan3(*q->scene, q->start, q->goal, q->options.plan, nullptr);
  ASSERT_TRUE(local.ok());
  EXPECT_EQ(response.path().control().x(), local->path->control.x);
  EXPECT_EQ(response.path().control().y(), local->path->control.y);
  EXPECT_EQ(response.path().control().z(), local->path->control.z);
  EXPECT_GT(response.path().clearance(), 0.0);
  EXPECT_EQ(response.stats().phi_slices(), 8u);
}

TEST_F(PlannerService3Test, ComputeCps3ReturnsEveryPlane) {
  v1::ComputeCps3Response response;
  ASSERT_TRUE(
      stub_->ComputeCps3(Context().get(), ToComputeCps3Request(CubeRequest()), &response)
          .ok());
  const v1::Cps3Grid& grid = response.cps();
  EXPECT_EQ(grid.phi_slices(), 8u);
  ASSERT_EQ(grid.planes_size(), 8);
  EXPECT_EQ(grid.planes(3).grid().slices_size(), 90);
  EXPECT_GE(grid.planes(0).workspace_section_size(), 4);
}

TEST_F(PlannerService3Test, StoredSceneWorksByIdAndInBatches) {
  v1::PlanPath3Request request = CubeRequest();
  v1::PutScene3Request put;
  *put.mutable_scene() = request.scene();
  v1::PutScene3Response stored;
  ASSERT_TRUE(stub_->PutScene3(Context().get(), put, &stored).ok());
  EXPECT_TRUE(absl::StartsWith(stored.scene_id(), "sha256:"));
  EXPECT_EQ(stored.triangles(), 12u);
  request.set_scene_id(stored.scene_id());
  v1::PlanPath3Response response;
  ASSERT_TRUE(stub_->PlanPath3(Context().get(), request, &response).ok());
  EXPECT_EQ(response.status(), v1::PLAN_STATUS_FOUND);

  v1::PlanBatch3Request batch;
  batch.set_scene_id(stored.scene_id());
  *batch.mutable_options() = request.options();
  for (double y : {2.0, 5.0, 8.0}) {
    v1::Query3* q = batch.add_queries();
    *q->mutable_start() = P(1, y, 5);
    *q->mutable_goal() = P(9, y, 5);
  }
  v1::Query3* bad = batch.add_queries();
  *bad->mutable_start() = P(5, 5, 5);  // Inside the box.
  *bad->mutable_goal() = P(9, 5, 5);
  auto context = Context();
  auto reader = stub_->PlanBatch3(context.get(), batch);
  std::vector<v1::PlanBatch3Response> out;
  v1::PlanBatch3Response r;
  while (reader->Read(&r)) out.push_back(r);
  ASSERT_TRUE(reader->Finish().ok());
  ASSERT_EQ(out.size(), 4u);
  for (int i = 0; i < 3; ++i) EXPECT_EQ(out[i].status(), v1::PLAN_STATUS_FOUND) << i;
  EXPECT_EQ(out[3].index(), 3u);
  EXPECT_TRUE(absl::StartsWith(out[3].error().message(), "queries[3].start"))
      << out[3].error().message();
}

TEST_F(PlannerService3Test, ErrorsNameTheField) {
  v1::PlanPath3Request request = CubeRequest();
  request.mutable_scene()->mutable_workspace()->mutable_max()->set_x(-1);
  v1::PlanPath3Response response;
  grpc::Status s = stub_->PlanPath3(Context().get(), request, &response);
  EXPECT_EQ(s.error_code(), grpc::StatusCode::INVALID_ARGUMENT);
  EXPECT_TRUE(absl::StartsWith(s.error_message(), "scene.workspace"))
      << s.error_message();
  request = CubeRequest();
  request.set_scene_id("sha256:unknown");
  s = stub_->PlanPath3(Context().get(), request, &response);
  EXPECT_EQ(s.error_code(), grpc::StatusCode::NOT_FOUND);
}

// ---- One scene-store budget for 2D and 3D scenes ----

// A 10 x 10 room with a 1 x 1 box, from (1, 1) to (9, 9).
v1::PlanPathRequest RoomRequest() {
  v1::PlanPathRequest r;
  for (const auto& [x, y] : {std::pair{0, 0}, {10, 0}, {10, 10}, {0, 10}}) {
    v1::Point2* p = r.mutable_scene()->mutable_workspace()->add_points();
    p->set_x(x);
    p->set_y(y);
  }
  v1::Polygon2* box = r.mutable_scene()->add_obstacles();
  for (const auto& [x, y] : {std::pair{4, 6}, {5, 6}, {5, 7}, {4, 7}}) {
    v1::Point2* p = box->add_points();
    p->set_x(x);
    p->set_y(y);
  }
  r.mutable_start()->set_x(1);
  r.mutable_start()->set_y(1);
  r.mutable_goal()->set_x(9);
  r.mutable_goal()->set_y(9);
  r.mutable_options()->set_theta_slices(90);
  return r;
}

// A server with `store_bytes`, its stub, and the scene-store series of its
// /metrics.
struct StoreServer {
  explicit StoreServer(size_t store_bytes) {
    ServerConfig config;
    config.listen = "127.0.0.1:0";
    config.threads = 2;
    config.metrics_listen = "127.0.0.1:0";
    config.scene_store_bytes = store_bytes;
    absl::StatusOr<std::unique_ptr<PlannerServer>> started = PlannerServer::Start(config);
    EXPECT_TRUE(started.ok()) << started.status();
    if (!started.ok()) return;
    server = *std::move(started);
    stub = v1::PlannerService::NewStub(integration::LocalChannel(server->port()));
  }

  // PutScene of the room: its stored bytes, and its id in *id.
  uint64_t Put2D(std::string* id) {
    v1::PutSceneRequest put;
    *put.mutable_scene() = RoomRequest().scene();
    v1::PutSceneResponse stored;
    auto context = std::make_unique<grpc::ClientContext>();
    const grpc::Status s = stub->PutScene(context.get(), put, &stored);
    EXPECT_TRUE(s.ok()) << integration::StatusText(s);
    *id = stored.scene_id();
    return stored.stored_bytes();
  }
  uint64_t Put3D(std::string* id) {
    v1::PutScene3Request put;
    *put.mutable_scene() = CubeRequest().scene();
    v1::PutScene3Response stored;
    auto context = std::make_unique<grpc::ClientContext>();
    const grpc::Status s = stub->PutScene3(context.get(), put, &stored);
    EXPECT_TRUE(s.ok()) << integration::StatusText(s);
    *id = stored.scene_id();
    return stored.stored_bytes();
  }
  // The code of a PlanPath or PlanPath3 by id.
  grpc::StatusCode Plan2D(const std::string& id) {
    v1::PlanPathRequest r = RoomRequest();
    r.set_scene_id(id);
    v1::PlanPathResponse response;
    auto context = std::make_unique<grpc::ClientContext>();
    return stub->PlanPath(context.get(), r, &response).error_code();
  }
  grpc::StatusCode Plan3D(const std::string& id) {
    v1::PlanPath3Request r = CubeRequest();
    r.set_scene_id(id);
    v1::PlanPath3Response response;
    auto context = std::make_unique<grpc::ClientContext>();
    return stub->PlanPath3(context.get(), r, &response).error_code();
  }
  double Metric(const std::string& series) {
    absl::StatusOr<std::string> text =
        integration::HttpGet(server->metrics_port(), "/metrics");
    EXPECT_TRUE(text.ok()) << text.status();
    return integration::MetricValue(text.ok() ? *text : "", series).value_or(-1);
  }

  std::unique_ptr<PlannerServer> server;
  std::unique_ptr<v1::PlannerService::Stub> stub;
};

// --scene-store-bytes bounds the 2D and the 3D scenes together: with room
// for either scene but not both, storing the 3D scene evicts the 2D one (and
// the reverse), and /metrics reports both kinds and the budget. (The 2D and
// 3D stores each had the whole budget once, and /metrics showed 2D only.)
TEST(SceneStoreBudget, OneBudgetHoldsTwoAndThreeDScenesTogether) {
  std::string id2;
  std::string id3;
  uint64_t bytes2 = 0;
  uint64_t bytes3 = 0;
  {
    StoreServer roomy(1 << 20);
    ASSERT_NE(roomy.server, nullptr);
    bytes2 = roomy.Put2D(&id2);
    bytes3 = roomy.Put3D(&id3);
    ASSERT_GT(bytes2, 0u);
    ASSERT_GT(bytes3, 0u);
    EXPECT_EQ(roomy.Metric("parapath_scene_store_bytes{kind=\"2d\"}"), bytes2);
    EXPECT_EQ(roomy.Metric("parapath_scene_store_bytes{kind=\"3d\"}"), bytes3);
    EXPECT_EQ(roomy.Metric("parapath_scene_store_scenes{kind=\"2d\"}"), 1.0);
    EXPECT_EQ(roomy.Metric("parapath_scene_store_scenes{kind=\"3d\"}"), 1.0);
    EXPECT_EQ(roomy.Metric("parapath_scene_store_budget_bytes"), 1 << 20);
  }
  const uint64_t budget = std::max(bytes2, bytes3) + std::min(bytes2, bytes3) / 2;
  SCOPED_TRACE(absl::StrCat("2D scene ", bytes2, " bytes, 3D scene ", bytes3,
                            " bytes, budget ", budget));
  StoreServer tight(budget);
  ASSERT_NE(tight.server, nullptr);
  std::string id;
  tight.Put2D(&id);
  EXPECT_EQ(tight.Plan2D(id2), grpc::StatusCode::OK);
  tight.Put3D(&id);
  EXPECT_EQ(tight.Plan3D(id3), grpc::StatusCode::OK);
  EXPECT_EQ(tight.Plan2D(id2), grpc::StatusCode::NOT_FOUND) << "the 2D scene was kept";
  EXPECT_EQ(tight.Metric("parapath_scene_store_bytes{kind=\"2d\"}"), 0.0);
  EXPECT_EQ(tight.Metric("parapath_scene_store_bytes{kind=\"3d\"}"), bytes3);
  EXPECT_EQ(tight.Metric("parapath_scene_store_scenes{kind=\"2d\"}"), 0.0);
  EXPECT_EQ(tight.Metric("parapath_scene_store_evictions_total{kind=\"2d\"}"), 1.0);
  EXPECT_EQ(tight.Metric("parapath_scene_store_evictions_total{kind=\"3d\"}"), 0.0);
  EXPECT_EQ(tight.Metric("parapath_scene_store_budget_bytes"), budget);

  tight.Put2D(&id);  // Now the 3D scene is the least recently used.
  EXPECT_EQ(tight.Plan3D(id3), grpc::StatusCode::NOT_FOUND) << "the 3D scene was kept";
  EXPECT_EQ(tight.Plan2D(id2), grpc::StatusCode::OK);
  EXPECT_EQ(tight.Metric("parapath_scene_store_evictions_total{kind=\"3d\"}"), 1.0);
  EXPECT_LE(tight.Metric("parapath_scene_store_bytes{kind=\"2d\"}") +
                tight.Metric("parapath_scene_store_bytes{kind=\"3d\"}"),
            budget);
}

}  // namespace
}  // namespace parapath
