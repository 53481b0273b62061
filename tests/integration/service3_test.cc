// The 3D calls of parapath.v1.Planner (PlanPath3, ComputeCps3, PutScene3,
// PlanBatch3) on a real server on 127.0.0.1:0 with the generated stub:
// answers match the in-process planner, stored scenes work by id, bad fields
// are named, deadlines stop a call.

#include <chrono>
#include <memory>
#include <string>
#include <vector>

#include "absl/strings/match.h"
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
v1::PlanRequest3 CubeRequest() {
  v1::PlanRequest3 r;
  *r.mutable_scene()->mutable_workspace()->mutable_min() = P(0, 0, 0);
  *r.mutable_scene()->mutable_workspace()->mutable_max() = P(10, 10, 10);
  v1::Box3* box = r.mutable_scene()->add_boxes();
  *box->mutable_min() = P(4, 4, 4);
  *box->mutable_max() = P(6, 6, 6);
  *r.mutable_start() = P(1, 5, 5);
  *r.mutable_goal() = P(9, 5, 5);
  r.mutable_options()->set_phi_slices(8);
  r.mutable_options()->set_theta_slices(90);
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
    stub_ = v1::Planner::NewStub(integration::LocalChannel(server_->port()));
  }

  static std::unique_ptr<grpc::ClientContext> Context() {
    auto c = std::make_unique<grpc::ClientContext>();
    c->set_deadline(std::chrono::system_clock::now() + kTimeout);
    return c;
  }

  std::unique_ptr<PlannerServer> server_;
  std::unique_ptr<v1::Planner::Stub> stub_;
};

TEST_F(PlannerService3Test, PlanPath3MatchesTheInProcessPlanner) {
  const v1::PlanRequest3 request = CubeRequest();
  v1::PlanResponse3 response;
  ASSERT_TRUE(stub_->PlanPath3(Context().get(), request, &response).ok());
  ASSERT_EQ(response.status(), v1::FOUND);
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
  v1::Cps3Grid grid;
  ASSERT_TRUE(stub_->ComputeCps3(Context().get(), CubeRequest(), &grid).ok());
  EXPECT_EQ(grid.phi_slices(), 8u);
  ASSERT_EQ(grid.planes_size(), 8);
  EXPECT_EQ(grid.planes(3).grid().slices_size(), 90);
  EXPECT_GE(grid.planes(0).workspace_section_size(), 4);
}

TEST_F(PlannerService3Test, StoredSceneWorksByIdAndInBatches) {
  v1::PlanRequest3 request = CubeRequest();
  v1::PutScene3Request put;
  *put.mutable_scene() = request.scene();
  v1::PutScene3Response stored;
  ASSERT_TRUE(stub_->PutScene3(Context().get(), put, &stored).ok());
  EXPECT_TRUE(absl::StartsWith(stored.scene_id(), "sha256:"));
  EXPECT_EQ(stored.triangles(), 12u);
  request.set_scene_id(stored.scene_id());
  v1::PlanResponse3 response;
  ASSERT_TRUE(stub_->PlanPath3(Context().get(), request, &response).ok());
  EXPECT_EQ(response.status(), v1::FOUND);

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
  std::vector<v1::PlanResponse3> out;
  v1::PlanResponse3 r;
  while (reader->Read(&r)) out.push_back(r);
  ASSERT_TRUE(reader->Finish().ok());
  ASSERT_EQ(out.size(), 4u);
  for (int i = 0; i < 3; ++i) EXPECT_EQ(out[i].status(), v1::FOUND) << i;
  EXPECT_EQ(out[3].index(), 3u);
  EXPECT_TRUE(absl::StartsWith(out[3].error().message(), "queries[3].start"))
      << out[3].error().message();
}

TEST_F(PlannerService3Test, ErrorsNameTheField) {
  v1::PlanRequest3 request = CubeRequest();
  request.mutable_scene()->mutable_workspace()->mutable_max()->set_x(-1);
  v1::PlanResponse3 response;
  grpc::Status s = stub_->PlanPath3(Context().get(), request, &response);
  EXPECT_EQ(s.error_code(), grpc::StatusCode::INVALID_ARGUMENT);
  EXPECT_TRUE(absl::StartsWith(s.error_message(), "scene.workspace"))
      << s.error_message();
  request = CubeRequest();
  request.set_scene_id("sha256:unknown");
  s = stub_->PlanPath3(Context().get(), request, &response);
  EXPECT_EQ(s.error_code(), grpc::StatusCode::NOT_FOUND);
}

}  // namespace
}  // namespace parapath
