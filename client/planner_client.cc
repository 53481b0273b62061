#include "client/planner_client.h"

#include <cstdint>
#include <optional>
#include <utility>

#include "absl/strings/str_cat.h"
#include "google/protobuf/repeated_field.h"
#include "grpcpp/client_context.h"
#include "grpcpp/create_channel.h"
#include "grpcpp/security/credentials.h"
#include "grpcpp/support/channel_arguments.h"
#include "grpcpp/support/sync_stream.h"
#include "proto/convert.h"

namespace parapath {
namespace {

// The request with its inline scene replaced by `scene_id`, everything else
// copied (the scene itself is not).
// Request: PlanPathRequest, ComputeCpsRequest or StreamCpsRequest (the same
// fields).
template <typename Request>
Request WithSceneId(const Request& request, const std::string& scene_id) {
  Request out;
  out.set_scene_id(scene_id);
  if (request.has_start()) *out.mutable_start() = request.start();
  if (request.has_goal()) *out.mutable_goal() = request.goal();
  if (request.has_options()) *out.mutable_options() = request.options();
  return out;
}

v1::PlanBatchRequest WithSceneId(const v1::PlanBatchRequest& request,
                                 const std::string& scene_id) {
  v1::PlanBatchRequest out;
  out.set_scene_id(scene_id);
  *out.mutable_queries() = request.queries();
  if (request.has_options()) *out.mutable_options() = request.options();
  return out;
}

}  // namespace

grpc::ChannelArguments MakePlannerChannelArguments(const ClientOptions& options) {
  grpc::ChannelArguments args;
  const int max_bytes = options.max_message_bytes > 0 ? options.max_message_bytes : -1;
  args.SetMaxReceiveMessageSize(max_bytes);
  args.SetMaxSendMessageSize(max_bytes);
  if (!options.service_config.empty()) {
    // The default service config; gRPC retries are on by default (1.51).
    args.SetServiceConfigJSON(options.service_config);
  }
  if (!options.tls_server_name.empty()) {
    args.SetSslTargetNameOverride(options.tls_server_name);
  }
  return args;
}

std::shared_ptr<grpc::Channel> MakePlannerChannel(const std::string& target,
                                                  const ClientOptions& options) {
  std::shared_ptr<grpc::ChannelCredentials> credentials =
      options.credentials != nullptr ? options.credentials
                                     : grpc::InsecureChannelCredentials();
  return grpc::CreateCustomChannel(target, credentials,
                                   MakePlannerChannelArguments(options));
}

void PreparePlannerCall(const ClientOptions& options, grpc::ClientContext* context) {
  if (options.deadline.count() > 0) {
    context->set_deadline(std::chrono::system_clock::now() + options.deadline);
  }
  if (!options.auth_token.empty()) {
    context->AddMetadata("authorization", absl::StrCat("Bearer ", options.auth_token));
  }
}

absl::Status StatusFromGrpc(const grpc::Status& status) {
  if (status.ok()) return absl::OkStatus();
  const int code = static_cast<int>(status.error_code());
  // Abseil's codes are gRPC's, 1 (CANCELLED) through 16 (UNAUTHENTICATED).
  const absl::StatusCode absl_code = code >= 1 && code <= 16
                                         ? static_cast<absl::StatusCode>(code)
                                         : absl::StatusCode::kUnknown;
  return absl::Status(absl_code, status.error_message());
}

// `options` is copied, not moved: the two arguments may be evaluated in either
// order, and a move first would hand MakePlannerChannel moved-from
// credentials and service config.
PlannerClient::PlannerClient(const std::string& target, ClientOptions options)
    : PlannerClient(MakePlannerChannel(target, options), options) {}

PlannerClient::PlannerClient(std::shared_ptr<grpc::Channel> channel,
                             ClientOptions options)
    : options_(std::move(options)),
      channel_(std::move(channel)),
      stub_(v1::PlannerService::NewStub(channel_)),
      scene_cache_(options_.scene_cache != nullptr ? options_.scene_cache
                                                   : std::make_shared<SceneIdCache>()) {}

void PlannerClient::Prepare(grpc::ClientContext* context) const {
  PreparePlannerCall(options_, context);
}

absl::StatusOr<std::string> PlannerClient::Upload(const v1::Scene& scene,
                                                  const SceneIdCache::Key& key) {
  v1::PutSceneRequest request;
  *request.mutable_scene() = scene;
  v1::PutSceneResponse response;
  grpc::ClientContext context;
  Prepare(&context);
  const grpc::Status status = stub_->PutScene(&context, request, &response);
  if (!status.ok()) return StatusFromGrpc(status);
  if (response.scene_id().empty()) {
    return absl::InternalError("PutScene: the server returned no scene_id");
  }
  scene_cache_->Insert(key, response.scene_id());
  return response.scene_id();
}

absl::StatusOr<v1::ImportMapResponse> PlannerClient::ImportMap(
    const v1::ImportMapRequest& request) {
  v1::ImportMapResponse response;
  grpc::ClientContext context;
  Prepare(&context);
  const grpc::Status status = stub_->ImportMap(&context, request, &response);
  if (!status.ok()) return StatusFromGrpc(status);
  if (response.scene_id().empty()) {
    return absl::InternalError("ImportMap: the server returned no scene_id");
  }
  return response;
}

template <typename Request>
absl::Status PlannerClient::CallWithScene(const Request& request,
                                          const Attempt<Request>& attempt,
                                          const std::function<bool()>& delivered) {
  if (!options_.scenes_by_id || request.scene_source_case() != Request::kScene) {
    return StatusFromGrpc(attempt(request));
  }
  const SceneIdCache::Key key = SceneIdCache::KeyOf(request.scene());
  std::optional<std::string> scene_id = scene_cache_->Find(key);
  absl::Status upload_status;
  // Uploads the scene into `scene_id`; false when the upload failed.
  auto upload = [&] {
    absl::StatusOr<std::string> uploaded = Upload(request.scene(), key);
    upload_status = uploaded.status();
    if (uploaded.ok()) scene_id = *std::move(uploaded);
    return uploaded.ok();
  };
  auto retryable = [&](const grpc::Status& status) {
    return status.error_code() == grpc::StatusCode::NOT_FOUND &&
           !(delivered && delivered());
  };

  if (!scene_id.has_value() && !upload()) return upload_status;
  grpc::Status status = attempt(WithSceneId(request, *scene_id));
  if (!retryable(status)) return StatusFromGrpc(status);

  // This server does not have the scene (any more): store it again, retry.
  if (!upload()) return upload_status;
  status = attempt(WithSceneId(request, *scene_id));
  if (!retryable(status)) return StatusFromGrpc(status);

  // The upload and the call reached different replicas: send the scene along.
  return StatusFromGrpc(attempt(request));
}

absl::StatusOr<v1::PlanPathResponse> PlannerClient::PlanPath(
    const v1::PlanPathRequest& request) {
  v1::PlanPathResponse response;
  const absl::Status status =
      CallWithScene<v1::PlanPathRequest>(request,
                                         [&](const v1::PlanPathRequest& r) {
                                           grpc::ClientContext context;
                                           Prepare(&context);
                                           response.Clear();
                                           return stub_->PlanPath(&context, r, &response);
                                         },
                                         {});
  if (!status.ok()) return status;
  return response;
}

absl::StatusOr<v1::CpsGrid> PlannerClient::ComputeCps(
    const v1::PlanPathRequest& request) {
  v1::ComputeCpsResponse response;
  const absl::Status status = CallWithScene<v1::ComputeCpsRequest>(
      ToComputeCpsRequest(request),
      [&](const v1::ComputeCpsRequest& r) {
        grpc::ClientContext context;
        Prepare(&context);
        response.Clear();
        return stub_->ComputeCps(&context, r, &response);
      },
      {});
  if (!status.ok()) return status;
  return std::move(*response.mutable_cps());
}

absl::StatusOr<v1::CpsGrid> PlannerClient::StreamCps(const v1::PlanPathRequest& request,
                                                     const ChunkCallback& on_chunk) {
  v1::CpsGrid grid;
  bool delivered = false;
  const absl::Status status = CallWithScene<v1::StreamCpsRequest>(
      ToStreamCpsRequest(request),
      [&](const v1::StreamCpsRequest& r) {
        grpc::ClientContext context;
        Prepare(&context);
        std::unique_ptr<grpc::ClientReader<v1::StreamCpsResponse>> reader =
            stub_->StreamCps(&context, r);
        google::protobuf::RepeatedPtrField<v1::CpsSlice> slices;
        v1::CpsGrid frame;
        bool have_frame = false;
        uint32_t total = 0;
        grpc::Status problem;  // Set when the stream itself is malformed.
        v1::StreamCpsResponse chunk;
        while (reader->Read(&chunk)) {
          if (!delivered) total = chunk.theta_slices();
          const auto expected = static_cast<uint32_t>(slices.size());
          if (chunk.first_slice() != expected || chunk.theta_slices() != total ||
              uint64_t{expected} + static_cast<uint64_t>(chunk.slices_size()) > total) {
            problem =
                grpc::Status(grpc::StatusCode::INTERNAL,
                             absl::StrCat("StreamCps: a chunk of ", chunk.slices_size(),
                                          " slices from slice ", chunk.first_slice(),
                                          " of ", chunk.theta_slices(), " arrived after ",
                                          expected, " of ", total, " slices"));
            context.TryCancel();
            break;
          }
          delivered = true;
          if (on_chunk) on_chunk(chunk);
          for (v1::CpsSlice& slice : *chunk.mutable_slices()) {
            *slices.Add() = std::move(slice);
          }
          if (chunk.has_frame()) {
            frame = std::move(*chunk.mutable_frame());
            have_frame = true;
          }
        }
        const grpc::Status finished = reader->Finish();
        if (!problem.ok()) return problem;
        if (!finished.ok()) return finished;
        if (static_cast<uint32_t>(slices.size()) != total || !have_frame) {
          return grpc::Status(
              grpc::StatusCode::INTERNAL,
              absl::StrCat("StreamCps: the stream ended after ", slices.size(), " of ",
                           total, " slices", have_frame ? "" : ", without the frame"));
        }
        grid = std::move(frame);
        grid.set_theta_slices(total);
        grid.mutable_slices()->Swap(&slices);
        return finished;
      },
      [&] { return delivered; });
  if (!status.ok()) return status;
  return grid;
}

absl::StatusOr<std::string> PlannerClient::PutScene(const v1::Scene& scene) {
  return Upload(scene, SceneIdCache::KeyOf(scene));
}

absl::Status PlannerClient::PlanBatch(const v1::Scene& scene, const v1::QuerySet& queries,
                                      const v1::PlanOptions& options,
                                      const ResponseCallback& on_response) {
  v1::PlanBatchRequest request;
  *request.mutable_scene() = scene;
  *request.mutable_queries() = queries.queries();
  *request.mutable_options() = options;
  return PlanBatch(request, on_response);
}

absl::Status PlannerClient::PlanBatch(const v1::PlanBatchRequest& request,
                                      const ResponseCallback& on_response) {
  bool delivered = false;
  return CallWithScene<v1::PlanBatchRequest>(
      request,
      [&](const v1::PlanBatchRequest& r) {
        grpc::ClientContext context;
        Prepare(&context);
        std::unique_ptr<grpc::ClientReader<v1::PlanBatchResponse>> reader =
            stub_->PlanBatch(&context, r);
        v1::PlanBatchResponse response;
        while (reader->Read(&response)) {
          delivered = true;
          if (on_response) on_response(response);
        }
        return reader->Finish();
      },
      [&] { return delivered; });
}

}  // namespace parapath
