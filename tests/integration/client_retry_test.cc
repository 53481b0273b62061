// PlannerClient's retry policy (ClientOptions::service_config,
// kRetryServiceConfig) against a real gRPC server on 127.0.0.1:0 whose
// Planner answers UNAVAILABLE (or another code) to the first calls: gRPC
// retries UNAVAILABLE, and only UNAVAILABLE, up to 5 attempts in all.

#include <memory>
#include <string>
#include <utility>

#include "absl/status/status.h"
#include "absl/strings/str_cat.h"
#include "absl/synchronization/mutex.h"
#include "client/planner_client.h"
#include "grpcpp/grpcpp.h"
#include "gtest/gtest.h"
#include "parapath/v1/planner.grpc.pb.h"

namespace parapath {
namespace {

// Answers PlanPath with `failure` for the first `failures` calls, then FOUND.
class FlakyPlanner final : public v1::PlannerService::Service {
 public:
  FlakyPlanner(int failures, grpc::Status failure)
      : failures_(failures), failure_(std::move(failure)) {}

  grpc::Status PlanPath(grpc::ServerContext* /*context*/,
                        const v1::PlanPathRequest* /*request*/,
                        v1::PlanPathResponse* response) override {
    absl::MutexLock lock(&mutex_);
    ++calls_;
    if (calls_ <= failures_) return failure_;
    response->set_status(v1::PLAN_STATUS_FOUND);
    return grpc::Status::OK;
  }

  int calls() const {
    absl::MutexLock lock(&mutex_);
    return calls_;
  }

 private:
  const int failures_;
  const grpc::Status failure_;
  mutable absl::Mutex mutex_;
  int calls_ ABSL_GUARDED_BY(mutex_) = 0;
};

class ClientRetryTest : public ::testing::Test {
 protected:
  // Serves a FlakyPlanner; returns the client's target.
  std::string Serve(int failures, grpc::Status failure) {
    planner_ = std::make_unique<FlakyPlanner>(failures, std::move(failure));
    grpc::ServerBuilder builder;
    int port = 0;
    builder.AddListeningPort("127.0.0.1:0", grpc::InsecureServerCredentials(), &port);
    builder.RegisterService(planner_.get());
    server_ = builder.BuildAndStart();
    EXPECT_NE(server_, nullptr);
    EXPECT_GT(port, 0);
    return absl::StrCat("127.0.0.1:", port);
  }

  void TearDown() override {
    if (server_ != nullptr) server_->Shutdown();
  }

  // A request by scene id, so that the client sends no PutScene first.
  static v1::PlanPathRequest Request() {
    v1::PlanPathRequest request;
    request.set_scene_id("sha256:any");
    return request;
  }

  std::unique_ptr<FlakyPlanner> planner_;
  std::unique_ptr<grpc::Server> server_;
};

const grpc::Status kUnavailable(grpc::StatusCode::UNAVAILABLE, "draining");

TEST_F(ClientRetryTest, RetriesUnavailableUntilTheServerAnswers) {
  PlannerClient client(Serve(3, kUnavailable));
  absl::StatusOr<v1::PlanPathResponse> response = client.PlanPath(Request());
  ASSERT_TRUE(response.ok()) << response.status();
  EXPECT_EQ(response->status(), v1::PLAN_STATUS_FOUND);
  EXPECT_EQ(planner_->calls(), 4);
}

TEST_F(ClientRetryTest, GivesUpAfterFiveAttempts) {
  PlannerClient client(Serve(100, kUnavailable));
  absl::StatusOr<v1::PlanPathResponse> response = client.PlanPath(Request());
  EXPECT_EQ(response.status().code(), absl::StatusCode::kUnavailable);
  EXPECT_EQ(response.status().message(), "draining");
  EXPECT_EQ(planner_->calls(), 5);
}

TEST_F(ClientRetryTest, DoesNotRetryOtherCodes) {
  PlannerClient client(
      Serve(1, grpc::Status(grpc::StatusCode::INVALID_ARGUMENT, "start: outside")));
  absl::StatusOr<v1::PlanPathResponse> response = client.PlanPath(Request());
  EXPECT_EQ(response.status().code(), absl::StatusCode::kInvalidArgument);
  EXPECT_EQ(planner_->calls(), 1);
}

TEST_F(ClientRetryTest, EmptyServiceConfigMeansNoRetries) {
  ClientOptions options;
  options.service_config = "";
  PlannerClient client(Serve(1, kUnavailable), options);
  absl::StatusOr<v1::PlanPathResponse> response = client.PlanPath(Request());
  EXPECT_EQ(response.status().code(), absl::StatusCode::kUnavailable);
  EXPECT_EQ(planner_->calls(), 1);
}

}  // namespace
}  // namespace parapath
