// The Parapath gRPC server: the parapath.v1.PlannerService service, health
// (grpc.health.v1), server reflection, limits, logging and metrics, over one
// mapper thread pool that lives as long as the server.
//
// Used by parapath_server's main and, in-process on port 0, by the
// integration tests.
//
// Thread-safe: Shutdown may be called from any thread (a signal-waiting
// thread in main), once.

#ifndef PARAPATH_SERVER_SERVER_H_
#define PARAPATH_SERVER_SERVER_H_

#include <chrono>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>

#include "absl/status/statusor.h"
#include "core/planner.h"

namespace parapath {

struct ServerConfig {
  // Where gRPC listens, "HOST:PORT"; port 0 picks a free port (see port()).
  // The default is every interface, in plaintext and without authentication
  // unless the fields below say otherwise (docs/security.md).
  std::string listen = "0.0.0.0:50051";

  // Transport security (server/tls.h): TLS with tls_cert_file and
  // tls_key_file (PEM files); mutual TLS with tls_client_ca_file too. All
  // empty: plaintext.
  std::string tls_cert_file;
  std::string tls_key_file;
  std::string tls_client_ca_file;
  // Bearer-token authentication of Planner calls (server/auth.h): the file of
  // accepted tokens, one a line; empty: none asked.
  std::string auth_token_file;
  // Mapper pool threads (slices of one call map in parallel on it).
  int threads = 0;  // 0: all hardware threads.
  // Calls planned at once; more wait in a queue (see max_concurrent_calls).
  int call_threads = 0;  // 0: twice the hardware threads.

  // Limits. Going past one is RESOURCE_EXHAUSTED (or INVALID_ARGUMENT for a
  // value outside what the API allows), with a message naming the limit.
  size_t max_edges = 200'000;               // Edges of one scene.
  uint32_t max_slices = kDefaultMaxSlices;  // options.theta_slices.
  size_t max_message_bytes = 64 << 20;      // Largest request message.
  int max_concurrent_calls = 256;           // Calls accepted and not finished.
  size_t max_batch_queries = 100'000;       // Queries of one PlanBatch.
  size_t scene_store_bytes = 256 << 20;     // LRU budget of stored scenes.
  // Cells of one ImportMap grid (width * height, raw or decoded from an
  // image); a 2000 x 2000 map is 4 M.
  uint64_t max_map_cells = 16'000'000;

  // Off when empty, else "HOST:PORT" of the Prometheus text endpoint
  // (GET /metrics).
  std::string metrics_listen;

  // How long Shutdown keeps serving after health turns NOT_SERVING, so that
  // load balancers polling health stop sending new calls first.
  std::chrono::milliseconds drain_delay{0};
  // How long Shutdown then waits for calls in flight before cancelling them.
  std::chrono::milliseconds shutdown_grace{10'000};
};

class PlannerServer {
 public:
  // Builds and starts the server; fails when it cannot listen (UNAVAILABLE)
  // or the config is invalid (INVALID_ARGUMENT), e.g. a TLS or token file that
  // cannot be read (the message names the flag).
  [[nodiscard]] static absl::StatusOr<std::unique_ptr<PlannerServer>> Start(
      const ServerConfig& config);
  ~PlannerServer();  // Shuts down (if not done yet) and waits.

  PlannerServer(const PlannerServer&) = delete;
  PlannerServer& operator=(const PlannerServer&) = delete;

  // The bound gRPC port (the real one when config.listen asked for port 0).
  [[nodiscard]] int port() const;
  // The bound metrics port, or 0 when metrics are off.
  [[nodiscard]] int metrics_port() const;
  // The threads of the mapper pool and the calls planned at once, as started
  // (config.threads and config.call_threads with 0 resolved).
  [[nodiscard]] int mapper_threads() const;
  [[nodiscard]] int call_threads() const;

  // Health turns NOT_SERVING; after config.drain_delay new calls are refused
  // with UNAVAILABLE, and calls in flight get up to config.shutdown_grace to
  // finish; the ones still running then are stopped and end UNAVAILABLE.
  // Returns when no admitted call is left; gRPC still runs (refusing every
  // call), so that no call is answered CANCELLED. Idempotent.
  void Drain();

  // Drain, then gRPC stops at once. gRPC 1.51 answers CANCELLED to a call
  // that reaches it from that moment on (grpc/grpc#41785), so a process
  // under load should exit after Drain instead (parapath_server does).
  // Returns when the server has stopped. Idempotent.
  void Shutdown();

  // Blocks until Shutdown has completed.
  void Wait();

  class Impl;

 private:
  explicit PlannerServer(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

}  // namespace parapath

#endif  // PARAPATH_SERVER_SERVER_H_
