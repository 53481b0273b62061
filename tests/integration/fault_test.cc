// Faults against a real PlannerServer in-process on 127.0.0.1:0: clients
// whose connection drops in the middle of a stream, calls cancelled while
// they map (or while they wait for a call thread), and a storm of calls with
// short deadlines. After each fault the server must have stopped the work the
// fault orphaned (its gauges go idle and the process stops using CPU), count
// the call as it ended, and serve the next call as before.
//
// A dropped connection is made real with a TCP proxy in this file between the
// client and the server: Cut() closes its sockets at once, as a client that
// crashes or loses its network does, without any gRPC cancel reaching the
// server.
//
// service_test.cc already covers a cancelled StreamCps and single calls past
// their deadline; server_process_test.cc covers SIGTERM under load.

#include <netinet/in.h>
#include <poll.h>
#include <sys/resource.h>
#include <sys/socket.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstdio>
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <utility>
#include <vector>

#include "absl/strings/str_cat.h"
#include "grpcpp/grpcpp.h"
#include "gtest/gtest.h"
#include "parapath/v1/planner.grpc.pb.h"
#include "proto/convert.h"
#include "server/server.h"
#include "tests/integration/server_test_util.h"

namespace parapath {
namespace {

using integration::GridRequest;
using integration::HealthCheck;
using integration::HttpGet;
using integration::LocalChannel;
using integration::MetricValue;
using integration::StatusText;
using integration::WaitFor;
using HealthResponse = grpc::health::v1::HealthCheckResponse;
using Clock = std::chrono::steady_clock;

// CPU time used by this process (every thread: the server's pools included).
double ProcessCpuSeconds() {
  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  auto seconds = [](const timeval& t) { return t.tv_sec + t.tv_usec * 1e-6; };
  return seconds(usage.ru_utime) + seconds(usage.ru_stime);
}

// A TCP proxy on 127.0.0.1 (any free port) to 127.0.0.1:target_port, with a
// thread per connection. Cut() closes every connection at once (with a
// reset) and refuses new ones. Counts the bytes sent from the server to the
// client.
class TcpProxy {
 public:
  explicit TcpProxy(int target_port) : target_port_(target_port) {
    listen_fd_ = socket(AF_INET, SOCK_STREAM, 0);
    sockaddr_in address{};
    address.sin_family = AF_INET;
    address.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    address.sin_port = 0;
    if (bind(listen_fd_, reinterpret_cast<sockaddr*>(&address), sizeof(address)) != 0 ||
        listen(listen_fd_, 16) != 0) {
      return;
    }
    socklen_t length = sizeof(address);
    getsockname(listen_fd_, reinterpret_cast<sockaddr*>(&address), &length);
    port_ = ntohs(address.sin_port);
    acceptor_ = std::thread([this] { AcceptLoop(); });
  }

  ~TcpProxy() {
    Cut();
    stop_ = true;
    if (acceptor_.joinable()) acceptor_.join();
    std::vector<std::thread> pumps;
    {
      std::lock_guard<std::mutex> lock(mu_);
      pumps.swap(pumps_);
    }
    for (std::thread& t : pumps) t.join();
    close(listen_fd_);
  }

  TcpProxy(const TcpProxy&) = delete;
  TcpProxy& operator=(const TcpProxy&) = delete;

  [[nodiscard]] int port() const { return port_; }
  [[nodiscard]] size_t downstream_bytes() const { return downstream_.load(); }

  // Resets every connection and refuses new ones.
  void Cut() {
    cut_ = true;
    std::lock_guard<std::mutex> lock(mu_);
    for (const int fd : open_fds_) {
      linger reset{1, 0};  // Close with RST, as a crashed peer's kernel does.
      setsockopt(fd, SOL_SOCKET, SO_LINGER, &reset, sizeof(reset));
      shutdown(fd, SHUT_RDWR);
    }
  }

 private:
  void AcceptLoop() {
    while (!stop_) {
      pollfd p{listen_fd_, POLLIN, 0};
      if (poll(&p, 1, 20) <= 0) continue;
      const int client = accept(listen_fd_, nullptr, nullptr);
      if (client < 0) continue;
      if (cut_) {
        close(client);
        continue;
      }
      const int server = socket(AF_INET, SOCK_STREAM, 0);
      sockaddr_in address{};
      address.sin_family = AF_INET;
      address.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
      address.sin_port = htons(static_cast<uint16_t>(target_port_));
      if (connect(server, reinterpret_cast<sockaddr*>(&address), sizeof(address)) != 0) {
        close(client);
        close(server);
        continue;
      }
      std::lock_guard<std::mutex> lock(mu_);
      open_fds_.push_back(client);
      open_fds_.push_back(server);
      pumps_.emplace_back([this, client, server] { Pump(client, server); });
    }
  }

