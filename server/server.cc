#include "server/server.h"

#include <condition_variable>
#include <mutex>
#include <optional>
#include <thread>
#include <utility>

#include "absl/strings/str_cat.h"
#include "core/thread_pool.h"
#include "grpcpp/ext/proto_server_reflection_plugin.h"
#include "grpcpp/grpcpp.h"
#include "grpcpp/health_check_service_interface.h"
#include "server/auth.h"
#include "server/metrics.h"
#include "server/metrics_http.h"
#include "server/planner_service.h"
#include "server/scene_store.h"
#include "server/tls.h"
#include "spdlog/spdlog.h"

namespace parapath {

constexpr char kServiceName[] = "parapath.v1.Planner";

class PlannerServer::Impl {
 public:
  Impl(const ServerConfig& config, std::optional<BearerTokens> tokens)
      : config_(config),
        tokens_(std::move(tokens)),
        mapper_pool_(config.threads > 0 ? config.threads : ThreadPool::HardwareThreads()),
        // Workers only: ThreadPool(n) starts n - 1 of them.
        call_pool_(1 + (config.call_threads > 0 ? config.call_threads
                                                : 2 * ThreadPool::HardwareThreads())),
        store_(config.scene_store_bytes),
        service_(config_, &mapper_pool_, &call_pool_, &store_, &metrics_,
                 tokens_ ? &*tokens_ : nullptr) {}

  absl::Status Start(const std::shared_ptr<grpc::ServerCredentials>& credentials) {
    metrics_.AddGauge("parapath_mapper_queue_depth",
                      "Mapper pool tasks waiting for a thread.",
                      [this] { return static_cast<double>(mapper_pool_.QueueDepth()); });
    metrics_.AddGauge("parapath_call_queue_depth", "Calls waiting for a call thread.",
                      [this] { return static_cast<double>(call_pool_.QueueDepth()); });
    metrics_.AddGauge("parapath_calls_in_flight", "Calls admitted and not finished.",
                      [this] { return static_cast<double>(service_.inflight()); });
    metrics_.AddGauge("parapath_scene_store_bytes", "Bytes of the stored scenes.",
                      [this] { return static_cast<double>(store_.bytes()); });
    metrics_.AddGauge("parapath_scene_store_scenes", "Scenes stored.",
                      [this] { return static_cast<double>(store_.size()); });

    grpc::EnableDefaultHealthCheckService(true);
    grpc::reflection::InitProtoReflectionServerBuilderPlugin();
    grpc::ServerBuilder builder;
    builder.AddListeningPort(config_.listen, credentials, &port_);
    builder.RegisterService(&service_);
    builder.SetMaxReceiveMessageSize(static_cast<int>(config_.max_message_bytes));
    server_ = builder.BuildAndStart();
    if (server_ == nullptr || port_ == 0) {
      return absl::UnavailableError(
          absl::StrCat("--listen ", config_.listen,
                       ": cannot listen there (in use, or not a "
                       "local address)"));
    }
    server_->GetHealthCheckService()->SetServingStatus(kServiceName, true);
    server_->GetHealthCheckService()->SetServingStatus(true);
    if (!config_.metrics_listen.empty()) {
      absl::StatusOr<std::unique_ptr<MetricsHttpServer>> http = MetricsHttpServer::Start(
          config_.metrics_listen, &metrics_,
          [](absl::string_view m) { spdlog::warn("metrics http: {}", std::string(m)); });
      if (!http.ok()) {
        server_->Shutdown();
        return http.status();
      }
      metrics_http_ = *std::move(http);
    }
    return absl::OkStatus();
  }

  void Drain() {
    std::call_once(drain_once_, [this] {
      spdlog::info("draining: health NOT_SERVING, delay {} ms, grace {} ms",
                   config_.drain_delay.count(), config_.shutdown_grace.count());
      server_->GetHealthCheckService()->SetServingStatus(kServiceName, false);
      server_->GetHealthCheckService()->SetServingStatus(false);
      std::this_thread::sleep_for(config_.drain_delay);
      // Refuse new calls ourselves (UNAVAILABLE, which clients retry) and let
      // the calls in flight finish within the grace; stop the ones still
      // running after it (they end UNAVAILABLE too).
      service_.BeginDrain();
      const auto give_up = std::chrono::steady_clock::now() + config_.shutdown_grace;
      WaitUnfinished(give_up);
      if (service_.unfinished() > 0) {
        spdlog::warn("grace over: stopping {} calls in flight (they end UNAVAILABLE)",
                     service_.unfinished());
        service_.AbortAdmitted();
        // A stopped call ends at its next stop-token check: promptly.
        WaitUnfinished(std::chrono::steady_clock::now() + kAbortWait);
      }
      spdlog::info("drained: no call in flight");
    });
  }

