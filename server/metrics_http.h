// The HTTP endpoint that Prometheus scrapes: GET /metrics answers 200 with
// Metrics::RenderPrometheus() as `text/plain; version=0.0.4; charset=utf-8`;
// any other path is 404 and any other method 405 (with `Allow: GET`).
//
// Served by an embedded civetweb server on a few threads of its own (the
// metrics never take a gRPC or mapper thread). Keep-alive is off: one request
// per connection, which is what a scraper does.
//
// Thread-safe: port() may be called from any thread. The destructor stops
// civetweb and returns when its threads have finished; after that no request
// touches the Metrics any more.
//
// Process-wide effects of civetweb: the first Start initializes the library
// (mg_init_library) for the rest of the process, and civetweb sets SIGPIPE
// to be ignored.

#ifndef PARAPATH_SERVER_METRICS_HTTP_H_
#define PARAPATH_SERVER_METRICS_HTTP_H_

#include <cstdint>
#include <functional>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include "absl/status/statusor.h"
#include "absl/strings/string_view.h"
#include "server/metrics.h"

struct mg_connection;
struct mg_context;

namespace parapath {

class MetricsHttpServer {
 public:
  // Called from civetweb's threads with each message civetweb logs once
  // started (a client's malformed request, a failed write, ...). Must be
  // thread-safe.
  using LogFunction = std::function<void(absl::string_view message)>;

  // Listens on `listen`, "HOST:PORT" where HOST is an IPv4 address or a host
  // name ("0.0.0.0" for every interface) and PORT is 0..65535; port 0 picks a
  // free port (see port()). Fails with INVALID_ARGUMENT when `listen` is not of
  // that form (this civetweb build has no IPv6) and UNAVAILABLE when it cannot
  // listen there (port in use, address not local, ...); both messages name the
  // address. Without `log`, civetweb's messages after start are dropped.
  // REQUIRES: metrics outlives the returned server.
  [[nodiscard]] static absl::StatusOr<std::unique_ptr<MetricsHttpServer>> Start(
      const std::string& listen, const Metrics* metrics, LogFunction log = nullptr);

  ~MetricsHttpServer();  // Stops civetweb; waits for its threads.

  MetricsHttpServer(const MetricsHttpServer&) = delete;
  MetricsHttpServer& operator=(const MetricsHttpServer&) = delete;

  // The bound port (the real one when `listen` asked for port 0).
  [[nodiscard]] int port() const { return port_; }

 private:
  MetricsHttpServer(const Metrics* metrics, LogFunction log);

  // civetweb callbacks; the server is the context's user data.
  static int BeginRequest(mg_connection* conn);
  static int LogMessage(const mg_connection* conn, const char* message);

  // Constant after construction.
  const Metrics* const metrics_;
  const LogFunction log_;

  // Set once by Start, before any caller can see the object.
  mg_context* context_ = nullptr;
  int port_ = 0;
  // Where the destructor connects to wake civetweb's accept loop: the
  // listening IPv4 address (127.0.0.1 for 0.0.0.0) in network byte order, or
  // 0 when it could not be worked out.
  uint32_t wake_address_ = 0;

  // What civetweb logged while starting, for Start's error message.
  std::mutex start_mu_;
  bool started_ = false;                     // GUARDED_BY(start_mu_)
  std::vector<std::string> start_messages_;  // GUARDED_BY(start_mu_)
};

}  // namespace parapath

#endif  // PARAPATH_SERVER_METRICS_HTTP_H_
