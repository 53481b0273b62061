// The CLI's two server backends, ServerBackend (2D) and MakeServer3Backend
// (3D), built from the same ClientOptions, call a server alike: every attempt
// carries the bearer token and the deadline, and UNAVAILABLE is retried by
// the channel's retry policy. Against an in-process Planner on 127.0.0.1:0
// that answers UNAVAILABLE to its first two calls.

#include <chrono>
#include <memory>
#include <string>
#include <vector>

#include "absl/synchronization/mutex.h"
#include "client/cli/planner3_backend.h"
#include "client/cli/server_backend.h"
#include "client/planner_client.h"
#include "grpcpp/grpcpp.h"
#include "gtest/gtest.h"
#include "parapath/v1/planner.grpc.pb.h"

namespace parapath::cli {
namespace {

// What the server saw of one call attempt.
struct Attempt {
  std::string authorization;
  bool has_deadline = false;
};

// PlanPath and PlanPath3 answer UNAVAILABLE to the first `failures` attempts,
// then OK, and remember every attempt.
class FlakyPlanner final : public v1::PlannerService::Service {
 public:
  explicit FlakyPlanner(int failures) : failures_(failures) {}

  grpc::Status PlanPath(grpc::ServerContext* context,
                        const v1::PlanPathRequest* /*request*/,
                        v1::PlanPathResponse* response) override {
    response->set_status(v1::PLAN_STATUS_FOUND);
    return Answer(context);
  }
  grpc::Status PlanPath3(grpc::ServerContext* context,
                         const v1::PlanPath3Request* /*request*/,
                         v1::PlanPath3Response* response) override {
    response->set_status(v1::PLAN_STATUS_FOUND);
    return Answer(context);
  }

  std::vector<Attempt> attempts() const {
    absl::MutexLock lock(&mutex_);
    return attempts_;
  }

 private:
  grpc::Status Answer(grpc::ServerContext* context) {
    Attempt attempt;
    const auto& metadata = context->client_metadata();
    if (auto it = metadata.find("authorization"); it != metadata.end()) {
      attempt.authorization = std::string(it->second.data(), it->second.size());
    }
    attempt.has_deadline = context->deadline() < std::chrono::system_clock::now() +
                                                     std::chrono::hours(24 * 365);
    absl::MutexLock lock(&mutex_);
    attempts_.push_back(attempt);
    if (static_cast<int>(attempts_.size()) <= failures_) {
      return grpc::Status(grpc::StatusCode::UNAVAILABLE, "not yet");
    }
    return grpc::Status::OK;
  }

  const int failures_;
  mutable absl::Mutex mutex_;
  std::vector<Attempt> attempts_ ABSL_GUARDED_BY(mutex_);
};

class ServerOptionsTest : public testing::TestWithParam<bool> {
 protected:
  void SetUp() override {
    grpc::ServerBuilder builder;
    int port = 0;
    builder.AddListeningPort("127.0.0.1:0", grpc::InsecureServerCredentials(), &port);
    builder.RegisterService(&planner_);
    server_ = builder.BuildAndStart();
    ASSERT_NE(server_, nullptr);
    target_ = "127.0.0.1:" + std::to_string(port);
  }
  void TearDown() override { server_->Shutdown(std::chrono::system_clock::now()); }

  // One Plan through the 2D or the 3D backend, built from `options`.
  absl::Status Plan(const ClientOptions& options) {
    if (!GetParam()) {
      ServerBackend backend(target_, options);
      v1::PlanPathRequest request;
      request.set_scene_id("sha256:" + std::string(64, '0'));  // Sent as it is.
      return backend.Plan(request).status();
    }
    std::unique_ptr<Planner3Backend> backend = MakeServer3Backend(target_, options);
    return backend->Plan(v1::PlanPath3Request()).status();
  }

  FlakyPlanner planner_{2};
  std::unique_ptr<grpc::Server> server_;
  std::string target_;
};

INSTANTIATE_TEST_SUITE_P(TwoAndThreeD, ServerOptionsTest, testing::Values(false, true),
                         [](const testing::TestParamInfo<bool>& param) {
                           return param.param ? "Backend3D" : "Backend2D";
                         });

TEST_P(ServerOptionsTest, EveryAttemptCarriesTheTokenAndTheDeadlineAndIsRetried) {
  ClientOptions options = ServerBackend::DefaultOptions();
  options.auth_token = "token-0123";
  options.deadline = std::chrono::seconds(30);
  const absl::Status s = Plan(options);
  EXPECT_TRUE(s.ok()) << s;
  const std::vector<Attempt> attempts = planner_.attempts();
  ASSERT_EQ(attempts.size(), 3u) << "two UNAVAILABLE answers, retried, then OK";
  for (const Attempt& attempt : attempts) {
    EXPECT_EQ(attempt.authorization, "Bearer token-0123");
    EXPECT_TRUE(attempt.has_deadline);
  }
}

TEST_P(ServerOptionsTest, TheCliDefaultsSetNoDeadlineAndNoToken) {
  const absl::Status s = Plan(ServerBackend::DefaultOptions());
  EXPECT_TRUE(s.ok()) << s;
  for (const Attempt& attempt : planner_.attempts()) {
    EXPECT_EQ(attempt.authorization, "");
    EXPECT_FALSE(attempt.has_deadline);
  }
}

TEST_P(ServerOptionsTest, WithoutARetryPolicyUnavailableIsExplained) {
  ClientOptions options = ServerBackend::DefaultOptions();
  options.service_config = "";
  const absl::Status s = Plan(options);
  EXPECT_EQ(s.code(), absl::StatusCode::kUnavailable) << s;
  EXPECT_NE(s.message().find("cannot reach server at " + target_), std::string::npos)
      << s;
  EXPECT_EQ(planner_.attempts().size(), 1u);
}

}  // namespace
}  // namespace parapath::cli
