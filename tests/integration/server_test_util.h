// Helpers shared by the gRPC server's integration tests (service_test.cc, the
// server in-process; server_process_test.cc, the parapath_server binary): the
// shared inputs, a health Check, a plain-socket scrape of GET /metrics, and a
// synthetic scene large enough that mapping it takes seconds.
//
// Header-only; every function is thread-safe.

#ifndef PARAPATH_TESTS_INTEGRATION_SERVER_TEST_UTIL_H_
#define PARAPATH_TESTS_INTEGRATION_SERVER_TEST_UTIL_H_

#include <arpa/inet.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <functional>
#include <memory>
#include <optional>
#include <sstream>
#include <string>
#include <thread>

#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "absl/strings/str_cat.h"
#include "core/status_macros.h"
#include "grpc/health/v1/health.grpc.pb.h"
#include "grpcpp/grpcpp.h"
#include "parapath/v1/plan.pb.h"
#include "parapath/v1/planner.grpc.pb.h"
#include "proto/json.h"

namespace parapath::integration {

inline std::string ExamplesDir() {
  return std::string(PARAPATH_SOURCE_DIR) + "/examples";
}
inline std::string OmplDir() { return std::string(PARAPATH_SHARED_SCENES) + "/ompl"; }

// The request in a JSON file, e.g. examples/two_boxes.request.json.
inline absl::StatusOr<v1::PlanPathRequest> ReadRequest(const std::string& path) {
  v1::PlanPathRequest request;
  RETURN_IF_ERROR(ReadJsonFile(path, &request));
  return request;
}

// A channel to 127.0.0.1:port without message size limits on the client side
// (the server's own limits are what the tests exercise).
inline std::shared_ptr<grpc::Channel> LocalChannel(int port) {
  grpc::ChannelArguments args;
  args.SetMaxReceiveMessageSize(-1);
  args.SetMaxSendMessageSize(-1);
  return grpc::CreateCustomChannel(absl::StrCat("127.0.0.1:", port),
                                   grpc::InsecureChannelCredentials(), args);
}

// grpc.health.v1.Health/Check of `service` ("" for the whole server), with a
// 5 s deadline. Returns the call's status; *serving is set when it is OK.
inline grpc::Status HealthCheck(
    const std::shared_ptr<grpc::Channel>& channel, const std::string& service,
    grpc::health::v1::HealthCheckResponse::ServingStatus* serving) {
  auto stub = grpc::health::v1::Health::NewStub(channel);
  grpc::ClientContext context;
  context.set_deadline(std::chrono::system_clock::now() + std::chrono::seconds(5));
  grpc::health::v1::HealthCheckRequest request;
  request.set_service(service);
  grpc::health::v1::HealthCheckResponse response;
  grpc::Status status = stub->Check(&context, request, &response);
  if (status.ok()) *serving = response.status();
  return status;
}

// The status of an HTTP/1.0 GET of `path` on 127.0.0.1:port over a plain
// socket; returns the body of a 200 answer.
inline absl::StatusOr<std::string> HttpGet(int port, const std::string& path) {
  const int fd = socket(AF_INET, SOCK_STREAM, 0);
  if (fd < 0) return absl::InternalError("socket() failed");
  sockaddr_in address{};
  address.sin_family = AF_INET;
  address.sin_port = htons(static_cast<uint16_t>(port));
  address.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  if (connect(fd, reinterpret_cast<const sockaddr*>(&address), sizeof(address)) != 0) {
    close(fd);
    return absl::UnavailableError(absl::StrCat("connect to port ", port, " failed"));
  }
  const std::string request =
      absl::StrCat("GET ", path, " HTTP/1.0\r\nHost: 127.0.0.1\r\n\r\n");
  size_t sent = 0;
  while (sent < request.size()) {
    const ssize_t n =
        send(fd, request.data() + sent, request.size() - sent, MSG_NOSIGNAL);
    if (n <= 0) {
      close(fd);
      return absl::UnavailableError("write failed");
    }
    sent += static_cast<size_t>(n);
  }
  std::string answer;
  char buffer[4096];
  for (;;) {
    const ssize_t n = read(fd, buffer, sizeof(buffer));
    if (n < 0) {
      close(fd);
      return absl::UnavailableError("read failed");
    }
    if (n == 0) break;
    answer.append(buffer, static_cast<size_t>(n));
  }
  close(fd);
  const size_t body = answer.find("\r\n\r\n");
  if (body == std::string::npos) return absl::DataLossError("no end of headers");
  const std::string status_line = answer.substr(0, answer.find("\r\n"));
  if (status_line.find(" 200") == std::string::npos) {
    return absl::FailedPreconditionError(absl::StrCat("HTTP answer: ", status_line));
  }
  return answer.substr(body + 4);
}

// The value of the sample `series` (a metric name with its labels, exactly as
// rendered, e.g. parapath_calls_total{method="PlanPath",code="OK"}) in a
// Prometheus text exposition; nullopt when absent.
inline std::optional<double> MetricValue(const std::string& exposition,
                                         const std::string& series) {
  std::istringstream lines(exposition);
  std::string line;
  while (std::getline(lines, line)) {
    if (line.size() > series.size() && line.compare(0, series.size(), series) == 0 &&
        line[series.size()] == ' ') {
      return std::strtod(line.c_str() + series.size() + 1, nullptr);
    }
  }
  return std::nullopt;
}

// Polls `done` every 10 ms until it is true or `timeout` passes; returns
// whether it became true.
inline bool WaitFor(const std::function<bool()>& done,
                    std::chrono::milliseconds timeout) {
  const auto end = std::chrono::steady_clock::now() + timeout;
  for (;;) {
    if (done()) return true;
    if (std::chrono::steady_clock::now() >= end) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
}

// "code N: message" of a gRPC status, for test failure messages.
inline std::string StatusText(const grpc::Status& s) {
  return absl::StrCat("code ", s.error_code(), ": ", s.error_message());
}

// A k x k grid of 0.4 x 0.4 square obstacles in the workspace [0, k]^2 (4 k^2
// + 4 edges), from (0.1, 0.1) to (k - 0.1, k - 0.1) at `theta_slices`. Its
// CPS is full (the diagonal crosses every diagonal square). On 2 cores, when
// written: k = 70 (19,604 edges) at 18,000 slices maps in about 2 s, and
// k = 100 (40,004 edges, a 0.8 MB request) at 36,000 slices in about 8 s.
inline v1::PlanPathRequest GridRequest(int k, uint32_t theta_slices) {
  v1::PlanPathRequest request;
  auto add = [](v1::Polygon2* ring, double x, double y) {
    v1::Point2* p = ring->add_points();
    p->set_x(x);
    p->set_y(y);
  };
  v1::Polygon2* workspace = request.mutable_scene()->mutable_workspace();
  add(workspace, 0, 0);
  add(workspace, k, 0);
  add(workspace, k, k);
  add(workspace, 0, k);
  for (int i = 0; i < k; ++i) {
    for (int j = 0; j < k; ++j) {
      v1::Polygon2* square = request.mutable_scene()->add_obstacles();
      add(square, i + 0.3, j + 0.3);
      add(square, i + 0.7, j + 0.3);
      add(square, i + 0.7, j + 0.7);
      add(square, i + 0.3, j + 0.7);
    }
  }
  request.mutable_start()->set_x(0.1);
  request.mutable_start()->set_y(0.1);
  request.mutable_goal()->set_x(k - 0.1);
  request.mutable_goal()->set_y(k - 0.1);
  request.mutable_options()->set_theta_slices(theta_slices);
  return request;
}

}  // namespace parapath::integration

#endif  // PARAPATH_TESTS_INTEGRATION_SERVER_TEST_UTIL_H_
