#include "server/server.h"

#include <netdb.h>
#include <sys/socket.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <condition_variable>
#include <cstring>
#include <mutex>
#include <optional>
#include <thread>
#include <utility>

#include "absl/strings/ascii.h"
#include "absl/strings/numbers.h"
#include "absl/strings/str_cat.h"
#include "core/status_macros.h"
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
#include "version/build_info.h"

namespace parapath {

namespace {

constexpr char kServiceName[] = "parapath.v1.PlannerService";

// The host and port of a "HOST:PORT" listening address, where HOST is a name,
// an IPv4 address or a bracketed IPv6 address ("[::1]"); INVALID_ARGUMENT
// naming `flag` when it is not one (gRPC would take "127.0.0.1" to mean port
// 443).
absl::Status SplitListen(absl::string_view flag, absl::string_view address,
                         std::string* host, std::string* port) {
  const auto invalid = [&](absl::string_view why) {
    return absl::InvalidArgumentError(absl::StrCat(flag, " ", address, ": ", why));
  };
  if (address.empty()) return invalid("empty; want HOST:PORT, e.g. 0.0.0.0:50051");
  const size_t colon = address.rfind(':');
  const size_t bracket = address.rfind(']');
  if (colon == absl::string_view::npos ||
      (bracket != absl::string_view::npos && colon < bracket)) {
    return invalid("no port; want HOST:PORT, e.g. 0.0.0.0:50051 (port 0: any free port)");
  }
  const absl::string_view h = address.substr(0, colon);
  const absl::string_view p = address.substr(colon + 1);
  if (h.empty()) return invalid("no host; want HOST:PORT, e.g. 0.0.0.0:50051");
  if (h.find(':') != absl::string_view::npos && (h.front() != '[' || h.back() != ']')) {
    return invalid("an IPv6 host needs brackets, e.g. [::1]:50051");
  }
  uint32_t number = 0;
  if (p.empty()) return invalid("the port is empty; want HOST:PORT, e.g. 0.0.0.0:50051");
  if (p.size() > 5 || !std::all_of(p.begin(), p.end(), absl::ascii_isdigit) ||
      !absl::SimpleAtoi(p, &number) || number > 65535) {
    return invalid(absl::StrCat("the port \"", p, "\" is not a number from 0 to 65535"));
  }
  *host = std::string(h.front() == '[' ? h.substr(1, h.size() - 2) : h);
  *port = std::string(p);
  return absl::OkStatus();
}

// Why binding host:port fails, as the system says it ("Address already in
// use"), by trying it as gRPC does (SO_REUSEADDR, no SO_REUSEPORT); empty
// when the probe binds.
std::string BindError(const std::string& host, const std::string& port) {
  addrinfo hints{};
  hints.ai_family = AF_UNSPEC;
  hints.ai_socktype = SOCK_STREAM;
  hints.ai_flags = AI_PASSIVE;
  addrinfo* found = nullptr;
  if (const int e = getaddrinfo(host.c_str(), port.c_str(), &hints, &found); e != 0) {
    return gai_strerror(e);
  }
  std::string error;
  const int fd = socket(found->ai_family, found->ai_socktype, found->ai_protocol);
  if (fd < 0) {
    error = std::strerror(errno);
  } else {
    const int on = 1;
    setsockopt(fd, SOL_SOCKET, SO_REUSEADDR, &on, sizeof(on));
    if (bind(fd, found->ai_addr, found->ai_addrlen) != 0) error = std::strerror(errno);
    close(fd);
  }
  freeaddrinfo(found);
  return error;
}

}  // namespace

class PlannerServer::Impl {
 public:
  Impl(const ServerConfig& config, std::optional<BearerTokens> tokens)
      : config_(config),
        tokens_(std::move(tokens)),
        mapper_threads_(config.threads > 0 ? config.threads
                                           : ThreadPool::HardwareThreads()),
        call_threads_(config.call_threads > 0 ? config.call_threads
                                              : 2 * ThreadPool::HardwareThreads()),
        mapper_pool_(mapper_threads_),
        // Workers only: ThreadPool(n) starts n - 1 of them.
        call_pool_(1 + call_threads_),
        store_(config.scene_store_bytes),
        service_(config_, &mapper_pool_, &call_pool_, &store_, &metrics_,
                 tokens_ ? &*tokens_ : nullptr) {}

