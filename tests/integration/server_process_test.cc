// The parapath_server binary as a child process on 127.0.0.1:0: it announces
// its port on stdout, answers health and reflection, plans like the embedded
// planner, and stops cleanly on SIGTERM and SIGINT: a call in flight completes
// OK, new calls are UNAVAILABLE, and the process exits 0 within a few seconds;
// under load, every call accepted before the signal completes. With TLS and a
// token file, health and reflection stay open while Planner calls need the
// token, and a file it cannot read stops it at start-up naming the flag.
//
// The child is started with posix_spawn; its stdout (the "listening on" line,
// then spdlog's log) is read on a thread until it closes.

#include <arpa/inet.h>
#include <fcntl.h>
#include <netinet/in.h>
#include <poll.h>
#include <signal.h>
#include <spawn.h>
#include <sys/socket.h>
#include <sys/types.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <chrono>
#include <condition_variable>
#include <cstdio>
#include <cstdlib>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <regex>
#include <string>
#include <thread>
#include <tuple>
#include <utility>
#include <vector>

#include "absl/strings/match.h"
#include "absl/strings/numbers.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_join.h"
#include "core/planner.h"
#include "core/thread_pool.h"
#include "google/protobuf/descriptor.pb.h"
#include "google/protobuf/util/message_differencer.h"
#include "grpc/reflection/v1alpha/reflection.grpc.pb.h"
#include "grpcpp/grpcpp.h"
#include "gtest/gtest.h"
#include "parapath/v1/planner.grpc.pb.h"
#include "proto/convert.h"
#include "tests/integration/server_test_util.h"
#include "tests/integration/test_certificates.h"

extern char** environ;

namespace parapath {
namespace {

using integration::GridRequest;
using integration::HealthCheck;
using integration::HttpGet;
using integration::LocalChannel;
using integration::MetricValue;
using integration::ReadRequest;
using integration::StatusText;
using integration::WaitFor;
using HealthResponse = grpc::health::v1::HealthCheckResponse;
using Clock = std::chrono::steady_clock;

// The port after `prefix` on a line of `text` ("parapath_server listening on
// 127.0.0.1:PORT"); nullopt before that line is complete.
std::optional<int> PortAfter(const std::string& text, const std::string& prefix) {
  const size_t at = text.find(prefix);
  if (at == std::string::npos) return std::nullopt;
  const size_t end = text.find('\n', at);
  if (end == std::string::npos) return std::nullopt;
  const std::string address = text.substr(at + prefix.size(), end - at - prefix.size());
  int port = 0;
  if (!absl::SimpleAtoi(address.substr(address.rfind(':') + 1), &port))
    return std::nullopt;
  return port;
}

// One parapath_server child process; killed (SIGKILL) if still running when
// destroyed.
class ServerProcess {
 public:
  ServerProcess() = default;
  ServerProcess(const ServerProcess&) = delete;
  ServerProcess& operator=(const ServerProcess&) = delete;

  ~ServerProcess() {
    if (pid_ > 0 && !exit_status_.has_value()) {
      kill(pid_, SIGKILL);
      int status = 0;
      waitpid(pid_, &status, 0);
    }
    if (reader_.joinable()) reader_.join();
    if (out_fd_ >= 0) close(out_fd_);
  }

  // Starts PARAPATH_SERVER --listen 127.0.0.1:0 --threads 2 `flags`... (no
  // --threads 2 when `flags` has --threads) and waits (up to 10 s) for its
  // "listening on" line (and, with --metrics-listen among the flags, its
  // "metrics on" line).
  void Start(const std::vector<std::string>& flags) {
    std::vector<std::string> args = {PARAPATH_SERVER, "--listen", "127.0.0.1:0"};
    if (std::find(flags.begin(), flags.end(), "--threads") == flags.end()) {
      args.insert(args.end(), {"--threads", "2"});
    }
    args.insert(args.end(), flags.begin(), flags.end());
    bool metrics = false;
    for (const std::string& flag : flags) metrics |= flag == "--metrics-listen";
    std::vector<char*> argv;
    for (std::string& arg : args) argv.push_back(arg.data());
    argv.push_back(nullptr);

    int out[2];
    ASSERT_EQ(pipe2(out, O_CLOEXEC), 0);
    posix_spawn_file_actions_t actions;
    posix_spawn_file_actions_init(&actions);
    posix_spawn_file_actions_adddup2(&actions, out[1], STDOUT_FILENO);
    posix_spawn_file_actions_adddup2(&actions, out[1], STDERR_FILENO);  // The log.
    posix_spawnattr_t attr;
    posix_spawnattr_init(&attr);
    sigset_t none;
    sigemptyset(&none);
    posix_spawnattr_setsigmask(&attr, &none);
    sigset_t stop_signals;
    sigemptyset(&stop_signals);
    sigaddset(&stop_signals, SIGTERM);
    sigaddset(&stop_signals, SIGINT);
    sigaddset(&stop_signals, SIGPIPE);
    posix_spawnattr_setsigdefault(&attr, &stop_signals);
    posix_spawnattr_setflags(&attr, POSIX_SPAWN_SETSIGMASK | POSIX_SPAWN_SETSIGDEF);
    const int spawned =
        posix_spawn(&pid_, argv[0], &actions, &attr, argv.data(), environ);
    posix_spawn_file_actions_destroy(&actions);
    posix_spawnattr_destroy(&attr);
    close(out[1]);
    out_fd_ = out[0];
    ASSERT_EQ(spawned, 0) << "posix_spawn " << argv[0];
    reader_ = std::thread([this] { ReadOutput(); });

    std::unique_lock<std::mutex> lock(mu_);
    const bool ready = cv_.wait_for(lock, std::chrono::seconds(10), [&] {
      return eof_ || (PortAfter(output_, "parapath_server listening on ").has_value() &&
                      (!metrics || PortAfter(output_, "parapath_server metrics on ")));
    });
    ASSERT_TRUE(ready) << "no \"listening on\" line within 10 s; stdout:\n" << output_;
    const std::optional<int> port = PortAfter(output_, "parapath_server listening on ");
    ASSERT_TRUE(port.has_value()) << "the server ended before listening; stdout:\n"
                                  << output_;
    EXPECT_TRUE(absl::StartsWith(output_, "parapath_server listening on 127.0.0.1:"))
        << output_;
    port_ = *port;
    ASSERT_GT(port_, 0);
    if (metrics)
      metrics_port_ = PortAfter(output_, "parapath_server metrics on ").value();
  }

  void Signal(int signal) const { ASSERT_EQ(kill(pid_, signal), 0); }

