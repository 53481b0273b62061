// A PlannerBackend that sends every request to a parapath_server over gRPC,
// through PlannerClient: the CLI's `--server HOST:PORT` mode. It answers as
// EmbeddedBackend does (the same responses apart from PlanStats timings, the
// same statuses), and a server that cannot be reached is UNAVAILABLE
// "cannot reach server at HOST:PORT: ...".
//
// Scenes are uploaded once (PutScene) and referred to by id; a PlanPathRequest
// with a scene_id is sent as it is. ComputeCps streams the CPS (StreamCps)
// and reports progress as the chunks arrive. PlanBatch checks that answers
// come in input order; if the stream breaks (or goes out of order) after some
// answers, every query left gets the error on its own line, as
// "queries[i]: ...", so that no query is dropped.
//
// Thread-safe: Plan, ComputeCps and PlanBatch may be called from several
// threads at once.

#ifndef PARAPATH_CLIENT_CLI_SERVER_BACKEND_H_
#define PARAPATH_CLIENT_CLI_SERVER_BACKEND_H_

#include <string>

#include "absl/status/statusor.h"
#include "client/cli/planner_backend.h"
#include "client/credentials.h"
#include "client/planner_client.h"

namespace parapath::cli {

// The CLI's flags for reaching a server (client/cli/main.cc).
struct ServerFlags {
  TlsClientFiles tls;           // --tls-ca, --tls-cert, --tls-key
  std::string tls_server_name;  // --tls-server-name
  bool use_tls = false;         // Any of the four TLS flags was given.
  std::string token_file;       // --auth-token-file; empty: no token.
};

// The one ClientOptions that both server backends, ServerBackend (2D) and
// MakeServer3Backend (3D, planner3_backend.h), are built with, so that they
// reach the server alike: ServerBackend::DefaultOptions() with TLS
// credentials when flags.use_tls and the bearer token of flags.token_file.
// INVALID_ARGUMENT naming the flag for a file that cannot be read.
[[nodiscard]] absl::StatusOr<ClientOptions> ServerClientOptions(const ServerFlags& flags);

class ServerBackend final : public PlannerBackend {
 public:
  // The CLI's client options: no deadline (as in embedded mode, a big batch
  // takes as long as it takes), scenes by id.
  [[nodiscard]] static ClientOptions DefaultOptions();

  // A client of the server at `target` ("HOST:PORT"); connects lazily.
  explicit ServerBackend(const std::string& target,
                         ClientOptions options = DefaultOptions());

  [[nodiscard]] absl::StatusOr<v1::PlanPathResponse> Plan(
      const v1::PlanPathRequest& request) override;
  [[nodiscard]] absl::StatusOr<v1::CpsGrid> ComputeCps(const v1::PlanPathRequest& request,
                                                       const Progress& progress) override;
  [[nodiscard]] absl::Status PlanBatch(const v1::Scene& scene,
                                       const v1::QuerySet& queries,
                                       const v1::PlanOptions& options,
                                       const BatchSink& sink) override;

 private:
  // `status`, with UNAVAILABLE explained as "cannot reach server at ...".
  [[nodiscard]] absl::Status Explain(const absl::Status& status) const;

  // Constant after construction.
  const std::string target_;
  PlannerClient client_;  // Thread-safe.
};

}  // namespace parapath::cli

#endif  // PARAPATH_CLIENT_CLI_SERVER_BACKEND_H_