  absl::Status Start(const std::shared_ptr<grpc::ServerCredentials>& credentials) {
    const BuildInfo& build = GetBuildInfo();
    metrics_.AddGauge("parapath_build_info",
                      "Always 1; the labels say what the server was built from.",
                      [] { return 1.0; },
                      {{"version", build.version},
                       {"commit", build.commit},
                       {"build_type", build.build_type}});
    metrics_.AddGauge("parapath_mapper_queue_depth",
                      "Mapper pool tasks waiting for a thread.",
                      [this] { return static_cast<double>(mapper_pool_.QueueDepth()); });
    metrics_.AddGauge("parapath_call_queue_depth", "Calls waiting for a call thread.",
                      [this] { return static_cast<double>(call_pool_.QueueDepth()); });
    metrics_.AddGauge("parapath_calls_in_flight", "Calls admitted and not finished.",
                      [this] { return static_cast<double>(service_.inflight()); });
    // One store and one budget (--scene-store-bytes) for 2D and 3D scenes.
    metrics_.AddGauge(
        "parapath_scene_store_budget_bytes",
        "The scene store's byte budget (--scene-store-bytes), for 2D and 3D scenes "
        "together.",
        [this] { return static_cast<double>(store_.max_bytes()); });
    AddStoreSeries<StoredScene>("2d");
    AddStoreSeries<Scene3>("3d");

    grpc::EnableDefaultHealthCheckService(true);
    grpc::reflection::InitProtoReflectionServerBuilderPlugin();
    grpc::ServerBuilder builder;
    // gRPC sets SO_REUSEPORT by default: a second server on a busy port would
    // then start and take half of its calls.
    builder.AddChannelArgument(GRPC_ARG_ALLOW_REUSEPORT, 0);
    builder.AddListeningPort(config_.listen, credentials, &port_);
    builder.RegisterService(&service_);
    builder.SetMaxReceiveMessageSize(static_cast<int>(config_.max_message_bytes));
    server_ = builder.BuildAndStart();
    if (server_ == nullptr || port_ == 0) {
      std::string host;
      std::string port;
      std::string why;
      if (SplitListen("--listen", config_.listen, &host, &port).ok()) {
        why = BindError(host, port);
      }
      return absl::UnavailableError(absl::StrCat(
          "--listen ", config_.listen,
          ": cannot listen there: ", why.empty() ? "in use, or not a local address" : why,
          why == std::strerror(EADDRINUSE) ? " (another server has this port)" : ""));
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
  int mapper_threads() const { return mapper_threads_; }
  int call_threads() const { return call_threads_; }

 private:
  // How long calls stopped at the end of the grace get to end.
  static constexpr std::chrono::seconds kAbortWait{5};

  // The scene store's series of one kind of scene: bytes, scenes and
  // evictions, labelled kind="2d" or kind="3d".
  template <typename Kind>
  void AddStoreSeries(const std::string& kind) {
    metrics_.AddGauge("parapath_scene_store_bytes",
                      "Bytes of the stored scenes, by kind.",
                      [this] { return static_cast<double>(store_.stats<Kind>().bytes); },
                      {{"kind", kind}});
    metrics_.AddGauge(
        "parapath_scene_store_scenes", "Scenes stored, by kind.",
        [this] { return static_cast<double>(store_.stats<Kind>().entries); },
        {{"kind", kind}});
    metrics_.AddCounter(
        "parapath_scene_store_evictions_total",
        "Scenes evicted from the store to keep it within its budget, by kind.",
        [this] { return static_cast<double>(store_.stats<Kind>().evictions); },
        {{"kind", kind}});
  }

  // Until no admitted call is left, or `until`.
  void WaitUnfinished(std::chrono::steady_clock::time_point until) const {
    while (service_.unfinished() > 0 && std::chrono::steady_clock::now() < until) {
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
  }

  const ServerConfig config_;
  const std::optional<BearerTokens> tokens_;  // Unset: no authentication.
  const int mapper_threads_;
  const int call_threads_;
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
  std::string host;
  std::string port;
  RETURN_IF_ERROR(SplitListen("--listen", config.listen, &host, &port));
  ASSIGN_OR_RETURN(std::shared_ptr<grpc::ServerCredentials> credentials,
                   ServerCredentialsFromFiles({config.tls_cert_file, config.tls_key_file,
                                               config.tls_client_ca_file}));
  std::optional<BearerTokens> tokens;
  if (!config.auth_token_file.empty()) {
    ASSIGN_OR_RETURN(tokens, BearerTokens::FromFile(config.auth_token_file));
  }
  auto impl = std::make_unique<Impl>(config, std::move(tokens));
  RETURN_IF_ERROR(impl->Start(credentials));
  return std::unique_ptr<PlannerServer>(new PlannerServer(std::move(impl)));
}

PlannerServer::PlannerServer(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}

PlannerServer::~PlannerServer() { impl_->Shutdown(); }

int PlannerServer::port() const { return impl_->port(); }
int PlannerServer::metrics_port() const { return impl_->metrics_port(); }
int PlannerServer::mapper_threads() const { return impl_->mapper_threads(); }
int PlannerServer::call_threads() const { return impl_->call_threads(); }
void PlannerServer::Drain() { impl_->Drain(); }
void PlannerServer::Shutdown() { impl_->Shutdown(); }
void PlannerServer::Wait() { impl_->Wait(); }

}  // namespace parapath
