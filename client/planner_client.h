// PlannerClient: a C++ client of the parapath.v1.PlannerService gRPC service
// (proto/parapath/v1/planner.proto), one method per rpc, every result an
// absl::Status or absl::StatusOr carrying the call's gRPC code and message
// (StatusFromGrpc). FOUND and NO_PARABOLIC_PATH are answers (OK), not errors.
//
// Scenes (docs/design.md section 2): a PlanPathRequest or PlanBatchRequest with an
// inline scene is sent by id. The client uploads the scene once with
// PutScene, remembers the id in a SceneIdCache keyed by the scene's bytes, and
// sends scene_id instead of the scene from then on. When the server answers
// NOT_FOUND (a replica behind a load balancer that never saw the scene, or a
// scene its store evicted), the client uploads the scene again and retries
// the call once by id; if that is NOT_FOUND too (a balancer that sent the
// upload and the call to different replicas), it sends the call once more
// with the scene inline, which every replica can answer. A failed upload
// (e.g. INVALID_ARGUMENT naming a "scene." field, or RESOURCE_EXHAUSTED for a
// scene over a server limit) is the call's status. Streaming calls are
// retried only when nothing has been delivered to the callback yet. Requests
// that already carry a scene_id are sent as they are, and
// ClientOptions::scenes_by_id = false sends inline scenes inline.
//
// Retries (docs/design.md section 2, scaling out): the channel's service config
// (ClientOptions::service_config, kRetryServiceConfig unless set otherwise)
// makes gRPC itself retry every parapath.v1.PlannerService call that ends UNAVAILABLE
// (a replica that died or is draining, or a load balancer's 502/503/504), up
// to 5 attempts with exponential backoff from 50 ms to 1 s. Every Planner rpc
// is idempotent, so a retried call is safe. gRPC does not retry a call once
// response data has arrived (a stream half delivered), nor one whose request
// is over the channel's per-call retry buffer (256 KiB by default).
//
// Thread-safe: one PlannerClient may be shared by many threads; calls run
// concurrently over one channel. Two threads sending the same new scene at
// once may both upload it, which is harmless (PutScene is idempotent).

#ifndef PARAPATH_CLIENT_PLANNER_CLIENT_H_
#define PARAPATH_CLIENT_PLANNER_CLIENT_H_

#include <chrono>
#include <functional>
#include <memory>
#include <string>

#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "client/scene_id_cache.h"
#include "grpcpp/channel.h"
#include "grpcpp/client_context.h"
#include "grpcpp/security/credentials.h"
#include "grpcpp/support/channel_arguments.h"
#include "grpcpp/support/status.h"
#include "parapath/v1/cps.pb.h"
#include "parapath/v1/map.pb.h"
#include "parapath/v1/plan.pb.h"
#include "parapath/v1/planner.grpc.pb.h"
#include "parapath/v1/planner.pb.h"
#include "parapath/v1/queries.pb.h"
#include "parapath/v1/scene.pb.h"

namespace parapath {

// The absl::Status with the same code and message as `status` (Abseil's codes
// are gRPC's one to one; a code outside them becomes UNKNOWN).
[[nodiscard]] absl::Status StatusFromGrpc(const grpc::Status& status);

// The default service config of PlannerClient's channels: every
// parapath.v1.PlannerService method retries UNAVAILABLE, 5 attempts, backoff 0.05 s
// doubling up to 1 s. The sample clients (client/python, client/node) use the
// same JSON.
inline constexpr char kRetryServiceConfig[] =
    R"({"methodConfig":[{"name":[{"service":"parapath.v1.PlannerService"}],)"
    R"("retryPolicy":{"maxAttempts":5,"initialBackoff":"0.05s","maxBackoff":"1s",)"
    R"("backoffMultiplier":2,"retryableStatusCodes":["UNAVAILABLE"]}}]})";

struct ClientOptions {
  // How the channel authenticates; nullptr means insecure (plaintext). For
  // TLS, pass grpc::SslCredentials(...) or TlsChannelCredentialsFromFiles
  // (client/credentials.h).
  std::shared_ptr<grpc::ChannelCredentials> credentials;
  // The name the server's certificate must carry when it differs from the
  // target's host (e.g. a target by IP address); empty: the target's host.
  std::string tls_server_name;
  // When non-empty, every call carries "authorization: Bearer <auth_token>"
  // metadata (a server started with --auth-token-file asks for it). Sent on
  // plaintext channels too: use TLS wherever the network is not trusted.
  std::string auth_token;
  // Deadline of each rpc attempt (a PutScene or a retry gets its own), from
  // when it starts; for a stream it covers the whole stream. Zero: none.
  std::chrono::milliseconds deadline{60'000};
  // Largest message the channel sends or receives, bytes; 0: no limit. A
  // CpsGrid with a raster can reach tens of MiB.
  int max_message_bytes = 256 << 20;
  // The channel's default service config (JSON), e.g. its retry policy; empty
  // means none (no retries).
  std::string service_config = kRetryServiceConfig;
  // Send inline scenes by id (PutScene once, then scene_id); false sends them
  // inline on every call.
  bool scenes_by_id = true;
  // Where scene ids are remembered. Clients given the same cache share it;
  // nullptr gives the client a cache of its own.
  std::shared_ptr<SceneIdCache> scene_cache;
};

// The channel arguments PlannerClient(target, options) creates its channel
// with: message size limits, the service config and tls_server_name.
[[nodiscard]] grpc::ChannelArguments MakePlannerChannelArguments(
    const ClientOptions& options);

// The channel PlannerClient(target, options) calls on: to `target` with
// options.credentials (plaintext when null) and
// MakePlannerChannelArguments(options). Every client of the PlannerService service
// (PlannerClient, the CLI's 3D backend) makes its channel here.
[[nodiscard]] std::shared_ptr<grpc::Channel> MakePlannerChannel(
    const std::string& target, const ClientOptions& options);

// Prepares one call attempt as PlannerClient does for each: the deadline
// options.deadline from now (none when zero) and the bearer token
// options.auth_token (none when empty).
void PreparePlannerCall(const ClientOptions& options, grpc::ClientContext* context);

class PlannerClient {
 public:
  using ChunkCallback = std::function<void(const v1::StreamCpsResponse& chunk)>;
  using ResponseCallback = std::function<void(const v1::PlanBatchResponse& response)>;

