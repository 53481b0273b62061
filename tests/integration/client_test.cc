// PlannerClient against real PlannerServers in this process (port 0): every
// rpc, the scene uploaded once and referred to by id, NOT_FOUND recovery
// (another replica, an evicted scene, a round-robin balancer over two
// replicas), StreamCps against ComputeCps, and PlanBatch's order and
// per-query errors. Calls are counted on the client side by an interceptor.

#include <algorithm>
#include <atomic>
#include <cstdint>
#include <map>
#include <memory>
#include <string>
#include <thread>
#include <utility>
#include <vector>

#include "absl/status/status.h"
#include "absl/strings/match.h"
#include "absl/strings/str_cat.h"
#include "absl/synchronization/mutex.h"
#include "client/planner_client.h"
#include "google/protobuf/util/message_differencer.h"
#include "grpcpp/create_channel.h"
#include "grpcpp/security/credentials.h"
#include "grpcpp/support/channel_arguments.h"
#include "grpcpp/support/client_interceptor.h"
#include "gtest/gtest.h"
#include "parapath/v1/plan.pb.h"
#include "parapath/v1/queries.pb.h"
#include "proto/json.h"
#include "server/server.h"

namespace parapath {
namespace {

// ---- Counting calls by method -----------------------------------------------

// Calls started on a channel, by method name ("/parapath.v1.PlannerService/PutScene").
class CallCounter {
 public:
  void Add(const std::string& method) {
    absl::MutexLock lock(&mutex_);
    ++counts_[method];
  }
  int Count(const std::string& rpc) const {
    absl::MutexLock lock(&mutex_);
    const auto it = counts_.find(absl::StrCat("/parapath.v1.PlannerService/", rpc));
    return it == counts_.end() ? 0 : it->second;
  }