  // The exit status (waitpid's) once the process has exited, or nullopt when
  // it is still running after `timeout`.
  std::optional<int> WaitExit(std::chrono::milliseconds timeout) {
    if (exit_status_.has_value()) return exit_status_;
    WaitFor(
        [&] {
          int status = 0;
          if (waitpid(pid_, &status, WNOHANG) == pid_) exit_status_ = status;
          return exit_status_.has_value();
        },
        timeout);
    return exit_status_;
  }

  std::string output() {
    std::lock_guard<std::mutex> lock(mu_);
    return output_;
  }

  // All the output, once the process has closed it (on exit; up to 10 s).
  std::string final_output() {
    std::unique_lock<std::mutex> lock(mu_);
    cv_.wait_for(lock, std::chrono::seconds(10), [&] { return eof_; });
    return output_;
  }

  int port() const { return port_; }
  int metrics_port() const { return metrics_port_; }

  double Metric(const std::string& series) const {
    absl::StatusOr<std::string> text = HttpGet(metrics_port_, "/metrics");
    if (!text.ok()) return -1;
    return MetricValue(*text, series).value_or(-1);
  }

 private:
  void ReadOutput() {
    char buffer[4096];
    for (;;) {
      const ssize_t n = read(out_fd_, buffer, sizeof(buffer));
      if (n < 0 && errno == EINTR) continue;
      std::lock_guard<std::mutex> lock(mu_);
      if (n <= 0) {
        eof_ = true;
        cv_.notify_all();
        return;
      }
      output_.append(buffer, static_cast<size_t>(n));
      cv_.notify_all();
    }
  }

