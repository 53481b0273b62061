// The CLI's ServerBackend against FakePlanner: what reaches the commands'
// sinks, and how transport problems read.

#include "client/cli/server_backend.h"

#include <cstdint>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "absl/status/status.h"
#include "absl/strings/match.h"
#include "grpcpp/support/status.h"
#include "gtest/gtest.h"
#include "tests/unit/client/fake_planner.h"

namespace parapath::cli {
namespace {

using testing_fake::FakePlanner;

v1::Scene Square() {
  v1::Scene scene;
  for (const auto& [x, y] :
       {std::pair{0.0, 0.0}, {10.0, 0.0}, {10.0, 10.0}, {0.0, 10.0}}) {
    v1::Point2* p = scene.mutable_workspace()->add_points();
    p->set_x(x);
    p->set_y(y);
  }
  return scene;
}

v1::QuerySet Queries(const std::vector<double>& start_xs) {
  v1::QuerySet queries;
  for (const double x : start_xs) {
    v1::Query* q = queries.add_queries();
    q->mutable_start()->set_x(x);
    q->mutable_goal()->set_x(9);
  }
  return queries;
}

struct Line {
  size_t index;
  absl::StatusOr<v1::PlanBatchResponse> response;
};

TEST(ServerBackend, ExplainsAnUnreachableServer) {
  auto server = std::make_unique<FakePlanner>();
  const std::string target = server->target();
  server.reset();
  ServerBackend backend(target);
  v1::PlanPathRequest request;
  *request.mutable_scene() = Square();
  const absl::StatusOr<v1::PlanPathResponse> response = backend.Plan(request);
  EXPECT_EQ(response.status().code(), absl::StatusCode::kUnavailable);
  EXPECT_TRUE(absl::StartsWith(response.status().message(),
                               "cannot reach server at " + target + ": "))
      << response.status();

  bool called = false;
  const absl::Status batch = backend.PlanBatch(
      Square(), Queries({1}), {},
      [&](size_t, const absl::StatusOr<v1::PlanBatchResponse>&) { called = true; });
  EXPECT_EQ(batch.code(), absl::StatusCode::kUnavailable);
  EXPECT_TRUE(absl::StrContains(batch.message(), "cannot reach server at")) << batch;
  EXPECT_FALSE(called);
}

TEST(ServerBackend, BatchGivesEveryQueryItsAnswerOrItsError) {
  FakePlanner server;
  ServerBackend backend(server.target());
  std::vector<Line> lines;
  ASSERT_TRUE(
      backend
          .PlanBatch(Square(), Queries({1, -1, 3}), {},
                     [&](size_t i, const absl::StatusOr<v1::PlanBatchResponse>& r) {
                       lines.push_back({i, r});
                     })
          .ok());
  ASSERT_EQ(lines.size(), 3u);
  for (size_t i = 0; i < 3; ++i) EXPECT_EQ(lines[i].index, i);
  ASSERT_TRUE(lines[0].response.ok());
  EXPECT_EQ(lines[0].response->index(), 0u);
  EXPECT_EQ(lines[1].response.status().code(), absl::StatusCode::kInvalidArgument);
  EXPECT_EQ(lines[1].response.status().message(),
            "queries[1].start: outside scene.workspace");
  ASSERT_TRUE(lines[2].response.ok());
  EXPECT_EQ(lines[2].response->path().start().x(), 3);
}

TEST(ServerBackend, BatchReportsAnswersOutOfOrderOnTheirLines) {
  FakePlanner server;
  server.set_batch_indices({0, 2});  // queries[1] is skipped.
  ServerBackend backend(server.target());
  std::vector<Line> lines;
  ASSERT_TRUE(
      backend
          .PlanBatch(Square(), Queries({1, 2, 3}), {},
                     [&](size_t i, const absl::StatusOr<v1::PlanBatchResponse>& r) {
                       lines.push_back({i, r});
                     })
          .ok());
  ASSERT_EQ(lines.size(), 3u);
  EXPECT_TRUE(lines[0].response.ok());
  EXPECT_EQ(lines[1].index, 1u);
  EXPECT_EQ(lines[1].response.status().code(), absl::StatusCode::kInternal);
  EXPECT_EQ(lines[1].response.status().message(),
            "queries[1]: the server answered queries[2] when queries[1] was due");
  EXPECT_EQ(lines[2].index, 2u);
  EXPECT_FALSE(lines[2].response.ok());
}

TEST(ServerBackend, BatchFailsWholeBeforeAnyAnswer) {
  FakePlanner server;
  server.set_put_error(
      grpc::Status(grpc::StatusCode::INVALID_ARGUMENT,
                   "scene.workspace.points: has 2 points, fewer than 3"));
  ServerBackend backend(server.target());
  bool called = false;
  const absl::Status batch = backend.PlanBatch(
      Square(), Queries({1}), {},
      [&](size_t, const absl::StatusOr<v1::PlanBatchResponse>&) { called = true; });
  EXPECT_EQ(batch.code(), absl::StatusCode::kInvalidArgument);
  EXPECT_EQ(batch.message(), "scene.workspace.points: has 2 points, fewer than 3");
  EXPECT_FALSE(called);
}

TEST(ServerBackend, ComputeCpsReportsProgress) {
  FakePlanner server;
  v1::CpsGrid grid;
  grid.set_theta_slices(5);
  for (int k = 0; k < 5; ++k) grid.add_slices()->set_theta(k);
  server.set_grid(grid, {2, 3, 0});
  ServerBackend backend(server.target());
  v1::PlanPathRequest request;
  *request.mutable_scene() = Square();
  std::vector<std::pair<uint32_t, uint32_t>> progress;
  const absl::StatusOr<v1::CpsGrid> streamed = backend.ComputeCps(
      request,
      [&](uint32_t done, uint32_t total) { progress.emplace_back(done, total); });
  ASSERT_TRUE(streamed.ok()) << streamed.status();
  EXPECT_EQ(streamed->slices_size(), 5);
  EXPECT_EQ(progress,
            (std::vector<std::pair<uint32_t, uint32_t>>{{2, 5}, {5, 5}, {5, 5}}));
}

}  // namespace
}  // namespace parapath::cli
