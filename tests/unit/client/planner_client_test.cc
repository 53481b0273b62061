// PlannerClient against FakePlanner: status conversion, scenes sent once by
// id, the NOT_FOUND recovery, StreamCps assembly and PlanBatch streaming.

#include "client/planner_client.h"

#include <chrono>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "absl/status/status.h"
#include "absl/strings/match.h"
#include "absl/time/time.h"
#include "google/protobuf/util/message_differencer.h"
#include "grpcpp/support/status.h"
#include "gtest/gtest.h"
#include "tests/unit/client/fake_planner.h"

namespace parapath {
namespace {

using testing_fake::CallCounts;
using testing_fake::FakePlanner;

v1::Scene Square(double size) {
  v1::Scene scene;
  for (const auto& [x, y] :
       {std::pair{0.0, 0.0}, {size, 0.0}, {size, size}, {0.0, size}}) {
    v1::Point2* p = scene.mutable_workspace()->add_points();
    p->set_x(x);
    p->set_y(y);
  }
  return scene;
}

v1::PlanPathRequest Request(const v1::Scene& scene, double start_x) {
  v1::PlanPathRequest request;
  *request.mutable_scene() = scene;
  request.mutable_start()->set_x(start_x);
  request.mutable_start()->set_y(1);
  request.mutable_goal()->set_x(9);
  request.mutable_goal()->set_y(9);
  request.mutable_options()->set_theta_slices(8);
  return request;
}

// A CPS of n slices with one clear interval each, and a frame.
v1::CpsGrid Grid(int n) {
  v1::CpsGrid grid;
  grid.set_theta_slices(static_cast<uint32_t>(n));
  for (int k = 0; k < n; ++k) {
    v1::CpsSlice* slice = grid.add_slices();
    slice->set_theta(k * 0.25);
    v1::Interval* clear = slice->add_clear();
    clear->set_lo(0.01 * k);
    clear->set_hi(0.5);
  }
  grid.mutable_start()->set_x(1);
  grid.mutable_goal()->set_x(9);
  grid.set_max_control_distance(20);
  grid.set_straight_clear(true);
  grid.set_rho_cells(2);
  grid.set_raster(std::string(static_cast<size_t>(2 * n), '\1'));
  return grid;
}

bool Same(const google::protobuf::Message& a, const google::protobuf::Message& b) {
  return google::protobuf::util::MessageDifferencer::Equals(a, b);
}

TEST(StatusFromGrpc, KeepsCodeAndMessage) {
  EXPECT_TRUE(StatusFromGrpc(grpc::Status::OK).ok());
  for (int code = 1; code <= 16; ++code) {
    SCOPED_TRACE(code);
    const absl::Status status = StatusFromGrpc(grpc::Status(
        static_cast<grpc::StatusCode>(code), "scene.obstacles[3].points: x"));
    EXPECT_EQ(static_cast<int>(status.code()), code);
    EXPECT_EQ(status.message(), "scene.obstacles[3].points: x");
  }
  EXPECT_EQ(StatusFromGrpc(grpc::Status(grpc::StatusCode::INVALID_ARGUMENT, "m")).code(),
            absl::StatusCode::kInvalidArgument);
  EXPECT_EQ(StatusFromGrpc(grpc::Status(grpc::StatusCode::NOT_FOUND, "m")).code(),
            absl::StatusCode::kNotFound);
  // A code outside the known ones (20: inside the range of values that
  // grpc::StatusCode can hold, -32 to 31, so that making it is not undefined
  // behaviour, which UBSan reported for 42).
  EXPECT_EQ(StatusFromGrpc(grpc::Status(static_cast<grpc::StatusCode>(20), "m")).code(),
            absl::StatusCode::kUnknown);
}

TEST(PlannerClient, UploadsASceneOnceForManyCalls) {
  FakePlanner server;
  PlannerClient client(server.target());
  for (int i = 0; i < 5; ++i) {
    absl::StatusOr<v1::PlanPathResponse> response =
        client.PlanPath(Request(Square(10), 1 + i));
    ASSERT_TRUE(response.ok()) << response.status();
    EXPECT_EQ(response->status(), v1::PLAN_STATUS_FOUND);
    EXPECT_EQ(response->path().start().x(), 1 + i);  // Start and goal went along.
    EXPECT_EQ(response->path().goal().y(), 9);
  }
  // ComputeCps, StreamCps and PlanBatch reuse the id too.
  server.set_grid(Grid(4), {4});
  EXPECT_TRUE(client.ComputeCps(Request(Square(10), 1)).ok());
  EXPECT_TRUE(client.StreamCps(Request(Square(10), 1)).ok());
  v1::QuerySet queries;
  queries.add_queries()->mutable_start()->set_x(1);
  EXPECT_TRUE(client.PlanBatch(Square(10), queries, {}, {}).ok());

  const CallCounts counts = server.counts();
  EXPECT_EQ(counts.put_scene, 1);
  EXPECT_EQ(counts.by_id, 8);
  EXPECT_EQ(counts.inline_scene, 0);
  EXPECT_EQ(client.scene_cache()->size(), 1u);

  // Another scene is another upload.
  EXPECT_TRUE(client.PlanPath(Request(Square(20), 1)).ok());
  EXPECT_EQ(server.counts().put_scene, 2);
}

TEST(PlannerClient, SendsInlineWhenAsked) {
  FakePlanner server;
  ClientOptions options;
  options.scenes_by_id = false;
  PlannerClient client(server.target(), options);
  for (int i = 0; i < 3; ++i) ASSERT_TRUE(client.PlanPath(Request(Square(10), 1)).ok());
  const CallCounts counts = server.counts();
  EXPECT_EQ(counts.put_scene, 0);
  EXPECT_EQ(counts.inline_scene, 3);
  EXPECT_EQ(counts.by_id, 0);
}

TEST(PlannerClient, SendsSceneIdRequestsAsTheyAre) {
  FakePlanner server;
  PlannerClient client(server.target());
  v1::PlanPathRequest request = Request(Square(10), 1);
  request.set_scene_id("id-unknown");
  const absl::StatusOr<v1::PlanPathResponse> response = client.PlanPath(request);
  EXPECT_EQ(response.status().code(), absl::StatusCode::kNotFound);
  EXPECT_TRUE(absl::StrContains(response.status().message(), "id-unknown"));
  EXPECT_EQ(server.counts().put_scene, 0);  // No scene to resend.

  const absl::StatusOr<std::string> id = client.PutScene(Square(10));
  ASSERT_TRUE(id.ok()) << id.status();
  request.set_scene_id(*id);
  EXPECT_TRUE(client.PlanPath(request).ok());
  EXPECT_EQ(server.counts().put_scene, 1);
}

TEST(PlannerClient, UploadsAgainWhenTheServerForgot) {
  FakePlanner server;
  PlannerClient client(server.target());
  ASSERT_TRUE(client.PlanPath(Request(Square(10), 1)).ok());
  server.forget();  // Evicted, or a restarted replica.
  const absl::StatusOr<v1::PlanPathResponse> response =
      client.PlanPath(Request(Square(10), 2));
  ASSERT_TRUE(response.ok()) << response.status();
  EXPECT_EQ(response->path().start().x(), 2);
  CallCounts counts = server.counts();
  EXPECT_EQ(counts.put_scene, 2);
  EXPECT_EQ(counts.not_found, 1);
  EXPECT_EQ(counts.by_id, 3);
  EXPECT_EQ(counts.inline_scene, 0);

  // The same for the streams, which have delivered nothing when NOT_FOUND.
  server.set_grid(Grid(3), {1, 2});
  server.forget();
  EXPECT_TRUE(client.StreamCps(Request(Square(10), 1)).ok());
  server.forget();
  v1::QuerySet queries;
  queries.add_queries()->mutable_start()->set_x(1);
  int responses = 0;
  EXPECT_TRUE(client
                  .PlanBatch(Square(10), queries, {},
                             [&](const v1::PlanBatchResponse&) { ++responses; })
                  .ok());
  EXPECT_EQ(responses, 1);
  counts = server.counts();
  EXPECT_EQ(counts.put_scene, 4);
  EXPECT_EQ(counts.not_found, 3);
}

TEST(PlannerClient, SharedCacheCarriesIdsToAnotherServer) {
  FakePlanner a;
  FakePlanner b;
  ClientOptions options;
  options.scene_cache = std::make_shared<SceneIdCache>();
  PlannerClient to_a(a.target(), options);
  PlannerClient to_b(b.target(), options);
  ASSERT_TRUE(to_a.PlanPath(Request(Square(10), 1)).ok());
  // B never saw the scene: NOT_FOUND, upload to B, retry.
  ASSERT_TRUE(to_b.PlanPath(Request(Square(10), 1)).ok());
  EXPECT_EQ(a.counts().put_scene, 1);
  EXPECT_EQ(b.counts().put_scene, 1);
  EXPECT_EQ(b.counts().not_found, 1);
  EXPECT_EQ(b.counts().by_id, 2);
}

TEST(PlannerClient, SendsTheSceneInlineWhenUploadsDoNotStick) {
  // A balancer that sends every upload to another replica than the call.
  FakePlanner server;
  server.set_store_nothing(true);
  PlannerClient client(server.target());
  const absl::StatusOr<v1::PlanPathResponse> response =
      client.PlanPath(Request(Square(10), 1));
  ASSERT_TRUE(response.ok()) << response.status();
  const CallCounts counts = server.counts();
  EXPECT_EQ(counts.put_scene, 2);  // Upload, then upload again once.
  EXPECT_EQ(counts.by_id, 2);
  EXPECT_EQ(counts.not_found, 2);
  EXPECT_EQ(counts.inline_scene, 1);  // Then inline.
}

TEST(PlannerClient, ReportsASceneTheStoreRefuses) {
  FakePlanner server;
  server.set_put_error(grpc::Status(grpc::StatusCode::RESOURCE_EXHAUSTED,
                                    "scene: has 211604 edges, over the limit of 200000"));
  PlannerClient client(server.target());
  const absl::Status status = client.PlanPath(Request(Square(10), 1)).status();
  EXPECT_EQ(status.code(), absl::StatusCode::kResourceExhausted);
  EXPECT_EQ(status.message(), "scene: has 211604 edges, over the limit of 200000");
  EXPECT_EQ(server.counts().by_id + server.counts().inline_scene, 0);  // Not sent again.
  EXPECT_EQ(client.scene_cache()->size(), 0u);
}

TEST(PlannerClient, ReportsABadSceneFromPutScene) {
  FakePlanner server;
  server.set_put_error(
      grpc::Status(grpc::StatusCode::INVALID_ARGUMENT,
                   "scene.workspace.points: has 2 points, fewer than 3"));
  PlannerClient client(server.target());
  const absl::StatusOr<v1::PlanPathResponse> response =
      client.PlanPath(Request(Square(10), 1));
  EXPECT_EQ(response.status().code(), absl::StatusCode::kInvalidArgument);
  EXPECT_EQ(response.status().message(),
            "scene.workspace.points: has 2 points, fewer than 3");
  EXPECT_EQ(server.counts().by_id + server.counts().inline_scene, 0);
  EXPECT_EQ(client.scene_cache()->size(), 0u);
}

TEST(PlannerClient, PassesCallErrorsThrough) {
  FakePlanner server;
  server.set_error(
      grpc::Status(grpc::StatusCode::INVALID_ARGUMENT, "start: outside scene.workspace"));
  for (bool by_id : {true, false}) {
    SCOPED_TRACE(by_id);
    ClientOptions options;
    options.scenes_by_id = by_id;
    PlannerClient c(server.target(), options);
    const absl::StatusOr<v1::PlanPathResponse> plan = c.PlanPath(Request(Square(10), 1));
    EXPECT_EQ(plan.status().code(), absl::StatusCode::kInvalidArgument);
    EXPECT_EQ(plan.status().message(), "start: outside scene.workspace");
    EXPECT_EQ(c.ComputeCps(Request(Square(10), 1)).status().code(),
              absl::StatusCode::kInvalidArgument);
    EXPECT_EQ(c.StreamCps(Request(Square(10), 1)).status().code(),
              absl::StatusCode::kInvalidArgument);
  }
}

TEST(PlannerClient, UnreachableServerIsUnavailable) {
  auto server = std::make_unique<FakePlanner>();
  PlannerClient client(server->target());
  server.reset();  // Nothing listens there any more.
  const absl::StatusOr<v1::PlanPathResponse> response =
      client.PlanPath(Request(Square(10), 1));
  EXPECT_EQ(response.status().code(), absl::StatusCode::kUnavailable)
      << response.status();
}

TEST(PlannerClient, HonoursTheDeadline) {
  FakePlanner server;
  server.set_delay(absl::Milliseconds(500));
  ClientOptions options;
  options.deadline = std::chrono::milliseconds(50);
  options.scenes_by_id = false;
  PlannerClient client(server.target(), options);
  EXPECT_EQ(client.PlanPath(Request(Square(10), 1)).status().code(),
            absl::StatusCode::kDeadlineExceeded);
}

TEST(PlannerClient, StreamCpsAssemblesTheChunksInOrder) {
  FakePlanner server;
  const v1::CpsGrid grid = Grid(10);
  server.set_grid(grid, {3, 0, 4, 3});
  PlannerClient client(server.target());
  std::vector<uint32_t> firsts;
  std::vector<uint32_t> done;
  const absl::StatusOr<v1::CpsGrid> streamed =
      client.StreamCps(Request(Square(10), 1), [&](const v1::StreamCpsResponse& chunk) {
        firsts.push_back(chunk.first_slice());
        done.push_back(chunk.slices_done());
        EXPECT_EQ(chunk.theta_slices(), 10u);
      });
  ASSERT_TRUE(streamed.ok()) << streamed.status();
  EXPECT_EQ(firsts, (std::vector<uint32_t>{0, 3, 3, 7}));
  EXPECT_EQ(done, (std::vector<uint32_t>{3, 3, 7, 10}));
  EXPECT_TRUE(Same(*streamed, grid)) << streamed->DebugString();

  const absl::StatusOr<v1::CpsGrid> whole = client.ComputeCps(Request(Square(10), 1));
  ASSERT_TRUE(whole.ok()) << whole.status();
  EXPECT_TRUE(Same(*whole, *streamed));
}

TEST(PlannerClient, StreamCpsRefusesChunksOutOfOrder) {
  FakePlanner server;
  server.set_grid(Grid(6), {2, 2, 2});
  server.set_chunk_order({0, 2, 1});
  PlannerClient client(server.target());
  int chunks = 0;
  const absl::StatusOr<v1::CpsGrid> grid = client.StreamCps(
      Request(Square(10), 1), [&](const v1::StreamCpsResponse&) { ++chunks; });
  EXPECT_EQ(grid.status().code(), absl::StatusCode::kInternal);
  EXPECT_TRUE(absl::StrContains(grid.status().message(), "from slice 4"))
      << grid.status();
  EXPECT_EQ(chunks, 1);
}

TEST(PlannerClient, StreamCpsRefusesAShortStream) {
  FakePlanner server;
  v1::CpsGrid grid = Grid(6);
  server.set_grid(grid, {2, 2});  // Slices 4 and 5 never come.
  PlannerClient client(server.target());
  const absl::StatusOr<v1::CpsGrid> streamed = client.StreamCps(Request(Square(10), 1));
  EXPECT_EQ(streamed.status().code(), absl::StatusCode::kInternal);
  EXPECT_TRUE(absl::StrContains(streamed.status().message(), "after 4 of 6 slices"))
      << streamed.status();
}

TEST(PlannerClient, PlanBatchStreamsOneResponseAQueryInOrder) {
  FakePlanner server;
  PlannerClient client(server.target());
  v1::QuerySet queries;
  for (int i = 0; i < 5; ++i) {
    v1::Query* q = queries.add_queries();
    q->mutable_start()->set_x(i == 2 ? -1 : i);  // queries[2] is bad.
    q->mutable_goal()->set_x(9);
  }
  v1::PlanOptions options;
  options.set_theta_slices(16);
  std::vector<v1::PlanBatchResponse> responses;
  ASSERT_TRUE(
      client
          .PlanBatch(Square(10), queries, options,
                     [&](const v1::PlanBatchResponse& r) { responses.push_back(r); })
          .ok());
  ASSERT_EQ(responses.size(), 5u);
  for (uint32_t i = 0; i < 5; ++i) {
    SCOPED_TRACE(i);
    EXPECT_EQ(responses[i].index(), i);
    EXPECT_EQ(responses[i].has_error(), i == 2);
  }
  EXPECT_EQ(responses[2].error().message(), "queries[2].start: outside scene.workspace");
  EXPECT_EQ(responses[4].path().start().x(), 4);
}

}  // namespace
}  // namespace parapath
