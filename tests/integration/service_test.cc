// The parapath.v1.PlannerService service end to end: a real PlannerServer in-process
// on 127.0.0.1:0, called through the generated stub over a real channel.
//
// Every rpc is called; the server's answers are compared, field for field
// (PlanStats timings aside), with the embedded planner's answers to the same
// request through the same conversion (proto/convert.h); and every error path
// (deadlines, cancellation, unknown scene ids, each server limit, bad inputs)
// gets its documented status code and a message naming the field or limit.
// After each error the server must still be healthy: health Check answers
// SERVING and a small PlanPath is FOUND.
//
// The example scenes are examples/*.request.json; the OMPL worlds come from
// ../shared/scenes/ompl and their test skips with a message when that folder
// is absent.

#include <algorithm>
#include <array>
#include <chrono>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <initializer_list>
#include <limits>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "absl/strings/match.h"
#include "absl/strings/str_cat.h"
#include "core/planner.h"
#include "core/status_macros.h"
#include "core/thread_pool.h"
#include "google/protobuf/util/message_differencer.h"
#include "grpcpp/grpcpp.h"
#include "gtest/gtest.h"
#include "parapath/v1/planner.grpc.pb.h"
#include "parapath/v1/queries.pb.h"
#include "proto/convert.h"
#include "proto/json.h"
#include "server/server.h"
#include "tests/integration/server_test_util.h"

namespace parapath {
namespace {

using integration::ExamplesDir;
using integration::GridRequest;
using integration::HealthCheck;
using integration::HttpGet;
using integration::MetricValue;
using integration::OmplDir;
using integration::ReadRequest;
using integration::StatusText;
using integration::WaitFor;
using HealthResponse = grpc::health::v1::HealthCheckResponse;
using Clock = std::chrono::steady_clock;

constexpr std::chrono::seconds kCallTimeout(30);
constexpr const char* kOmplWorlds[] = {"BugTrap", "Maze", "RandomPolygons",
                                       "UniqueSolutionMaze"};

v1::Point2 MakePoint(double x, double y) {
  v1::Point2 p;
  p.set_x(x);
  p.set_y(y);
  return p;
}

v1::Polygon2 MakeRing(std::initializer_list<std::pair<double, double>> points) {
  v1::Polygon2 ring;
  for (const auto& [x, y] : points) *ring.add_points() = MakePoint(x, y);
  return ring;
}

// An empty 10 x 10 room (4 edges), from (1, 1) to (9, 9): FOUND (the
// straight segment), under every limit the tests set.
v1::PlanPathRequest EmptyRoomRequest() {
  v1::PlanPathRequest request;
  *request.mutable_scene()->mutable_workspace() =
      MakeRing({{0, 0}, {10, 0}, {10, 10}, {0, 10}});
  *request.mutable_start() = MakePoint(1, 1);
  *request.mutable_goal() = MakePoint(9, 9);
  return request;
}

// A 10 x 10 room with one 1 x 1 box at (x, y): 8 edges; scenes of this shape
// all have the same stored size.
v1::Scene RoomWithBox(double x, double y) {
  v1::Scene scene = EmptyRoomRequest().scene();
  *scene.add_obstacles() = MakeRing({{x, y}, {x + 1, y}, {x + 1, y + 1}, {x, y + 1}});
  return scene;
}

v1::PlanPathRequest ExampleRequest(const std::string& name) {
  absl::StatusOr<v1::PlanPathRequest> request =
      ReadRequest(ExamplesDir() + "/" + name + ".request.json");
  EXPECT_TRUE(request.ok()) << request.status();
  return request.ok() ? *request : v1::PlanPathRequest();
}

template <typename Response>  // PlanPathResponse or PlanBatchResponse.
void ClearTimings(Response* response) {
  response->mutable_stats()->clear_map_seconds();
  response->mutable_stats()->clear_select_seconds();
}

// The plan of a batch answer, as PlanPath would answer it (no index, no error).
v1::PlanPathResponse PlanOf(const v1::PlanBatchResponse& answer) {
  v1::PlanPathResponse plan;
  plan.set_status(answer.status());
  if (answer.has_path()) *plan.mutable_path() = answer.path();
  if (answer.has_cps()) *plan.mutable_cps() = answer.cps();
  if (answer.has_stats()) *plan.mutable_stats() = answer.stats();
  return plan;
}

// Exact equality (doubles bit for bit), with the differences in the failure.
void ExpectSameMessage(const google::protobuf::Message& expected,
                       const google::protobuf::Message& actual) {
  google::protobuf::util::MessageDifferencer differencer;
  std::string differences;
  differencer.ReportDifferencesToString(&differences);
  EXPECT_TRUE(differencer.Compare(expected, actual)) << differences;
}

template <typename Response>  // PlanPathResponse or PlanBatchResponse.
void ExpectSameResponse(Response expected, Response actual) {
  ClearTimings(&expected);
  ClearTimings(&actual);
  ExpectSameMessage(expected, actual);
}

// ---- The embedded planner, through the same conversion as the server ----

absl::StatusOr<v1::PlanPathResponse> EmbeddedPlan(const v1::PlanPathRequest& request,
                                                  ThreadPool* pool) {
  ASSIGN_OR_RETURN(PlanQuery q, InlinePlanQueryFromProto(request));
  ASSIGN_OR_RETURN(PlanResult r, Plan(*q.scene, q.start, q.goal, q.options.plan, pool));
  return ToProto(r, q.options);
}

absl::StatusOr<v1::CpsGrid> EmbeddedCps(const v1::PlanPathRequest& request,
                                        ThreadPool* pool) {
  ASSIGN_OR_RETURN(PlanQuery q, InlinePlanQueryFromProto(request));
  ASSIGN_OR_RETURN(Cps cps, MapQuery(*q.scene, q.start, q.goal, q.options.plan, pool));
  return ToProto(cps, q.options.cps_raster_rho_cells);
}

// What PlanBatch should stream: one response per query, in order, with its
// index, and the error in place of a refused query.
absl::StatusOr<std::vector<v1::PlanBatchResponse>> EmbeddedBatch(
    const v1::Scene& scene_proto, const v1::QuerySet& queries,
    const v1::PlanOptions& options, ThreadPool* pool) {
  ASSIGN_OR_RETURN(Scene scene, SceneFromProto(scene_proto));
  ASSIGN_OR_RETURN(RequestOptions opts, OptionsFromProto(options));
  std::vector<v1::PlanBatchResponse> out;
  for (int i = 0; i < queries.queries_size(); ++i) {
    v1::PlanPathResponse response;
    absl::Status status;
    absl::StatusOr<Endpoints> q = QueryFromProto(queries.queries(i), scene, opts.plan,
                                                 absl::StrCat("queries[", i, "]"));
    if (q.ok()) {
      absl::StatusOr<PlanResult> r = Plan(scene, q->start, q->goal, opts.plan, pool);
      if (r.ok()) {
        response = ToProto(*r, opts);
      } else {
        status = r.status();
      }
    } else {
      status = q.status();
    }
    out.push_back(status.ok()
                      ? ToBatchResponse(std::move(response), static_cast<uint32_t>(i))
                      : BatchErrorResponse(static_cast<uint32_t>(i), status));
  }
  return out;
}

// ---- The fixture: one server per test, started with the test's config ----

class PlannerServiceTest : public ::testing::Test {
 protected:
  static ServerConfig TestConfig() {
    ServerConfig config;
    config.listen = "127.0.0.1:0";
    config.threads = 2;
    config.call_threads = 4;
    config.metrics_listen = "127.0.0.1:0";
    config.shutdown_grace = std::chrono::milliseconds(2000);
    return config;
  }

  void StartServer(const ServerConfig& config = TestConfig()) {
    absl::StatusOr<std::unique_ptr<PlannerServer>> server = PlannerServer::Start(config);
    ASSERT_TRUE(server.ok()) << server.status();
    server_ = *std::move(server);
    ASSERT_GT(server_->port(), 0);
    channel_ = integration::LocalChannel(server_->port());
    stub_ = v1::PlannerService::NewStub(channel_);
  }

  static std::unique_ptr<grpc::ClientContext> Context(
      std::chrono::microseconds timeout = kCallTimeout) {
    auto context = std::make_unique<grpc::ClientContext>();
    context->set_deadline(std::chrono::system_clock::now() + timeout);
    return context;
  }

