#include "client/cli/planner3_backend.h"

#include <utility>

#include "absl/strings/str_cat.h"
#include "client/cli/embedded_backend.h"
#include "core/planner3.h"
#include "core/status_macros.h"
#include "grpcpp/grpcpp.h"
#include "proto/convert3.h"

namespace parapath::cli {
namespace {

class Embedded3Backend final : public Planner3Backend {
 public:
  Embedded3Backend(int threads, uint32_t max_slices)
      : max_slices_(max_slices), pool_(threads) {}

  absl::StatusOr<v1::PlanPath3Response> Plan(
      const v1::PlanPath3Request& request) override {
    ASSIGN_OR_RETURN(PlanQuery3 q, InlinePlanQuery3FromProto(request));
    RETURN_IF_ERROR(CheckEmbeddedSliceLimit(q.options.plan.theta_slices, max_slices_));
    ASSIGN_OR_RETURN(Plan3Result r,
                     Plan3(*q.scene, q.start, q.goal, q.options.plan, &pool_));
    return ToProto(r, q.options);
  }

  absl::StatusOr<v1::Cps3Grid> ComputeCps(const v1::PlanPath3Request& request) override {
    ASSIGN_OR_RETURN(PlanQuery3 q, InlinePlanQuery3FromProto(request));
    RETURN_IF_ERROR(CheckEmbeddedSliceLimit(q.options.plan.theta_slices, max_slices_));
    ASSIGN_OR_RETURN(Cps3 cps,
                     MapQuery3(*q.scene, q.start, q.goal, q.options.plan, &pool_));
    return ToProto(cps);
  }

  absl::Status PlanBatch(const v1::PlanBatch3Request& request,
                         const BatchSink& sink) override {
    if (request.scene_source_case() != v1::PlanBatch3Request::kScene) {
      return absl::InvalidArgumentError(
          "scene: the embedded planner needs the scene inline");
    }
    ASSIGN_OR_RETURN(Scene3 scene, Scene3FromProto(request.scene()));
    ASSIGN_OR_RETURN(RequestOptions3 options, OptionsFromProto(request.options()));
    RETURN_IF_ERROR(CheckEmbeddedSliceLimit(options.plan.theta_slices, max_slices_));
    for (int i = 0; i < request.queries_size(); ++i) {
      absl::StatusOr<Endpoints3> q = Query3FromProto(
          request.queries(i), scene, options.plan, absl::StrCat("queries[", i, "]"));
      if (!q.ok()) {
        sink(static_cast<size_t>(i), q.status());
        continue;
      }
      absl::StatusOr<Plan3Result> r =
          Plan3(scene, q->start, q->goal, options.plan, &pool_);
      if (!r.ok()) {
        sink(static_cast<size_t>(i), r.status());
        continue;
      }
      sink(static_cast<size_t>(i),
           ToBatchResponse(ToProto(*r, options), static_cast<uint32_t>(i)));
    }
    return absl::OkStatus();
  }

 private:
  const uint32_t max_slices_;
  ThreadPool pool_;
};

absl::Status FromGrpc(const grpc::Status& s, const std::string& target) {
  if (s.ok()) return absl::OkStatus();
  const auto code = static_cast<absl::StatusCode>(s.error_code());
  if (code == absl::StatusCode::kUnavailable) {
    return absl::UnavailableError(
        absl::StrCat("cannot reach server at ", target, ": ", s.error_message()));
  }
  return absl::Status(code, s.error_message());
}

class Server3Backend final : public Planner3Backend {
 public:
  Server3Backend(std::string target, ClientOptions options)
      : target_(std::move(target)),
        options_(std::move(options)),
        stub_(v1::PlannerService::NewStub(MakePlannerChannel(target_, options_))) {}

  absl::StatusOr<v1::PlanPath3Response> Plan(
      const v1::PlanPath3Request& request) override {
    grpc::ClientContext context;
    PreparePlannerCall(options_, &context);
    v1::PlanPath3Response response;
    RETURN_IF_ERROR(FromGrpc(stub_->PlanPath3(&context, request, &response), target_));
    return response;
  }

  absl::StatusOr<v1::Cps3Grid> ComputeCps(const v1::PlanPath3Request& request) override {
    grpc::ClientContext context;
    PreparePlannerCall(options_, &context);
    v1::ComputeCps3Response response;
    RETURN_IF_ERROR(FromGrpc(
        stub_->ComputeCps3(&context, ToComputeCps3Request(request), &response), target_));
    return std::move(*response.mutable_cps());
  }

  absl::Status PlanBatch(const v1::PlanBatch3Request& request,
                         const BatchSink& sink) override {
    grpc::ClientContext context;
    PreparePlannerCall(options_, &context);
    auto reader = stub_->PlanBatch3(&context, request);
    v1::PlanBatch3Response response;
    int next = 0;
    while (reader->Read(&response)) {
      const size_t index = response.index();
      if (response.has_error()) {
        sink(index, absl::Status(static_cast<absl::StatusCode>(response.error().code()),
                                 response.error().message()));
      } else {
        sink(index, response);
      }
      ++next;
    }
    absl::Status s = FromGrpc(reader->Finish(), target_);
    if (!s.ok() && next == 0) return s;
    for (int i = next; i < request.queries_size(); ++i) {
      sink(static_cast<size_t>(i),
           absl::Status(s.ok() ? absl::StatusCode::kInternal : s.code(),
                        absl::StrCat("queries[", i, "]: no answer: ", s.message())));
    }
    return absl::OkStatus();
  }

 private:
  const std::string target_;
  const ClientOptions options_;
  std::unique_ptr<v1::PlannerService::Stub> stub_;
};

}  // namespace

std::unique_ptr<Planner3Backend> MakeEmbedded3Backend(int threads, uint32_t max_slices) {
  return std::make_unique<Embedded3Backend>(threads, max_slices);
}

std::unique_ptr<Planner3Backend> MakeServer3Backend(const std::string& target,
                                                    ClientOptions options) {
  return std::make_unique<Server3Backend>(target, std::move(options));
}

}  // namespace parapath::cli