  // Copies bytes both ways until either side closes or Cut().
  void Pump(int client, int server) {
    char buffer[16384];
    bool open = true;
    while (open && !cut_) {
      pollfd p[2] = {{client, POLLIN, 0}, {server, POLLIN, 0}};
      if (poll(p, 2, 20) <= 0) continue;
      for (int i = 0; i < 2 && open; ++i) {
        if ((p[i].revents & (POLLIN | POLLHUP | POLLERR)) == 0) continue;
        const int from = i == 0 ? client : server;
        const int to = i == 0 ? server : client;
        const ssize_t n = read(from, buffer, sizeof(buffer));
        if (n <= 0) {
          open = false;
          break;
        }
        ssize_t sent = 0;
        while (sent < n) {
          const ssize_t m = send(to, buffer + sent, n - sent, MSG_NOSIGNAL);
          if (m <= 0) {
            open = false;
            break;
          }
          sent += m;
        }
        if (i == 1) downstream_ += static_cast<size_t>(n);
      }
    }
    std::lock_guard<std::mutex> lock(mu_);
    for (const int fd : {client, server}) {
      open_fds_.erase(std::remove(open_fds_.begin(), open_fds_.end(), fd),
                      open_fds_.end());
      close(fd);
    }
  }

  const int target_port_;
  int listen_fd_ = -1;
  int port_ = 0;
  std::atomic<bool> stop_{false};
  std::atomic<bool> cut_{false};
  std::atomic<size_t> downstream_{0};
  std::thread acceptor_;
  std::mutex mu_;
  std::vector<int> open_fds_;       // GUARDED_BY(mu_)
  std::vector<std::thread> pumps_;  // GUARDED_BY(mu_)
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

// A batch of `queries` copies of `request`'s query on its scene.
v1::PlanBatchRequest BatchOf(const v1::PlanPathRequest& request, int queries) {
  v1::PlanBatchRequest batch;
  *batch.mutable_scene() = request.scene();
  *batch.mutable_options() = request.options();
  for (int i = 0; i < queries; ++i) {
    v1::Query* q = batch.add_queries();
    *q->mutable_start() = request.start();
    *q->mutable_goal() = request.goal();
  }
  return batch;
}

class FaultTest : public ::testing::Test {
 protected:
  void StartServer(int call_threads = 4) {
    ServerConfig config;
    config.listen = "127.0.0.1:0";
    config.threads = 2;
    config.call_threads = call_threads;
    config.metrics_listen = "127.0.0.1:0";
    config.shutdown_grace = std::chrono::milliseconds(2000);
    absl::StatusOr<std::unique_ptr<PlannerServer>> server = PlannerServer::Start(config);
    ASSERT_TRUE(server.ok()) << server.status();
    server_ = *std::move(server);
    channel_ = LocalChannel(server_->port());
    stub_ = v1::PlannerService::NewStub(channel_);
  }

  std::string Scrape() const {
    absl::StatusOr<std::string> text = HttpGet(server_->metrics_port(), "/metrics");
    return text.ok() ? *text : std::string();
  }
  double Metric(const std::string& series) const {
    return MetricValue(Scrape(), series).value_or(0);
  }
  double Calls(const std::string& method, const std::string& code) const {
    return Metric(absl::StrCat("parapath_calls_total{method=\"", method, "\",code=\"",
                               code, "\"}"));
  }

  // Every admitted call has finished and neither pool has work queued.
  bool WaitIdle(std::chrono::milliseconds timeout) const {
    return WaitFor(
        [&] {
          const std::string text = Scrape();
          return MetricValue(text, "parapath_calls_in_flight") == 0.0 &&
                 MetricValue(text, "parapath_mapper_queue_depth") == 0.0 &&
                 MetricValue(text, "parapath_call_queue_depth") == 0.0;
        },
        timeout);
  }

  // The server has stopped working: idle gauges, and then, over half a
  // second, less than a quarter of a CPU second used by the whole process
  // (the mapping these tests orphan keeps both mapper threads busy: about a
  // CPU second in that time).
  void ExpectNoWorkLeft() {
    ASSERT_TRUE(WaitIdle(std::chrono::seconds(3)))
        << "the server kept working after the fault:\n"
        << Scrape();
    const double before = ProcessCpuSeconds();
    std::this_thread::sleep_for(std::chrono::milliseconds(500));
    const double used = ProcessCpuSeconds() - before;
    EXPECT_LT(used, 0.25) << "the process used " << used
                          << " CPU seconds in 0.5 s after the fault";
  }

