// parapath_server: the Parapath gRPC server.
//
//   parapath_server [--listen HOST:PORT] [--threads N] [limits...]
//                   [--tls-cert PEM --tls-key PEM [--tls-client-ca PEM]]
//                   [--auth-token-file FILE] [--metrics-listen HOST:PORT]
//                   [--log-level LEVEL]
//
// The default, 0.0.0.0:50051 in plaintext without a token, lets anyone who can
// reach the port in (docs/security.md). A TLS or token file that cannot be
// read stops the start-up with exit code 2 and a message naming the flag.
//
// Prints "parapath_server listening on HOST:PORT" on stdout once serving.
// SIGTERM or SIGINT: stop accepting, finish calls in flight within the grace
// period, exit 0.

#include <pthread.h>
#include <signal.h>

#include <cstdio>
#include <iostream>
#include <string>

#include "CLI/CLI.hpp"
#include "absl/synchronization/mutex.h"
#include "server/server.h"
#include "spdlog/sinks/stdout_color_sinks.h"
#include "spdlog/spdlog.h"

int main(int argc, char** argv) {
  parapath::ServerConfig config;
  std::string log_level = "info";
  int64_t grace_ms = config.shutdown_grace.count();
  int64_t drain_ms = config.drain_delay.count();

  CLI::App app{
      "parapath_server: collision-free parabolic paths by Geometry Mapping, over gRPC"};
  app.add_option("--listen", config.listen,
                 "gRPC address HOST:PORT (port 0: any free port)")
      ->capture_default_str();
  app.add_option("--threads", config.threads, "Mapper pool threads (0: all cores)")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  app.add_option("--call-threads", config.call_threads,
                 "Calls planned at once; more wait in a queue (0: twice the cores)")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  app.add_option("--max-edges", config.max_edges, "Largest scene, in edges")
      ->capture_default_str();
  app.add_option("--max-slices", config.max_slices, "Largest options.theta_slices")
      ->capture_default_str();
  app.add_option("--max-message-bytes", config.max_message_bytes,
                 "Largest request message, bytes")
      ->capture_default_str();
  app.add_option("--max-concurrent-calls", config.max_concurrent_calls,
                 "Calls accepted and not finished; more are RESOURCE_EXHAUSTED")
      ->capture_default_str();
  app.add_option("--max-batch-queries", config.max_batch_queries,
                 "Largest PlanBatch, in queries")
      ->capture_default_str();
  app.add_option("--max-map-cells", config.max_map_cells,
                 "Largest ImportMap grid, in cells (width * height)")
      ->capture_default_str();
  app.add_option("--scene-store-bytes", config.scene_store_bytes,
                 "Byte budget of the stored scenes (least recently used evicted)")
      ->capture_default_str();
  app.add_option("--tls-cert", config.tls_cert_file,
                 "PEM certificate chain (leaf first): serve TLS instead of plaintext");
  app.add_option("--tls-key", config.tls_key_file, "PEM private key of --tls-cert");
  app.add_option("--tls-client-ca", config.tls_client_ca_file,
                 "PEM CA certificates: require every client to present a certificate "
                 "they signed (mutual TLS; needs --tls-cert)");
  app.add_option("--auth-token-file", config.auth_token_file,
                 "File of accepted bearer tokens, one a line: Planner calls need "
                 "\"authorization: Bearer <token>\" metadata (health and reflection "
                 "stay open)");
  app.add_option("--metrics-listen", config.metrics_listen,
                 "Prometheus text endpoint HOST:PORT (GET /metrics); off when empty");
  app.add_option("--drain-delay-ms", drain_ms,
                 "On SIGTERM, keep serving this long after health turns NOT_SERVING")
      ->capture_default_str();
  app.add_option("--shutdown-grace-ms", grace_ms,
                 "On SIGTERM, how long calls in flight may still run")
      ->capture_default_str();
  app.add_option("--log-level", log_level,
                 "trace, debug, info, warn, error, critical or off")
      ->check(
          CLI::IsMember({"trace", "debug", "info", "warn", "error", "critical", "off"}))
      ->capture_default_str();
  CLI11_PARSE(app, argc, argv);
  // Debian's Abseil checks every mutex acquisition for lock-order cycles, a
  // debugging aid that costs about 3% of a small call.
  absl::SetMutexDeadlockDetectionMode(absl::OnDeadlockCycle::kIgnore);
  config.shutdown_grace = std::chrono::milliseconds(grace_ms);
  config.drain_delay = std::chrono::milliseconds(drain_ms);
  // Logs go to stderr; stdout carries only the "listening on" lines.
  spdlog::set_default_logger(spdlog::stderr_color_mt("parapath_server"));
  spdlog::set_level(spdlog::level::from_str(log_level));

  // Block the stop signals before gRPC starts its threads, so that only
  // sigwait below receives them (as PID 1 in a container, too).
  sigset_t stop_signals;
  sigemptyset(&stop_signals);
  sigaddset(&stop_signals, SIGTERM);
  sigaddset(&stop_signals, SIGINT);
  pthread_sigmask(SIG_BLOCK, &stop_signals, nullptr);

  absl::StatusOr<std::unique_ptr<parapath::PlannerServer>> server =
      parapath::PlannerServer::Start(config);
  if (!server.ok()) {
    std::cerr << "parapath_server: " << server.status().message() << "\n";
    return server.status().code() == absl::StatusCode::kInvalidArgument ? 2 : 1;
  }
  const std::string host = config.listen.substr(0, config.listen.rfind(':'));
  std::printf("parapath_server listening on %s:%d\n", host.c_str(), (*server)->port());
  if ((*server)->metrics_port() != 0) {
    std::printf("parapath_server metrics on %s:%d\n",
                config.metrics_listen.substr(0, config.metrics_listen.rfind(':')).c_str(),
                (*server)->metrics_port());
  }
  std::fflush(stdout);
  const bool tls = !config.tls_cert_file.empty();
  const bool auth = !config.auth_token_file.empty();
  spdlog::info("transport {}; Planner calls {}",
               !tls                                ? "plaintext"
               : config.tls_client_ca_file.empty() ? "TLS"
                                                   : "mutual TLS (client certificates)",
               auth ? "need a bearer token" : "need no token");
  const bool loopback = host == "127.0.0.1" || host == "localhost" || host == "[::1]";
  if (!loopback && !tls && !auth) {
    spdlog::warn(
        "listening on {} in plaintext without authentication: anyone who can reach "
        "the port can plan and store scenes (see --tls-cert, --auth-token-file)",
        config.listen);
  }
  spdlog::info("serving on port {} with {} mapper threads", (*server)->port(),
               config.threads);

  int signal = 0;
  sigwait(&stop_signals, &signal);
  spdlog::info("signal {}: shutting down", signal);
  (*server)->Shutdown();
  return 0;
}
