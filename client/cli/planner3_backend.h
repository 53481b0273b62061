// What answers the CLI's subcommands for 3D files: PlanPath3, ComputeCps3 and
// PlanBatch3 in parapath.v1 messages, in-process (Embedded3Backend) or on a
// parapath_server (Server3Backend: a gRPC stub on the channel that
// MakePlannerChannel makes from the same ClientOptions as the 2D
// ServerBackend's, so TLS, mutual TLS, the token, the deadline and the retry
// policy are the same for 2D and 3D). Statuses are the service's, messages
// starting with the field path; a server that cannot be reached is
// UNAVAILABLE "cannot reach server at TARGET: ...".
//
// Thread-compatible: one call at a time per backend.

#ifndef PARAPATH_CLIENT_CLI_PLANNER3_BACKEND_H_
#define PARAPATH_CLIENT_CLI_PLANNER3_BACKEND_H_

#include <cstddef>
#include <functional>
#include <memory>
#include <string>

#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "client/planner_client.h"
#include "core/planner.h"
#include "core/thread_pool.h"
#include "parapath/v1/plan3.pb.h"
#include "parapath/v1/planner.grpc.pb.h"

namespace parapath::cli {

class Planner3Backend {
 public:
  using BatchSink = std::function<void(
      size_t index, const absl::StatusOr<v1::PlanBatch3Response>& response)>;
  virtual ~Planner3Backend() = default;
  [[nodiscard]] virtual absl::StatusOr<v1::PlanPath3Response> Plan(
      const v1::PlanPath3Request& request) = 0;
  [[nodiscard]] virtual absl::StatusOr<v1::Cps3Grid> ComputeCps(
      const v1::PlanPath3Request& request) = 0;
  // A non-OK return: the whole batch failed and `sink` was not called.
  [[nodiscard]] virtual absl::Status PlanBatch(const v1::PlanBatch3Request& request,
                                               const BatchSink& sink) = 0;
};

// Plans in-process on its own pool of `threads` threads; theta_slices over
// `max_slices` is RESOURCE_EXHAUSTED, as on the server (--max-slices).
[[nodiscard]] std::unique_ptr<Planner3Backend> MakeEmbedded3Backend(
    int threads, uint32_t max_slices = kDefaultMaxSlices);
// Calls the parapath_server at `target` ("HOST:PORT", or a gRPC target URI)
// with `options` (credentials, token, deadline, service config and message
// size, as PlannerClient; scene_cache and scenes_by_id are not used: 3D
// scenes go inline).
[[nodiscard]] std::unique_ptr<Planner3Backend> MakeServer3Backend(
    const std::string& target, ClientOptions options);

}  // namespace parapath::cli

#endif  // PARAPATH_CLIENT_CLI_PLANNER3_BACKEND_H_