 private:
  mutable absl::Mutex mutex_;
  std::map<std::string, int> counts_ ABSL_GUARDED_BY(mutex_);
};

class CountingInterceptor final : public grpc::experimental::Interceptor {
 public:
  void Intercept(grpc::experimental::InterceptorBatchMethods* methods) override {
    methods->Proceed();
  }
};

class CountingFactory final
    : public grpc::experimental::ClientInterceptorFactoryInterface {
 public:
  explicit CountingFactory(std::shared_ptr<CallCounter> counter)
      : counter_(std::move(counter)) {}
  grpc::experimental::Interceptor* CreateClientInterceptor(
      grpc::experimental::ClientRpcInfo* info) override {
    counter_->Add(info->method());
    return new CountingInterceptor();
  }

 private:
  std::shared_ptr<CallCounter> counter_;
};

// A channel to `target` whose calls `counter` counts.
std::shared_ptr<grpc::Channel> CountedChannel(const std::string& target,
                                              std::shared_ptr<CallCounter> counter,
                                              grpc::ChannelArguments args = {}) {
  args.SetMaxReceiveMessageSize(-1);
  std::vector<std::unique_ptr<grpc::experimental::ClientInterceptorFactoryInterface>>
      factories;
  factories.push_back(std::make_unique<CountingFactory>(std::move(counter)));
  return grpc::experimental::CreateCustomChannelWithInterceptors(
      target, grpc::InsecureChannelCredentials(), args, std::move(factories));
}

// ---- Servers and inputs ---------------------------------------------------------

std::unique_ptr<PlannerServer> StartServer(size_t scene_store_bytes = 256 << 20) {
  ServerConfig config;
  config.listen = "127.0.0.1:0";
  config.threads = 2;
  config.scene_store_bytes = scene_store_bytes;
  config.shutdown_grace = std::chrono::milliseconds(1000);
  absl::StatusOr<std::unique_ptr<PlannerServer>> server = PlannerServer::Start(config);
  EXPECT_TRUE(server.ok()) << server.status();
  return server.ok() ? *std::move(server) : nullptr;
}

std::string Target(const PlannerServer& server) {
  return absl::StrCat("127.0.0.1:", server.port());
}

v1::PlanPathRequest Example(const std::string& name) {
  v1::PlanPathRequest request;
  const absl::Status s =
      ReadJsonFile(absl::StrCat(PARAPATH_SOURCE_DIR, "/examples/", name), &request);
  EXPECT_TRUE(s.ok()) << s;
  return request;
}

v1::Point2 Point(double x, double y) {
  v1::Point2 p;
  p.set_x(x);
  p.set_y(y);
  return p;
}

// The 10 x 10 workspace with the square [4, 6]^2 in the middle.
v1::Scene SquareScene(double size = 2) {
  v1::Scene scene;
  for (const v1::Point2& p : {Point(0, 0), Point(10, 0), Point(10, 10), Point(0, 10)}) {
    *scene.mutable_workspace()->add_points() = p;
  }
  const double lo = 5 - size / 2;
  const double hi = 5 + size / 2;
  v1::Polygon2* obstacle = scene.add_obstacles();
  for (const v1::Point2& p :
       {Point(lo, lo), Point(hi, lo), Point(hi, hi), Point(lo, hi)}) {
    *obstacle->add_points() = p;
  }
  return scene;
}

v1::PlanPathRequest SquareRequest(double start_y,
                                  const v1::Scene& scene = SquareScene()) {
  v1::PlanPathRequest request;
  *request.mutable_scene() = scene;
  *request.mutable_start() = Point(1, start_y);
  *request.mutable_goal() = Point(9, 9 - start_y);
  request.mutable_options()->set_theta_slices(90);
  return request;
}

void ClearTimings(v1::PlanPathResponse* r) {
  r->mutable_stats()->clear_map_seconds();
  r->mutable_stats()->clear_select_seconds();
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

bool SameIgnoringTimings(v1::PlanPathResponse a, v1::PlanPathResponse b) {
  ClearTimings(&a);
  ClearTimings(&b);
  return google::protobuf::util::MessageDifferencer::Equals(a, b);
}

bool Same(const google::protobuf::Message& a, const google::protobuf::Message& b) {
  return google::protobuf::util::MessageDifferencer::Equals(a, b);
}

class ClientTest : public testing::Test {
 protected:
  void SetUp() override {
    server_ = StartServer();
    ASSERT_NE(server_, nullptr);
  }

  // A client of server_ whose calls counter_ counts.
  std::unique_ptr<PlannerClient> Client(ClientOptions options = {}) {
    return std::make_unique<PlannerClient>(CountedChannel(Target(*server_), counter_),
                                           std::move(options));
  }

  std::unique_ptr<PlannerServer> server_;
  std::shared_ptr<CallCounter> counter_ = std::make_shared<CallCounter>();
};

// ---- Every rpc ------------------------------------------------------------------

TEST_F(ClientTest, EveryRpcAnswers) {
  const std::unique_ptr<PlannerClient> client = Client();
  const v1::PlanPathRequest request = Example("two_boxes.request.json");

  absl::StatusOr<v1::PlanPathResponse> plan = client->PlanPath(request);
  ASSERT_TRUE(plan.ok()) << plan.status();
  EXPECT_EQ(plan->status(), v1::PLAN_STATUS_FOUND);
  EXPECT_GT(plan->path().length(), 0);

  absl::StatusOr<v1::CpsGrid> grid = client->ComputeCps(request);
  ASSERT_TRUE(grid.ok()) << grid.status();
  EXPECT_EQ(grid->theta_slices(), 360u);
  EXPECT_EQ(grid->slices_size(), 360);

  absl::StatusOr<v1::CpsGrid> streamed = client->StreamCps(request);
  ASSERT_TRUE(streamed.ok()) << streamed.status();
  EXPECT_EQ(streamed->slices_size(), 360);

  absl::StatusOr<std::string> id = client->PutScene(request.scene());
  ASSERT_TRUE(id.ok()) << id.status();
  EXPECT_TRUE(absl::StartsWith(*id, "sha256:")) << *id;
  EXPECT_EQ(id->size(), 7u + 64u) << *id;

  v1::QuerySet queries;
  v1::Query* query = queries.add_queries();
  *query->mutable_start() = request.start();
  *query->mutable_goal() = request.goal();
  std::vector<v1::PlanBatchResponse> responses;
  const absl::Status batch =
      client->PlanBatch(request.scene(), queries, request.options(),
                        [&](const v1::PlanBatchResponse& r) { responses.push_back(r); });
  ASSERT_TRUE(batch.ok()) << batch;
  ASSERT_EQ(responses.size(), 1u);
  EXPECT_EQ(responses[0].index(), 0u);
  EXPECT_FALSE(responses[0].has_error());
  EXPECT_TRUE(SameIgnoringTimings(PlanOf(responses[0]), *plan));
}

TEST_F(ClientTest, ByIdAndInlineGiveTheSameAnswers) {
  ClientOptions inline_options;
  inline_options.scenes_by_id = false;
  const std::unique_ptr<PlannerClient> by_id = Client();
  const std::unique_ptr<PlannerClient> inline_client = Client(inline_options);
  for (const char* name :
       {"two_boxes.request.json", "walls.request.json", "blocked.request.json",
        "hexagon_workspace.request.json", "u_trap_outside.request.json"}) {
    SCOPED_TRACE(name);
    v1::PlanPathRequest request = Example(name);
    request.mutable_options()->set_include_cps(true);
    absl::StatusOr<v1::PlanPathResponse> a = by_id->PlanPath(request);
    absl::StatusOr<v1::PlanPathResponse> b = inline_client->PlanPath(request);
    ASSERT_TRUE(a.ok()) << a.status();
    ASSERT_TRUE(b.ok()) << b.status();
    EXPECT_TRUE(SameIgnoringTimings(*a, *b));
  }
  EXPECT_EQ(counter_->Count("PutScene"), 5);
  EXPECT_EQ(counter_->Count("PlanPath"), 10);
}

TEST_F(ClientTest, ErrorsKeepTheirCodeAndNameTheField) {
  for (const bool by_id : {true, false}) {
    SCOPED_TRACE(by_id);
    ClientOptions options;
    options.scenes_by_id = by_id;
    const std::unique_ptr<PlannerClient> client = Client(options);

    v1::PlanPathRequest bad_scene = SquareRequest(1);
    bad_scene.mutable_scene()->mutable_obstacles(0)->mutable_points()->RemoveLast();
    bad_scene.mutable_scene()->mutable_obstacles(0)->mutable_points()->RemoveLast();
    absl::StatusOr<v1::PlanPathResponse> plan = client->PlanPath(bad_scene);
    EXPECT_EQ(plan.status().code(), absl::StatusCode::kInvalidArgument);
    EXPECT_TRUE(absl::StartsWith(plan.status().message(),
                                 "scene.obstacles[0].points: has 2 points"))
        << plan.status();

    v1::PlanPathRequest bad_start = SquareRequest(1);
    *bad_start.mutable_start() = Point(5, 5);
    for (const absl::Status& status :
         {client->PlanPath(bad_start).status(), client->ComputeCps(bad_start).status(),
          client->StreamCps(bad_start).status()}) {
      EXPECT_EQ(status.code(), absl::StatusCode::kInvalidArgument);
      EXPECT_EQ(status.message(), "start: inside scene.obstacles[0]");
    }

    v1::PlanPathRequest bad_slices = SquareRequest(1);
    bad_slices.mutable_options()->set_theta_slices(2);
    EXPECT_TRUE(absl::StartsWith(client->PlanPath(bad_slices).status().message(),
                                 "options.theta_slices: 2 is outside"));
  }
}

// ---- Scenes by id ---------------------------------------------------------------

TEST_F(ClientTest, UploadsTheSceneOnceForManyCalls) {
  const std::unique_ptr<PlannerClient> client = Client();
  for (int i = 0; i < 10; ++i) {
    SCOPED_TRACE(i);
    absl::StatusOr<v1::PlanPathResponse> response =
        client->PlanPath(SquareRequest(1 + 0.2 * i));
    ASSERT_TRUE(response.ok()) << response.status();
    EXPECT_EQ(response->status(), v1::PLAN_STATUS_FOUND);
  }
  EXPECT_TRUE(client->ComputeCps(SquareRequest(1)).ok());
  EXPECT_TRUE(client->StreamCps(SquareRequest(1)).ok());
  EXPECT_EQ(counter_->Count("PutScene"), 1);
  EXPECT_EQ(counter_->Count("PlanPath"), 10);
  EXPECT_EQ(client->scene_cache()->size(), 1u);

  // The server stores it: another client can name it, and gets the same id.
  const std::unique_ptr<PlannerClient> other = Client();
  absl::StatusOr<std::string> id = other->PutScene(SquareScene());
  ASSERT_TRUE(id.ok()) << id.status();
  EXPECT_EQ(client->scene_cache()->Find(SceneIdCache::KeyOf(SquareScene())), *id);
  v1::PlanPathRequest by_id = SquareRequest(1);
  by_id.set_scene_id(*id);
  absl::StatusOr<v1::PlanPathResponse> named = other->PlanPath(by_id);
  ASSERT_TRUE(named.ok()) << named.status();
  absl::StatusOr<v1::PlanPathResponse> with_scene = client->PlanPath(SquareRequest(1));
  ASSERT_TRUE(with_scene.ok()) << with_scene.status();
  EXPECT_TRUE(SameIgnoringTimings(*named, *with_scene));
}

TEST_F(ClientTest, OneClientServesManyThreads) {
  const std::unique_ptr<PlannerClient> client = Client();
  const absl::StatusOr<v1::PlanPathResponse> expected =
      client->PlanPath(SquareRequest(1));
  ASSERT_TRUE(expected.ok()) << expected.status();
  std::vector<std::thread> threads;
  std::atomic<int> failures{0};
  for (int t = 0; t < 4; ++t) {
    threads.emplace_back([&, t] {
      for (int i = 0; i < 10; ++i) {
        // Two scenes: the first is cached, the second is new to every thread.
        const v1::Scene scene = SquareScene(i % 2 == 0 ? 2 : 2.5);
        absl::StatusOr<v1::PlanPathResponse> r =
            client->PlanPath(SquareRequest(1, scene));
        if (!r.ok() || (i % 2 == 0 && !SameIgnoringTimings(*r, *expected))) {
          ++failures;
        }
        if (i == 5 && t == 0) {
          absl::StatusOr<v1::CpsGrid> grid = client->StreamCps(SquareRequest(1, scene));
          if (!grid.ok()) ++failures;
        }
      }
    });
  }
  for (std::thread& t : threads) t.join();
  EXPECT_EQ(failures.load(), 0);
  // The first scene once; the second once per thread at most (racing uploads).
  EXPECT_GE(counter_->Count("PutScene"), 2);
  EXPECT_LE(counter_->Count("PutScene"), 1 + 4);
  EXPECT_EQ(counter_->Count("PlanPath"), 1 + 40);
}

TEST_F(ClientTest, SendsSceneIdRequestsAsTheyAre) {
  const std::unique_ptr<PlannerClient> client = Client();
  v1::PlanPathRequest request = SquareRequest(1);
  request.set_scene_id("sha256:0000");
  const absl::Status status = client->PlanPath(request).status();
  EXPECT_EQ(status.code(), absl::StatusCode::kNotFound);
  EXPECT_TRUE(absl::StrContains(status.message(), "sha256:0000")) << status;
  EXPECT_EQ(counter_->Count("PutScene"), 0);
  EXPECT_EQ(counter_->Count("PlanPath"), 1);
}

TEST(ClientRecovery, UploadsToAReplicaThatNeverSawTheScene) {
  const std::unique_ptr<PlannerServer> a = StartServer();
  const std::unique_ptr<PlannerServer> b = StartServer();
  ASSERT_NE(a, nullptr);
  ASSERT_NE(b, nullptr);
  auto on_a = std::make_shared<CallCounter>();
  auto on_b = std::make_shared<CallCounter>();
  ClientOptions options;
  options.scene_cache = std::make_shared<SceneIdCache>();  // Shared: B's client
                                                           // starts with A's id.
  PlannerClient to_a(CountedChannel(Target(*a), on_a), options);
  PlannerClient to_b(CountedChannel(Target(*b), on_b), options);

  absl::StatusOr<v1::PlanPathResponse> from_a = to_a.PlanPath(SquareRequest(1));
  ASSERT_TRUE(from_a.ok()) << from_a.status();
  absl::StatusOr<v1::PlanPathResponse> from_b = to_b.PlanPath(SquareRequest(1));
  ASSERT_TRUE(from_b.ok()) << from_b.status();
  EXPECT_TRUE(SameIgnoringTimings(*from_a, *from_b));
  EXPECT_EQ(on_a->Count("PutScene"), 1);
  EXPECT_EQ(on_a->Count("PlanPath"), 1);
  EXPECT_EQ(on_b->Count("PutScene"), 1);  // After B's NOT_FOUND...
  EXPECT_EQ(on_b->Count("PlanPath"), 2);  // ...the retry.

  // The same for the other calls that take a scene, on fresh replicas.
  for (const char* rpc : {"ComputeCps", "StreamCps", "PlanBatch"}) {
    SCOPED_TRACE(rpc);
    const std::unique_ptr<PlannerServer> c = StartServer();
    ASSERT_NE(c, nullptr);
    auto on_c = std::make_shared<CallCounter>();
    PlannerClient to_c(CountedChannel(Target(*c), on_c), options);
    absl::Status status;
    if (std::string(rpc) == "ComputeCps") {
      status = to_c.ComputeCps(SquareRequest(1)).status();
    } else if (std::string(rpc) == "StreamCps") {
      status = to_c.StreamCps(SquareRequest(1)).status();
    } else {
      v1::QuerySet queries;
      *queries.add_queries()->mutable_start() = Point(1, 1);
      *queries.mutable_queries(0)->mutable_goal() = Point(9, 8);
      int responses = 0;
      status = to_c.PlanBatch(SquareScene(), queries, {},
                              [&](const v1::PlanBatchResponse&) { ++responses; });
      EXPECT_EQ(responses, 1);
    }
    EXPECT_TRUE(status.ok()) << status;
    EXPECT_EQ(on_c->Count("PutScene"), 1);
    EXPECT_EQ(on_c->Count(rpc), 2);
  }
}

TEST(ClientRecovery, UploadsAgainAnEvictedScene) {
  // Measure what the two scenes cost in a store, then give a server room for
  // one of them only.
  const v1::Scene small = SquareScene(2);
  const v1::Scene large = SquareScene(3);
  uint64_t small_bytes = 0;
  uint64_t large_bytes = 0;
  {
    const std::unique_ptr<PlannerServer> probe = StartServer();
    ASSERT_NE(probe, nullptr);
    // A raw stub, to read stored_bytes.
    auto stub = v1::PlannerService::NewStub(
        grpc::CreateChannel(Target(*probe), grpc::InsecureChannelCredentials()));
    auto stored_bytes = [&](const v1::Scene& scene) -> uint64_t {
      grpc::ClientContext context;
      v1::PutSceneRequest request;
      *request.mutable_scene() = scene;
      v1::PutSceneResponse response;
      const grpc::Status status = stub->PutScene(&context, request, &response);
      EXPECT_TRUE(status.ok()) << status.error_message();
      return response.stored_bytes();
    };
    small_bytes = stored_bytes(small);
    large_bytes = stored_bytes(large);
  }
  ASSERT_GT(small_bytes, 0u);
  ASSERT_GT(large_bytes, 0u);
  const std::unique_ptr<PlannerServer> server = StartServer(
      std::max(small_bytes, large_bytes) + std::min(small_bytes, large_bytes) / 2);
  ASSERT_NE(server, nullptr);
  auto counter = std::make_shared<CallCounter>();
  PlannerClient client(CountedChannel(Target(*server), counter), {});

  ASSERT_TRUE(client.PlanPath(SquareRequest(1, small)).ok());
  ASSERT_TRUE(client.PlanPath(SquareRequest(1, large)).ok());  // Evicts `small`.
  EXPECT_EQ(counter->Count("PutScene"), 2);
  absl::StatusOr<v1::PlanPathResponse> again = client.PlanPath(SquareRequest(1, small));
  ASSERT_TRUE(again.ok()) << again.status();
  EXPECT_EQ(counter->Count("PutScene"), 3);
  EXPECT_EQ(counter->Count("PlanPath"), 4);  // NOT_FOUND, then the retry.
}

TEST(ClientRecovery, AnswersThroughARoundRobinOverTwoReplicas) {
  // A balancer that may send the upload and the call to different replicas.
  const std::unique_ptr<PlannerServer> a = StartServer();
  const std::unique_ptr<PlannerServer> b = StartServer();
  ASSERT_NE(a, nullptr);
  ASSERT_NE(b, nullptr);
  grpc::ChannelArguments args;
  args.SetLoadBalancingPolicyName("round_robin");
  auto counter = std::make_shared<CallCounter>();
  PlannerClient client(
      CountedChannel(absl::StrCat("ipv4:127.0.0.1:", a->port(), ",127.0.0.1:", b->port()),
                     counter, args),
      {});
  for (int i = 0; i < 12; ++i) {
    SCOPED_TRACE(i);
    v1::Scene scene = SquareScene(1 + 0.1 * (i % 4));  // Four scenes, three times.
    absl::StatusOr<v1::PlanPathResponse> response =
        client.PlanPath(SquareRequest(1, scene));
    ASSERT_TRUE(response.ok()) << response.status();
    EXPECT_EQ(response->status(), v1::PLAN_STATUS_FOUND);
  }
  EXPECT_LE(counter->Count("PlanPath"), 12 * 3);
  EXPECT_LE(counter->Count("PutScene"), 12 * 2);
}

// ---- StreamCps --------------------------------------------------------------------

TEST_F(ClientTest, StreamCpsChunksComeInOrderAndAssembleIntoComputeCps) {
  const std::unique_ptr<PlannerClient> client = Client();
  for (const uint32_t rho_cells : {0u, 16u}) {
    for (const char* name :
         {"two_boxes.request.json", "walls.request.json", "blocked.request.json"}) {
      SCOPED_TRACE(absl::StrCat(name, " rho_cells ", rho_cells));
      v1::PlanPathRequest request = Example(name);
      request.mutable_options()->set_theta_slices(720);
      request.mutable_options()->set_cps_raster_rho_cells(rho_cells);
      uint32_t next = 0;
      uint32_t last_done = 0;
      int chunks = 0;
      absl::StatusOr<v1::CpsGrid> streamed =
          client->StreamCps(request, [&](const v1::StreamCpsResponse& chunk) {
            ++chunks;
            EXPECT_EQ(chunk.theta_slices(), 720u);
            EXPECT_EQ(chunk.first_slice(), next);
            next += static_cast<uint32_t>(chunk.slices_size());
            EXPECT_EQ(chunk.slices_done(), next);
            EXPECT_GE(chunk.slices_done(), last_done);
            last_done = chunk.slices_done();
          });
      ASSERT_TRUE(streamed.ok()) << streamed.status();
      EXPECT_EQ(next, 720u);
      EXPECT_GE(chunks, 2);
      absl::StatusOr<v1::CpsGrid> whole = client->ComputeCps(request);
      ASSERT_TRUE(whole.ok()) << whole.status();
      EXPECT_EQ(whole->rho_cells(), rho_cells);
      EXPECT_TRUE(Same(*streamed, *whole));

      // And the CPS that PlanPath carries with include_cps.
      request.mutable_options()->set_include_cps(true);
      absl::StatusOr<v1::PlanPathResponse> planned = client->PlanPath(request);
      ASSERT_TRUE(planned.ok()) << planned.status();
      EXPECT_TRUE(Same(planned->cps(), *whole));
    }
  }
}

// ---- PlanBatch ----------------------------------------------------------------------

TEST_F(ClientTest, PlanBatchAnswersInOrderWithPerQueryErrors) {
  const std::unique_ptr<PlannerClient> client = Client();
  v1::QuerySet queries;
  const std::vector<std::pair<v1::Point2, v1::Point2>> pairs = {
      {Point(1, 1), Point(9, 8)}, {Point(5, 5), Point(9, 1)},   // Starts in the square.
      {Point(1, 9), Point(9, 9)}, {Point(-1, 1), Point(9, 1)},  // Starts outside.
      {Point(2, 1), Point(8, 9)}, {Point(3, 3), Point(3, 3)},   // Start == goal.
  };
  for (const auto& [start, goal] : pairs) {
    v1::Query* q = queries.add_queries();
    *q->mutable_start() = start;
    *q->mutable_goal() = goal;
  }
  v1::PlanOptions options;
  options.set_theta_slices(120);
  options.set_objective(v1::OBJECTIVE_SAFEST);
  std::vector<v1::PlanBatchResponse> responses;
  const absl::Status status =
      client->PlanBatch(SquareScene(), queries, options,
                        [&](const v1::PlanBatchResponse& r) { responses.push_back(r); });
  ASSERT_TRUE(status.ok()) << status;
  ASSERT_EQ(responses.size(), pairs.size());
  for (size_t i = 0; i < pairs.size(); ++i) {
    SCOPED_TRACE(i);
    const v1::PlanBatchResponse& r = responses[i];
    EXPECT_EQ(r.index(), i);
    const bool bad = i == 1 || i == 3 || i == 5;
    EXPECT_EQ(r.has_error(), bad);
    if (bad) {
      EXPECT_EQ(r.error().code(), static_cast<int>(absl::StatusCode::kInvalidArgument));
      EXPECT_TRUE(absl::StartsWith(r.error().message(), absl::StrCat("queries[", i, "]")))
          << r.error().message();
      EXPECT_EQ(r.status(), v1::PLAN_STATUS_UNSPECIFIED);
      continue;
    }
    // The same answer as PlanPath for that query.
    v1::PlanPathRequest single = SquareRequest(1);
    *single.mutable_start() = pairs[i].first;
    *single.mutable_goal() = pairs[i].second;
    *single.mutable_options() = options;
    absl::StatusOr<v1::PlanPathResponse> alone = client->PlanPath(single);
    ASSERT_TRUE(alone.ok()) << alone.status();
    EXPECT_FALSE(r.has_error());
    EXPECT_TRUE(SameIgnoringTimings(PlanOf(r), *alone));
  }
  EXPECT_EQ(responses[1].error().message(),
            "queries[1].start: inside scene.obstacles[0]");
  EXPECT_EQ(counter_->Count("PutScene"), 1);  // The batch and the single calls share it.
}

TEST_F(ClientTest, PlanBatchWithABadSceneOrBadOptionsFailsWhole) {
  const std::unique_ptr<PlannerClient> client = Client();
  v1::QuerySet queries;
  *queries.add_queries()->mutable_start() = Point(1, 1);
  *queries.mutable_queries(0)->mutable_goal() = Point(9, 8);
  int responses = 0;
  auto count = [&](const v1::PlanBatchResponse&) { ++responses; };

  v1::Scene bad = SquareScene();
  bad.mutable_workspace()->mutable_points()->RemoveLast();
  bad.mutable_workspace()->mutable_points()->RemoveLast();
  absl::Status status = client->PlanBatch(bad, queries, {}, count);
  EXPECT_EQ(status.code(), absl::StatusCode::kInvalidArgument);
  EXPECT_TRUE(absl::StartsWith(status.message(), "scene.workspace.points: has 2 points"))
      << status;

  v1::PlanOptions options;
  options.set_theta_slices(3);
  status = client->PlanBatch(SquareScene(), queries, options, count);
  EXPECT_EQ(status.code(), absl::StatusCode::kInvalidArgument);
  EXPECT_TRUE(absl::StartsWith(status.message(), "options.theta_slices")) << status;
  EXPECT_EQ(responses, 0);
}

}  // namespace
}  // namespace parapath
