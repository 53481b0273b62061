#include "client/cli/server_backend.h"

#include <cstddef>
#include <cstdint>
#include <utility>

#include "absl/strings/str_cat.h"
#include "core/status_macros.h"
#include "grpcpp/support/status.h"

namespace parapath::cli {
namespace {

// The status a batch response's error stands for.
absl::Status QueryErrorStatus(const google::rpc::Status& error) {
  const absl::Status status =
      StatusFromGrpc(grpc::Status(static_cast<grpc::StatusCode>(error.code()), ""));
  const absl::StatusCode code = status.ok() ? absl::StatusCode::kUnknown : status.code();
  return absl::Status(code, error.message());
}

}  // namespace

absl::StatusOr<ClientOptions> ServerClientOptions(const ServerFlags& flags) {
  ClientOptions options = ServerBackend::DefaultOptions();
  if (flags.use_tls) {
    ASSIGN_OR_RETURN(options.credentials, TlsChannelCredentialsFromFiles(flags.tls));
    options.tls_server_name = flags.tls_server_name;
  }
  if (!flags.token_file.empty()) {
    ASSIGN_OR_RETURN(options.auth_token, ReadTokenFile(flags.token_file));
  }
  return options;
}

ClientOptions ServerBackend::DefaultOptions() {
  ClientOptions options;
  options.deadline = std::chrono::milliseconds(0);
  return options;
}

ServerBackend::ServerBackend(const std::string& target, ClientOptions options)
    : target_(target), client_(target, std::move(options)) {}

absl::Status ServerBackend::Explain(const absl::Status& status) const {
  if (status.code() != absl::StatusCode::kUnavailable) return status;
  return absl::UnavailableError(
      absl::StrCat("cannot reach server at ", target_, ": ", status.message()));
}

absl::StatusOr<v1::PlanPathResponse> ServerBackend::Plan(
    const v1::PlanPathRequest& request) {
  absl::StatusOr<v1::PlanPathResponse> response = client_.PlanPath(request);
  if (!response.ok()) return Explain(response.status());
  return response;
}

absl::StatusOr<v1::CpsGrid> ServerBackend::ComputeCps(const v1::PlanPathRequest& request,
                                                      const Progress& progress) {
  absl::StatusOr<v1::CpsGrid> grid =
      client_.StreamCps(request, [&](const v1::StreamCpsResponse& chunk) {
        if (progress) progress(chunk.slices_done(), chunk.theta_slices());
      });
  if (!grid.ok()) return Explain(grid.status());
  return grid;
}

absl::Status ServerBackend::PlanBatch(const v1::Scene& scene, const v1::QuerySet& queries,
                                      const v1::PlanOptions& options,
                                      const BatchSink& sink) {
  const auto count = static_cast<size_t>(queries.queries_size());
  size_t next = 0;  // The query whose answer is due.
  absl::Status disorder;
  const absl::Status status = client_.PlanBatch(
      scene, queries, options, [&](const v1::PlanBatchResponse& response) {
        if (!disorder.ok()) return;
        if (response.index() != next || next >= count) {
          disorder = absl::InternalError(absl::StrCat("the server answered queries[",
                                                      response.index(), "] when queries[",
                                                      next, "] was due"));
          return;
        }
        if (response.has_error()) {
          sink(next, QueryErrorStatus(response.error()));
        } else {
          sink(next, response);
        }
        ++next;
      });
  if (next == 0 && !status.ok()) return Explain(status);  // The whole batch failed.

  // Every query gets its line: the ones the stream never answered get why.
  absl::Status missing = !disorder.ok() ? disorder : Explain(status);
  if (missing.ok()) missing = absl::InternalError("the server sent no answer");
  for (; next < count; ++next) {
    sink(next, absl::Status(missing.code(),
                            absl::StrCat("queries[", next, "]: ", missing.message())));
  }
  return absl::OkStatus();
}

}  // namespace parapath::cli
