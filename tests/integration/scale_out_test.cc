// Scale-out behind a real load balancer (docker/compose.yaml's set-up, on one
// host): three parapath_server processes on loopback ports behind Debian's
// nginx, started as a plain child process (not the system service) with
// docker/nginx.conf itself, only its upstream `server` line and its `listen`
// line replaced, and its own pid, log and temp paths in a temp dir.
//
// 2,000 PlanPath calls of examples/two_boxes.request.json from 8 threads go
// through one PlannerClient (its retry policy, kRetryServiceConfig, and its
// scene ids) to nginx, and replica 0 is killed with SIGKILL when half of them
// have been answered. No call may fail, every answer must be the same path,
// and the replicas' stderr logs (one line per call) must show the load
// spread: the killed replica answered some calls before it died, and both
// survivors answered some after the kill. The test prints the counts.
//
// Skipped (GTEST_SKIP, reported as skipped by CTest) when there is no nginx
// ($PARAPATH_NGINX, else /usr/sbin/nginx; scripts/install-test-deps.sh
// installs it).

#include <arpa/inet.h>
#include <fcntl.h>
#include <netinet/in.h>
#include <signal.h>
#include <spawn.h>
#include <stdlib.h>
#include <sys/socket.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <regex>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_join.h"
#include "client/planner_client.h"
#include "gtest/gtest.h"
#include "server_test_util.h"