  void Shutdown() {
    Drain();
    std::call_once(shutdown_once_, [this] {
      // At once, so that idle connections cannot hold the exit up. (gRPC
      // 1.51 answers CANCELLED to calls that reach it from here on: the
      // parapath_server binary exits after Drain instead, see main.cc.)
      server_->Shutdown(std::chrono::system_clock::now());
      metrics_http_.reset();
      {
        std::lock_guard<std::mutex> lock(mu_);
        stopped_ = true;
      }
      stopped_cv_.notify_all();
      spdlog::info("stopped");
    });
  }

  void Wait() {
    std::unique_lock<std::mutex> lock(mu_);
    stopped_cv_.wait(lock, [this] { return stopped_; });
  }

  int port() const { return port_; }
  int metrics_port() const { return metrics_http_ ? metrics_http_->port() : 0; }

 private:
  // How long calls stopped at the end of the grace get to end.
  static constexpr std::chrono::seconds kAbortWait{5};

  // Until no admitted call is left, or `until`.
  void WaitUnfinished(std::chrono::steady_clock::time_point until) const {
    while (service_.unfinished() > 0 && std::chrono::steady_clock::now() < until) {
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
  }

  const ServerConfig config_;
  const std::optional<BearerTokens> tokens_;  // Unset: no authentication.
  ThreadPool mapper_pool_;
  ThreadPool call_pool_;
  SceneStore store_;
  Metrics metrics_;
  PlannerService service_;
  std::unique_ptr<grpc::Server> server_;
  std::unique_ptr<MetricsHttpServer> metrics_http_;
  int port_ = 0;

  std::once_flag drain_once_;
  std::once_flag shutdown_once_;
  std::mutex mu_;
  std::condition_variable stopped_cv_;
  bool stopped_ = false;  // GUARDED_BY(mu_)
};

absl::StatusOr<std::unique_ptr<PlannerServer>> PlannerServer::Start(
    const ServerConfig& config) {
  if (config.max_concurrent_calls < 1 || config.max_slices < 4 || config.max_edges < 3 ||
      config.max_message_bytes < 1024 || config.max_message_bytes > (1u << 31) - 1) {
    return absl::InvalidArgumentError(
        "limits: --max-concurrent-calls >= 1, --max-slices >= 4, --max-edges >= 3 and "
        "--max-message-bytes in [1024, 2^31 - 1] are required");
  }
  absl::StatusOr<std::shared_ptr<grpc::ServerCredentials>> credentials =
      ServerCredentialsFromFiles(
          {config.tls_cert_file, config.tls_key_file, config.tls_client_ca_file});
  if (!credentials.ok()) return credentials.status();
  std::optional<BearerTokens> tokens;
  if (!config.auth_token_file.empty()) {
    absl::StatusOr<BearerTokens> read = BearerTokens::FromFile(config.auth_token_file);
    if (!read.ok()) return read.status();
    tokens = *std::move(read);
  }
  auto impl = std::make_unique<Impl>(config, std::move(tokens));
  if (absl::Status s = impl->Start(*credentials); !s.ok()) return s;
  return std::unique_ptr<PlannerServer>(new PlannerServer(std::move(impl)));
}

PlannerServer::PlannerServer(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}

PlannerServer::~PlannerServer() { impl_->Shutdown(); }

int PlannerServer::port() const { return impl_->port(); }
int PlannerServer::metrics_port() const { return impl_->metrics_port(); }
void PlannerServer::Drain() { impl_->Drain(); }
void PlannerServer::Shutdown() { impl_->Shutdown(); }
void PlannerServer::Wait() { impl_->Wait(); }

}  // namespace parapath