  grpc::Status PlanPath(const v1::PlanPathRequest& request,
                        v1::PlanPathResponse* response,
                        std::chrono::microseconds timeout = kCallTimeout) {
    auto context = Context(timeout);
    return stub_->PlanPath(context.get(), request, response);
  }

  grpc::Status ComputeCps(const v1::PlanPathRequest& request, v1::CpsGrid* response) {
    auto context = Context();
    v1::ComputeCpsResponse answer;
    grpc::Status status =
        stub_->ComputeCps(context.get(), ToComputeCpsRequest(request), &answer);
    *response = std::move(*answer.mutable_cps());
    return status;
  }

  grpc::Status PutScene(const v1::Scene& scene, v1::PutSceneResponse* response) {
    auto context = Context();
    v1::PutSceneRequest request;
    *request.mutable_scene() = scene;
    return stub_->PutScene(context.get(), request, response);
  }

  grpc::Status StreamCps(const v1::PlanPathRequest& request,
                         std::vector<v1::StreamCpsResponse>* chunks,
                         std::chrono::microseconds timeout = kCallTimeout) {
    auto context = Context(timeout);
    std::unique_ptr<grpc::ClientReader<v1::StreamCpsResponse>> reader =
        stub_->StreamCps(context.get(), ToStreamCpsRequest(request));
    v1::StreamCpsResponse chunk;
    while (reader->Read(&chunk)) chunks->push_back(chunk);
    return reader->Finish();
  }

  grpc::Status PlanBatch(const v1::PlanBatchRequest& request,
                         std::vector<v1::PlanBatchResponse>* responses,
                         std::chrono::microseconds timeout = kCallTimeout) {
    auto context = Context(timeout);
    std::unique_ptr<grpc::ClientReader<v1::PlanBatchResponse>> reader =
        stub_->PlanBatch(context.get(), request);
    v1::PlanBatchResponse response;
    while (reader->Read(&response)) responses->push_back(response);
    return reader->Finish();
  }

  // GET /metrics of the server.
  std::string Scrape() {
    absl::StatusOr<std::string> text = HttpGet(server_->metrics_port(), "/metrics");
    EXPECT_TRUE(text.ok()) << text.status();
    return text.ok() ? *text : std::string();
  }

  double Gauge(const std::string& name) {
    return MetricValue(Scrape(), name).value_or(std::numeric_limits<double>::quiet_NaN());
  }

  // Whether every admitted call has finished and the mapper pool has no work
  // queued, within `timeout`.
  bool WaitIdle(std::chrono::milliseconds timeout) {
    return WaitFor(
        [&] {
          const std::string text = Scrape();
          return MetricValue(text, "parapath_calls_in_flight") == 0.0 &&
                 MetricValue(text, "parapath_mapper_queue_depth") == 0.0 &&
                 MetricValue(text, "parapath_call_queue_depth") == 0.0;
        },
        timeout);
  }

  // The server still works: every call has finished, health is SERVING (for
  // the server and the PlannerService service), and a small PlanPath is FOUND.
  void ExpectHealthy() {
    EXPECT_TRUE(WaitIdle(std::chrono::seconds(5))) << Scrape();
    for (const std::string service : {"", "parapath.v1.PlannerService"}) {
      SCOPED_TRACE("health of \"" + service + "\"");
      HealthResponse::ServingStatus serving = HealthResponse::UNKNOWN;
      const grpc::Status s = HealthCheck(channel_, service, &serving);
      ASSERT_TRUE(s.ok()) << StatusText(s);
      EXPECT_EQ(serving, HealthResponse::SERVING);
    }
    v1::PlanPathResponse response;
    const grpc::Status s = PlanPath(EmptyRoomRequest(), &response);
    ASSERT_TRUE(s.ok()) << StatusText(s);
    EXPECT_EQ(response.status(), v1::PLAN_STATUS_FOUND);
  }

