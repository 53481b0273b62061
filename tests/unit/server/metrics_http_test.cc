// Tests of server/metrics_http.h: a real civetweb server on 127.0.0.1:0,
// scraped by a plain POSIX-socket HTTP/1.0 client written here. GET /metrics
// is 200 with the exposition's content type and RenderPrometheus() as body;
// other paths are 404, other methods 405; a taken port or a malformed address
// fails with a status naming the address.

#include "server/metrics_http.h"

#include <arpa/inet.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <sys/time.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cstring>
#include <fstream>
#include <map>
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include "absl/status/status.h"
#include "absl/strings/ascii.h"
#include "absl/strings/match.h"
#include "absl/strings/numbers.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_split.h"
#include "absl/strings/string_view.h"
#include "gtest/gtest.h"
#include "server/metrics.h"

namespace parapath {
namespace {

constexpr char kContentType[] = "text/plain; version=0.0.4; charset=utf-8";

struct HttpResponse {
  std::string status_line;
  int status = 0;
  std::map<std::string, std::string> headers;  // Lower-case names.
  std::string body;

  // The value of header `name` (lower case), or "" when it is absent.
  [[nodiscard]] std::string Header(const std::string& name) const {
    const auto it = headers.find(name);
    return it == headers.end() ? "" : it->second;
  }
};

// Opens a TCP connection to 127.0.0.1:port, or returns -1 with errno set.
int Connect(int port) {
  const int fd = ::socket(AF_INET, SOCK_STREAM, 0);
  if (fd < 0) return -1;
  timeval timeout{};
  timeout.tv_sec = 10;  // A hung server fails the test instead of hanging it.
  ::setsockopt(fd, SOL_SOCKET, SO_RCVTIMEO, &timeout, sizeof(timeout));
  ::setsockopt(fd, SOL_SOCKET, SO_SNDTIMEO, &timeout, sizeof(timeout));
  sockaddr_in address{};
  address.sin_family = AF_INET;
  address.sin_port = htons(static_cast<uint16_t>(port));
  address.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  if (::connect(fd, reinterpret_cast<const sockaddr*>(&address), sizeof(address)) != 0) {
    const int error = errno;
    ::close(fd);
    errno = error;
    return -1;
  }
  return fd;
}

// Sends `request` as is and reads the response until the server closes the
// connection (HTTP/1.0, no keep-alive). Fails the test on a socket error.
HttpResponse Exchange(int port, const std::string& request) {
  HttpResponse response;
  const int fd = Connect(port);
  if (fd < 0) {
    ADD_FAILURE() << "connect to port " << port << ": " << std::strerror(errno);
    return response;
  }
  for (size_t sent = 0; sent < request.size();) {
    const ssize_t n =
        ::send(fd, request.data() + sent, request.size() - sent, MSG_NOSIGNAL);
    if (n <= 0) {
      ADD_FAILURE() << "send: " << std::strerror(errno);
      ::close(fd);
      return response;
    }
    sent += static_cast<size_t>(n);
  }
  std::string raw;
  char buffer[4096];
  for (;;) {
    const ssize_t n = ::recv(fd, buffer, sizeof(buffer), 0);
    if (n == 0) break;
    if (n < 0) {
      ADD_FAILURE() << "recv: " << std::strerror(errno);
      break;
    }
    raw.append(buffer, static_cast<size_t>(n));
  }
  ::close(fd);

  const size_t end_of_headers = raw.find("\r\n\r\n");
  if (end_of_headers == std::string::npos) {
    ADD_FAILURE() << "no end of headers in: " << raw;
    return response;
  }
  response.body = raw.substr(end_of_headers + 4);
  const std::vector<absl::string_view> lines =
      absl::StrSplit(absl::string_view(raw).substr(0, end_of_headers), "\r\n");
  response.status_line = std::string(lines[0]);
  const std::vector<absl::string_view> status_parts =
      absl::StrSplit(lines[0], absl::MaxSplits(' ', 2));
  if (status_parts.size() < 2 || !absl::SimpleAtoi(status_parts[1], &response.status)) {
    ADD_FAILURE() << "bad status line: " << lines[0];
  }
  for (size_t i = 1; i < lines.size(); ++i) {
    const size_t colon = lines[i].find(':');
    if (colon == absl::string_view::npos) continue;
    response.headers[absl::AsciiStrToLower(lines[i].substr(0, colon))] =
        std::string(absl::StripAsciiWhitespace(lines[i].substr(colon + 1)));
  }
  return response;
}

HttpResponse Get(int port, absl::string_view path) {
  return Exchange(port, absl::StrCat("GET ", path, " HTTP/1.0\r\n\r\n"));
}

// A registry with a few calls and a gauge, as a running server would have.
void Populate(Metrics& metrics) {
  metrics.RecordCall("PlanPath", "OK", 0.003);
  metrics.RecordCall("PlanPath", "INVALID_ARGUMENT", 0.0001);
  metrics.RecordCall("PutScene", "OK", 0.02);
  metrics.AddGauge("parapath_scenes_stored", "Scenes in the store.", [] { return 2; });
}

std::unique_ptr<MetricsHttpServer> StartOrDie(const std::string& listen,
                                              const Metrics* metrics) {
  absl::StatusOr<std::unique_ptr<MetricsHttpServer>> server =
      MetricsHttpServer::Start(listen, metrics);
  EXPECT_TRUE(server.ok()) << server.status();
  return server.ok() ? *std::move(server) : nullptr;
}

TEST(MetricsHttpServer, ServesTheExpositionOnAPortPickedByTheSystem) {
  Metrics metrics;
  Populate(metrics);
  std::unique_ptr<MetricsHttpServer> server = StartOrDie("127.0.0.1:0", &metrics);
  ASSERT_NE(server, nullptr);
  ASSERT_GT(server->port(), 0);

  const HttpResponse response = Get(server->port(), "/metrics");
  EXPECT_TRUE(absl::StartsWith(response.status_line, "HTTP/1."));
  EXPECT_TRUE(absl::EndsWith(response.status_line, " 200 OK")) << response.status_line;
  EXPECT_EQ(response.Header("content-type"), kContentType);
  EXPECT_EQ(response.Header("content-length"), absl::StrCat(response.body.size()));
  EXPECT_EQ(response.body, metrics.RenderPrometheus());
  EXPECT_TRUE(absl::StrContains(
      response.body, "parapath_calls_total{method=\"PlanPath\",code=\"OK\"} 1\n"));
}

TEST(MetricsHttpServer, EachScrapeSeesTheCallsRecordedBeforeIt) {
  Metrics metrics;
  std::unique_ptr<MetricsHttpServer> server = StartOrDie("127.0.0.1:0", &metrics);
  ASSERT_NE(server, nullptr);
  EXPECT_EQ(Get(server->port(), "/metrics").body, metrics.RenderPrometheus());
  metrics.RecordCall("ComputeCps", "OK", 1.5);
  const HttpResponse response = Get(server->port(), "/metrics");
  EXPECT_EQ(response.body, metrics.RenderPrometheus());
  EXPECT_TRUE(absl::StrContains(
      response.body, "parapath_calls_total{method=\"ComputeCps\",code=\"OK\"} 1\n"));
}

TEST(MetricsHttpServer, AQueryStringIsIgnored) {
  Metrics metrics;
  Populate(metrics);
  std::unique_ptr<MetricsHttpServer> server = StartOrDie("127.0.0.1:0", &metrics);
  ASSERT_NE(server, nullptr);
  const HttpResponse response = Get(server->port(), "/metrics?name[]=up");
  EXPECT_EQ(response.status, 200);
  EXPECT_EQ(response.body, metrics.RenderPrometheus());
}

TEST(MetricsHttpServer, OtherPathsAreNotFound) {
  Metrics metrics;
  std::unique_ptr<MetricsHttpServer> server = StartOrDie("127.0.0.1:0", &metrics);
  ASSERT_NE(server, nullptr);
  for (const char* path : {"/", "/metrics/", "/metricsx", "/Metrics", "/foo/bar",
                           "/CMakeLists.txt", "/../metrics/x"}) {
    SCOPED_TRACE(path);
    const HttpResponse response = Get(server->port(), path);
    EXPECT_EQ(response.status, 404) << response.status_line;
    EXPECT_EQ(response.Header("content-length"), absl::StrCat(response.body.size()));
  }
}

TEST(MetricsHttpServer, OtherMethodsAreNotAllowed) {
  Metrics metrics;
  std::unique_ptr<MetricsHttpServer> server = StartOrDie("127.0.0.1:0", &metrics);
  ASSERT_NE(server, nullptr);
  for (const char* method : {"POST", "PUT", "DELETE", "HEAD"}) {
    SCOPED_TRACE(method);
    const HttpResponse response =
        Exchange(server->port(),
                 absl::StrCat(method, " /metrics HTTP/1.0\r\nContent-Length: 0\r\n\r\n"));
    EXPECT_EQ(response.status, 405) << response.status_line;
    EXPECT_EQ(response.Header("allow"), "GET");
    if (std::strcmp(method, "HEAD") == 0) {
      EXPECT_EQ(response.body, "");
    }
  }
}

TEST(MetricsHttpServer, ConcurrentScrapesAllSucceed) {
  constexpr int kScrapers = 4;
  constexpr int kScrapesEach = 25;
  Metrics metrics;
  Populate(metrics);
  std::unique_ptr<MetricsHttpServer> server = StartOrDie("127.0.0.1:0", &metrics);
  ASSERT_NE(server, nullptr);
  std::atomic<bool> done{false};
  std::thread recorder([&] {
    while (!done) metrics.RecordCall("PlanPath", "OK", 0.001);
  });
  std::atomic<int> ok{0};
  std::vector<std::thread> scrapers;
  scrapers.reserve(kScrapers);
  for (int t = 0; t < kScrapers; ++t) {
    scrapers.emplace_back([&] {
      for (int i = 0; i < kScrapesEach; ++i) {
        const HttpResponse response = Get(server->port(), "/metrics");
        if (response.status == 200 &&
            absl::StrContains(response.body, "parapath_scenes_stored 2\n")) {
          ++ok;
        }
      }
    });
  }
  for (std::thread& scraper : scrapers) scraper.join();
  done = true;
  recorder.join();
  EXPECT_EQ(ok.load(), kScrapers * kScrapesEach);
}

TEST(MetricsHttpServer, ATakenPortFailsCleanlyWithUnavailable) {
  Metrics metrics;
  std::unique_ptr<MetricsHttpServer> first = StartOrDie("127.0.0.1:0", &metrics);
  ASSERT_NE(first, nullptr);
  const std::string listen = absl::StrCat("127.0.0.1:", first->port());

  absl::StatusOr<std::unique_ptr<MetricsHttpServer>> second =
      MetricsHttpServer::Start(listen, &metrics);
  ASSERT_FALSE(second.ok());
  EXPECT_EQ(second.status().code(), absl::StatusCode::kUnavailable) << second.status();
  EXPECT_TRUE(absl::StrContains(second.status().message(), listen)) << second.status();
  EXPECT_TRUE(absl::StrContains(second.status().message(), "in use")) << second.status();

  // The first server is untouched.
  EXPECT_EQ(Get(first->port(), "/metrics").status, 200);
}

TEST(MetricsHttpServer, ANonLocalAddressIsUnavailable) {
  std::ifstream nonlocal_bind("/proc/sys/net/ipv4/ip_nonlocal_bind");
  int allowed = 0;
  if (nonlocal_bind >> allowed && allowed != 0) {
    GTEST_SKIP() << "net.ipv4.ip_nonlocal_bind is on: any address binds";
  }
  Metrics metrics;
  // 192.0.2.0/24 is TEST-NET-1 (RFC 5737), never a local address.
  absl::StatusOr<std::unique_ptr<MetricsHttpServer>> server =
      MetricsHttpServer::Start("192.0.2.1:0", &metrics);
  ASSERT_FALSE(server.ok());
  EXPECT_EQ(server.status().code(), absl::StatusCode::kUnavailable) << server.status();
  EXPECT_TRUE(absl::StrContains(server.status().message(), "192.0.2.1:0"))
      << server.status();
}

TEST(MetricsHttpServer, AMalformedAddressIsInvalidArgument) {
  Metrics metrics;
  for (const char* listen :
       {"", "9090", ":9090", "127.0.0.1:", "127.0.0.1:x", "127.0.0.1:65536",
        "127.0.0.1:999999", "127.0.0.1:9090s", "127.0.0.1:-1", "[::1]:0", "::1:0",
        "127.0.0.1:0,127.0.0.1:0", "a b:0"}) {
    SCOPED_TRACE(listen);
    absl::StatusOr<std::unique_ptr<MetricsHttpServer>> server =
        MetricsHttpServer::Start(listen, &metrics);
    ASSERT_FALSE(server.ok());
    EXPECT_EQ(server.status().code(), absl::StatusCode::kInvalidArgument)
        << server.status();
    EXPECT_TRUE(
        absl::StrContains(server.status().message(), absl::StrCat("\"", listen, "\"")))
        << server.status();
  }
}

TEST(MetricsHttpServer, AHostNameIsAccepted) {
  Metrics metrics;
  std::unique_ptr<MetricsHttpServer> server = StartOrDie("localhost:0", &metrics);
  ASSERT_NE(server, nullptr);
  EXPECT_EQ(Get(server->port(), "/metrics").status, 200);
}

TEST(MetricsHttpServer, DestructionStopsListening) {
  Metrics metrics;
  std::unique_ptr<MetricsHttpServer> server = StartOrDie("127.0.0.1:0", &metrics);
  ASSERT_NE(server, nullptr);
  const int port = server->port();
  EXPECT_EQ(Get(port, "/metrics").status, 200);
  server.reset();
  const int fd = Connect(port);
  EXPECT_LT(fd, 0) << "port " << port << " still accepts connections";
  if (fd >= 0) ::close(fd);
}

TEST(MetricsHttpServer, ANullRegistryIsInvalidArgument) {
  absl::StatusOr<std::unique_ptr<MetricsHttpServer>> server =
      MetricsHttpServer::Start("127.0.0.1:0", nullptr);
  ASSERT_FALSE(server.ok());
  EXPECT_EQ(server.status().code(), absl::StatusCode::kInvalidArgument);
}

}  // namespace
}  // namespace parapath
