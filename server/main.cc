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
// --version prints the version, git commit and build type.
//
// Exit codes: 0 stopped by SIGTERM or SIGINT (after the drain), or --help,
// --version; 1 cannot serve (e.g. the --listen port is in use, or not a local
// address); 2 bad flags or configuration (a value out of range, --listen
// without a port, a TLS or token file that cannot be read).
// SIGTERM or SIGINT: health NOT_SERVING, then (after --drain-delay-ms) new
// calls are refused UNAVAILABLE while the calls in flight finish within
// --shutdown-grace-ms (those still running then end UNAVAILABLE); exit 0.
// No call ends CANCELLED.

#include <pthread.h>
#include <signal.h>

#include <cstdio>
#include <cstdlib>
#include <iostream>
#include <string>

#include "CLI/CLI.hpp"
#include "absl/strings/numbers.h"
#include "absl/strings/str_cat.h"
#include "absl/synchronization/mutex.h"
#include "server/server.h"
#include "spdlog/sinks/stdout_color_sinks.h"
#include "spdlog/spdlog.h"
#include "version/build_info.h"

namespace {

constexpr int kExitCannotServe = 1;
constexpr int kExitBadFlags = 2;

constexpr char kFooter[] =
    "Exit codes: 0 stopped by SIGTERM or SIGINT after draining (or --help,\n"
    "--version); 1 cannot serve (e.g. the --listen port is in use); 2 bad flags\n"
    "or configuration (a value out of range, --listen without a port, a TLS or\n"
    "token file that cannot be read).";

// A check that a flag's value is a whole number from `lo` to `hi`, with a
// plain message ("--threads: -1 is not a whole number from 0 to 1024 (0: all
// cores)") instead of CLI11's range with a 300-digit bound.
CLI::Validator WholeNumber(int64_t lo, int64_t hi, const std::string& note = "") {
  return CLI::Validator(
      [=](std::string& value) -> std::string {
        int64_t n = 0;
        if (absl::SimpleAtoi(value, &n) && n >= lo && n <= hi) return "";
        return absl::StrCat(value, " is not a whole number from ", lo, " to ", hi, note);
      },
      absl::StrCat("INT in [", lo, ", ", hi, "]"));
}

}  // namespace

int main(int argc, char** argv) {
  parapath::ServerConfig config;
  std::string log_level = "info";
  int64_t grace_ms = config.shutdown_grace.count();
  int64_t drain_ms = config.drain_delay.count();

  CLI::App app{
      "parapath_server: collision-free parabolic paths by Geometry Mapping, over gRPC"};
  app.footer(kFooter);
  app.set_version_flag("--version", parapath::VersionLine("parapath_server"),
                       "Print the version, git commit and build type, and exit");
  app.add_option("--listen", config.listen,
                 "gRPC address HOST:PORT (port 0: any free port)")
      ->capture_default_str();
  constexpr int64_t kMaxThreads = 1024;
  app.add_option("--threads", config.threads, "Mapper pool threads (0: all cores)")
      ->check(WholeNumber(0, kMaxThreads, " (0: all cores)"))
      ->capture_default_str();
  app.add_option("--call-threads", config.call_threads,
                 "Calls planned at once; more wait in a queue (0: twice the cores)")
      ->check(WholeNumber(0, kMaxThreads, " (0: twice the cores)"))
      ->capture_default_str();
  app.add_option("--max-edges", config.max_edges, "Largest scene, in edges")
      ->check(WholeNumber(3, int64_t{1} << 40))
      ->capture_default_str();
  app.add_option("--max-slices", config.max_slices, "Largest options.theta_slices")
      ->check(WholeNumber(parapath::kMinThetaSlices, parapath::kMaxThetaSlices))
      ->capture_default_str();
  app.add_option("--max-message-bytes", config.max_message_bytes,
                 "Largest request message, bytes")
      ->check(WholeNumber(1024, (int64_t{1} << 31) - 1))
      ->capture_default_str();
  app.add_option("--max-concurrent-calls", config.max_concurrent_calls,
                 "Calls accepted and not finished; more are RESOURCE_EXHAUSTED")
      ->check(WholeNumber(1, 1'000'000))
      ->capture_default_str();
  app.add_option("--max-batch-queries", config.max_batch_queries,
                 "Largest PlanBatch, in queries")
      ->check(WholeNumber(1, int64_t{1} << 40))
      ->capture_default_str();
  app.add_option("--max-map-cells", config.max_map_cells,
                 "Largest ImportMap grid, in cells (width * height)")
      ->capture_default_str();
  app.add_option("--scene-store-bytes", config.scene_store_bytes,
                 "Byte budget of the stored 2D and 3D scenes together (least recently "
                 "used evicted)")
      ->check(WholeNumber(0, int64_t{1} << 50))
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
  constexpr int64_t kDayMs = 24 * 3600 * 1000;
  app.add_option("--drain-delay-ms", drain_ms,
                 "On SIGTERM, keep serving this long after health turns NOT_SERVING")
      ->check(WholeNumber(0, kDayMs))
      ->capture_default_str();
  app.add_option("--shutdown-grace-ms", grace_ms,
                 "On SIGTERM, how long calls in flight may still run (then they end "
                 "UNAVAILABLE)")
      ->check(WholeNumber(0, kDayMs))
      ->capture_default_str();
  app.add_option("--log-level", log_level,
                 "trace, debug, info, warn, error, critical or off")
      ->check(
          CLI::IsMember({"trace", "debug", "info", "warn", "error", "critical", "off"}))
      ->capture_default_str();
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    // --help and --version exit 0; every usage error exits kExitBadFlags.
    return app.exit(e) == 0 ? 0 : kExitBadFlags;
  }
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
    return server.status().code() == absl::StatusCode::kInvalidArgument
               ? kExitBadFlags
               : kExitCannotServe;
  }
  const std::string host = config.listen.substr(0, config.listen.rfind(':'));
  // The bound address, HOST:PORT, as every line below names it.
  const std::string address = absl::StrCat(host, ":", (*server)->port());
  std::printf("parapath_server listening on %s\n", address.c_str());
  if ((*server)->metrics_port() != 0) {
    std::printf("parapath_server metrics on %s:%d\n",
                config.metrics_listen.substr(0, config.metrics_listen.rfind(':')).c_str(),
                (*server)->metrics_port());
  }
  std::fflush(stdout);
  const bool tls = !config.tls_cert_file.empty();
  const bool auth = !config.auth_token_file.empty();
  spdlog::info("{} serving on {} with {} mapper threads and {} call threads",
               parapath::VersionLine("parapath_server"), address,
               (*server)->mapper_threads(), (*server)->call_threads());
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
        address);
  }

  int signal = 0;
  sigwait(&stop_signals, &signal);
  spdlog::info("signal {}: shutting down", signal);
  (*server)->Drain();
  // Exit without stopping gRPC: every admitted call has been answered and
  // every later one refused UNAVAILABLE, and closing the sockets ends the
  // calls still arriving UNAVAILABLE as well, where gRPC 1.51's own
  // Server::Shutdown would answer them CANCELLED (grpc/grpc#41785), which
  // retrying clients do not retry.
  spdlog::info("stopped");
  spdlog::shutdown();
  std::fflush(stdout);
  std::fflush(stderr);
  std::_Exit(0);
}