  std::unique_ptr<PlannerServer> server_;
  std::shared_ptr<grpc::Channel> channel_;
  std::unique_ptr<v1::PlannerService::Stub> stub_;
  ThreadPool pool_{2};
};

// ---- Every rpc ----

TEST_F(PlannerServiceTest, PlanPathFindsAPathAndIncludesTheCps) {
  ASSERT_NO_FATAL_FAILURE(StartServer());
  v1::PlanPathRequest request = ExampleRequest("two_boxes");
  request.mutable_options()->set_include_cps(true);
  request.mutable_options()->set_path_samples(16);
  v1::PlanPathResponse response;
  const grpc::Status s = PlanPath(request, &response);
  ASSERT_TRUE(s.ok()) << StatusText(s);
  EXPECT_EQ(response.status(), v1::PLAN_STATUS_FOUND);
  ASSERT_TRUE(response.has_path());
  EXPECT_EQ(response.path().samples_size(), 16);
  EXPECT_GT(response.path().length(), 8.0);  // |T - S| = 8, and the box is in the way.
  EXPECT_GT(response.path().clearance(), 0.0);
  EXPECT_EQ(response.cps().theta_slices(), 360u);
  EXPECT_EQ(response.cps().slices_size(), 360);
  EXPECT_EQ(response.stats().theta_slices(), 360u);
  EXPECT_EQ(response.stats().scene_edges(), 12u);
  ExpectHealthy();
}

TEST_F(PlannerServiceTest, PlanPathReportsNoParabolicPathAsAnAnswer) {
  ASSERT_NO_FATAL_FAILURE(StartServer());
  v1::PlanPathRequest request = ExampleRequest("blocked");
  request.mutable_options()->set_include_cps(true);
  v1::PlanPathResponse response;
  const grpc::Status s = PlanPath(request, &response);
  ASSERT_TRUE(s.ok()) << StatusText(s);
  EXPECT_EQ(response.status(), v1::PLAN_STATUS_NO_PARABOLIC_PATH);
  EXPECT_FALSE(response.has_path());
  ASSERT_EQ(response.cps().slices_size(), 360);
  for (const v1::CpsSlice& slice : response.cps().slices()) {
    EXPECT_EQ(slice.clear_size(), 0) << "theta " << slice.theta();
  }
  EXPECT_EQ(response.stats().clear_fraction(), 0.0);
  ExpectHealthy();
}

TEST_F(PlannerServiceTest, PlanPathPassesChainsHeadingsAndCurvatureThrough) {
  ASSERT_NO_FATAL_FAILURE(StartServer());
  // Two walls force an S-bend: no single parabola.
  v1::PlanPathRequest request;
  for (auto [x, y] : {std::pair{0.0, 0.0}, {20.0, 0.0}, {20.0, 10.0}, {0.0, 10.0}}) {
    v1::Point2* p = request.mutable_scene()->mutable_workspace()->add_points();
    p->set_x(x);
    p->set_y(y);
  }
  for (auto [x0, y0, x1, y1] :
       {std::array{7.0, 0.0, 7.0, 8.0}, {13.0, 2.0, 13.0, 10.0}}) {
    v1::Polyline2* w = request.mutable_scene()->add_walls();
    v1::Point2* a = w->add_points();
    a->set_x(x0);
    a->set_y(y0);
    v1::Point2* b = w->add_points();
    b->set_x(x1);
    b->set_y(y1);
  }
  request.mutable_start()->set_x(3);
  request.mutable_start()->set_y(5);
  request.mutable_goal()->set_x(17);
  request.mutable_goal()->set_y(5);
  request.mutable_options()->set_allow_chain(true);
  request.mutable_options()->set_max_curvature(2.0);
  v1::PlanPathResponse response;
  grpc::Status s = PlanPath(request, &response);
  ASSERT_TRUE(s.ok()) << StatusText(s);
  ASSERT_EQ(response.status(), v1::PLAN_STATUS_FOUND_CHAIN);
  EXPECT_GE(response.path().segments_size(), 2);
  EXPECT_LE(response.path().max_curvature(), 2.0);
  EXPECT_GT(response.stats().route_lower_bound(), 0.0);
  EXPECT_GE(response.path().length(), response.stats().route_lower_bound());

  request.mutable_options()->clear_max_curvature();
  request.mutable_options()->set_start_heading(-1.5707963267948966);
  s = PlanPath(request, &response);
  ASSERT_TRUE(s.ok()) << StatusText(s);
  ASSERT_EQ(response.status(), v1::PLAN_STATUS_FOUND_CHAIN);
  const v1::PathSegment& first = response.path().segments(0);
  EXPECT_NEAR(first.control().x(), 3.0, 1e-12);  // Leaves S straight down.
  EXPECT_LT(first.control().y(), 5.0);

  request.mutable_options()->set_max_curvature(0.0);
  s = PlanPath(request, &response);
  EXPECT_EQ(s.error_code(), grpc::StatusCode::INVALID_ARGUMENT);
  EXPECT_TRUE(absl::StartsWith(s.error_message(), "options.max_curvature: "))
      << s.error_message();
  ExpectHealthy();
}

TEST_F(PlannerServiceTest, ComputeCpsReturnsTheSlicesAndTheRaster) {
  ASSERT_NO_FATAL_FAILURE(StartServer());
  v1::PlanPathRequest request = ExampleRequest("two_boxes");
  request.mutable_options()->set_theta_slices(720);
  request.mutable_options()->set_cps_raster_rho_cells(64);
  v1::CpsGrid grid;
  const grpc::Status s = ComputeCps(request, &grid);
  ASSERT_TRUE(s.ok()) << StatusText(s);
  EXPECT_EQ(grid.theta_slices(), 720u);
  EXPECT_EQ(grid.slices_size(), 720);
  EXPECT_EQ(grid.rho_cells(), 64u);
  ASSERT_EQ(grid.raster().size(), 720u * 64u);
  const auto ones = std::count(grid.raster().begin(), grid.raster().end(), '\1');
  const auto zeros = std::count(grid.raster().begin(), grid.raster().end(), '\0');
  EXPECT_EQ(ones + zeros, 720 * 64);
  EXPECT_GT(ones, 0);
  EXPECT_GT(zeros, 0);
  absl::StatusOr<v1::CpsGrid> embedded = EmbeddedCps(request, &pool_);
  ASSERT_TRUE(embedded.ok()) << embedded.status();
  ExpectSameMessage(*embedded, grid);
  ExpectHealthy();
}

TEST_F(PlannerServiceTest, StreamCpsChunksConcatenateToComputeCps) {
  ASSERT_NO_FATAL_FAILURE(StartServer());
  v1::PlanPathRequest request = ExampleRequest("two_boxes");
  constexpr uint32_t kSlices = 36000;
  request.mutable_options()->set_theta_slices(kSlices);
  request.mutable_options()->set_cps_raster_rho_cells(8);
  std::vector<v1::StreamCpsResponse> chunks;
  const grpc::Status s = StreamCps(request, &chunks);
  ASSERT_TRUE(s.ok()) << StatusText(s);
  ASSERT_GE(chunks.size(), 2u);

  v1::CpsGrid streamed;
  uint32_t next = 0;
  uint32_t slice_chunks = 0;
  for (size_t i = 0; i < chunks.size(); ++i) {
    SCOPED_TRACE(absl::StrCat("chunk ", i));
    const v1::StreamCpsResponse& chunk = chunks[i];
    EXPECT_EQ(chunk.theta_slices(), kSlices);
    EXPECT_EQ(chunk.first_slice(), next);
    EXPECT_EQ(chunk.slices_done(), chunk.first_slice() + chunk.slices_size());
    if (chunk.slices_size() > 0) {
      ++slice_chunks;
      EXPECT_GT(chunk.slices_done(), i > 0 ? chunks[i - 1].slices_done() : 0u);
    }
    next = chunk.slices_done();
    for (const v1::CpsSlice& slice : chunk.slices()) *streamed.add_slices() = slice;
    EXPECT_EQ(chunk.has_frame(), i + 1 == chunks.size());
  }
  EXPECT_GE(slice_chunks, 2u) << "the slices came in one message: not streamed";
  EXPECT_EQ(chunks.back().slices_done(), kSlices);
  ASSERT_TRUE(chunks.back().has_frame());
  const v1::CpsGrid& frame = chunks.back().frame();
  EXPECT_EQ(frame.slices_size(), 0);
  streamed.MergeFrom(frame);

  v1::CpsGrid whole;
  const grpc::Status cs = ComputeCps(request, &whole);
  ASSERT_TRUE(cs.ok()) << StatusText(cs);
  ASSERT_EQ(whole.slices_size(), static_cast<int>(kSlices));
  ExpectSameMessage(whole, streamed);
  ExpectHealthy();
}

TEST_F(PlannerServiceTest, PutSceneIsContentAddressed) {
  ASSERT_NO_FATAL_FAILURE(StartServer());
  const v1::PlanPathRequest two_boxes = ExampleRequest("two_boxes");
  v1::PutSceneResponse first;
  v1::PutSceneResponse again;
  v1::PutSceneResponse other;
  grpc::Status s = PutScene(two_boxes.scene(), &first);
  ASSERT_TRUE(s.ok()) << StatusText(s);
  s = PutScene(two_boxes.scene(), &again);
  ASSERT_TRUE(s.ok()) << StatusText(s);
  s = PutScene(ExampleRequest("walls").scene(), &other);
  ASSERT_TRUE(s.ok()) << StatusText(s);

  ASSERT_TRUE(absl::StartsWith(first.scene_id(), "sha256:")) << first.scene_id();
  ASSERT_EQ(first.scene_id().size(), 7u + 64u) << first.scene_id();
  EXPECT_TRUE(std::all_of(
      first.scene_id().begin() + 7, first.scene_id().end(),
      [](char c) { return (c >= '0' && c <= '9') || (c >= 'a' && c <= 'f'); }))
      << first.scene_id();
  EXPECT_EQ(first.edges(), 12u);
  EXPECT_GT(first.stored_bytes(), 0u);
  ExpectSameMessage(first, again);
  EXPECT_NE(other.scene_id(), first.scene_id());

  // Another server (a replica) gives the same scene the same id.
  {
    absl::StatusOr<std::unique_ptr<PlannerServer>> replica =
        PlannerServer::Start(TestConfig());
    ASSERT_TRUE(replica.ok()) << replica.status();
    auto replica_stub =
        v1::PlannerService::NewStub(integration::LocalChannel((*replica)->port()));
    grpc::ClientContext context;
    v1::PutSceneRequest put;
    *put.mutable_scene() = two_boxes.scene();
    v1::PutSceneResponse replica_response;
    s = replica_stub->PutScene(&context, put, &replica_response);
    ASSERT_TRUE(s.ok()) << StatusText(s);
    EXPECT_EQ(replica_response.scene_id(), first.scene_id());
  }

  // PlanPath, ComputeCps and StreamCps by id answer as with the scene inline.
  v1::PlanPathRequest by_id = two_boxes;
  by_id.set_scene_id(first.scene_id());
  v1::PlanPathResponse inline_response;
  v1::PlanPathResponse id_response;
  s = PlanPath(two_boxes, &inline_response);
  ASSERT_TRUE(s.ok()) << StatusText(s);
  s = PlanPath(by_id, &id_response);
  ASSERT_TRUE(s.ok()) << StatusText(s);
  EXPECT_EQ(id_response.status(), v1::PLAN_STATUS_FOUND);
  ExpectSameResponse(inline_response, id_response);

  v1::CpsGrid inline_grid;
  v1::CpsGrid id_grid;
  s = ComputeCps(two_boxes, &inline_grid);
  ASSERT_TRUE(s.ok()) << StatusText(s);
  s = ComputeCps(by_id, &id_grid);
  ASSERT_TRUE(s.ok()) << StatusText(s);
  ExpectSameMessage(inline_grid, id_grid);

  std::vector<v1::StreamCpsResponse> chunks;
  s = StreamCps(by_id, &chunks);
  ASSERT_TRUE(s.ok()) << StatusText(s);
  ASSERT_FALSE(chunks.empty());
  EXPECT_EQ(chunks.back().slices_done(), 360u);
  ExpectHealthy();
}

TEST_F(PlannerServiceTest, PlanBatchAnswersInOrderAndReportsBadQueriesInPlace) {
  ASSERT_NO_FATAL_FAILURE(StartServer());
  const v1::Scene scene = ExampleRequest("two_boxes").scene();
  v1::QuerySet queries;
  auto add = [&](v1::Point2 start, v1::Point2 goal) {
    v1::Query* q = queries.add_queries();
    *q->mutable_start() = start;
    *q->mutable_goal() = goal;
  };
  add(MakePoint(1, 5), MakePoint(9, 5));      // 0: around the box.
  add(MakePoint(5, 5), MakePoint(9, 5));      // 1: starts inside obstacles[0].
  add(MakePoint(1, 1), MakePoint(9, 9));      // 2: a diagonal.
  add(MakePoint(1, 1), MakePoint(1, 1));      // 3: goal == start.
  add(MakePoint(0.5, 9.5), MakePoint(9, 1));  // 4
  add(MakePoint(1, 5), MakePoint(11, 5));     // 5: goal outside the workspace.
  v1::PlanOptions options;
  options.set_path_samples(4);
  options.set_objective(v1::OBJECTIVE_SAFEST);

  absl::StatusOr<std::vector<v1::PlanBatchResponse>> expected =
      EmbeddedBatch(scene, queries, options, &pool_);
  ASSERT_TRUE(expected.ok()) << expected.status();

  v1::PutSceneResponse stored;
  const grpc::Status ps = PutScene(scene, &stored);
  ASSERT_TRUE(ps.ok()) << StatusText(ps);

  for (const bool by_id : {false, true}) {
    SCOPED_TRACE(by_id ? "scene_id" : "inline scene");
    v1::PlanBatchRequest request;
    if (by_id) {
      request.set_scene_id(stored.scene_id());
    } else {
      *request.mutable_scene() = scene;
    }
    *request.mutable_queries() = queries.queries();
    *request.mutable_options() = options;
    std::vector<v1::PlanBatchResponse> responses;
    const grpc::Status s = PlanBatch(request, &responses);
    ASSERT_TRUE(s.ok()) << StatusText(s);
    ASSERT_EQ(responses.size(), 6u);
    for (size_t i = 0; i < responses.size(); ++i) {
      SCOPED_TRACE(absl::StrCat("queries[", i, "]"));
      EXPECT_EQ(responses[i].index(), i);
      ExpectSameResponse((*expected)[i], responses[i]);
    }
    for (const size_t bad : {1u, 3u, 5u}) {
      SCOPED_TRACE(absl::StrCat("bad queries[", bad, "]"));
      EXPECT_EQ(responses[bad].error().code(), 3);
      EXPECT_TRUE(absl::StartsWith(responses[bad].error().message(),
                                   absl::StrCat("queries[", bad, "].")))
          << responses[bad].error().message();
      EXPECT_EQ(responses[bad].status(), v1::PLAN_STATUS_UNSPECIFIED);
    }
    EXPECT_TRUE(absl::StartsWith(responses[1].error().message(), "queries[1].start"));
    EXPECT_TRUE(absl::StartsWith(responses[3].error().message(), "queries[3].goal"));
    EXPECT_TRUE(absl::StartsWith(responses[5].error().message(), "queries[5].goal"));
    for (const size_t good : {0u, 2u, 4u}) {
      EXPECT_FALSE(responses[good].has_error()) << good;
      EXPECT_NE(responses[good].status(), v1::PLAN_STATUS_UNSPECIFIED) << good;
    }
    EXPECT_EQ(responses[0].status(), v1::PLAN_STATUS_FOUND);
    EXPECT_EQ(responses[0].path().samples_size(), 4);

    // Each answer is also what PlanPath gives for that query alone.
    v1::PlanPathRequest single;
    *single.mutable_scene() = scene;
    *single.mutable_start() = queries.queries(0).start();
    *single.mutable_goal() = queries.queries(0).goal();
    *single.mutable_options() = options;
    v1::PlanPathResponse alone;
    const grpc::Status ss = PlanPath(single, &alone);
    ASSERT_TRUE(ss.ok()) << StatusText(ss);
    ExpectSameResponse(alone, PlanOf(responses[0]));

    // No queries: an empty stream.
    request.clear_queries();
    responses.clear();
    const grpc::Status es = PlanBatch(request, &responses);
    ASSERT_TRUE(es.ok()) << StatusText(es);
    EXPECT_TRUE(responses.empty());
  }
  ExpectHealthy();
}

// ---- Embedded and server answers are identical ----

TEST_F(PlannerServiceTest, ServerAnswersEqualEmbeddedOnTheExamples) {
  ASSERT_NO_FATAL_FAILURE(StartServer());
  std::vector<std::string> files;
  for (const auto& entry : std::filesystem::directory_iterator(ExamplesDir())) {
    if (absl::EndsWith(entry.path().string(), ".request.json")) {
      files.push_back(entry.path().string());
    }
  }
  std::sort(files.begin(), files.end());
  ASSERT_GE(files.size(), 5u);
  for (const std::string& file : files) {
    absl::StatusOr<v1::PlanPathRequest> base = ReadRequest(file);
    ASSERT_TRUE(base.ok()) << base.status();
    // The request as written, then with the CPS and each objective.
    std::vector<v1::PlanPathRequest> variants = {*base};
    for (const v1::Objective objective :
         {v1::OBJECTIVE_SHORTEST, v1::OBJECTIVE_SAFEST, v1::OBJECTIVE_CPS_CENTER,
          v1::OBJECTIVE_WIDEST_RANGE, v1::OBJECTIVE_FIRST_FOUND}) {
      v1::PlanPathRequest variant = *base;
      variant.mutable_options()->set_objective(objective);
      variant.mutable_options()->set_include_cps(true);
      variant.mutable_options()->set_cps_raster_rho_cells(32);
      variant.mutable_options()->set_path_samples(8);
      variants.push_back(variant);
    }
    // FIRST_FOUND without the CPS: it may stop early.
    v1::PlanPathRequest first_found = *base;
    first_found.mutable_options()->set_objective(v1::OBJECTIVE_FIRST_FOUND);
    variants.push_back(first_found);
    for (size_t v = 0; v < variants.size(); ++v) {
      SCOPED_TRACE(absl::StrCat(file, " variant ", v));
      absl::StatusOr<v1::PlanPathResponse> embedded = EmbeddedPlan(variants[v], &pool_);
      ASSERT_TRUE(embedded.ok()) << embedded.status();
      v1::PlanPathResponse served;
      const grpc::Status s = PlanPath(variants[v], &served);
      ASSERT_TRUE(s.ok()) << StatusText(s);
      ExpectSameResponse(*embedded, served);
    }
  }
  ExpectHealthy();
}

TEST_F(PlannerServiceTest, ServerAnswersEqualEmbeddedOnTheOmplWorlds) {
  if (!std::filesystem::exists(OmplDir())) {
    GTEST_SKIP() << OmplDir() << " is absent; the OMPL worlds are not bundled";
  }
  ASSERT_NO_FATAL_FAILURE(StartServer());
  for (const char* world : kOmplWorlds) {
    SCOPED_TRACE(world);
    const std::string prefix = OmplDir() + "/" + world;
    absl::StatusOr<v1::PlanPathRequest> request = ReadRequest(prefix + ".request.json");
    ASSERT_TRUE(request.ok()) << request.status();
    absl::StatusOr<v1::PlanPathResponse> embedded = EmbeddedPlan(*request, &pool_);
    ASSERT_TRUE(embedded.ok()) << embedded.status();
    v1::PlanPathResponse served;
    grpc::Status s = PlanPath(*request, &served);
    ASSERT_TRUE(s.ok()) << StatusText(s);
    EXPECT_EQ(served.status(),
              v1::PLAN_STATUS_NO_PARABOLIC_PATH);  // docs/design.md section 3.
    ExpectSameResponse(*embedded, served);

    v1::Scene scene;
    ASSERT_TRUE(ReadJsonFile(prefix + ".scene.json", &scene).ok());
    v1::QuerySet queries;
    ASSERT_TRUE(ReadJsonFile(prefix + ".queries.json", &queries).ok());
    ASSERT_EQ(queries.queries_size(), 40);
    v1::PlanOptions options;
    options.set_path_samples(8);
    absl::StatusOr<std::vector<v1::PlanBatchResponse>> expected =
        EmbeddedBatch(scene, queries, options, &pool_);
    ASSERT_TRUE(expected.ok()) << expected.status();

    v1::PutSceneResponse stored;
    s = PutScene(scene, &stored);
    ASSERT_TRUE(s.ok()) << StatusText(s);
    for (const bool by_id : {false, true}) {
      SCOPED_TRACE(by_id ? "scene_id" : "inline scene");
      v1::PlanBatchRequest batch;
      if (by_id) {
        batch.set_scene_id(stored.scene_id());
      } else {
        *batch.mutable_scene() = scene;
      }
      *batch.mutable_queries() = queries.queries();
      *batch.mutable_options() = options;
      std::vector<v1::PlanBatchResponse> responses;
      s = PlanBatch(batch, &responses);
      ASSERT_TRUE(s.ok()) << StatusText(s);
      ASSERT_EQ(responses.size(), 40u);
      int found = 0;
      for (size_t i = 0; i < responses.size(); ++i) {
        SCOPED_TRACE(absl::StrCat("queries[", i, "]"));
        EXPECT_FALSE(responses[i].has_error()) << responses[i].error().message();
        found += responses[i].status() == v1::PLAN_STATUS_FOUND;
        ExpectSameResponse((*expected)[i], responses[i]);
      }
      EXPECT_GT(found, 0);
    }
  }
  ExpectHealthy();
}

// ---- Deadlines and cancellation ----

// A deadline that has passed before the call starts is DEADLINE_EXCEEDED, for
// every kind of call, whatever the machine's speed. (A 1 us deadline, as this
// test once had, is rounded up by gRPC's millisecond clock, and a small plan
// sometimes finished within it: about 1 run in 800 was OK.)
TEST_F(PlannerServiceTest, ExpiredDeadlineIsDeadlineExceeded) {
  ASSERT_NO_FATAL_FAILURE(StartServer());
  constexpr auto kPast = std::chrono::microseconds(-1'000'000);
  const v1::PlanPathRequest request = ExampleRequest("two_boxes");
  v1::PlanPathResponse response;
  grpc::Status s = PlanPath(request, &response, kPast);
  EXPECT_EQ(s.error_code(), grpc::StatusCode::DEADLINE_EXCEEDED) << StatusText(s);
  std::vector<v1::StreamCpsResponse> chunks;
  s = StreamCps(request, &chunks, kPast);
  EXPECT_EQ(s.error_code(), grpc::StatusCode::DEADLINE_EXCEEDED) << StatusText(s);
  EXPECT_TRUE(chunks.empty());
  v1::PlanBatchRequest batch;
  *batch.mutable_scene() = request.scene();
  *batch.mutable_queries()->Add() = v1::Query();
  *batch.mutable_queries(0)->mutable_start() = request.start();
  *batch.mutable_queries(0)->mutable_goal() = request.goal();
  std::vector<v1::PlanBatchResponse> responses;
  s = PlanBatch(batch, &responses, kPast);
  EXPECT_EQ(s.error_code(), grpc::StatusCode::DEADLINE_EXCEEDED) << StatusText(s);
  EXPECT_TRUE(responses.empty());
  ExpectHealthy();
}

// A 40,004-edge scene at 36,000 slices (about 8 s of mapping on 2 cores,
// under the server's default limits) with a 50 ms deadline: the caller hears
// DEADLINE_EXCEEDED at once, and the server stops mapping soon after.
TEST_F(PlannerServiceTest, DeadlineStopsALargeMappingPromptly) {
  ASSERT_NO_FATAL_FAILURE(StartServer());
  const v1::PlanPathRequest request = GridRequest(100, 36000);
  constexpr auto kDeadline = std::chrono::milliseconds(50);
  {
    const Clock::time_point start = Clock::now();
    v1::PlanPathResponse response;
    const grpc::Status s = PlanPath(request, &response, kDeadline);
    const auto elapsed = Clock::now() - start;
    EXPECT_EQ(s.error_code(), grpc::StatusCode::DEADLINE_EXCEEDED) << StatusText(s);
    EXPECT_LT(elapsed, std::chrono::seconds(2));
    EXPECT_TRUE(WaitIdle(std::chrono::seconds(2)))
        << "the server kept working after the deadline:\n"
        << Scrape();
  }
  {
    std::vector<v1::StreamCpsResponse> chunks;
    const Clock::time_point start = Clock::now();
    const grpc::Status s = StreamCps(request, &chunks, kDeadline);
    EXPECT_EQ(s.error_code(), grpc::StatusCode::DEADLINE_EXCEEDED) << StatusText(s);
    EXPECT_LT(Clock::now() - start, std::chrono::seconds(2));
    EXPECT_TRUE(WaitIdle(std::chrono::seconds(2))) << Scrape();
  }
  {
    v1::PlanBatchRequest batch;
    *batch.mutable_scene() = request.scene();
    *batch.mutable_options() = request.options();
    for (int i = 0; i < 10; ++i) {
      v1::Query* q = batch.add_queries();
      *q->mutable_start() = request.start();
      *q->mutable_goal() = request.goal();
    }
    std::vector<v1::PlanBatchResponse> responses;
    const Clock::time_point start = Clock::now();
    const grpc::Status s = PlanBatch(batch, &responses, kDeadline);
    EXPECT_EQ(s.error_code(), grpc::StatusCode::DEADLINE_EXCEEDED) << StatusText(s);
    EXPECT_LT(Clock::now() - start, std::chrono::seconds(2));
    EXPECT_TRUE(responses.empty());
    EXPECT_TRUE(WaitIdle(std::chrono::seconds(2))) << Scrape();
  }
  // The next call is not held up by leftover work.
  const Clock::time_point start = Clock::now();
  ExpectHealthy();
  EXPECT_LT(Clock::now() - start, std::chrono::seconds(1));
}

TEST_F(PlannerServiceTest, CancellingALargeStreamCpsStopsTheWork) {
  ASSERT_NO_FATAL_FAILURE(StartServer());
  const v1::PlanPathRequest request = GridRequest(100, 36000);
  grpc::ClientContext context;
  context.set_deadline(std::chrono::system_clock::now() + kCallTimeout);
  std::unique_ptr<grpc::ClientReader<v1::StreamCpsResponse>> reader =
      stub_->StreamCps(&context, ToStreamCpsRequest(request));
  v1::StreamCpsResponse chunk;
  ASSERT_TRUE(reader->Read(&chunk));
  EXPECT_EQ(chunk.first_slice(), 0u);
  EXPECT_GT(chunk.slices_size(), 0);
  EXPECT_LT(chunk.slices_done(), 36000u);
  EXPECT_EQ(Gauge("parapath_calls_in_flight"), 1.0);

  const Clock::time_point cancelled_at = Clock::now();
  context.TryCancel();
  int more = 0;
  while (reader->Read(&chunk)) ++more;
  const grpc::Status s = reader->Finish();
  EXPECT_EQ(s.error_code(), grpc::StatusCode::CANCELLED) << StatusText(s);
  EXPECT_TRUE(WaitIdle(std::chrono::seconds(2)))
      << "the server kept mapping after the cancel:\n"
      << Scrape();
  EXPECT_LT(Clock::now() - cancelled_at, std::chrono::seconds(2));
  ExpectHealthy();
}

// ---- Unknown scene ids ----

TEST_F(PlannerServiceTest, UnknownSceneIdIsNotFoundNamingSceneId) {
  ASSERT_NO_FATAL_FAILURE(StartServer());
  const std::string unknown = "sha256:" + std::string(64, '0');
  v1::PlanPathRequest request = ExampleRequest("two_boxes");
  request.set_scene_id(unknown);
  auto expect_not_found = [&](const grpc::Status& s) {
    EXPECT_EQ(s.error_code(), grpc::StatusCode::NOT_FOUND) << StatusText(s);
    EXPECT_TRUE(absl::StartsWith(s.error_message(), "scene_id")) << s.error_message();
    EXPECT_TRUE(absl::StrContains(s.error_message(), unknown)) << s.error_message();
  };
  v1::PlanPathResponse response;
  expect_not_found(PlanPath(request, &response));
  v1::CpsGrid grid;
  expect_not_found(ComputeCps(request, &grid));
  std::vector<v1::StreamCpsResponse> chunks;
  expect_not_found(StreamCps(request, &chunks));
  EXPECT_TRUE(chunks.empty());
  v1::PlanBatchRequest batch;
  batch.set_scene_id(unknown);
  *batch.add_queries()->mutable_start() = request.start();
  *batch.mutable_queries(0)->mutable_goal() = request.goal();
  std::vector<v1::PlanBatchResponse> responses;
  expect_not_found(PlanBatch(batch, &responses));
  EXPECT_TRUE(responses.empty());
  ExpectHealthy();
}

// ---- Limits ----

TEST_F(PlannerServiceTest, MaxEdgesIsResourceExhaustedNamingTheScene) {
  ServerConfig config = TestConfig();
  config.max_edges = 10;
  ASSERT_NO_FATAL_FAILURE(StartServer(config));
  const v1::PlanPathRequest request = ExampleRequest("two_boxes");  // 12 edges.
  auto expect_exhausted = [](const grpc::Status& s) {
    EXPECT_EQ(s.error_code(), grpc::StatusCode::RESOURCE_EXHAUSTED) << StatusText(s);
    EXPECT_TRUE(absl::StartsWith(s.error_message(), "scene")) << s.error_message();
    EXPECT_TRUE(absl::StrContains(s.error_message(), "10")) << s.error_message();
  };
  v1::PlanPathResponse response;
  expect_exhausted(PlanPath(request, &response));
  v1::CpsGrid grid;
  expect_exhausted(ComputeCps(request, &grid));
  std::vector<v1::StreamCpsResponse> chunks;
  expect_exhausted(StreamCps(request, &chunks));
  v1::PutSceneResponse stored;
  expect_exhausted(PutScene(request.scene(), &stored));
  v1::PlanBatchRequest batch;
  *batch.mutable_scene() = request.scene();
  *batch.add_queries()->mutable_start() = request.start();
  *batch.mutable_queries(0)->mutable_goal() = request.goal();
  std::vector<v1::PlanBatchResponse> responses;
  expect_exhausted(PlanBatch(batch, &responses));
  ExpectHealthy();
}

TEST_F(PlannerServiceTest, MaxSlicesIsResourceExhaustedNamingThetaSlices) {
  ServerConfig config = TestConfig();
  config.max_slices = 1000;
  ASSERT_NO_FATAL_FAILURE(StartServer(config));
  v1::PlanPathRequest request = ExampleRequest("two_boxes");
  request.mutable_options()->set_theta_slices(1001);
  auto expect_exhausted = [](const grpc::Status& s) {
    EXPECT_EQ(s.error_code(), grpc::StatusCode::RESOURCE_EXHAUSTED) << StatusText(s);
    EXPECT_TRUE(absl::StartsWith(s.error_message(), "options.theta_slices"))
        << s.error_message();
  };
  v1::PlanPathResponse response;
  expect_exhausted(PlanPath(request, &response));
  v1::CpsGrid grid;
  expect_exhausted(ComputeCps(request, &grid));
  std::vector<v1::StreamCpsResponse> chunks;
  expect_exhausted(StreamCps(request, &chunks));
  v1::PlanBatchRequest batch;
  *batch.mutable_scene() = request.scene();
  *batch.mutable_options() = request.options();
  *batch.add_queries()->mutable_start() = request.start();
  *batch.mutable_queries(0)->mutable_goal() = request.goal();
  std::vector<v1::PlanBatchResponse> responses;
  expect_exhausted(PlanBatch(batch, &responses));

  // The limit itself is allowed.
  request.mutable_options()->set_theta_slices(1000);
  const grpc::Status s = PlanPath(request, &response);
  ASSERT_TRUE(s.ok()) << StatusText(s);
  EXPECT_EQ(response.stats().theta_slices(), 1000u);
  ExpectHealthy();
}

// Not a server setting: the API's own bound, theta_slices x
// cps_raster_rho_cells <= 2^26 (proto/convert.h).
TEST_F(PlannerServiceTest, RasterOverTheCellLimitIsResourceExhausted) {
  ASSERT_NO_FATAL_FAILURE(StartServer());
  v1::PlanPathRequest request = ExampleRequest("two_boxes");
  request.mutable_options()->set_theta_slices(36000);
  request.mutable_options()->set_cps_raster_rho_cells(4096);  // 1.5 x 2^26 cells.
  request.mutable_options()->set_include_cps(true);
  v1::CpsGrid grid;
  grpc::Status s = ComputeCps(request, &grid);
  EXPECT_EQ(s.error_code(), grpc::StatusCode::RESOURCE_EXHAUSTED) << StatusText(s);
  EXPECT_TRUE(absl::StartsWith(s.error_message(), "options.")) << s.error_message();
  std::vector<v1::StreamCpsResponse> chunks;
  s = StreamCps(request, &chunks);
  EXPECT_EQ(s.error_code(), grpc::StatusCode::RESOURCE_EXHAUSTED) << StatusText(s);
  EXPECT_TRUE(chunks.empty());
  ExpectHealthy();
}

TEST_F(PlannerServiceTest, MaxMessageBytesIsResourceExhaustedFromGrpc) {
  ServerConfig config = TestConfig();
  config.max_message_bytes = 4096;
  ASSERT_NO_FATAL_FAILURE(StartServer(config));
  const v1::PlanPathRequest big = GridRequest(10, 360);  // About 8 KB.
  ASSERT_GT(big.ByteSizeLong(), 4096u);
  v1::PlanPathResponse response;
  grpc::Status s = PlanPath(big, &response);
  EXPECT_EQ(s.error_code(), grpc::StatusCode::RESOURCE_EXHAUSTED) << StatusText(s);
  v1::PutSceneResponse stored;
  s = PutScene(big.scene(), &stored);
  EXPECT_EQ(s.error_code(), grpc::StatusCode::RESOURCE_EXHAUSTED) << StatusText(s);
  v1::PlanBatchRequest batch;
  batch.set_scene_id("sha256:" + std::string(64, '0'));
  for (int i = 0; i < 200; ++i) {
    v1::Query* q = batch.add_queries();
    *q->mutable_start() = MakePoint(1, 1);
    *q->mutable_goal() = MakePoint(9, 9);
  }
  ASSERT_GT(batch.ByteSizeLong(), 4096u);
  std::vector<v1::PlanBatchResponse> responses;
  s = PlanBatch(batch, &responses);
  EXPECT_EQ(s.error_code(), grpc::StatusCode::RESOURCE_EXHAUSTED) << StatusText(s);
  ExpectHealthy();
}

TEST_F(PlannerServiceTest, MaxConcurrentCallsRefusesCallsBeyondIt) {
  ServerConfig config = TestConfig();
  config.max_concurrent_calls = 1;
  ASSERT_NO_FATAL_FAILURE(StartServer(config));
  // A slow call, known to be admitted once its first chunk arrives.
  grpc::ClientContext slow;
  slow.set_deadline(std::chrono::system_clock::now() + kCallTimeout);
  std::unique_ptr<grpc::ClientReader<v1::StreamCpsResponse>> reader =
      stub_->StreamCps(&slow, ToStreamCpsRequest(GridRequest(100, 36000)));
  v1::StreamCpsResponse chunk;
  ASSERT_TRUE(reader->Read(&chunk));

  v1::PlanPathResponse response;
  grpc::Status s = PlanPath(EmptyRoomRequest(), &response);
  EXPECT_EQ(s.error_code(), grpc::StatusCode::RESOURCE_EXHAUSTED) << StatusText(s);
  EXPECT_TRUE(absl::StartsWith(s.error_message(), "server busy")) << s.error_message();
  std::vector<v1::StreamCpsResponse> chunks;
  s = StreamCps(EmptyRoomRequest(), &chunks);
  EXPECT_EQ(s.error_code(), grpc::StatusCode::RESOURCE_EXHAUSTED) << StatusText(s);
  EXPECT_TRUE(absl::StartsWith(s.error_message(), "server busy")) << s.error_message();
  v1::PlanBatchRequest batch;
  *batch.mutable_scene() = EmptyRoomRequest().scene();
  std::vector<v1::PlanBatchResponse> responses;
  s = PlanBatch(batch, &responses);
  EXPECT_EQ(s.error_code(), grpc::StatusCode::RESOURCE_EXHAUSTED) << StatusText(s);
  // Health is not a planner call: it still answers.
  HealthResponse::ServingStatus serving = HealthResponse::UNKNOWN;
  s = HealthCheck(channel_, "", &serving);
  ASSERT_TRUE(s.ok()) << StatusText(s);
  EXPECT_EQ(serving, HealthResponse::SERVING);

  slow.TryCancel();
  while (reader->Read(&chunk)) {
  }
  s = reader->Finish();
  EXPECT_EQ(s.error_code(), grpc::StatusCode::CANCELLED) << StatusText(s);
  ExpectHealthy();
}

TEST_F(PlannerServiceTest, MaxBatchQueriesIsResourceExhaustedNamingQueries) {
  ServerConfig config = TestConfig();
  config.max_batch_queries = 3;
  ASSERT_NO_FATAL_FAILURE(StartServer(config));
  v1::PlanBatchRequest batch;
  *batch.mutable_scene() = EmptyRoomRequest().scene();
  for (int i = 0; i < 4; ++i) {
    v1::Query* q = batch.add_queries();
    *q->mutable_start() = MakePoint(1, 1 + i);
    *q->mutable_goal() = MakePoint(9, 9 - i);
  }
  std::vector<v1::PlanBatchResponse> responses;
  grpc::Status s = PlanBatch(batch, &responses);
  EXPECT_EQ(s.error_code(), grpc::StatusCode::RESOURCE_EXHAUSTED) << StatusText(s);
  EXPECT_TRUE(absl::StartsWith(s.error_message(), "queries")) << s.error_message();
  EXPECT_TRUE(responses.empty());

  batch.mutable_queries()->RemoveLast();
  responses.clear();
  s = PlanBatch(batch, &responses);
  ASSERT_TRUE(s.ok()) << StatusText(s);
  EXPECT_EQ(responses.size(), 3u);
  ExpectHealthy();
}

TEST_F(PlannerServiceTest, SceneBiggerThanTheStoreIsResourceExhausted) {
  ServerConfig config = TestConfig();
  config.scene_store_bytes = 4096;
  ASSERT_NO_FATAL_FAILURE(StartServer(config));
  v1::PutSceneResponse stored;
  grpc::Status s = PutScene(GridRequest(10, 360).scene(), &stored);  // 404 edges.
  EXPECT_EQ(s.error_code(), grpc::StatusCode::RESOURCE_EXHAUSTED) << StatusText(s);
  EXPECT_TRUE(absl::StartsWith(s.error_message(), "scene")) << s.error_message();
  s = PutScene(EmptyRoomRequest().scene(), &stored);
  ASSERT_TRUE(s.ok()) << StatusText(s);
  EXPECT_LE(stored.stored_bytes(), 4096u);
  ExpectHealthy();
}

TEST_F(PlannerServiceTest, SceneStoreEvictsTheLeastRecentlyUsedScene) {
  // The stored size of one scene (the same for every RoomWithBox), from a
  // server with the default budget.
  ASSERT_NO_FATAL_FAILURE(StartServer());
  v1::PutSceneResponse probe;
  grpc::Status s = PutScene(RoomWithBox(2, 2), &probe);
  ASSERT_TRUE(s.ok()) << StatusText(s);
  const uint64_t one = probe.stored_bytes();
  ASSERT_GT(one, 0u);

  auto plan_by_id = [&](const std::string& id) {
    v1::PlanPathRequest request = EmptyRoomRequest();
    request.set_scene_id(id);
    *request.mutable_start() = MakePoint(0.5, 9.5);
    *request.mutable_goal() = MakePoint(9.5, 9.5);
    v1::PlanPathResponse response;
    return PlanPath(request, &response);
  };
  auto put = [&](const v1::Scene& scene) {
    v1::PutSceneResponse response;
    const grpc::Status put_status = PutScene(scene, &response);
    EXPECT_TRUE(put_status.ok()) << StatusText(put_status);
    EXPECT_EQ(response.stored_bytes(), one);
    return response.scene_id();
  };

  {
    SCOPED_TRACE("a budget for one scene");
    ServerConfig config = TestConfig();
    config.scene_store_bytes = one + one / 2;
    ASSERT_NO_FATAL_FAILURE(StartServer(config));
    const std::string a = put(RoomWithBox(2, 2));
    EXPECT_TRUE(plan_by_id(a).ok());
    const std::string b = put(RoomWithBox(5, 5));
    s = plan_by_id(a);
    EXPECT_EQ(s.error_code(), grpc::StatusCode::NOT_FOUND) << StatusText(s);
    EXPECT_TRUE(plan_by_id(b).ok());
    EXPECT_EQ(Gauge("parapath_scene_store_scenes{kind=\"2d\"}"), 1.0);
    ExpectHealthy();
  }
  {
    SCOPED_TRACE("a budget for two scenes");
    ServerConfig config = TestConfig();
    config.scene_store_bytes = 2 * one + one / 2;
    ASSERT_NO_FATAL_FAILURE(StartServer(config));
    const std::string a = put(RoomWithBox(2, 2));
    const std::string b = put(RoomWithBox(5, 5));
    EXPECT_TRUE(plan_by_id(a).ok());  // A is now more recent than B.
    const std::string c = put(RoomWithBox(3, 6));
    s = plan_by_id(b);
    EXPECT_EQ(s.error_code(), grpc::StatusCode::NOT_FOUND) << StatusText(s);
    EXPECT_TRUE(plan_by_id(a).ok());
    EXPECT_TRUE(plan_by_id(c).ok());
    EXPECT_EQ(Gauge("parapath_scene_store_scenes{kind=\"2d\"}"), 2.0);
    EXPECT_EQ(Gauge("parapath_scene_store_bytes{kind=\"2d\"}"),
              static_cast<double>(2 * one));
    ExpectHealthy();
  }
}

// ---- Bad inputs ----

struct BadInput {
  const char* name;
  std::function<void(v1::PlanPathRequest*)> spoil;
  const char* field;  // The message starts with it.
};

std::vector<BadInput> BadInputs() {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  return {
      {"NaN start", [=](v1::PlanPathRequest* r) { r->mutable_start()->set_x(nan); },
       "start"},
      {"start outside the workspace",
       [](v1::PlanPathRequest* r) { *r->mutable_start() = MakePoint(-1, 5); }, "start"},
      {"missing start", [](v1::PlanPathRequest* r) { r->clear_start(); }, "start"},
      {"goal inside an obstacle",
       [](v1::PlanPathRequest* r) { *r->mutable_goal() = MakePoint(5, 5); }, "goal"},
      {"start on an obstacle's edge",
       [](v1::PlanPathRequest* r) { *r->mutable_start() = MakePoint(4, 5); }, "start"},
      {"start = goal", [](v1::PlanPathRequest* r) { *r->mutable_goal() = r->start(); },
       "goal"},
      {"2-point obstacle ring",
       [](v1::PlanPathRequest* r) {
         r->mutable_scene()->mutable_obstacles(0)->mutable_points()->DeleteSubrange(2, 2);
       },
       "scene.obstacles[0]"},
      {"self-intersecting workspace",
       [](v1::PlanPathRequest* r) {
         *r->mutable_scene()->mutable_workspace() =
             MakeRing({{0, 0}, {10, 10}, {10, 0}, {0, 10}});
       },
       "scene.workspace"},
      {"infinite workspace point",
       [=](v1::PlanPathRequest* r) {
         r->mutable_scene()->mutable_workspace()->mutable_points(1)->set_y(inf);
       },
       "scene.workspace"},
      {"1-point wall",
       [](v1::PlanPathRequest* r) {
         *r->mutable_scene()->add_walls()->add_points() = MakePoint(3, 3);
       },
       "scene.walls[0]"},
      {"missing scene", [](v1::PlanPathRequest* r) { r->clear_scene(); }, "scene"},
      {"empty scene_id", [](v1::PlanPathRequest* r) { r->set_scene_id(""); }, "scene_id"},
      {"scene_id of 257 bytes",
       [](v1::PlanPathRequest* r) { r->set_scene_id("sha256:" + std::string(250, 'a')); },
       "scene_id"},
      {"theta_slices 3",
       [](v1::PlanPathRequest* r) { r->mutable_options()->set_theta_slices(3); },
       "options.theta_slices"},
      {"theta_slices 10^8",
       [](v1::PlanPathRequest* r) {
         r->mutable_options()->set_theta_slices(100'000'000);
       },
       "options.theta_slices"},
      {"negative robot_radius",
       [](v1::PlanPathRequest* r) { r->mutable_options()->set_robot_radius(-0.5); },
       "options.robot_radius"},
      {"NaN robot_radius",
       [=](v1::PlanPathRequest* r) { r->mutable_options()->set_robot_radius(nan); },
       "options.robot_radius"},
      {"start closer to an edge than robot_radius",
       [](v1::PlanPathRequest* r) { r->mutable_options()->set_robot_radius(1.5); },
       "start"},
      {"unknown objective 17",
       [](v1::PlanPathRequest* r) {
         r->mutable_options()->set_objective(static_cast<v1::Objective>(17));
       },
       "options.objective"},
      {"path_samples 1",
       [](v1::PlanPathRequest* r) { r->mutable_options()->set_path_samples(1); },
       "options.path_samples"},
      {"cps_raster_rho_cells 5000",
       [](v1::PlanPathRequest* r) {
         r->mutable_options()->set_cps_raster_rho_cells(5000);
       },
       "options.cps_raster_rho_cells"},
  };
}

TEST_F(PlannerServiceTest, BadInputsAreInvalidArgumentNamingTheField) {
  ASSERT_NO_FATAL_FAILURE(StartServer());
  const v1::PlanPathRequest base =
      ExampleRequest("two_boxes");  // S = (1, 5), T = (9, 5).
  for (const BadInput& bad : BadInputs()) {
    SCOPED_TRACE(bad.name);
    v1::PlanPathRequest request = base;
    bad.spoil(&request);
    auto expect_invalid = [&](const char* rpc, const grpc::Status& s) {
      SCOPED_TRACE(rpc);
      EXPECT_EQ(s.error_code(), grpc::StatusCode::INVALID_ARGUMENT) << StatusText(s);
      EXPECT_TRUE(absl::StartsWith(s.error_message(), bad.field))
          << "\"" << s.error_message() << "\" does not start with " << bad.field;
    };
    v1::PlanPathResponse response;
    expect_invalid("PlanPath", PlanPath(request, &response));
    v1::CpsGrid grid;
    expect_invalid("ComputeCps", ComputeCps(request, &grid));
    std::vector<v1::StreamCpsResponse> chunks;
    expect_invalid("StreamCps", StreamCps(request, &chunks));
    EXPECT_TRUE(chunks.empty());

    // In a batch, a bad start or goal is that query's error; anything else
    // refuses the whole call.
    v1::PlanBatchRequest batch;
    if (request.has_scene()) *batch.mutable_scene() = request.scene();
    if (request.scene_source_case() == v1::PlanPathRequest::kSceneId) {
      batch.set_scene_id(request.scene_id());
    }
    *batch.mutable_options() = request.options();
    v1::Query* query = batch.add_queries();
    if (request.has_start()) *query->mutable_start() = request.start();
    if (request.has_goal()) *query->mutable_goal() = request.goal();
    std::vector<v1::PlanBatchResponse> responses;
    const grpc::Status s = PlanBatch(batch, &responses);
    const bool per_query =
        absl::StartsWith(bad.field, "start") || absl::StartsWith(bad.field, "goal");
    if (per_query) {
      ASSERT_TRUE(s.ok()) << StatusText(s);
      ASSERT_EQ(responses.size(), 1u);
      EXPECT_EQ(responses[0].error().code(), 3);
      EXPECT_TRUE(absl::StartsWith(responses[0].error().message(),
                                   absl::StrCat("queries[0].", bad.field)))
          << responses[0].error().message();
    } else {
      expect_invalid("PlanBatch", s);
      EXPECT_TRUE(responses.empty());
    }
  }
  ExpectHealthy();
}

// PlanBatchRequest.scene_id is checked as PlanPathRequest.scene_id is, with the
// same message: before ee41ef8 an empty id was NOT_FOUND, and an id of any
// length was echoed whole in the NOT_FOUND message, so that at 20 kB the
// client saw RESOURCE_EXHAUSTED "received initial metadata size exceeds
// limit" instead of the server's answer.
TEST_F(PlannerServiceTest, PlanBatchValidatesSceneIdLikePlanPath) {
  ASSERT_NO_FATAL_FAILURE(StartServer());
  for (const size_t length : {size_t{0}, kMaxSceneIdBytes + 1, size_t{20'000}}) {
    SCOPED_TRACE(absl::StrCat("scene_id of ", length, " bytes"));
    v1::PlanPathRequest single = EmptyRoomRequest();
    single.set_scene_id(std::string(length, 'a'));
    v1::PlanPathResponse response;
    const grpc::Status expected = PlanPath(single, &response);
    ASSERT_EQ(expected.error_code(), grpc::StatusCode::INVALID_ARGUMENT)
        << StatusText(expected);

    v1::PlanBatchRequest batch;
    batch.set_scene_id(single.scene_id());
    *batch.add_queries()->mutable_start() = single.start();
    *batch.mutable_queries(0)->mutable_goal() = single.goal();
    std::vector<v1::PlanBatchResponse> responses;
    const grpc::Status s = PlanBatch(batch, &responses);
    EXPECT_EQ(s.error_code(), grpc::StatusCode::INVALID_ARGUMENT) << StatusText(s);
    EXPECT_EQ(s.error_message(), expected.error_message());
  }
  ExpectHealthy();
}

// ---- Metrics ----

TEST_F(PlannerServiceTest, MetricsCountCallsAndExposeTheGauges) {
  ASSERT_NO_FATAL_FAILURE(StartServer());
  ASSERT_GT(server_->metrics_port(), 0);
  for (int i = 0; i < 3; ++i) {
    v1::PlanPathResponse response;
    const grpc::Status s = PlanPath(EmptyRoomRequest(), &response);
    ASSERT_TRUE(s.ok()) << StatusText(s);
  }
  v1::PlanPathRequest bad = EmptyRoomRequest();
  bad.mutable_options()->set_theta_slices(3);
  v1::PlanPathResponse response;
  EXPECT_EQ(PlanPath(bad, &response).error_code(), grpc::StatusCode::INVALID_ARGUMENT);
  v1::PutSceneResponse stored;
  ASSERT_TRUE(PutScene(EmptyRoomRequest().scene(), &stored).ok());

  // A call leaves parapath_calls_in_flight in gRPC's OnDone, just after its
  // client has the answer: wait for the last one.
  EXPECT_TRUE(
      WaitFor([&] { return MetricValue(Scrape(), "parapath_calls_in_flight") == 0.0; },
              std::chrono::seconds(2)));
  const std::string text = Scrape();
  EXPECT_EQ(MetricValue(text, R"(parapath_calls_total{method="PlanPath",code="OK"})"),
            3.0)
      << text;
  EXPECT_EQ(
      MetricValue(text,
                  R"(parapath_calls_total{method="PlanPath",code="INVALID_ARGUMENT"})"),
      1.0)
      << text;
  EXPECT_EQ(MetricValue(text, R"(parapath_calls_total{method="PutScene",code="OK"})"),
            1.0)
      << text;
  EXPECT_EQ(
      MetricValue(text,
                  R"(parapath_call_latency_seconds_count{method="PlanPath",code="OK"})"),
      3.0)
      << text;
  EXPECT_EQ(MetricValue(text, "parapath_calls_in_flight"), 0.0) << text;
  EXPECT_EQ(MetricValue(text, "parapath_scene_store_scenes{kind=\"2d\"}"), 1.0) << text;
  EXPECT_EQ(MetricValue(text, "parapath_scene_store_bytes{kind=\"2d\"}"),
            static_cast<double>(stored.stored_bytes()))
      << text;
  EXPECT_TRUE(MetricValue(text, "parapath_mapper_queue_depth").has_value()) << text;
  EXPECT_TRUE(MetricValue(text, "parapath_call_queue_depth").has_value()) << text;
  EXPECT_TRUE(absl::StrContains(text, "# TYPE parapath_calls_total counter")) << text;
  ExpectHealthy();
}

}  // namespace
}  // namespace parapath