  // A good PlanPath on a direct channel is FOUND, and health is SERVING.
  void ExpectServes() {
    grpc::ClientContext context;
    context.set_deadline(std::chrono::system_clock::now() + std::chrono::seconds(10));
    v1::PlanPathResponse response;
    const grpc::Status s = stub_->PlanPath(&context, EmptyRoomRequest(), &response);
    ASSERT_TRUE(s.ok()) << StatusText(s);
    EXPECT_EQ(response.status(), v1::PLAN_STATUS_FOUND);
    HealthResponse::ServingStatus serving = HealthResponse::UNKNOWN;
    const grpc::Status health =
        HealthCheck(channel_, "parapath.v1.PlannerService", &serving);
    ASSERT_TRUE(health.ok()) << StatusText(health);
    EXPECT_EQ(serving, HealthResponse::SERVING);
  }

  std::unique_ptr<PlannerServer> server_;
  std::shared_ptr<grpc::Channel> channel_;
  std::unique_ptr<v1::PlannerService::Stub> stub_;
};

// ---- Clients that disconnect mid-stream ----

// A 40,004-edge scene at 36,000 slices (about 8 s of mapping): the client has
// some chunks, then its connection drops. The server must notice, stop
// mapping and count the call CANCELLED.
TEST_F(FaultTest, StreamCpsClientThatDisconnectsMidStreamStopsTheMapping) {
  ASSERT_NO_FATAL_FAILURE(StartServer());
  TcpProxy proxy(server_->port());
  ASSERT_GT(proxy.port(), 0);
  {
    auto stub = v1::PlannerService::NewStub(LocalChannel(proxy.port()));
    grpc::ClientContext context;
    context.set_deadline(std::chrono::system_clock::now() + std::chrono::seconds(60));
    auto reader = stub->StreamCps(&context, ToStreamCpsRequest(GridRequest(100, 36000)));
    v1::StreamCpsResponse chunk;
    ASSERT_TRUE(reader->Read(&chunk));
    ASSERT_TRUE(reader->Read(&chunk));
    EXPECT_LT(chunk.slices_done(), 36000u) << "the stream ended before the cut";
    EXPECT_GT(proxy.downstream_bytes(), 0u);
    proxy.Cut();
    while (reader->Read(&chunk)) {
    }
    const grpc::Status s = reader->Finish();
    EXPECT_FALSE(s.ok());
    EXPECT_NE(s.error_code(), grpc::StatusCode::DEADLINE_EXCEEDED) << StatusText(s);
  }
  ASSERT_NO_FATAL_FAILURE(ExpectNoWorkLeft());
  EXPECT_EQ(Calls("StreamCps", "CANCELLED"), 1.0) << Scrape();
  EXPECT_EQ(Calls("StreamCps", "OK"), 0.0) << Scrape();
  ExpectServes();
}

// A batch whose answers carry their CPS (about half a megabyte each): the
// client reads one answer and stops reading, so that the server's writes back
// up (flow control, then the call's queue of 16, where the producer waits for
// room); then the connection drops. The producer must wake up and stop.
TEST_F(FaultTest, PlanBatchClientThatStopsReadingThenDisconnectsStopsTheBatch) {
  ASSERT_NO_FATAL_FAILURE(StartServer());
  TcpProxy proxy(server_->port());
  ASSERT_GT(proxy.port(), 0);
  v1::PlanPathRequest request = GridRequest(10, 36000);
  request.mutable_options()->set_include_cps(true);
  {
    auto stub = v1::PlannerService::NewStub(LocalChannel(proxy.port()));
    grpc::ClientContext context;
    context.set_deadline(std::chrono::system_clock::now() + std::chrono::seconds(60));
    auto reader = stub->PlanBatch(&context, BatchOf(request, 500));
    v1::PlanBatchResponse response;
    ASSERT_TRUE(reader->Read(&response));
    EXPECT_EQ(response.index(), 0u);
    EXPECT_GT(response.cps().slices_size(), 0);
    // Not reading: the server runs ahead until flow control stops it.
    std::this_thread::sleep_for(std::chrono::milliseconds(500));
    EXPECT_EQ(Metric("parapath_calls_in_flight"), 1.0);
    proxy.Cut();
    while (reader->Read(&response)) {
    }
    EXPECT_FALSE(reader->Finish().ok());
  }
  ASSERT_NO_FATAL_FAILURE(ExpectNoWorkLeft());
  EXPECT_EQ(Calls("PlanBatch", "CANCELLED"), 1.0) << Scrape();
  ExpectServes();
}

// The same batch, read steadily, dropped after a few answers.
TEST_F(FaultTest, PlanBatchClientThatDisconnectsMidStreamStopsTheBatch) {
  ASSERT_NO_FATAL_FAILURE(StartServer());
  TcpProxy proxy(server_->port());
  ASSERT_GT(proxy.port(), 0);
  {
    auto stub = v1::PlannerService::NewStub(LocalChannel(proxy.port()));
    grpc::ClientContext context;
    context.set_deadline(std::chrono::system_clock::now() + std::chrono::seconds(60));
    // 200 queries of about 1 s each (see GridRequest): minutes of work.
    auto reader = stub->PlanBatch(&context, BatchOf(GridRequest(70, 9000), 200));
    v1::PlanBatchResponse response;
    ASSERT_TRUE(reader->Read(&response));
    proxy.Cut();
    while (reader->Read(&response)) {
    }
    EXPECT_FALSE(reader->Finish().ok());
  }
  ASSERT_NO_FATAL_FAILURE(ExpectNoWorkLeft());
  EXPECT_EQ(Calls("PlanBatch", "CANCELLED"), 1.0) << Scrape();
  ExpectServes();
}

// ---- Calls cancelled during mapping ----

TEST_F(FaultTest, UnaryCallsCancelledDuringMappingStopTheWork) {
  ASSERT_NO_FATAL_FAILURE(StartServer());
  const v1::PlanPathRequest request = GridRequest(100, 36000);  // About 8 s.
  for (const std::string method : {"PlanPath", "ComputeCps"}) {
    SCOPED_TRACE(method);
    grpc::ClientContext context;
    context.set_deadline(std::chrono::system_clock::now() + std::chrono::seconds(60));
    grpc::Status status;
    std::thread call([&] {
      if (method == "PlanPath") {
        v1::PlanPathResponse response;
        status = stub_->PlanPath(&context, request, &response);
      } else {
        v1::ComputeCpsResponse grid;
        status = stub_->ComputeCps(&context, ToComputeCpsRequest(request), &grid);
      }
    });
    // Mapping: admitted, and the mapper pool busy for a while.
    const bool mapping =
        WaitFor([&] { return Metric("parapath_calls_in_flight") == 1.0; },
                std::chrono::seconds(5));
    const double cpu_before = ProcessCpuSeconds();
    std::this_thread::sleep_for(std::chrono::milliseconds(300));
    // Printed, not checked: on a shared machine the mapping gets what CPU it
    // can, but the call is admitted and has seconds of mapping left.
    std::printf("%s: %.3f CPU seconds in the 0.3 s before the cancel\n", method.c_str(),
                ProcessCpuSeconds() - cpu_before);
    context.TryCancel();
    call.join();
    ASSERT_TRUE(mapping);
    EXPECT_EQ(status.error_code(), grpc::StatusCode::CANCELLED) << StatusText(status);
    ASSERT_NO_FATAL_FAILURE(ExpectNoWorkLeft());
    EXPECT_EQ(Calls(method, "CANCELLED"), 1.0) << Scrape();
  }
  ExpectServes();
}

// One call thread: a long call runs, a second waits in the call queue and is
// cancelled there. Once the first is cancelled too, the second must not start
// mapping when its turn comes.
TEST_F(FaultTest, CallCancelledWhileQueuedNeverMaps) {
  ASSERT_NO_FATAL_FAILURE(StartServer(/*call_threads=*/1));
  const v1::PlanPathRequest request = GridRequest(100, 36000);
  grpc::ClientContext first_context;
  grpc::ClientContext queued_context;
  for (grpc::ClientContext* c : {&first_context, &queued_context}) {
    c->set_deadline(std::chrono::system_clock::now() + std::chrono::seconds(60));
  }
  grpc::Status first_status;
  grpc::Status queued_status;
  std::thread first([&] {
    v1::PlanPathResponse response;
    first_status = stub_->PlanPath(&first_context, request, &response);
  });
  // Running: admitted and taken off the call queue by the only call thread.
  ASSERT_TRUE(WaitFor(
      [&] {
        const std::string text = Scrape();
        return MetricValue(text, "parapath_calls_in_flight") == 1.0 &&
               MetricValue(text, "parapath_call_queue_depth") == 0.0;
      },
      std::chrono::seconds(5)));
  std::thread queued([&] {
    v1::PlanPathResponse response;
    queued_status = stub_->PlanPath(&queued_context, request, &response);
  });
  const bool waiting = WaitFor(
      [&] {
        const std::string text = Scrape();
        return MetricValue(text, "parapath_calls_in_flight") == 2.0 &&
               MetricValue(text, "parapath_call_queue_depth") == 1.0;
      },
      std::chrono::seconds(5));
  queued_context.TryCancel();
  queued.join();
  EXPECT_TRUE(waiting) << Scrape();
  EXPECT_EQ(queued_status.error_code(), grpc::StatusCode::CANCELLED)
      << StatusText(queued_status);
  first_context.TryCancel();
  first.join();
  EXPECT_EQ(first_status.error_code(), grpc::StatusCode::CANCELLED)
      << StatusText(first_status);
  ASSERT_NO_FATAL_FAILURE(ExpectNoWorkLeft());
  EXPECT_EQ(Calls("PlanPath", "CANCELLED"), 2.0) << Scrape();
  ExpectServes();
}

// ---- Deadline storms ----

// 200 calls at once (PlanPath, StreamCps and PlanBatch), each with a deadline
// between 1 and 100 ms, on a scene whose calls take far longer (together
// about a minute of mapping on 2 cores). Each ends DEADLINE_EXCEEDED (or OK
// if it did finish in time); the server then drops all the orphaned work and
// serves the next call at once.
TEST_F(FaultTest, DeadlineStormLeavesNoWorkAndTheServerServesPromptly) {
  ASSERT_NO_FATAL_FAILURE(StartServer());
  const v1::PlanPathRequest request = GridRequest(40, 9000);  // 6,404 edges.
  const v1::PlanBatchRequest batch = BatchOf(request, 5);
  constexpr int kCalls = 200;
  std::mutex mu;
  std::condition_variable go_cv;
  bool go = false;                        // GUARDED_BY(mu)
  std::map<grpc::StatusCode, int> codes;  // GUARDED_BY(mu)
  std::vector<std::thread> callers;
  for (int i = 0; i < kCalls; ++i) {
    callers.emplace_back([&, i] {
      {
        std::unique_lock<std::mutex> lock(mu);
        go_cv.wait(lock, [&] { return go; });
      }
      grpc::ClientContext context;
      context.set_deadline(std::chrono::system_clock::now() +
                           std::chrono::milliseconds(1 + i % 100));
      grpc::Status s;
      if (i % 5 < 3) {
        v1::PlanPathResponse response;
        s = stub_->PlanPath(&context, request, &response);
      } else if (i % 5 == 3) {
        auto reader = stub_->StreamCps(&context, ToStreamCpsRequest(request));
        v1::StreamCpsResponse chunk;
        while (reader->Read(&chunk)) {
        }
        s = reader->Finish();
      } else {
        auto reader = stub_->PlanBatch(&context, batch);
        v1::PlanBatchResponse response;
        while (reader->Read(&response)) {
        }
        s = reader->Finish();
      }
      std::lock_guard<std::mutex> lock(mu);
      ++codes[s.error_code()];
    });
  }
  {
    std::lock_guard<std::mutex> lock(mu);
    go = true;
  }
  go_cv.notify_all();
  for (std::thread& t : callers) t.join();

  {
    std::lock_guard<std::mutex> lock(mu);
    EXPECT_GT(codes[grpc::StatusCode::DEADLINE_EXCEEDED], kCalls / 2);
    for (const auto& [code, count] : codes) {
      EXPECT_TRUE(code == grpc::StatusCode::DEADLINE_EXCEEDED ||
                  code == grpc::StatusCode::OK)
          << count << " calls ended with code " << code;
    }
    std::printf("deadline storm: %d DEADLINE_EXCEEDED, %d OK of %d calls\n",
                codes[grpc::StatusCode::DEADLINE_EXCEEDED], codes[grpc::StatusCode::OK],
                kCalls);
  }
  ASSERT_NO_FATAL_FAILURE(ExpectNoWorkLeft());
  // The next call is not held up by leftover work: it meets a 2 s deadline.
  grpc::ClientContext context;
  context.set_deadline(std::chrono::system_clock::now() + std::chrono::seconds(2));
  v1::PlanPathResponse response;
  const grpc::Status s = stub_->PlanPath(&context, EmptyRoomRequest(), &response);
  ASSERT_TRUE(s.ok()) << StatusText(s);
  EXPECT_EQ(response.status(), v1::PLAN_STATUS_FOUND);
  ExpectServes();
}

}  // namespace
}  // namespace parapath
