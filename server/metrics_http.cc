#include "server/metrics_http.h"

#include <arpa/inet.h>
#include <civetweb.h>
#include <netdb.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdint>
#include <cstring>
#include <mutex>
#include <thread>
#include <utility>

#include "absl/status/status.h"
#include "absl/strings/ascii.h"
#include "absl/strings/numbers.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_join.h"
#include "core/status_macros.h"

namespace parapath {
namespace {

constexpr char kContentType[] = "text/plain; version=0.0.4; charset=utf-8";
constexpr char kMetricsPath[] = "/metrics";

// civetweb's own threads: enough for a scraper or two plus a stray client.
constexpr char kNumThreads[] = "3";
// A client that sends nothing gives up its thread after this long.
constexpr char kRequestTimeoutMs[] = "10000";

// Checks `listen` is HOST:PORT with a host civetweb can take (an IPv4 address
// or a name; no list, no "s"/"r" port suffix, no IPv6, which this build lacks).
absl::Status ValidateListen(absl::string_view listen) {
  const auto invalid = [listen](absl::string_view why) {
    return absl::InvalidArgumentError(
        absl::StrCat("metrics listen address \"", listen, "\": ", why));
  };
  if (listen.find(',') != absl::string_view::npos) {
    return invalid("expected one HOST:PORT, not a list");
  }
  const size_t colon = listen.rfind(':');
  if (colon == absl::string_view::npos) return invalid("expected HOST:PORT");
  const absl::string_view host = listen.substr(0, colon);
  const absl::string_view port = listen.substr(colon + 1);
  if (host.empty()) return invalid("expected HOST:PORT, the host is empty");
  if (host.front() == '[' || host.find(':') != absl::string_view::npos) {
    return invalid("IPv6 is not supported by this civetweb build");
  }
  for (const char c : host) {
    if (!absl::ascii_isalnum(static_cast<unsigned char>(c)) && c != '.' && c != '-' &&
        c != '_') {
      return invalid("the host must be an IPv4 address or a host name");
    }
  }
  uint32_t port_number = 0;
  if (port.empty() || port.size() > 5 ||
      !std::all_of(
          port.begin(), port.end(),
          [](char c) { return absl::ascii_isdigit(static_cast<unsigned char>(c)); }) ||
      !absl::SimpleAtoi(port, &port_number) || port_number > 65535) {
    return invalid("the port must be a number from 0 to 65535");
  }
  return absl::OkStatus();
}

// mg_init_library once per process, before the first mg_start2; civetweb's
// documentation does not promise that it is thread-safe.
void InitCivetwebOnce() {
  [[maybe_unused]] static const unsigned features = mg_init_library(0);
}

// Sends a complete response. HEAD requests get the headers only.
void SendResponse(mg_connection* conn, int status, absl::string_view body,
                  const char* allow = nullptr) {
  const mg_request_info* request = mg_get_request_info(conn);
  const bool head = request != nullptr && request->request_method != nullptr &&
                    std::strcmp(request->request_method, "HEAD") == 0;
  const std::string length = absl::StrCat(body.size());
  mg_response_header_start(conn, status);
  mg_response_header_add(conn, "Content-Type", kContentType, -1);
  mg_response_header_add(conn, "Content-Length", length.c_str(), -1);
  mg_response_header_add(conn, "Cache-Control", "no-store", -1);
  if (allow != nullptr) mg_response_header_add(conn, "Allow", allow, -1);
  {
    // civetweb 1.15 formats the Date header with gmtime(), whose result
    // buffer is shared by the whole process: one header send at a time
    // (ThreadSanitizer saw two scrapes race there).
    static std::mutex gmtime_mu;
    std::lock_guard<std::mutex> lock(gmtime_mu);
    mg_response_header_send(conn);
  }
  if (!head && !body.empty()) mg_write(conn, body.data(), body.size());
}

// The IPv4 address (network byte order) a connection to `host` reaches the
// listener on: 127.0.0.1 for the wildcard 0.0.0.0, else the host's first
// IPv4 address; 0 when it does not resolve.
uint32_t WakeAddress(const std::string& host) {
  in_addr address{};
  if (inet_pton(AF_INET, host.c_str(), &address) == 1) {
    return address.s_addr == htonl(INADDR_ANY) ? htonl(INADDR_LOOPBACK) : address.s_addr;
  }
  addrinfo hints{};
  hints.ai_family = AF_INET;
  hints.ai_socktype = SOCK_STREAM;
  addrinfo* results = nullptr;
  if (getaddrinfo(host.c_str(), nullptr, &hints, &results) != 0 || results == nullptr) {
    return 0;
  }
  const uint32_t first =
      reinterpret_cast<const sockaddr_in*>(results->ai_addr)->sin_addr.s_addr;
  freeaddrinfo(results);
  return first;
}

// Opens and at once closes a TCP connection to address:port, ignoring errors.
void ConnectAndClose(uint32_t address, int port) {
  const int fd = socket(AF_INET, SOCK_STREAM | SOCK_CLOEXEC, 0);
  if (fd < 0) return;
  sockaddr_in peer{};
  peer.sin_family = AF_INET;
  peer.sin_port = htons(static_cast<uint16_t>(port));
  peer.sin_addr.s_addr = address;
  (void)connect(fd, reinterpret_cast<const sockaddr*>(&peer), sizeof(peer));
  close(fd);
}

}  // namespace

MetricsHttpServer::MetricsHttpServer(const Metrics* metrics, LogFunction log)
    : metrics_(metrics), log_(std::move(log)) {}

absl::StatusOr<std::unique_ptr<MetricsHttpServer>> MetricsHttpServer::Start(
    const std::string& listen, const Metrics* metrics, LogFunction log) {
  if (metrics == nullptr) {
    return absl::InvalidArgumentError("MetricsHttpServer::Start: metrics is null");
  }
  RETURN_IF_ERROR(ValidateListen(listen));
  InitCivetwebOnce();

  // Not make_unique: the constructor is private.
  std::unique_ptr<MetricsHttpServer> server(
      new MetricsHttpServer(metrics, std::move(log)));

  mg_callbacks callbacks;
  std::memset(&callbacks, 0, sizeof(callbacks));
  callbacks.begin_request = &MetricsHttpServer::BeginRequest;
  callbacks.log_message = &MetricsHttpServer::LogMessage;

  // No document_root: civetweb serves no files, and every request reaches
  // BeginRequest, which is set before the first connection is accepted.
  // clang-format off
  const char* options[] = {
      "listening_ports", listen.c_str(),
      "num_threads", kNumThreads,
      "request_timeout_ms", kRequestTimeoutMs,
      "enable_keep_alive", "no",
      nullptr};
  // clang-format on
  char error_text[256] = "";
  unsigned error_code = 0;
  mg_error_data error;
  error.code = &error_code;
  error.text = error_text;
  error.text_buffer_size = sizeof(error_text);
  mg_init_data init;
  init.callbacks = &callbacks;
  init.user_data = server.get();
  init.configuration_options = options;

  server->context_ = mg_start2(&init, &error);

  std::vector<std::string> messages;
  {
    std::lock_guard<std::mutex> lock(server->start_mu_);
    server->started_ = true;
    messages = std::move(server->start_messages_);
    server->start_messages_.clear();
  }
  if (server->context_ == nullptr) {
    // civetweb's own text is generic ("Failed to setup server ports"); the
    // reason (e.g. "cannot bind to 127.0.0.1:80: 98 (Address already in use)")
    // came through the log callback.
    messages.erase(std::remove(messages.begin(), messages.end(), error_text),
                   messages.end());
    if (messages.empty()) {
      messages.push_back(error_text[0] != '\0' ? error_text : "failed");
    }
    return absl::UnavailableError(absl::StrCat("metrics: cannot listen on \"", listen,
                                               "\": ", absl::StrJoin(messages, "; ")));
  }

  mg_server_port ports[2];
  const int num_ports = mg_get_server_ports(server->context_, 2, ports);
  if (num_ports != 1 || ports[0].port <= 0) {
    // The destructor stops civetweb.
    return absl::InternalError(absl::StrCat("metrics: civetweb listens on ", num_ports,
                                            " ports for \"", listen, "\", not one"));
  }
  server->port_ = ports[0].port;
  server->wake_address_ = WakeAddress(listen.substr(0, listen.rfind(':')));
  return server;
}

MetricsHttpServer::~MetricsHttpServer() {
  if (context_ == nullptr) return;
  if (wake_address_ == 0 || port_ <= 0) {
    mg_stop(context_);
    return;
  }
  // civetweb's accept loop polls the listening socket in 2 s quanta and only
  // then looks at the stop flag mg_stop sets, so a bare mg_stop takes up to
  // 2 s. A connection makes the poll return at once: keep connecting until
  // mg_stop is done. (A connection that arrives before the flag is set is
  // accepted, reads end-of-file and is closed.)
  std::atomic<bool> stopped{false};
  std::thread stopper([this, &stopped] {
    mg_stop(context_);
    stopped = true;
  });
  while (!stopped) {
    ConnectAndClose(wake_address_, port_);
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  stopper.join();
}

int MetricsHttpServer::BeginRequest(mg_connection* conn) {
  const auto* self =
      static_cast<const MetricsHttpServer*>(mg_get_user_data(mg_get_context(conn)));
  const mg_request_info* request = mg_get_request_info(conn);
  const char* method = request->request_method != nullptr ? request->request_method : "";
  const char* path = request->local_uri != nullptr ? request->local_uri : "";

  if (std::strcmp(path, kMetricsPath) != 0) {
    SendResponse(conn, 404, "404 Not Found: only GET /metrics is served here\n");
    return 404;
  }
  if (std::strcmp(method, "GET") != 0) {
    SendResponse(conn, 405, "405 Method Not Allowed: use GET /metrics\n", "GET");
    return 405;
  }
  SendResponse(conn, 200, self->metrics_->RenderPrometheus());
  return 200;
}

int MetricsHttpServer::LogMessage(const mg_connection* conn, const char* message) {
  if (conn == nullptr || message == nullptr) return 1;
  auto* self = static_cast<MetricsHttpServer*>(mg_get_user_data(mg_get_context(conn)));
  if (self == nullptr) return 1;
  {
    std::lock_guard<std::mutex> lock(self->start_mu_);
    if (!self->started_) {
      self->start_messages_.emplace_back(message);
      return 1;
    }
  }
  if (self->log_) self->log_(message);
  return 1;  // Handled: civetweb writes nothing itself.
}

}  // namespace parapath