namespace parapath::integration {
namespace {

using std::chrono::milliseconds;
using Clock = std::chrono::steady_clock;

constexpr int kReplicas = 3;
constexpr int kCalls = 2000;
constexpr int kClientThreads = 8;
constexpr int kKillAfter = kCalls / 2;  // Answered calls before the SIGKILL.

std::string ReadFile(const std::string& path) {
  std::ifstream in(path);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

bool WaitFor(const std::function<bool()>& done, milliseconds timeout) {
  const auto end = Clock::now() + timeout;
  while (!done()) {
    if (Clock::now() > end) return false;
    std::this_thread::sleep_for(milliseconds(20));
  }
  return true;
}

// A free loopback TCP port (bound and released; nginx binds it right after).
int FreePort() {
  const int fd = socket(AF_INET, SOCK_STREAM, 0);
  sockaddr_in address{};
  address.sin_family = AF_INET;
  address.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  address.sin_port = 0;
  socklen_t length = sizeof(address);
  int port = 0;
  if (bind(fd, reinterpret_cast<sockaddr*>(&address), sizeof(address)) == 0 &&
      getsockname(fd, reinterpret_cast<sockaddr*>(&address), &length) == 0) {
    port = ntohs(address.sin_port);
  }
  close(fd);
  return port;
}

// A child process with stdout and stderr in files; SIGKILLed if still
// running when destroyed.
class Child {
 public:
  Child(std::vector<std::string> args, std::string out_path, std::string err_path)
      : out_path_(std::move(out_path)), err_path_(std::move(err_path)) {
    std::vector<char*> argv;
    for (std::string& arg : args) argv.push_back(arg.data());
    argv.push_back(nullptr);
    posix_spawn_file_actions_t actions;
    posix_spawn_file_actions_init(&actions);
    posix_spawn_file_actions_addopen(&actions, STDIN_FILENO, "/dev/null", O_RDONLY, 0);
    posix_spawn_file_actions_addopen(&actions, STDOUT_FILENO, out_path_.c_str(),
                                     O_WRONLY | O_CREAT | O_TRUNC, 0644);
    posix_spawn_file_actions_addopen(&actions, STDERR_FILENO, err_path_.c_str(),
                                     O_WRONLY | O_CREAT | O_TRUNC, 0644);
    posix_spawnattr_t attr;
    posix_spawnattr_init(&attr);
    sigset_t none;
    sigemptyset(&none);
    posix_spawnattr_setsigmask(&attr, &none);
    sigset_t defaults;
    sigemptyset(&defaults);
    sigaddset(&defaults, SIGTERM);
    sigaddset(&defaults, SIGINT);
    sigaddset(&defaults, SIGQUIT);
    sigaddset(&defaults, SIGPIPE);
    posix_spawnattr_setsigdefault(&attr, &defaults);
    posix_spawnattr_setflags(&attr, POSIX_SPAWN_SETSIGMASK | POSIX_SPAWN_SETSIGDEF);
    if (posix_spawn(&pid_, argv[0], &actions, &attr, argv.data(), environ) != 0) {
      pid_ = -1;
    }
    posix_spawn_file_actions_destroy(&actions);
    posix_spawnattr_destroy(&attr);
  }
  Child(const Child&) = delete;
  Child& operator=(const Child&) = delete;
  ~Child() {
    if (running()) {
      kill(pid_, SIGKILL);
      Wait(milliseconds(5000));
    }
  }

  [[nodiscard]] bool started() const { return pid_ > 0; }
  [[nodiscard]] bool running() {
    Poll();
    return pid_ > 0 && !status_.has_value();
  }
  void Signal(int signal) const {
    if (pid_ > 0) kill(pid_, signal);
  }
  // waitpid's status once the child has exited within `timeout`, else nullopt.
  std::optional<int> Wait(milliseconds timeout) {
    WaitFor(
        [&] {
          Poll();
          return status_.has_value();
        },
        timeout);
    return status_;
  }
  [[nodiscard]] std::string out() const { return ReadFile(out_path_); }
  [[nodiscard]] std::string err() const { return ReadFile(err_path_); }

 private:
  void Poll() {
    int status = 0;
    if (pid_ > 0 && !status_.has_value() && waitpid(pid_, &status, WNOHANG) == pid_) {
      status_ = status;
    }
  }

  const std::string out_path_;
  const std::string err_path_;
  pid_t pid_ = -1;
  std::optional<int> status_;
};

// The lines of a replica's log that record a PlanPath answered OK.
int AnsweredPlanPaths(const std::string& log) {
  int count = 0;
  std::istringstream lines(log);
  for (std::string line; std::getline(lines, line);) {
    if (line.find(" PlanPath id=") != std::string::npos &&
        line.find(" status=OK ") != std::string::npos) {
      ++count;
    }
  }
  return count;
}

std::optional<std::string> FindNginx() {
  if (const char* env = std::getenv("PARAPATH_NGINX"); env != nullptr && *env != 0) {
    return std::string(env);
  }
  for (const char* path : {"/usr/sbin/nginx", "/usr/local/sbin/nginx"}) {
    if (access(path, X_OK) == 0) return std::string(path);
  }
  return std::nullopt;
}

// docker/nginx.conf with its upstream server line replaced by one line per
// `ports` entry (same parameters) and its listen line by 127.0.0.1:listen_port.
// Fails when the file no longer has exactly one of each.
absl::StatusOr<std::string> ProxyConfig(const std::vector<int>& ports, int listen_port) {
  const std::string path = std::string(PARAPATH_SOURCE_DIR) + "/docker/nginx.conf";
  std::string text = ReadFile(path);
  const std::regex server_line(R"(( *)server parapath:50051([^;]*);)");
  const std::regex listen_line(R"(listen 50051 http2;)");
  auto count = [&](const std::regex& re) {
    return std::distance(std::sregex_iterator(text.begin(), text.end(), re),
                         std::sregex_iterator());
  };
  if (count(server_line) != 1 || count(listen_line) != 1) {
    return absl::FailedPreconditionError(
        absl::StrCat(path,
                     ": expected one `server parapath:50051 ...;` line and one "
                     "`listen 50051 http2;` line"));
  }
  std::string servers;
  for (int port : ports) {
    servers +=
        absl::StrCat(servers.empty() ? "" : "\n", "$1server 127.0.0.1:", port, "$2;");
  }
  text = std::regex_replace(text, server_line, servers);
  text = std::regex_replace(text, listen_line,
                            absl::StrCat("listen 127.0.0.1:", listen_port, " http2;"));
  return text;
}

class ScaleOutTest : public ::testing::Test {
 protected:
  void SetUp() override {
    char dir_template[] = "/tmp/parapath_scale_out.XXXXXX";
    ASSERT_NE(mkdtemp(dir_template), nullptr);
    dir_ = dir_template;
    // nginx's workers run as www-data when the test is root: let them in.
    chmod(dir_.c_str(), 0755);
  }

  void TearDown() override {
    if (HasFailure()) {
      std::printf("scale_out_test: logs kept in %s\n", dir_.c_str());
    } else {
      std::filesystem::remove_all(dir_);
    }
  }

  std::string Path(const std::string& name) const { return dir_ + "/" + name; }

  // Starts replica i; returns its port (0 on failure).
  int StartReplica(int i) {
    replicas_.push_back(std::make_unique<Child>(
        std::vector<std::string>{PARAPATH_SERVER, "--listen", "127.0.0.1:0", "--threads",
                                 "1", "--log-level", "info", "--shutdown-grace-ms",
                                 "2000"},
        Path(absl::StrCat("replica", i, ".out")),
        Path(absl::StrCat("replica", i, ".log"))));
    Child& child = *replicas_.back();
    if (!child.started()) return 0;
    const std::regex listening(R"(parapath_server listening on 127\.0\.0\.1:(\d+))");
    std::smatch match;
    std::string out;
    WaitFor(
        [&] {
          out = child.out();
          return std::regex_search(out, match, listening) || !child.running();
        },
        milliseconds(10'000));
    return std::regex_search(out, match, listening) ? std::stoi(match[1]) : 0;
  }

  // Starts nginx in front of `ports` on a free loopback port; returns it
  // (0 on failure, with the reason added to the test's failures).
  int StartNginx(const std::string& nginx, const std::vector<int>& ports) {
    for (int attempt = 0; attempt < 3; ++attempt) {
      const int port = FreePort();
      absl::StatusOr<std::string> proxy = ProxyConfig(ports, port);
      if (!proxy.ok()) {
        ADD_FAILURE() << proxy.status();
        return 0;
      }
      std::ofstream(Path("parapath.conf")) << *proxy;
      std::ofstream main(Path("nginx.conf"));
      main << "# Generated by tests/integration/scale_out_test.cc.\n"
           << "daemon off;\nmaster_process on;\nworker_processes 1;\n"
           << (geteuid() == 0 ? "user www-data;\n" : "") << "pid " << Path("nginx.pid")
           << ";\nerror_log " << Path("nginx-error.log") << " notice;\n"
           << "events { worker_connections 1024; }\n"
           << "http {\n"
           << "  log_format upstreams '$status $upstream_addr $upstream_status "
              "$request_time';\n"
           << "  access_log " << Path("nginx-access.log") << " upstreams;\n";
      for (const char* temp : {"client_body", "proxy", "fastcgi", "uwsgi", "scgi"}) {
        main << "  " << temp << "_temp_path " << Path(absl::StrCat("temp-", temp))
             << ";\n";
      }
      main << "  include " << Path("parapath.conf") << ";\n}\n";
      main.close();

      nginx_ = std::make_unique<Child>(
          std::vector<std::string>{nginx, "-p", dir_, "-e", Path("nginx-error.log"), "-c",
                                   Path("nginx.conf")},
          Path("nginx.out"), Path("nginx.err"));
      // Up when a health Check through it is answered (by some replica). A
      // new channel each time: one refused connection would put a channel
      // into reconnect backoff (1 s, then longer).
      const bool up = WaitFor(
          [&] {
            if (!nginx_->running()) return true;
            auto channel = grpc::CreateChannel(absl::StrCat("127.0.0.1:", port),
                                               grpc::InsecureChannelCredentials());
            grpc::health::v1::HealthCheckResponse::ServingStatus serving{};
            return HealthCheck(channel, "", &serving).ok() &&
                   serving == grpc::health::v1::HealthCheckResponse::SERVING;
          },
          milliseconds(10'000));
      if (up && nginx_->running()) return port;
      const std::string log = ReadFile(Path("nginx-error.log")) + nginx_->err();
      nginx_.reset();
      if (log.find("Address already in use") == std::string::npos) {
        ADD_FAILURE() << "nginx did not start:\n" << log;
        return 0;
      }
    }
    ADD_FAILURE() << "nginx: no free port in 3 attempts";
    return 0;
  }

  std::string dir_;
  std::vector<std::unique_ptr<Child>> replicas_;
  std::unique_ptr<Child> nginx_;
};

TEST_F(ScaleOutTest, KillingAReplicaMidwayFailsNoCall) {
  const std::optional<std::string> nginx = FindNginx();
  if (!nginx.has_value()) {
    GTEST_SKIP() << "no nginx (apt-get install nginx, or scripts/install-test-deps.sh; "
                    "$PARAPATH_NGINX names another)";
  }
  absl::StatusOr<v1::PlanPathRequest> request =
      ReadRequest(ExamplesDir() + "/two_boxes.request.json");
  ASSERT_TRUE(request.ok()) << request.status();

  const auto setup_start = Clock::now();
  std::vector<int> ports;
  for (int i = 0; i < kReplicas; ++i) {
    const int port = StartReplica(i);
    ASSERT_GT(port, 0) << "replica " << i << " did not start: " << replicas_[i]->err();
    ports.push_back(port);
  }
  const int proxy_port = StartNginx(*nginx, ports);
  ASSERT_GT(proxy_port, 0);
  const double setup_s =
      std::chrono::duration<double>(Clock::now() - setup_start).count();

  // One client, shared by the threads, with the library's defaults: the retry
  // policy and scenes sent by id (so replicas that lack the scene answer
  // NOT_FOUND and the client uploads it again, as docs/design.md describes).
  auto client = std::make_unique<PlannerClient>(absl::StrCat("127.0.0.1:", proxy_port));
  std::atomic<int> next{0};
  std::atomic<int> answered{0};
  std::mutex mutex;
  std::vector<std::string> failures;  // Guarded by mutex.
  std::optional<std::string> first_path;
  int different_paths = 0;

  const auto start = Clock::now();
  std::vector<std::thread> threads;
  for (int t = 0; t < kClientThreads; ++t) {
    threads.emplace_back([&] {
      for (int i = next++; i < kCalls; i = next++) {
        absl::StatusOr<v1::PlanPathResponse> response = client->PlanPath(*request);
        std::lock_guard<std::mutex> lock(mutex);
        if (!response.ok()) {
          failures.push_back(
              absl::StrCat("call ", i, ": ", response.status().ToString()));
        } else if (response->status() != v1::PLAN_STATUS_FOUND) {
          failures.push_back(absl::StrCat("call ", i, ": not FOUND"));
        } else {
          const std::string path = response->path().SerializeAsString();
          if (!first_path.has_value()) first_path = path;
          if (path != *first_path) ++different_paths;
        }
        ++answered;
      }
    });
  }

  // Halfway: SIGKILL replica 0, and note what each replica had answered.
  ASSERT_TRUE(WaitFor([&] { return answered >= kKillAfter; }, milliseconds(60'000)));
  replicas_[0]->Signal(SIGKILL);
  const int answered_at_kill = answered;
  const auto kill_time = Clock::now();
  std::vector<int> at_kill;
  for (int i = 0; i < kReplicas; ++i)
    at_kill.push_back(AnsweredPlanPaths(replicas_[i]->err()));
  const std::optional<int> killed_status = replicas_[0]->Wait(milliseconds(5000));

  for (std::thread& thread : threads) thread.join();
  client.reset();  // Its connection to nginx would hold up nginx's graceful stop.
  const double seconds = std::chrono::duration<double>(Clock::now() - start).count();
  const double after_kill_s =
      std::chrono::duration<double>(Clock::now() - kill_time).count();

  // The survivors stop cleanly; their logs are then complete.
  const auto stop_start = Clock::now();
  std::vector<int> final_counts = {AnsweredPlanPaths(replicas_[0]->err())};
  for (int i = 1; i < kReplicas; ++i) {
    replicas_[i]->Signal(SIGTERM);
    const std::optional<int> status = replicas_[i]->Wait(milliseconds(10'000));
    ASSERT_TRUE(status.has_value())
        << "replica " << i << " still running 10 s after SIGTERM";
    EXPECT_TRUE(WIFEXITED(*status) && WEXITSTATUS(*status) == 0)
        << "replica " << i << " exit status " << *status;
    final_counts.push_back(AnsweredPlanPaths(replicas_[i]->err()));
  }
  nginx_->Signal(SIGQUIT);  // Graceful: the workers finish and exit.
  EXPECT_TRUE(nginx_->Wait(milliseconds(10'000)).has_value());
  const double stop_s = std::chrono::duration<double>(Clock::now() - stop_start).count();

  // What nginx saw: answers by HTTP status, and calls it resent to another
  // replica itself ($upstream_addr lists more than one).
  std::map<std::string, int> http_statuses;
  int resent_by_nginx = 0;
  {
    std::istringstream lines(ReadFile(Path("nginx-access.log")));
    for (std::string line; std::getline(lines, line);) {
      ++http_statuses[line.substr(0, line.find(' '))];
      if (line.find(", ") != std::string::npos) ++resent_by_nginx;
    }
  }
  std::vector<std::string> status_counts;
  int http_responses = 0;
  for (const auto& [status, count] : http_statuses) {
    status_counts.push_back(absl::StrCat(status, ": ", count));
    http_responses += count;
  }
  std::printf(
      "scale_out_test: %d PlanPath calls from %d threads through nginx to %d replicas in "
      "%.2f s, %zu failed; replica 0 SIGKILLed after %d answers (killed: %s)\n"
      "  answered OK per replica (log lines): before the kill %d / %d / %d, in all "
      "%d / %d / %d\n"
      "  nginx: %d HTTP responses (%s; 204 is nginx's own UNAVAILABLE, retried by the "
      "client), %d calls resent to another replica by nginx; "
      "%.2f s from the kill to the last answer\n"
      "  start-up (3 replicas, nginx) %.2f s, stop (SIGTERM, SIGQUIT) %.2f s\n",
      kCalls, kClientThreads, kReplicas, seconds, failures.size(), answered_at_kill,
      killed_status.has_value() && WIFSIGNALED(*killed_status) ? "yes" : "no", at_kill[0],
      at_kill[1], at_kill[2], final_counts[0], final_counts[1], final_counts[2],
      http_responses, absl::StrJoin(status_counts, ", ").c_str(), resent_by_nginx,
      after_kill_s, setup_s, stop_s);

  EXPECT_TRUE(failures.empty())
      << failures.size() << " calls failed, e.g. "
      << absl::StrJoin(failures.begin(),
                       failures.begin() + std::min<size_t>(5, failures.size()), "; ");
  EXPECT_EQ(different_paths, 0) << "replicas answered with different paths";
  ASSERT_TRUE(killed_status.has_value() && WIFSIGNALED(*killed_status));
  EXPECT_GT(final_counts[0], 0) << "the killed replica answered nothing before it died";
  for (int i = 1; i < kReplicas; ++i) {
    EXPECT_GT(final_counts[i] - at_kill[i], 0)
        << "survivor " << i << " answered nothing after the kill";
  }
  int total = 0;
  for (int count : final_counts) total += count;
  EXPECT_GE(total, kCalls) << "fewer PlanPath log lines than answered calls";
}

}  // namespace
}  // namespace parapath::integration