  // A channel to `target` ("HOST:PORT", or any gRPC target URI, e.g.
  // "dns:///parapath-headless:50051" with a round_robin service config) with
  // options.credentials, options.max_message_bytes and
  // options.service_config. Connecting is lazy: an unreachable server shows
  // as UNAVAILABLE from the first call (after the retries).
  explicit PlannerClient(const std::string& target, ClientOptions options = {});
  // Over an existing channel (e.g. one with interceptors); the options'
  // credentials, tls_server_name, max_message_bytes and service_config are
  // not used (give the channel MakePlannerChannelArguments(options) for the
  // same behaviour), auth_token is.
  // REQUIRES: channel != nullptr.
  PlannerClient(std::shared_ptr<grpc::Channel> channel, ClientOptions options);

  PlannerClient(const PlannerClient&) = delete;
  PlannerClient& operator=(const PlannerClient&) = delete;

  // Plans one query: the PlanPathResponse (FOUND or NO_PARABOLIC_PATH).
  [[nodiscard]] absl::StatusOr<v1::PlanPathResponse> PlanPath(
      const v1::PlanPathRequest& request);

  // The query's whole CPS (with a raster when options.cps_raster_rho_cells > 0).
  [[nodiscard]] absl::StatusOr<v1::CpsGrid> ComputeCps(
      const v1::PlanPathRequest& request);

  // The query's CPS, streamed: `on_chunk` (may be empty) sees every chunk in
  // slice order as it arrives (StreamCpsResponse.slices_done / theta_slices is the
  // progress), and the chunks' slices and frame (the rest of the CpsGrid,
  // raster included, in whichever chunk carries it) are assembled into the
  // CpsGrid that is returned, the same as ComputeCps's. A chunk out of order,
  // or a stream that ends early or without a frame, is INTERNAL.
  [[nodiscard]] absl::StatusOr<v1::CpsGrid> StreamCps(const v1::PlanPathRequest& request,
                                                      const ChunkCallback& on_chunk = {});

  // Stores `scene` on the server and returns its content-addressed id
  // ("sha256:..."), remembering it in the scene cache.
  [[nodiscard]] absl::StatusOr<std::string> PutScene(const v1::Scene& scene);

  // Imports an occupancy-grid map (raw cells or an image file with its YAML
  // fields, map.proto) and returns the stored scene's id and the import's
  // stats. Plan with a PlanPathRequest carrying that scene_id; a replica that does
  // not hold it answers NOT_FOUND, and the map must be imported again (there
  // is no inline form to fall back on).
  [[nodiscard]] absl::StatusOr<v1::ImportMapResponse> ImportMap(
      const v1::ImportMapRequest& request);

  // Plans `queries` against `scene` with `options`; `on_response` sees one
  // PlanBatchResponse per query, in input order, each with its index, and with
  // `error` set for a query the server refused (the others still run). A
  // non-OK return is the stream's status (e.g. a bad scene or bad options,
  // before any response).
  [[nodiscard]] absl::Status PlanBatch(const v1::Scene& scene,
                                       const v1::QuerySet& queries,
                                       const v1::PlanOptions& options,
                                       const ResponseCallback& on_response);
  // The same for a request built by the caller (scene inline or by id).
  [[nodiscard]] absl::Status PlanBatch(const v1::PlanBatchRequest& request,
                                       const ResponseCallback& on_response);

  [[nodiscard]] const std::shared_ptr<SceneIdCache>& scene_cache() const {
    return scene_cache_;
  }

 private:
  // One attempt of a call with a given request; the status says how it ended.
  template <typename Request>
  using Attempt = std::function<grpc::Status(const Request& request)>;

  // Runs `attempt` with `request`, its inline scene replaced by a stored id
  // when options_.scenes_by_id (uploading first and re-uploading on NOT_FOUND,
  // see the file comment). `delivered` says whether the last attempt already
  // gave the caller data (no retry then); empty means never.
  template <typename Request>
  [[nodiscard]] absl::Status CallWithScene(const Request& request,
                                           const Attempt<Request>& attempt,
                                           const std::function<bool()>& delivered);

  // PutScene, and remember the id under `key`.
  [[nodiscard]] absl::StatusOr<std::string> Upload(const v1::Scene& scene,
                                                   const SceneIdCache::Key& key);

  // A fresh context with the per-call deadline and the bearer token.
  void Prepare(grpc::ClientContext* context) const;

  // Constant after construction.
  const ClientOptions options_;
  const std::shared_ptr<grpc::Channel> channel_;
  const std::unique_ptr<v1::PlannerService::Stub> stub_;  // Thread-safe.
  const std::shared_ptr<SceneIdCache> scene_cache_;       // Thread-safe.
};

}  // namespace parapath

#endif  // PARAPATH_CLIENT_PLANNER_CLIENT_H_