  pid_t pid_ = -1;
  int out_fd_ = -1;
  int port_ = 0;
  int metrics_port_ = 0;
  std::optional<int> exit_status_;
  std::thread reader_;
  std::mutex mu_;
  std::condition_variable cv_;
  std::string output_;  // GUARDED_BY(mu_)
  bool eof_ = false;    // GUARDED_BY(mu_)
};

v1::PlanPathRequest EmptyRoomRequest() {
  v1::PlanPathRequest request;
  v1::Polygon2* workspace = request.mutable_scene()->mutable_workspace();
  for (const auto& [x, y] : {std::pair{0, 0}, {10, 0}, {10, 10}, {0, 10}}) {
    v1::Point2* p = workspace->add_points();
    p->set_x(x);
    p->set_y(y);
  }
  request.mutable_start()->set_x(1);
  request.mutable_start()->set_y(1);
  request.mutable_goal()->set_x(9);
  request.mutable_goal()->set_y(9);
  return request;
}

grpc::Status PlanPathOn(const std::shared_ptr<grpc::Channel>& channel,
                        const v1::PlanPathRequest& request,
                        v1::PlanPathResponse* response,
                        std::chrono::milliseconds timeout = std::chrono::seconds(30)) {
  auto stub = v1::PlannerService::NewStub(channel);
  grpc::ClientContext context;
  context.set_deadline(std::chrono::system_clock::now() + timeout);
  return stub->PlanPath(&context, request, response);
}

void ExpectExitedZero(ServerProcess* server, std::chrono::milliseconds timeout) {
  const std::optional<int> status = server->WaitExit(timeout);
  ASSERT_TRUE(status.has_value())
      << "still running " << timeout.count() << " ms after the signal; stdout:\n"
      << server->output();
  ASSERT_TRUE(WIFEXITED(*status)) << "status " << *status << "; stdout:\n"
                                  << server->output();
  EXPECT_EQ(WEXITSTATUS(*status), 0) << server->output();
}

TEST(ServerProcess, ServesHealthAndPlansLikeTheEmbeddedPlanner) {
  ServerProcess server;
  ASSERT_NO_FATAL_FAILURE(server.Start({"--log-level", "warn"}));
  std::shared_ptr<grpc::Channel> channel = LocalChannel(server.port());
  for (const std::string service : {"", "parapath.v1.PlannerService"}) {
    HealthResponse::ServingStatus serving = HealthResponse::UNKNOWN;
    const grpc::Status s = HealthCheck(channel, service, &serving);
    ASSERT_TRUE(s.ok()) << StatusText(s);
    EXPECT_EQ(serving, HealthResponse::SERVING) << service;
  }

  absl::StatusOr<v1::PlanPathRequest> request =
      ReadRequest(std::string(PARAPATH_SOURCE_DIR) + "/examples/two_boxes.request.json");
  ASSERT_TRUE(request.ok()) << request.status();
  request->mutable_options()->set_include_cps(true);
  v1::PlanPathResponse served;
  const grpc::Status s = PlanPathOn(channel, *request, &served);
  ASSERT_TRUE(s.ok()) << StatusText(s);
  EXPECT_EQ(served.status(), v1::PLAN_STATUS_FOUND);

  absl::StatusOr<PlanQuery> q = InlinePlanQueryFromProto(*request);
  ASSERT_TRUE(q.ok()) << q.status();
  ThreadPool pool(1);
  absl::StatusOr<PlanResult> r =
      Plan(*q->scene, q->start, q->goal, q->options.plan, &pool);
  ASSERT_TRUE(r.ok()) << r.status();
  v1::PlanPathResponse embedded = ToProto(*r, q->options);
  for (v1::PlanPathResponse* response : {&served, &embedded}) {
    response->mutable_stats()->clear_map_seconds();
    response->mutable_stats()->clear_select_seconds();
  }
  google::protobuf::util::MessageDifferencer differencer;
  std::string differences;
  differencer.ReportDifferencesToString(&differences);
  EXPECT_TRUE(differencer.Compare(embedded, served)) << differences;

  // Idle, with no client connected: a SIGTERM stops it at once.
  channel.reset();
  const Clock::time_point signalled = Clock::now();
  server.Signal(SIGTERM);
  ExpectExitedZero(&server, std::chrono::seconds(5));
  EXPECT_LT(Clock::now() - signalled, std::chrono::seconds(2));
}

// One request on a new ServerReflectionInfo stream. (gRPC 1.51's reflection
// service does not clear its response between the requests of one stream:
// each answer also repeats the files of the ones before it.)
absl::StatusOr<grpc::reflection::v1alpha::ServerReflectionResponse> Reflect(
    grpc::reflection::v1alpha::ServerReflection::Stub* stub,
    const grpc::reflection::v1alpha::ServerReflectionRequest& request) {
  grpc::ClientContext context;
  context.set_deadline(std::chrono::system_clock::now() + std::chrono::seconds(10));
  auto stream = stub->ServerReflectionInfo(&context);
  grpc::reflection::v1alpha::ServerReflectionResponse response;
  if (!stream->Write(request) || !stream->Read(&response)) {
    return absl::UnavailableError("the reflection stream ended early");
  }
  stream->WritesDone();
  const grpc::Status s = stream->Finish();
  if (!s.ok()) return absl::UnavailableError(StatusText(s));
  return response;
}

TEST(ServerProcess, ReflectionListsPlannerHealthAndReflection) {
  ServerProcess server;
  ASSERT_NO_FATAL_FAILURE(server.Start({"--log-level", "warn"}));
  namespace reflection = grpc::reflection::v1alpha;
  auto stub = reflection::ServerReflection::NewStub(LocalChannel(server.port()));

  reflection::ServerReflectionRequest request;
  request.set_list_services("");
  absl::StatusOr<reflection::ServerReflectionResponse> response =
      Reflect(stub.get(), request);
  ASSERT_TRUE(response.ok()) << response.status();
  std::vector<std::string> services;
  for (const auto& service : response->list_services_response().service()) {
    services.push_back(service.name());
  }
  for (const char* expected : {"parapath.v1.PlannerService", "grpc.health.v1.Health",
                               "grpc.reflection.v1alpha.ServerReflection"}) {
    EXPECT_NE(std::find(services.begin(), services.end(), expected), services.end())
        << expected << " is not listed";
  }

  // The services' files are described, under their include-root names, with
  // their dependencies.
  for (const auto& [symbol, file, methods] :
       {std::tuple{"parapath.v1.PlannerService", "parapath/v1/planner.proto", 10},
        {"grpc.health.v1.Health", "grpc/health/v1/health.proto", 2}}) {
    SCOPED_TRACE(symbol);
    request.set_file_containing_symbol(symbol);
    response = Reflect(stub.get(), request);
    ASSERT_TRUE(response.ok()) << response.status();
    ASSERT_TRUE(response->has_file_descriptor_response())
        << response->error_response().error_message();
    ASSERT_GT(response->file_descriptor_response().file_descriptor_proto_size(), 0);
    google::protobuf::FileDescriptorProto descriptor;
    ASSERT_TRUE(descriptor.ParseFromString(
        response->file_descriptor_response().file_descriptor_proto(0)));
    EXPECT_EQ(descriptor.name(), file);
    ASSERT_EQ(descriptor.service_size(), 1);
    EXPECT_EQ(descriptor.service(0).method_size(), methods);
  }
}

// SIGTERM or SIGINT while a ~2 s PlanPath is in flight: from the signal on,
// the server refuses new calls with UNAVAILABLE, on a new connection and on
// the connection of the call in flight; the call in flight completes OK, and
// the process exits 0 soon after.
void ExpectDrainOn(int signal) {
  ServerProcess server;
  ASSERT_NO_FATAL_FAILURE(
      server.Start({"--metrics-listen", "127.0.0.1:0", "--shutdown-grace-ms", "20000"}));
  std::shared_ptr<grpc::Channel> channel = LocalChannel(server.port());

  // 19,604 edges at 18,000 slices: about 2 s.
  const v1::PlanPathRequest slow_request = GridRequest(70, 18000);
  std::atomic<bool> slow_done{false};
  grpc::Status slow_status;
  v1::PlanPathResponse slow_response;
  std::thread slow([&] {
    slow_status = PlanPathOn(channel, slow_request, &slow_response);
    slow_done = true;
  });
  const bool in_flight =
      WaitFor([&] { return server.Metric("parapath_calls_in_flight") >= 1.0; },
              std::chrono::seconds(5));
  if (!in_flight) {
    slow.join();
    FAIL() << "the slow call never showed in parapath_calls_in_flight";
  }

  server.Signal(signal);
  EXPECT_TRUE(WaitFor([&] { return absl::StrContains(server.output(), "draining"); },
                      std::chrono::seconds(3)))
      << "no drain 3 s after the signal";
  {
    v1::PlanPathResponse response;
    const grpc::Status s = PlanPathOn(LocalChannel(server.port()), EmptyRoomRequest(),
                                      &response, std::chrono::seconds(2));
    EXPECT_EQ(s.error_code(), grpc::StatusCode::UNAVAILABLE) << StatusText(s);
  }
  {
    v1::PlanPathResponse response;
    const grpc::Status s =
        PlanPathOn(channel, EmptyRoomRequest(), &response, std::chrono::seconds(2));
    EXPECT_EQ(s.error_code(), grpc::StatusCode::UNAVAILABLE) << StatusText(s);
  }
  EXPECT_FALSE(slow_done) << "the slow call ended before the drain was checked";

  slow.join();
  EXPECT_TRUE(slow_status.ok()) << StatusText(slow_status);
  EXPECT_EQ(slow_response.status(), v1::PLAN_STATUS_NO_PARABOLIC_PATH);
  EXPECT_EQ(slow_response.stats().theta_slices(), 18000u);
  channel.reset();
  // Exits within 5 s of the call's end. How long the call itself takes after
  // the signal depends on the machine's load (17 s on a loaded CI machine), so
  // it is not timed; a call longer than the grace would fail above.
  ExpectExitedZero(&server, std::chrono::seconds(5));
  EXPECT_TRUE(absl::StrContains(server.final_output(), "stopped")) << server.output();
}

TEST(ServerProcess, SigtermLetsTheCallInFlightCompleteAndExitsZero) {
  ExpectDrainOn(SIGTERM);
}

TEST(ServerProcess, SigintLetsTheCallInFlightCompleteAndExitsZero) {
  ExpectDrainOn(SIGINT);
}

// A call longer than --shutdown-grace-ms is stopped when the grace ends and
// answered UNAVAILABLE (which clients retry; gRPC's own cancel would be
// CANCELLED), its mapping stops, and the process still exits 0 promptly.
TEST(ServerProcess, ShutdownGraceCancelsLongerCalls) {
  ServerProcess server;
  ASSERT_NO_FATAL_FAILURE(
      server.Start({"--metrics-listen", "127.0.0.1:0", "--shutdown-grace-ms", "300",
                    "--log-level", "warn"}));
  std::shared_ptr<grpc::Channel> channel = LocalChannel(server.port());
  grpc::Status status;
  std::thread slow([&] {
    v1::PlanPathResponse response;
    status = PlanPathOn(channel, GridRequest(100, 36000), &response);  // About 8 s.
  });
  const bool in_flight =
      WaitFor([&] { return server.Metric("parapath_calls_in_flight") >= 1.0; },
              std::chrono::seconds(5));
  if (!in_flight) {
    slow.join();
    FAIL() << "the slow call never showed in parapath_calls_in_flight";
  }
  const Clock::time_point signalled = Clock::now();
  server.Signal(SIGTERM);
  slow.join();
  EXPECT_EQ(status.error_code(), grpc::StatusCode::UNAVAILABLE) << StatusText(status);
  EXPECT_TRUE(absl::StrContains(status.error_message(), "shutdown grace"))
      << StatusText(status);
  channel.reset();
  EXPECT_LT(Clock::now() - signalled, std::chrono::seconds(3)) << StatusText(status);
  ExpectExitedZero(&server, std::chrono::seconds(5));
  EXPECT_LT(Clock::now() - signalled, std::chrono::seconds(4));
}

// With --drain-delay-ms, health turns NOT_SERVING at once while calls are
// still served until the delay ends; then they are refused.
TEST(ServerProcess, DrainDelayTurnsHealthNotServingFirst) {
  constexpr auto kDelay = std::chrono::milliseconds(1500);
  ServerProcess server;
  ASSERT_NO_FATAL_FAILURE(server.Start(
      {"--drain-delay-ms", std::to_string(kDelay.count()), "--log-level", "warn"}));
  std::shared_ptr<grpc::Channel> channel = LocalChannel(server.port());
  const Clock::time_point signalled = Clock::now();
  server.Signal(SIGTERM);
  HealthResponse::ServingStatus serving = HealthResponse::SERVING;
  const bool not_serving = WaitFor(
      [&] {
        const grpc::Status s =
            HealthCheck(channel, "parapath.v1.PlannerService", &serving);
        return s.ok() && serving == HealthResponse::NOT_SERVING;
      },
      std::chrono::seconds(1));
  EXPECT_TRUE(not_serving);
  v1::PlanPathResponse response;
  const grpc::Status during = PlanPathOn(channel, EmptyRoomRequest(), &response);
  if (Clock::now() - signalled < kDelay - std::chrono::milliseconds(300)) {
    EXPECT_TRUE(during.ok()) << "refused within the drain delay: " << StatusText(during);
  } else {
    std::printf("machine too slow to check a call within the drain delay\n");
  }
  channel.reset();
  ExpectExitedZero(&server, std::chrono::seconds(5));
  EXPECT_GE(Clock::now() - signalled, kDelay);
}

// With no call in flight, a SIGTERM exits at once even while a client keeps an
// idle connection open. (This once waited for every connection to ack the PING
// of gRPC's graceful GOAWAY, up to --shutdown-grace-ms: the server now drains
// its calls itself and then stops gRPC at once.)
TEST(ServerProcess, SigtermWithAnIdleConnectionExitsPromptly) {
  ServerProcess server;
  ASSERT_NO_FATAL_FAILURE(server.Start({"--log-level", "warn"}));
  std::shared_ptr<grpc::Channel> channel = LocalChannel(server.port());
  v1::PlanPathResponse response;
  const grpc::Status s = PlanPathOn(channel, EmptyRoomRequest(), &response);
  ASSERT_TRUE(s.ok()) << StatusText(s);
  const Clock::time_point signalled = Clock::now();
  server.Signal(SIGTERM);
  ExpectExitedZero(&server, std::chrono::seconds(12));
  EXPECT_LT(Clock::now() - signalled, std::chrono::seconds(2));
}

// Calls that reach the server while it drains are refused with UNAVAILABLE
// (which clients may retry), never CANCELLED: a slow call keeps the drain open
// while four clients, two of them on new connections each time, call across
// the signal. (DrainsUnderLoadEndEveryCallOkOrUnavailable below also covers
// the very end, when the process exits.)
TEST(ServerProcess, CallsDuringTheDrainAreUnavailableNotCancelled) {
  for (int round = 0; round < 3; ++round) {
    SCOPED_TRACE(absl::StrCat("round ", round));
    ServerProcess server;
    ASSERT_NO_FATAL_FAILURE(
        server.Start({"--log-level", "warn", "--metrics-listen", "127.0.0.1:0",
                      "--shutdown-grace-ms", "20000"}));
    std::shared_ptr<grpc::Channel> slow_channel = LocalChannel(server.port());
    grpc::Status slow_status;
    v1::PlanPathResponse slow_response;
    std::thread slow([&] {
      // About 1 s (see GridRequest).
      slow_status = PlanPathOn(slow_channel, GridRequest(70, 9000), &slow_response);
    });
    ASSERT_TRUE(WaitFor([&] { return server.Metric("parapath_calls_in_flight") >= 1.0; },
                        std::chrono::seconds(5)));
    std::atomic<bool> stop{false};
    std::mutex mu;
    std::map<grpc::StatusCode, int> codes;  // GUARDED_BY(mu)
    std::vector<std::thread> clients;
    for (int c = 0; c < 4; ++c) {
      clients.emplace_back([&, c] {
        std::shared_ptr<grpc::Channel> channel = LocalChannel(server.port());
        while (!stop) {
          if (c % 2 == 0) channel = LocalChannel(server.port());  // A new connection.
          v1::PlanPathResponse response;
          const grpc::Status s =
              PlanPathOn(channel, EmptyRoomRequest(), &response, std::chrono::seconds(2));
          std::lock_guard<std::mutex> lock(mu);
          ++codes[s.error_code()];
        }
      });
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
    server.Signal(SIGTERM);
    std::this_thread::sleep_for(std::chrono::milliseconds(200));
    stop = true;
    for (std::thread& client : clients) client.join();
    const bool slow_still_running = server.Metric("parapath_calls_in_flight") >= 1.0;
    slow.join();
    EXPECT_TRUE(slow_status.ok()) << StatusText(slow_status);
    ExpectExitedZero(&server, std::chrono::seconds(10));
    if (!slow_still_running) {
      // The machine was too slow for the drain to outlast the clients; the
      // round proves nothing either way.
      continue;
    }
    std::lock_guard<std::mutex> lock(mu);
    EXPECT_GT(codes[grpc::StatusCode::OK], 0);
    EXPECT_GT(codes[grpc::StatusCode::UNAVAILABLE], 0);
    for (const auto& [code, count] : codes) {
      EXPECT_TRUE(code == grpc::StatusCode::OK || code == grpc::StatusCode::UNAVAILABLE)
          << count << " calls ended with code " << code;
    }
  }
}

// ---- SIGTERM under load ----

// One call thread, a ~1 s PlanPath running on it and 16 more calls of every
// streaming and unary kind admitted behind it (queued: parapath_calls_in_flight
// counts them). SIGTERM then: every one of the 17 accepted calls completes OK
// and whole, calls made after the signal are UNAVAILABLE (the first few may
// still be accepted before the signal is handled; those complete OK too), and
// the process exits 0.
TEST(ServerProcess, SigtermDuringLoadCompletesEveryAcceptedCall) {
  ServerProcess server;
  ASSERT_NO_FATAL_FAILURE(
      server.Start({"--log-level", "warn", "--metrics-listen", "127.0.0.1:0",
                    "--call-threads", "1", "--shutdown-grace-ms", "60000"}));
  std::shared_ptr<grpc::Channel> channel = LocalChannel(server.port());
  auto stub = v1::PlannerService::NewStub(channel);
  constexpr auto kTimeout = std::chrono::seconds(60);

  std::atomic<bool> blocker_done{false};
  grpc::Status blocker_status;
  std::thread blocker([&] {
    v1::PlanPathResponse response;
    blocker_status = PlanPathOn(channel, GridRequest(70, 9000), &response, kTimeout);
    blocker_done = true;
  });
  ASSERT_TRUE(WaitFor([&] { return server.Metric("parapath_calls_in_flight") >= 1.0; },
                      std::chrono::seconds(5)));

  // 1,604 edges at 3,600 slices: tens of milliseconds a query.
  const v1::PlanPathRequest request = GridRequest(20, 3600);
  v1::PlanBatchRequest batch;
  *batch.mutable_scene() = request.scene();
  *batch.mutable_options() = request.options();
  for (int i = 0; i < 3; ++i) {
    v1::Query* q = batch.add_queries();
    *q->mutable_start() = request.start();
    *q->mutable_goal() = request.goal();
  }
  constexpr int kQueued = 16;
  std::vector<grpc::Status> statuses(kQueued);
  std::vector<std::string> problems(kQueued);  // Incomplete answers.
  std::vector<std::thread> calls;
  for (int i = 0; i < kQueued; ++i) {
    calls.emplace_back([&, i] {
      grpc::ClientContext context;
      context.set_deadline(std::chrono::system_clock::now() + kTimeout);
      if (i % 4 < 2) {
        v1::PlanPathResponse response;
        statuses[i] = stub->PlanPath(&context, request, &response);
        if (statuses[i].ok() && response.stats().theta_slices() != 3600) {
          problems[i] = "PlanPath answered without its stats";
        }
      } else if (i % 4 == 2) {
        auto reader = stub->StreamCps(&context, ToStreamCpsRequest(request));
        v1::StreamCpsResponse chunk;
        uint32_t slices_done = 0;
        while (reader->Read(&chunk)) slices_done = chunk.slices_done();
        statuses[i] = reader->Finish();
        if (statuses[i].ok() && slices_done != 3600) {
          problems[i] = absl::StrCat("StreamCps ended at slice ", slices_done);
        }
      } else {
        auto reader = stub->PlanBatch(&context, batch);
        v1::PlanBatchResponse response;
        int answers = 0;
        while (reader->Read(&response)) ++answers;
        statuses[i] = reader->Finish();
        if (statuses[i].ok() && answers != 3) {
          problems[i] = absl::StrCat("PlanBatch gave ", answers, " answers of 3");
        }
      }
    });
  }
  const bool all_admitted =
      WaitFor([&] { return server.Metric("parapath_calls_in_flight") >= 1.0 + kQueued; },
              std::chrono::seconds(5));
  const bool blocker_running = !blocker_done;
  server.Signal(SIGTERM);

  // Calls after the signal, on new connections and on the loaded one, one
  // every 10 ms, each on its own thread: one that the server accepted before
  // it handled the signal waits behind the queue and must complete OK.
  constexpr int kAfter = 20;
  std::vector<grpc::StatusCode> after(kAfter, grpc::StatusCode::UNKNOWN);
  std::vector<std::thread> probes;
  for (int i = 0; i < kAfter; ++i) {
    probes.emplace_back([&, i] {
      v1::PlanPathResponse response;
      after[i] = PlanPathOn(i % 2 == 0 ? LocalChannel(server.port()) : channel,
                            EmptyRoomRequest(), &response, kTimeout)
                     .error_code();
    });
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  const bool drain_outlasted_probes = server.Metric("parapath_calls_in_flight") >= 1.0;
  for (std::thread& call : calls) call.join();
  for (std::thread& probe : probes) probe.join();
  blocker.join();
  ASSERT_TRUE(all_admitted) << "the queued calls never all showed as in flight";
  ASSERT_TRUE(blocker_running) << "the blocking call ended before the signal";
  EXPECT_TRUE(blocker_status.ok()) << StatusText(blocker_status);
  for (int i = 0; i < kQueued; ++i) {
    SCOPED_TRACE(absl::StrCat("accepted call ", i));
    EXPECT_TRUE(statuses[i].ok()) << StatusText(statuses[i]);
    EXPECT_TRUE(problems[i].empty()) << problems[i];
  }
  if (drain_outlasted_probes) {
    for (int i = 0; i < kAfter; ++i) {
      SCOPED_TRACE(absl::StrCat("call ", i, " after the signal"));
      EXPECT_TRUE(after[i] == grpc::StatusCode::OK ||
                  after[i] == grpc::StatusCode::UNAVAILABLE)
          << "code " << after[i];
      // From 100 ms after the signal on, the drain has surely begun.
      if (i >= kAfter / 2) {
        EXPECT_EQ(after[i], grpc::StatusCode::UNAVAILABLE);
      }
    }
  } else {
    std::printf("machine too slow: the drain ended before the calls after the signal\n");
  }
  channel.reset();
  ExpectExitedZero(&server, std::chrono::seconds(10));
}

// ---- Drains under load, counted ----

// What the callers of DrainsUnderLoadEndEveryCallOkOrUnavailable saw.
struct CallCounts {
  std::mutex mu;
  std::map<grpc::StatusCode, int> codes;  // GUARDED_BY(mu)
  int refused = 0;     // GUARDED_BY(mu): UNAVAILABLE from the draining service.
  std::string others;  // GUARDED_BY(mu): the first few codes that are neither.
};

// One caller: calls in a loop until `exited`, on a new connection for every
// call when `fresh_connections`, and counts every call's status. `kind` 0 is
// PlanPath, 1 StreamCps, 2 PlanBatch.
void CallUntilExited(int port, int kind, bool fresh_connections,
                     const v1::PlanPathRequest& request, const std::atomic<bool>& exited,
                     std::atomic<int>* ok_calls, CallCounts* counts) {
  v1::PlanBatchRequest batch;
  *batch.mutable_scene() = request.scene();
  *batch.mutable_options() = request.options();
  for (int i = 0; i < 2; ++i) {
    v1::Query* q = batch.add_queries();
    *q->mutable_start() = request.start();
    *q->mutable_goal() = request.goal();
  }
  std::shared_ptr<grpc::Channel> channel = LocalChannel(port);
  while (!exited) {
    if (fresh_connections) channel = LocalChannel(port);
    auto stub = v1::PlannerService::NewStub(channel);
    grpc::ClientContext context;
    context.set_deadline(std::chrono::system_clock::now() + std::chrono::seconds(30));
    grpc::Status s;
    if (kind == 0) {
      v1::PlanPathResponse response;
      s = stub->PlanPath(&context, request, &response);
    } else if (kind == 1) {
      auto reader = stub->StreamCps(&context, ToStreamCpsRequest(request));
      v1::StreamCpsResponse chunk;
      while (reader->Read(&chunk)) {
      }
      s = reader->Finish();
    } else {
      auto reader = stub->PlanBatch(&context, batch);
      v1::PlanBatchResponse response;
      while (reader->Read(&response)) {
      }
      s = reader->Finish();
    }
    if (s.ok()) ++*ok_calls;
    std::lock_guard<std::mutex> lock(counts->mu);
    ++counts->codes[s.error_code()];
    if (s.error_code() == grpc::StatusCode::UNAVAILABLE &&
        absl::StrContains(s.error_message(), "shutting down")) {
      ++counts->refused;
    }
    if (!s.ok() && s.error_code() != grpc::StatusCode::UNAVAILABLE &&
        counts->others.size() < 2000) {
      absl::StrAppend(&counts->others, "\n  ", StatusText(s));
    }
  }
}

// The lines of a server's log that record a call that ended OK.
int LoggedOkCalls(const std::string& log) {
  int n = 0;
  for (size_t at = log.find(" status=OK "); at != std::string::npos;
       at = log.find(" status=OK ", at + 1)) {
    ++n;
  }
  return n;
}

// 20 drains of a parapath_server process (no drain delay, the default 10 s
// grace) under 8 callers that keep calling across the SIGTERM until the
// process has exited: 5 PlanPath callers (2 of them on a new connection for
// every call), 2 StreamCps and 1 PlanBatch, on a small scene (a few ms a
// call). Every call must end OK or UNAVAILABLE (what a retrying client or
// balancer retries), none CANCELLED or anything else; every call the server
// logged as OK must have reached its caller as OK; and every drain exits 0.
// The signal goes once 40 calls of the round were answered, so that calls
// are running and queued at that moment. (gRPC 1.51's Server::Shutdown
// answered 2-11 calls of most drains CANCELLED.)
TEST(ServerProcess, DrainsUnderLoadEndEveryCallOkOrUnavailable) {
  constexpr int kRounds = 20;
  constexpr int kCallers = 8;
  const v1::PlanPathRequest request = GridRequest(10, 720);  // 404 edges.
  std::map<grpc::StatusCode, int> total;
  int total_refused = 0;
  std::vector<int> exit_codes;
  for (int round = 0; round < kRounds; ++round) {
    SCOPED_TRACE(absl::StrCat("drain ", round));
    ServerProcess server;
    ASSERT_NO_FATAL_FAILURE(server.Start({"--log-level", "info"}));
    std::atomic<bool> exited{false};
    std::atomic<int> ok_calls{0};
    CallCounts counts;
    std::vector<std::thread> callers;
    for (int c = 0; c < kCallers; ++c) {
      const int kind = c < 5 ? 0 : c < 7 ? 1 : 2;
      callers.emplace_back(CallUntilExited, server.port(), kind, c < 2,
                           std::cref(request), std::cref(exited), &ok_calls, &counts);
    }
    const bool loaded = WaitFor([&] { return ok_calls >= 40; }, std::chrono::seconds(20));
    server.Signal(SIGTERM);
    const std::optional<int> status = server.WaitExit(std::chrono::seconds(30));
    exited = true;
    for (std::thread& caller : callers) caller.join();
    ASSERT_TRUE(loaded) << "fewer than 40 calls answered in 20 s";
    ASSERT_TRUE(status.has_value()) << "still running 30 s after SIGTERM";
    ASSERT_TRUE(WIFEXITED(*status)) << "status " << *status;
    exit_codes.push_back(WEXITSTATUS(*status));
    EXPECT_EQ(WEXITSTATUS(*status), 0);
    std::lock_guard<std::mutex> lock(counts.mu);
    EXPECT_TRUE(counts.others.empty())
        << "calls ended neither OK nor UNAVAILABLE:" << counts.others;
    EXPECT_EQ(counts.codes[grpc::StatusCode::OK], LoggedOkCalls(server.final_output()))
        << "calls the server answered OK did not reach their callers as OK";
    for (const auto& [code, count] : counts.codes) total[code] += count;
    total_refused += counts.refused;
  }
  std::string text;
  for (const auto& [code, count] : total)
    absl::StrAppend(&text, " code ", code, ": ", count, ";");
  std::printf(
      "%d drains under %d callers:%s (UNAVAILABLE: %d refused by the draining server, "
      "the rest refused connections after the exit); exit codes %s\n",
      kRounds, kCallers, text.c_str(), total_refused,
      absl::StrJoin(exit_codes, ",").c_str());
  EXPECT_EQ(total[grpc::StatusCode::CANCELLED], 0);
}

// ---- Security: TLS, tokens and start-up errors ----

// Runs `program` `flags`... to its exit (it must exit within 10 s); returns
// its exit status and its stdout and stderr together.
std::pair<int, std::string> RunProgramToExit(const std::string& program,
                                             std::vector<std::string> flags) {
  flags.insert(flags.begin(), program);
  std::vector<char*> argv;
  for (std::string& arg : flags) argv.push_back(arg.data());
  argv.push_back(nullptr);
  int out[2];
  if (pipe2(out, O_CLOEXEC) != 0) return {-1, "pipe failed"};
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_adddup2(&actions, out[1], STDOUT_FILENO);
  posix_spawn_file_actions_adddup2(&actions, out[1], STDERR_FILENO);
  pid_t pid = -1;
  const int spawned = posix_spawn(&pid, argv[0], &actions, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  close(out[1]);
  if (spawned != 0) {
    close(out[0]);
    return {-1, "posix_spawn failed"};
  }
  std::string output;
  const Clock::time_point give_up = Clock::now() + std::chrono::seconds(10);
  char buffer[4096];
  for (;;) {
    pollfd p{out[0], POLLIN, 0};
    if (Clock::now() > give_up) {
      kill(pid, SIGKILL);
      output += "\n(killed: still running after 10 s)";
      break;
    }
    if (poll(&p, 1, 100) <= 0) continue;
    const ssize_t n = read(out[0], buffer, sizeof(buffer));
    if (n <= 0) break;
    output.append(buffer, static_cast<size_t>(n));
  }
  close(out[0]);
  int status = 0;
  waitpid(pid, &status, 0);
  return {status, output};
}

// PARAPATH_SERVER `flags`... to its exit.
std::pair<int, std::string> RunToExit(std::vector<std::string> flags) {
  return RunProgramToExit(PARAPATH_SERVER, std::move(flags));
}

// A second server on a port that one already serves, and --listen without a
// port, stop the start-up with a message naming the address and a non-zero
// exit code: 1 for an address it cannot listen on, 2 for one that is not
// HOST:PORT. (gRPC's default SO_REUSEPORT once let the second server share
// the port and half its calls, and "127.0.0.1" meant port 443.)
TEST(ServerProcess, BusyPortOrNoPortStopsTheStartNamingTheAddress) {
  ServerProcess first;
  ASSERT_NO_FATAL_FAILURE(first.Start({"--log-level", "warn"}));
  const std::string busy = absl::StrCat("127.0.0.1:", first.port());
  {
    const auto [status, output] = RunToExit({"--listen", busy, "--log-level", "warn"});
    ASSERT_TRUE(WIFEXITED(status)) << "status " << status << ":\n" << output;
    EXPECT_EQ(WEXITSTATUS(status), 1) << output;
    EXPECT_TRUE(absl::StrContains(
        output, "--listen " + busy + ": cannot listen there: Address already in use"))
        << output;
    EXPECT_FALSE(absl::StrContains(output, "listening on")) << output;
  }
  v1::PlanPathResponse response;
  const grpc::Status s =
      PlanPathOn(LocalChannel(first.port()), EmptyRoomRequest(), &response);
  EXPECT_TRUE(s.ok()) << "the first server stopped serving: " << StatusText(s);

  for (const auto& [address, why] :
       {std::pair<std::string, std::string>{"127.0.0.1", "no port"},
        {"localhost:", "the port is empty"},
        {"::1:50051", "an IPv6 host needs brackets"},
        {"[::1]", "no port"},
        {"127.0.0.1:65536", "the port \"65536\" is not a number from 0 to 65535"},
        {":50051", "no host"}}) {
    SCOPED_TRACE(address);
    const auto [status, output] = RunToExit({"--listen", address});
    ASSERT_TRUE(WIFEXITED(status)) << "status " << status << ":\n" << output;
    EXPECT_EQ(WEXITSTATUS(status), 2) << output;
    EXPECT_TRUE(absl::StrContains(output, "--listen " + address + ": " + why)) << output;
  }
}

// ---- What an operator sees: --version, parapath_build_info, the start-up
// log, flag errors ----

// The "(commit C, T build)" version line of a binary, as --version prints it.
const std::regex kVersionLine(
    R"((parapath_server|parapath_health_probe) (\d+\.\d+\.\d+) \(commit ([0-9a-f]{12}|unknown), (\w+) build\)\n)");

TEST(ServerProcess, VersionOfEveryBinaryAndTheBuildInfoMetricAgree) {
  std::string versions[2];
  int i = 0;
  for (const std::string program : {PARAPATH_SERVER, PARAPATH_HEALTH_PROBE}) {
    SCOPED_TRACE(program);
    const auto [status, output] = RunProgramToExit(program, {"--version"});
    ASSERT_TRUE(WIFEXITED(status)) << output;
    EXPECT_EQ(WEXITSTATUS(status), 0) << output;
    std::smatch m;
    ASSERT_TRUE(std::regex_match(output, m, kVersionLine)) << output;
    EXPECT_EQ(m[2].str(), PARAPATH_VERSION);
    EXPECT_EQ(m[4].str(), PARAPATH_BUILD_TYPE);
    versions[i++] = output.substr(output.find(' '));  // Without the program name.
  }
  EXPECT_EQ(versions[0], versions[1]);

  ServerProcess server;
  ASSERT_NO_FATAL_FAILURE(server.Start({"--metrics-listen", "127.0.0.1:0"}));
  absl::StatusOr<std::string> text = HttpGet(server.metrics_port(), "/metrics");
  ASSERT_TRUE(text.ok()) << text.status();
  std::smatch m;
  const std::string version_text = versions[0];
  ASSERT_TRUE(std::regex_search(
      version_text, m, std::regex(R"(^ (\S+) \(commit ([^,]+), (\w+) build\))")));
  const std::string series =
      absl::StrCat("parapath_build_info{version=\"", m[1].str(), "\",commit=\"",
                   m[2].str(), "\",build_type=\"", m[3].str(), "\"}");
  EXPECT_EQ(MetricValue(*text, series), 1.0) << series << " in\n" << *text;
}

// The start-up log names the real thread counts (not "0" for all cores) and
// the address the server listens on, as HOST:PORT like its stdout line.
TEST(ServerProcess, StartupLogNamesTheAddressAndTheRealThreadCounts) {
  {
    ServerProcess server;
    ASSERT_NO_FATAL_FAILURE(server.Start({"--call-threads", "3"}));  // --threads 2.
    const std::string line = absl::StrCat("serving on 127.0.0.1:", server.port(),
                                          " with 2 mapper threads and 3 call threads");
    // (The log line follows the "listening on" line that Start waits for.)
    EXPECT_TRUE(WaitFor([&] { return absl::StrContains(server.output(), line); },
                        std::chrono::seconds(5)))
        << server.output();
  }
  ServerProcess server;
  ASSERT_NO_FATAL_FAILURE(server.Start({"--threads", "0", "--call-threads", "0"}));
  const int cores = ThreadPool::HardwareThreads();
  const std::string line =
      absl::StrCat("serving on 127.0.0.1:", server.port(), " with ", cores,
                   " mapper threads and ", 2 * cores, " call threads");
  EXPECT_TRUE(WaitFor([&] { return absl::StrContains(server.output(), line); },
                      std::chrono::seconds(5)))
      << server.output();
}

// A flag value out of range is a plain message naming the flag and the
// range, and exit code 2, as documented in --help.
TEST(ServerProcess, BadFlagValuesExitTwoWithAPlainMessage) {
  for (const auto& [flags, message] :
       {std::pair<std::vector<std::string>, std::string>{
            {"--threads", "-1"}, "--threads: -1 is not a whole number from 0 to 1024"},
        {{"--threads", "many"}, "--threads: many is not a whole number from 0 to 1024"},
        {{"--call-threads", "-2"}, "--call-threads: -2 is not a whole number from 0"},
        {{"--max-edges", "-5"}, "--max-edges: -5 is not a whole number from 3"},
        {{"--shutdown-grace-ms", "-1"}, "--shutdown-grace-ms: -1 is not a whole number"},
        {{"--no-such-flag"}, "--no-such-flag"}}) {
    SCOPED_TRACE(flags[0]);
    const auto [status, output] = RunToExit(flags);
    ASSERT_TRUE(WIFEXITED(status)) << output;
    EXPECT_EQ(WEXITSTATUS(status), 2) << output;
    EXPECT_TRUE(absl::StrContains(output, message)) << output;
    EXPECT_LT(output.size(), 200u) << "not a plain message: " << output;
  }
  const auto [status, output] = RunToExit({"--help"});
  EXPECT_EQ(WEXITSTATUS(status), 0);
  EXPECT_TRUE(absl::StrContains(output, "Exit codes: 0 stopped by SIGTERM")) << output;
}

class ServerProcessSecurity : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    absl::StatusOr<integration::TestCertificates> made =
        integration::TestCertificates::Make();
    if (made.ok()) {
      certs_ = new integration::TestCertificates(*std::move(made));
    } else {
      error_ = new std::string(made.status().ToString());
    }
  }
  static void TearDownTestSuite() {
    delete certs_;
    certs_ = nullptr;
    delete error_;
    error_ = nullptr;
  }
  void SetUp() override {
    ASSERT_NE(certs_, nullptr) << "making the test certificates failed: "
                               << (error_ != nullptr ? *error_ : "");
  }

  static std::shared_ptr<grpc::Channel> TlsChannel(int port) {
    grpc::SslCredentialsOptions options;
    options.pem_root_certs = certs_->Read("ca.pem");
    return grpc::CreateChannel(absl::StrCat("127.0.0.1:", port),
                               grpc::SslCredentials(options));
  }

  static integration::TestCertificates* certs_;
  static std::string* error_;
};

integration::TestCertificates* ServerProcessSecurity::certs_ = nullptr;
std::string* ServerProcessSecurity::error_ = nullptr;

constexpr char kProcessToken[] = "process-token-0123456789abcdef";

// Over TLS with a token file: Planner calls need the token; health and
// reflection answer without one (docs/security.md); parapath_health_probe
// checks health over TLS. The log says what is on.
TEST_F(ServerProcessSecurity, TlsWithATokenKeepsHealthAndReflectionOpen) {
  ServerProcess server;
  ASSERT_NO_FATAL_FAILURE(server.Start(
      {"--tls-cert", certs_->Path("server.pem"), "--tls-key", certs_->Path("server.key"),
       "--auth-token-file", certs_->Write("process-tokens", kProcessToken)}));
  std::shared_ptr<grpc::Channel> channel = TlsChannel(server.port());
  EXPECT_TRUE(WaitFor(
      [&] {
        return absl::StrContains(server.output(),
                                 "transport TLS; Planner calls need a bearer token");
      },
      std::chrono::seconds(5)))
      << server.output();

  auto stub = v1::PlannerService::NewStub(channel);
  {
    grpc::ClientContext context;
    context.set_deadline(std::chrono::system_clock::now() + std::chrono::seconds(10));
    v1::PlanPathResponse response;
    const grpc::Status s = stub->PlanPath(&context, EmptyRoomRequest(), &response);
    EXPECT_EQ(s.error_code(), grpc::StatusCode::UNAUTHENTICATED) << StatusText(s);
  }
  {
    grpc::ClientContext context;
    context.set_deadline(std::chrono::system_clock::now() + std::chrono::seconds(10));
    context.AddMetadata("authorization", absl::StrCat("Bearer ", kProcessToken));
    v1::PlanPathResponse response;
    const grpc::Status s = stub->PlanPath(&context, EmptyRoomRequest(), &response);
    ASSERT_TRUE(s.ok()) << StatusText(s);
    EXPECT_EQ(response.status(), v1::PLAN_STATUS_FOUND);
  }
  HealthResponse::ServingStatus serving = HealthResponse::UNKNOWN;
  const grpc::Status health =
      HealthCheck(channel, "parapath.v1.PlannerService", &serving);
  ASSERT_TRUE(health.ok()) << StatusText(health);
  EXPECT_EQ(serving, HealthResponse::SERVING);

  namespace reflection = grpc::reflection::v1alpha;
  auto reflect = reflection::ServerReflection::NewStub(channel);
  reflection::ServerReflectionRequest request;
  request.set_list_services("");
  absl::StatusOr<reflection::ServerReflectionResponse> listed =
      Reflect(reflect.get(), request);
  ASSERT_TRUE(listed.ok()) << listed.status();
  EXPECT_GT(listed->list_services_response().service_size(), 0);

  // parapath_health_probe over TLS (it has no token flag: health needs none).
  const std::string probe =
      absl::StrCat(PARAPATH_HEALTH_PROBE, " --addr 127.0.0.1:", server.port());
  EXPECT_EQ(
      std::system(
          (probe + " --tls-ca " + certs_->Path("ca.pem") + " >/dev/null 2>&1").c_str()),
      0);
  EXPECT_NE(std::system((probe + " >/dev/null 2>&1").c_str()), 0)
      << "a plaintext probe was answered by a TLS server";
  server.Signal(SIGTERM);
  ExpectExitedZero(&server, std::chrono::seconds(10));
}

TEST_F(ServerProcessSecurity, UnreadableOrBadFilesStopTheStartNamingTheFlag) {
  const std::string missing = certs_->Path("missing.pem");
  const std::string cert = certs_->Path("server.pem");
  const std::string key = certs_->Path("server.key");
  struct Case {
    std::vector<std::string> flags;
    std::string expected;  // The line on stderr.
  };
  const std::vector<Case> cases = {
      {{"--tls-cert", missing, "--tls-key", key},
       absl::StrCat("--tls-cert ", missing, ": cannot read")},
      {{"--tls-cert", cert, "--tls-key", missing},
       absl::StrCat("--tls-key ", missing, ": cannot read")},
      {{"--tls-cert", cert, "--tls-key", certs_->Path("client.key")},
       "--tls-key " + certs_->Path("client.key") + ": does not match"},
      {{"--tls-cert", cert, "--tls-key", key, "--tls-client-ca", missing},
       absl::StrCat("--tls-client-ca ", missing, ": cannot read")},
      {{"--tls-cert", cert}, "--tls-cert needs --tls-key"},
      {{"--auth-token-file", missing}, absl::StrCat("--auth-token-file ", missing)},
      {{"--auth-token-file", certs_->dir()}, "--auth-token-file " + certs_->dir()},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(absl::StrJoin(c.flags, " "));
    std::vector<std::string> flags = {"--listen", "127.0.0.1:0"};
    flags.insert(flags.end(), c.flags.begin(), c.flags.end());
    const auto [status, output] = RunToExit(flags);
    ASSERT_TRUE(WIFEXITED(status)) << output;
    EXPECT_EQ(WEXITSTATUS(status), 2) << output;
    EXPECT_TRUE(absl::StrContains(output, "parapath_server: " + c.expected)) << output;
    EXPECT_FALSE(absl::StrContains(output, "listening on")) << output;
  }
}

}  // namespace
}  // namespace parapath
