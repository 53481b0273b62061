// parapath_loadgen: a closed-loop load generator for Planner.PlanPath. A
// benchmark program: it prints numbers and asserts nothing about them.
//
//   parapath_loadgen [--target HOST:PORT]
//                    [--request FILE | --scene FILE [--queries FILE] [--query-index I]]
//                    [--scene-id] [--slices N] [--concurrency 1,8,64]
//                    [--calls N | --duration SECONDS] [--warmup N]
//                    [--client-threads T] [--channels C] [--deadline-ms MS]
//                    [--server-binary PATH] [--server-threads N]
//                    [--server-arg=ARG ...] [--server-log FILE]
//                    [--all-queries] [--rss-sample-ms MS]
//                    [--max-rss-growth-percent P --max-rss-growth-mib M]
//
// Without --target it starts parapath_server (the one built beside it) on
// 127.0.0.1:0 with --threads N, its stdout and stderr going to a log file,
// reads the port from the server's "parapath_server listening on HOST:PORT"
// line, and at the end stops it with SIGTERM and reports its exit code and
// CPU time.
//
// The request is a PlanPathRequest JSON file, or a scene file and one query of a
// queries file (QuerySet JSON; by default the scene's name with .queries.json
// for .scene.json). With --scene-id the scene is stored once with PutScene and
// every call sends only its id. With --all-queries every query of the
// queries file is a request, and calls take them in turn.
//
// For each concurrency level C it runs --warmup calls (not counted), then
// --calls calls (or as many as fit in --duration seconds) with C calls in
// flight at all times: a new call starts as soon as one finishes (closed
// loop). Calls go through the async API on CompletionQueues that
// --client-threads threads drive (default one), so that C = 64 needs no more
// client threads than C = 1. A call's latency is steady_clock time from just
// before it is sent to its completion.
//
// Every response is checked: status OK, and the same PlanStatus as the first
// response to the same request, and for FOUND the same control point,
// compared exactly. A failed call counts under its status code; a different
// answer under MISMATCH.
//
// Memory (soak): when it started the server, it reads the server's VmRSS
// (/proc/PID/status) at the start of each level (after its warmup), every
// --rss-sample-ms while it runs, and at its end, and reports the start, the
// sample nearest the middle (by calls completed), the end and the largest.
// With --max-rss-growth-percent and --max-rss-growth-mib, a final RSS above
// baseline * (1 + P / 100) + M MiB (baseline: the first level's start, after
// warm-up) fails the run (exit status 3), so that a test can bound growth
// without asserting anything about time.
//
// Output: one line per level (calls, errors by code, calls/s, latency p50 /
// p90 / p99 / max in microseconds, the server's mean map + select time from
// PlanStats, and CPU time per call of this process and of the server when it
// started it), then one JSON line with every level.
//
// Exit status: 0 when every call succeeded and the server (if started) exited
// 0; 3 when some call failed or mismatched, the RSS bound (if given) was
// exceeded or the server exited otherwise; 1
// when the run could not be set up; 2 for bad flags.

#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <condition_variable>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <utility>
#include <vector>

#include "CLI/CLI.hpp"
#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "absl/strings/ascii.h"
#include "absl/strings/match.h"
#include "absl/strings/numbers.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "absl/strings/str_join.h"
#include "absl/strings/str_split.h"
#include "core/status_macros.h"
#include "grpcpp/grpcpp.h"
#include "parapath/v1/plan.pb.h"
#include "parapath/v1/planner.grpc.pb.h"
#include "parapath/v1/queries.pb.h"
#include "parapath/v1/scene.pb.h"
#include "proto/json.h"

extern char** environ;

namespace parapath {
namespace {

using Clock = std::chrono::steady_clock;

constexpr char kDefaultRequest[] = PARAPATH_SOURCE_DIR "/examples/two_boxes.request.json";
constexpr char kListeningPrefix[] = "parapath_server listening on ";
constexpr std::chrono::seconds kServerStartTimeout{30};
constexpr std::chrono::seconds kSetupCallTimeout{60};

struct Flags {
  std::string target;
  std::string request_path = kDefaultRequest;
  std::string scene_path;
  std::string queries_path;
  int query_index = 0;
  bool scene_id = false;
  uint32_t slices = 0;  // 0: as the request says.
  std::vector<int> concurrency = {1, 8, 64};
  int64_t calls = 5000;
  double duration_seconds = 0;  // > 0: run each level this long instead.
  int64_t warmup = 200;
  int client_threads = 1;
  int channels = 1;
  int64_t deadline_ms = 10'000;
  std::string server_binary = PARAPATH_SERVER_BINARY;
  int server_threads = 2;
  std::vector<std::string> server_args;
  std::string server_log;  // Empty: a temporary file, removed after a clean run.
  bool all_queries = false;
  int rss_sample_ms = 200;
  double max_rss_growth_percent = -1;  // < 0: no bound.
  double max_rss_growth_mib = 0;
};

// ---- The server subprocess -------------------------------------------------

// CPU time (user + system) a process has used so far, seconds; "self" for
// this one. Negative when /proc cannot be read.
double ProcessCpuSeconds(const std::string& pid) {
  std::ifstream in("/proc/" + pid + "/stat");
  std::string stat((std::istreambuf_iterator<char>(in)),
                   std::istreambuf_iterator<char>());
  // Fields after the command name, which is in parentheses and may hold
  // spaces: state is field 3, utime 14, stime 15.
  const size_t close = stat.rfind(')');
  if (close == std::string::npos) return -1;
  std::vector<std::string> fields =
      absl::StrSplit(stat.substr(close + 2), ' ', absl::SkipEmpty());
  int64_t utime = 0;
  int64_t stime = 0;
  if (fields.size() < 13 || !absl::SimpleAtoi(fields[11], &utime) ||
      !absl::SimpleAtoi(fields[12], &stime)) {
    return -1;
  }
  return static_cast<double>(utime + stime) / static_cast<double>(sysconf(_SC_CLK_TCK));
}

// CPU time every core of the machine has spent busy (not idle or waiting for
// I/O) since boot, seconds; negative when /proc/stat cannot be read.
double MachineBusySeconds() {
  std::ifstream in("/proc/stat");
  std::string cpu;
  int64_t user = 0, nice = 0, system = 0, idle = 0, iowait = 0, irq = 0, softirq = 0,
          steal = 0;
  if (!(in >> cpu >> user >> nice >> system >> idle >> iowait >> irq >> softirq >>
        steal) ||
      cpu != "cpu") {
    return -1;
  }
  return static_cast<double>(user + nice + system + irq + softirq + steal) /
         static_cast<double>(sysconf(_SC_CLK_TCK));
}

// OS threads of this process.
int OwnThreads() {
  std::ifstream in("/proc/self/status");
  for (std::string line; std::getline(in, line);) {
    int threads = 0;
    if (absl::StartsWith(line, "Threads:") &&
        absl::SimpleAtoi(absl::StripAsciiWhitespace(line.substr(8)), &threads)) {
      return threads;
    }
  }
  return -1;
}

// VmRSS of a process in KiB; -1 when /proc cannot be read.
int64_t ResidentKib(pid_t pid) {
  std::ifstream in("/proc/" + std::to_string(pid) + "/status");
  for (std::string line; std::getline(in, line);) {
    if (!absl::StartsWith(line, "VmRSS:")) continue;
    std::vector<std::string> fields =
        absl::StrSplit(line.substr(6), ' ', absl::SkipWhitespace());
    int64_t kib = -1;
    if (!fields.empty() && absl::SimpleAtoi(fields[0], &kib)) return kib;
  }
  return -1;
}

// parapath_server as a child process, its stdout and stderr (spdlog writes
// one line per call) going to a log file, so that nothing here has to read
// them while the load runs. Stop() ends it with SIGTERM; the destructor kills
// a server that was not stopped. Not thread-safe.
class ServerProcess {
 public:
  // Spawns `binary` with `args` and waits until its log holds the listening
  // line.
  [[nodiscard]] static absl::StatusOr<std::unique_ptr<ServerProcess>> Start(
      const std::string& binary, const std::vector<std::string>& args,
      const std::string& log_path) {
    posix_spawn_file_actions_t actions;
    posix_spawn_file_actions_init(&actions);
    posix_spawn_file_actions_addopen(&actions, STDOUT_FILENO, log_path.c_str(),
                                     O_WRONLY | O_CREAT | O_TRUNC | O_APPEND, 0644);
    posix_spawn_file_actions_adddup2(&actions, STDOUT_FILENO, STDERR_FILENO);
    std::vector<char*> argv;
    argv.push_back(const_cast<char*>(binary.c_str()));
    for (const std::string& a : args) argv.push_back(const_cast<char*>(a.c_str()));
    argv.push_back(nullptr);
    pid_t pid = 0;
    const int rc =
        posix_spawn(&pid, binary.c_str(), &actions, nullptr, argv.data(), environ);
    posix_spawn_file_actions_destroy(&actions);
    if (rc != 0) {
      return absl::UnavailableError(
          absl::StrCat("cannot start ", binary, ": ", std::strerror(rc)));
    }
    auto server = std::unique_ptr<ServerProcess>(new ServerProcess(pid));
    if (absl::Status s = server->WaitForAddress(log_path); !s.ok()) {
      return absl::Status(s.code(), absl::StrCat(binary, ": ", s.message(),
                                                 " (its log: ", log_path, ")"));
    }
    return server;
  }

  ~ServerProcess() {
    if (running_) {
      kill(pid_, SIGKILL);
      waitpid(pid_, nullptr, 0);
    }
  }

  ServerProcess(const ServerProcess&) = delete;
  ServerProcess& operator=(const ServerProcess&) = delete;

  [[nodiscard]] const std::string& address() const { return address_; }
  [[nodiscard]] pid_t pid() const { return pid_; }
  [[nodiscard]] double CpuSeconds() const {
    return ProcessCpuSeconds(std::to_string(pid_));
  }

  // Sends SIGTERM and waits. Returns the exit code, or 128 + the signal that
  // ended it.
  int Stop() {
    kill(pid_, SIGTERM);
    int status = 0;
    waitpid(pid_, &status, 0);
    running_ = false;
    if (WIFEXITED(status)) return WEXITSTATUS(status);
    return 128 + WTERMSIG(status);
  }

 private:
  explicit ServerProcess(pid_t pid) : pid_(pid) {}

  // Reads the log every 10 ms until it holds "parapath_server listening on
  // HOST:PORT" and a newline.
  absl::Status WaitForAddress(const std::string& log_path) {
    const Clock::time_point deadline = Clock::now() + kServerStartTimeout;
    while (Clock::now() < deadline) {
      std::ifstream in(log_path);
      for (std::string line; std::getline(in, line) && !in.eof();) {
        if (absl::StartsWith(line, kListeningPrefix)) {
          address_ = line.substr(sizeof(kListeningPrefix) - 1);
          return absl::OkStatus();
        }
      }
      int status = 0;
      if (waitpid(pid_, &status, WNOHANG) == pid_) {
        running_ = false;
        return absl::UnavailableError(absl::StrCat(
            "exited before listening (",
            WIFEXITED(status) ? absl::StrCat("exit code ", WEXITSTATUS(status))
                              : absl::StrCat("signal ", WTERMSIG(status)),
            ")"));
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
    return absl::DeadlineExceededError("no listening line within 30 s");
  }

  const pid_t pid_;
  bool running_ = true;
  std::string address_;
};

// ---- The request and the expected answer -----------------------------------

absl::StatusOr<std::vector<v1::PlanPathRequest>> LoadRequests(const Flags& flags) {
  v1::PlanPathRequest request;
  std::vector<v1::PlanPathRequest> out;
  if (flags.scene_path.empty()) {
    RETURN_IF_ERROR(ReadJsonFile(flags.request_path, &request));
    if (flags.slices != 0) request.mutable_options()->set_theta_slices(flags.slices);
    out.push_back(std::move(request));
  } else {
    std::string queries_path = flags.queries_path;
    if (queries_path.empty()) {
      if (!absl::EndsWith(flags.scene_path, ".scene.json")) {
        return absl::InvalidArgumentError(
            "--queries: needed when the --scene file's name does not end with "
            ".scene.json");
      }
      queries_path =
          flags.scene_path.substr(0, flags.scene_path.size() - 11) + ".queries.json";
    }
    v1::QuerySet queries;
    RETURN_IF_ERROR(ReadJsonFile(flags.scene_path, request.mutable_scene()));
    RETURN_IF_ERROR(ReadJsonFile(queries_path, &queries));
    if (flags.slices != 0) request.mutable_options()->set_theta_slices(flags.slices);
    if (flags.all_queries) {
      if (queries.queries_size() == 0) {
        return absl::InvalidArgumentError(
            absl::StrCat("--all-queries: ", queries_path, " has no queries"));
      }
      for (const v1::Query& q : queries.queries()) {
        *request.mutable_start() = q.start();
        *request.mutable_goal() = q.goal();
        out.push_back(request);
      }
      return out;
    }
    if (flags.query_index < 0 || flags.query_index >= queries.queries_size()) {
      return absl::InvalidArgumentError(
          absl::StrCat("--query-index: ", flags.query_index, " is outside [0, ",
                       queries.queries_size(), ") (", queries_path, ")"));
    }
    const v1::Query& q = queries.queries(flags.query_index);
    *request.mutable_start() = q.start();
    *request.mutable_goal() = q.goal();
    out.push_back(std::move(request));
  }
  return out;
}

// What every response must say: the first response's status and, for FOUND,
// its control point.
struct Expected {
  v1::PlanStatus status = v1::PLAN_STATUS_UNSPECIFIED;
  double control_x = 0;
  double control_y = 0;
};

// "" when the call is as expected; else its status code's name, or MISMATCH.
std::string CheckCall(const grpc::Status& status, const v1::PlanPathResponse& response,
                      const Expected& expected) {
  if (!status.ok()) {
    return absl::StatusCodeToString(static_cast<absl::StatusCode>(status.error_code()));
  }
  if (response.status() != expected.status) return "MISMATCH";
  if (expected.status == v1::PLAN_STATUS_FOUND &&
      (response.path().control().x() != expected.control_x ||
       response.path().control().y() != expected.control_y)) {
    return "MISMATCH";
  }
  return "";
}

// ---- The load --------------------------------------------------------------

// One phase (a warmup or a measured level): how many calls are left to start,
// or until when calls may start.
class Tickets {
 public:
  Tickets(int64_t calls, std::optional<Clock::time_point> until)
      : left_(calls), until_(until) {}
  // True when one more call may start.
  bool Take() {
    if (until_.has_value()) return Clock::now() < *until_;
    return left_.fetch_sub(1, std::memory_order_relaxed) > 0;
  }

 private:
  std::atomic<int64_t> left_;
  const std::optional<Clock::time_point> until_;
};

// The requests calls take in turn, what each must answer, and counts shared
// by the client threads.
struct Workload {
  const std::vector<v1::PlanPathRequest>* requests = nullptr;
  const std::vector<Expected>* expected = nullptr;
  std::atomic<uint64_t> next{0};      // The next call's sequence number.
  std::atomic<int64_t> completed{0};  // Calls completed in the current phase.
};

// What one client thread saw in one phase.
struct ThreadResult {
  std::vector<int64_t> latencies_ns;
  std::map<std::string, int64_t> errors;
  double plan_seconds = 0;  // Sum of PlanStats map + select of the OK calls.
  Clock::time_point last_done;
};

// One PlanPath in flight.
struct Call {
  size_t request = 0;  // Index into Workload::requests.
  grpc::ClientContext context;
  v1::PlanPathResponse response;
  grpc::Status status;
  Clock::time_point sent;
  std::unique_ptr<grpc::ClientAsyncResponseReader<v1::PlanPathResponse>> reader;
};

// Keeps `in_flight` calls going on its own CompletionQueue until `tickets`
// runs out, then waits for the last of them.
ThreadResult DriveCalls(
    const std::vector<std::unique_ptr<v1::PlannerService::Stub>>& stubs, Workload* work,
    std::chrono::milliseconds deadline, int in_flight, Tickets* tickets) {
  ThreadResult result;
  grpc::CompletionQueue cq;
  int outstanding = 0;
  size_t next_stub = 0;
  auto start_call = [&] {
    if (!tickets->Take()) return;
    auto* call = new Call;
    call->request = static_cast<size_t>(
        work->next.fetch_add(1, std::memory_order_relaxed) % work->requests->size());
    call->context.set_deadline(std::chrono::system_clock::now() + deadline);
    v1::PlannerService::Stub* stub = stubs[next_stub++ % stubs.size()].get();
    call->sent = Clock::now();
    call->reader =
        stub->PrepareAsyncPlanPath(&call->context, (*work->requests)[call->request], &cq);
    call->reader->StartCall();
    call->reader->Finish(&call->response, &call->status, call);
    ++outstanding;
  };
  for (int i = 0; i < in_flight; ++i) start_call();
  while (outstanding > 0) {
    void* tag = nullptr;
    bool ok = false;
    if (!cq.Next(&tag, &ok)) break;
    const Clock::time_point done = Clock::now();
    std::unique_ptr<Call> call(static_cast<Call*>(tag));
    --outstanding;
    result.latencies_ns.push_back(
        std::chrono::duration_cast<std::chrono::nanoseconds>(done - call->sent).count());
    result.last_done = done;
    work->completed.fetch_add(1, std::memory_order_relaxed);
    if (std::string error =
            CheckCall(call->status, call->response, (*work->expected)[call->request]);
        !error.empty()) {
      ++result.errors[error];
    } else {
      result.plan_seconds +=
          call->response.stats().map_seconds() + call->response.stats().select_seconds();
    }
    start_call();
  }
  cq.Shutdown();
  void* tag = nullptr;
  bool ok = false;
  while (cq.Next(&tag, &ok)) {
  }
  return result;
}

struct LevelResult {
  int concurrency = 0;
  int64_t calls = 0;
  std::map<std::string, int64_t> errors;
  int64_t warmup_errors = 0;
  double seconds = 0;
  double throughput = 0;  // Calls per second.
  double p50_us = 0;
  double p90_us = 0;
  double p99_us = 0;
  double max_us = 0;
  double plan_us = 0;         // Mean server map + select time of the OK calls.
  double client_cpu_us = 0;   // This process's CPU time per call.
  double server_cpu_us = -1;  // The server's per call; -1 when unknown.
  // Cores that other processes kept busy meanwhile (machine busy time less
  // this process's and the server's, over the level's wall time); -1 when
  // unknown (no server started here).
  double other_cores = -1;
  // The server's VmRSS in KiB (-1: unknown): at the start (after the warmup),
  // the sample nearest the middle by calls completed, the end, the largest.
  int64_t rss_start_kib = -1;
  int64_t rss_mid_kib = -1;
  int64_t rss_end_kib = -1;
  int64_t rss_max_kib = -1;
};

// The nearest-rank percentile of sorted values, in microseconds.
double PercentileUs(const std::vector<int64_t>& sorted, double p) {
  if (sorted.empty()) return 0;
  size_t rank =
      static_cast<size_t>(std::ceil(p / 100.0 * static_cast<double>(sorted.size())));
  rank = std::clamp<size_t>(rank, 1, sorted.size());
  return static_cast<double>(sorted[rank - 1]) / 1e3;
}

// Runs one phase at `concurrency` on up to `client_threads` threads.
std::vector<ThreadResult> RunPhase(
    const std::vector<std::unique_ptr<v1::PlannerService::Stub>>& stubs, Workload* work,
    const Flags& flags, int concurrency, Tickets* tickets) {
  const int threads = std::min(flags.client_threads, concurrency);
  std::vector<ThreadResult> results(static_cast<size_t>(threads));
  std::vector<std::thread> workers;
  for (int t = 0; t < threads; ++t) {
    const int share = concurrency / threads + (t < concurrency % threads ? 1 : 0);
    workers.emplace_back([&, t, share] {
      results[static_cast<size_t>(t)] = DriveCalls(
          stubs, work, std::chrono::milliseconds(flags.deadline_ms), share, tickets);
    });
  }
  for (std::thread& w : workers) w.join();
  return results;
}

// Samples the server's VmRSS every `period` on its own thread, with the
// number of calls completed at the time, until Stop().
class RssSampler {
 public:
  struct Sample {
    int64_t completed = 0;
    int64_t kib = -1;
  };
  RssSampler(pid_t pid, const std::atomic<int64_t>* completed,
             std::chrono::milliseconds period)
      : thread_([this, pid, completed, period] {
          while (!stop_.load()) {
            const int64_t kib = ResidentKib(pid);
            const int64_t n = completed->load(std::memory_order_relaxed);
            {
              std::lock_guard<std::mutex> lock(mu_);
              samples_.push_back({n, kib});
            }
            std::unique_lock<std::mutex> lock(mu_);
            wake_.wait_for(lock, period, [this] { return stop_.load(); });
          }
        }) {}
  ~RssSampler() { Stop(); }
  RssSampler(const RssSampler&) = delete;
  RssSampler& operator=(const RssSampler&) = delete;

  std::vector<Sample> Stop() {
    {
      std::lock_guard<std::mutex> lock(mu_);
      stop_.store(true);
    }
    wake_.notify_all();
    if (thread_.joinable()) thread_.join();
    std::lock_guard<std::mutex> lock(mu_);
    return samples_;
  }

 private:
  std::atomic<bool> stop_{false};
  std::mutex mu_;
  std::condition_variable wake_;
  std::vector<Sample> samples_;  // GUARDED_BY(mu_)
  std::thread thread_;           // Last: starts after the members it uses.
};

LevelResult RunLevel(const std::vector<std::unique_ptr<v1::PlannerService::Stub>>& stubs,
                     Workload* work, const Flags& flags, int concurrency,
                     const ServerProcess* server) {
  LevelResult level;
  level.concurrency = concurrency;
  if (flags.warmup > 0) {
    Tickets warmup(flags.warmup, std::nullopt);
    for (const ThreadResult& r : RunPhase(stubs, work, flags, concurrency, &warmup)) {
      for (const auto& [code, count] : r.errors) level.warmup_errors += count;
    }
  }

  const double machine_busy0 = MachineBusySeconds();
  const double client_cpu0 = ProcessCpuSeconds("self");
  const double server_cpu0 = server != nullptr ? server->CpuSeconds() : -1;
  const Clock::time_point start = Clock::now();
  std::optional<Clock::time_point> until;
  if (flags.duration_seconds > 0) {
    until = start + std::chrono::duration_cast<Clock::duration>(
                        std::chrono::duration<double>(flags.duration_seconds));
  }
  Tickets tickets(flags.calls, until);
  work->completed.store(0);
  std::optional<RssSampler> sampler;
  if (server != nullptr) {
    level.rss_start_kib = ResidentKib(server->pid());
    sampler.emplace(server->pid(), &work->completed,
                    std::chrono::milliseconds(flags.rss_sample_ms));
  }
  std::vector<ThreadResult> results = RunPhase(stubs, work, flags, concurrency, &tickets);
  if (sampler.has_value()) {
    const std::vector<RssSampler::Sample> samples = sampler->Stop();
    level.rss_end_kib = ResidentKib(server->pid());
    level.rss_max_kib = std::max(level.rss_start_kib, level.rss_end_kib);
    const int64_t half = work->completed.load() / 2;
    int64_t best_gap = -1;
    for (const RssSampler::Sample& sample : samples) {
      level.rss_max_kib = std::max(level.rss_max_kib, sample.kib);
      const int64_t gap = std::abs(sample.completed - half);
      if (sample.kib >= 0 && (best_gap < 0 || gap < best_gap)) {
        best_gap = gap;
        level.rss_mid_kib = sample.kib;
      }
    }
  }
  const double client_cpu1 = ProcessCpuSeconds("self");
  const double server_cpu1 = server != nullptr ? server->CpuSeconds() : -1;
  const double machine_busy1 = MachineBusySeconds();

  std::vector<int64_t> latencies;
  Clock::time_point end = start;
  double plan_seconds = 0;
  int64_t failed = 0;
  for (const ThreadResult& r : results) {
    latencies.insert(latencies.end(), r.latencies_ns.begin(), r.latencies_ns.end());
    if (!r.latencies_ns.empty()) end = std::max(end, r.last_done);
    for (const auto& [code, count] : r.errors) {
      level.errors[code] += count;
      failed += count;
    }
    plan_seconds += r.plan_seconds;
  }
  std::sort(latencies.begin(), latencies.end());
  level.calls = static_cast<int64_t>(latencies.size());
  level.seconds = std::chrono::duration<double>(end - start).count();
  level.throughput =
      level.seconds > 0 ? static_cast<double>(level.calls) / level.seconds : 0;
  level.p50_us = PercentileUs(latencies, 50);
  level.p90_us = PercentileUs(latencies, 90);
  level.p99_us = PercentileUs(latencies, 99);
  level.max_us = PercentileUs(latencies, 100);
  const int64_t ok_calls = level.calls - failed;
  level.plan_us = ok_calls > 0 ? plan_seconds / static_cast<double>(ok_calls) * 1e6 : 0;
  if (level.calls > 0) {
    const double n = static_cast<double>(level.calls);
    level.client_cpu_us = (client_cpu1 - client_cpu0) / n * 1e6;
    if (server_cpu0 >= 0 && server_cpu1 >= 0) {
      level.server_cpu_us = (server_cpu1 - server_cpu0) / n * 1e6;
      if (machine_busy0 >= 0 && machine_busy1 >= 0 && level.seconds > 0) {
        const double others = (machine_busy1 - machine_busy0) -
                              (client_cpu1 - client_cpu0) - (server_cpu1 - server_cpu0);
        level.other_cores = std::max(0.0, others) / level.seconds;
      }
    }
  }
  return level;
}

// ---- Output ----------------------------------------------------------------

std::string ErrorsText(const std::map<std::string, int64_t>& errors) {
  if (errors.empty()) return "0";
  return absl::StrJoin(errors, ",", absl::PairFormatter("="));
}

std::string JsonString(const std::string& s) {
  std::string out = "\"";
  for (const char c : s) {
    if (c == '"' || c == '\\') {
      out += '\\';
      out += c;
    } else if (static_cast<unsigned char>(c) < 0x20) {
      absl::StrAppendFormat(&out, "\\u%04x", c);
    } else {
      out += c;
    }
  }
  return out + "\"";
}

std::string LevelJson(const LevelResult& l) {
  std::string errors = "{";
  for (const auto& [code, count] : l.errors) {
    if (errors.size() > 1) errors += ",";
    absl::StrAppend(&errors, JsonString(code), ":", count);
  }
  errors += "}";
  return absl::StrFormat(
      "{\"concurrency\":%d,\"calls\":%d,\"errors\":%s,\"warmup_errors\":%d,"
      "\"seconds\":%.6f,\"calls_per_s\":%.1f,\"p50_us\":%.1f,\"p90_us\":%.1f,"
      "\"p99_us\":%.1f,\"max_us\":%.1f,\"plan_us\":%.1f,\"client_cpu_us_per_call\":%.1f,"
      "\"server_cpu_us_per_call\":%s,\"other_cores\":%s,\"server_rss_kib\":{\"start\":%d,"
      "\"mid\":%d,\"end\":%d,\"max\":%d}}",
      l.concurrency, l.calls, errors, l.warmup_errors, l.seconds, l.throughput, l.p50_us,
      l.p90_us, l.p99_us, l.max_us, l.plan_us, l.client_cpu_us,
      l.server_cpu_us >= 0 ? absl::StrFormat("%.1f", l.server_cpu_us) : "null",
      l.other_cores >= 0 ? absl::StrFormat("%.2f", l.other_cores) : "null",
      l.rss_start_kib, l.rss_mid_kib, l.rss_end_kib, l.rss_max_kib);
}

// KiB as MiB with one decimal, "-" when unknown.
std::string Mib(int64_t kib) {
  return kib >= 0 ? absl::StrFormat("%.1f", static_cast<double>(kib) / 1024.0) : "-";
}

void PrintLevel(const LevelResult& l) {
  absl::PrintF(
      "%11d %8d %8s %10.1f %9.1f %9.1f %9.1f %9.1f %9.1f %10.1f %10s %7s  %s / %s / %s "
      "(max %s)\n",
      l.concurrency, l.calls, ErrorsText(l.errors), l.throughput, l.p50_us, l.p90_us,
      l.p99_us, l.max_us, l.plan_us, l.client_cpu_us,
      l.server_cpu_us >= 0 ? absl::StrFormat("%.1f", l.server_cpu_us) : "-",
      l.other_cores >= 0 ? absl::StrFormat("%.2f", l.other_cores) : "-",
      Mib(l.rss_start_kib), Mib(l.rss_mid_kib), Mib(l.rss_end_kib), Mib(l.rss_max_kib));
}

// ---- Main ------------------------------------------------------------------

int Run(const Flags& flags) {
  absl::StatusOr<std::vector<v1::PlanPathRequest>> requests = LoadRequests(flags);
  if (!requests.ok()) {
    std::fprintf(stderr, "parapath_loadgen: %s\n",
                 std::string(requests.status().message()).c_str());
    return 1;
  }

  // The server first, before gRPC starts any thread in this process.
  std::unique_ptr<ServerProcess> server;
  std::string target = flags.target;
  std::string log_path = flags.server_log;
  if (target.empty()) {
    if (log_path.empty()) {
      char name[] = "/tmp/parapath_loadgen_server_XXXXXX.log";
      const int fd = mkstemps(name, 4);
      if (fd < 0) {
        std::fprintf(stderr, "parapath_loadgen: cannot create a log file in /tmp\n");
        return 1;
      }
      close(fd);
      log_path = name;
    }
    std::vector<std::string> args = {"--listen", "127.0.0.1:0", "--threads",
                                     std::to_string(flags.server_threads)};
    args.insert(args.end(), flags.server_args.begin(), flags.server_args.end());
    absl::StatusOr<std::unique_ptr<ServerProcess>> started =
        ServerProcess::Start(flags.server_binary, args, log_path);
    if (!started.ok()) {
      std::fprintf(stderr, "parapath_loadgen: %s\n",
                   std::string(started.status().message()).c_str());
      return 1;
    }
    server = *std::move(started);
    target = server->address();
    std::printf("server: %s %s (pid %d, log %s) on %s\n", flags.server_binary.c_str(),
                absl::StrJoin(args, " ").c_str(), static_cast<int>(server->pid()),
                log_path.c_str(), target.c_str());
  } else {
    std::printf("server: %s\n", target.c_str());
  }

  std::vector<std::unique_ptr<v1::PlannerService::Stub>> stubs;
  for (int i = 0; i < flags.channels; ++i) {
    grpc::ChannelArguments args;
    args.SetMaxReceiveMessageSize(-1);
    // Distinct arguments give each channel its own connection.
    args.SetInt("parapath.loadgen.channel", i);
    std::shared_ptr<grpc::Channel> channel =
        grpc::CreateCustomChannel(target, grpc::InsecureChannelCredentials(), args);
    if (!channel->WaitForConnected(std::chrono::system_clock::now() +
                                   kSetupCallTimeout)) {
      std::fprintf(stderr, "parapath_loadgen: cannot connect to %s\n", target.c_str());
      return 1;
    }
    stubs.push_back(v1::PlannerService::NewStub(channel));
  }

  const std::string source =
      flags.scene_path.empty() ? flags.request_path
      : flags.all_queries
          ? absl::StrCat(flags.scene_path, " all ", requests->size(), " queries")
          : absl::StrCat(flags.scene_path, " query ", flags.query_index);
  std::string scene_id;
  if (flags.scene_id) {
    grpc::ClientContext context;
    context.set_deadline(std::chrono::system_clock::now() + kSetupCallTimeout);
    v1::PutSceneRequest put;
    *put.mutable_scene() = requests->front().scene();
    v1::PutSceneResponse stored;
    if (grpc::Status s = stubs[0]->PutScene(&context, put, &stored); !s.ok()) {
      std::fprintf(stderr, "parapath_loadgen: PutScene: %s\n", s.error_message().c_str());
      return 1;
    }
    scene_id = stored.scene_id();
    // All requests share the scene (one scene file); set_scene_id clears it.
    for (v1::PlanPathRequest& r : *requests) r.set_scene_id(scene_id);
  }

  // The first response to each request: what every later one must repeat.
  std::vector<Expected> expected(requests->size());
  uint32_t slices = 0;
  size_t found = 0;
  for (size_t i = 0; i < requests->size(); ++i) {
    grpc::ClientContext context;
    context.set_deadline(std::chrono::system_clock::now() + kSetupCallTimeout);
    v1::PlanPathResponse first;
    if (grpc::Status s = stubs[0]->PlanPath(&context, (*requests)[i], &first); !s.ok()) {
      std::fprintf(
          stderr, "parapath_loadgen: first PlanPath of request %zu: %s: %s\n", i,
          absl::StatusCodeToString(static_cast<absl::StatusCode>(s.error_code())).c_str(),
          s.error_message().c_str());
      return 1;
    }
    expected[i].status = first.status();
    expected[i].control_x = first.path().control().x();
    expected[i].control_y = first.path().control().y();
    if (first.status() == v1::PLAN_STATUS_FOUND) ++found;
    if (i > 0) continue;
    slices = first.stats().theta_slices();
    std::printf(
        "request: %s, %s, %u slices, %u edges, %zu request bytes; first answer %s%s\n",
        source.c_str(),
        scene_id.empty() ? "scene inline" : ("scene_id " + scene_id).c_str(),
        first.stats().theta_slices(), first.stats().scene_edges(),
        (*requests)[0].ByteSizeLong(), v1::PlanStatus_Name(first.status()).c_str(),
        first.status() == v1::PLAN_STATUS_FOUND
            ? absl::StrFormat(" control (%.17g, %.17g)", expected[0].control_x,
                              expected[0].control_y)
                  .c_str()
            : "");
  }
  if (requests->size() > 1) {
    std::printf("requests: %zu, taken in turn; %zu FOUND, %zu NO_PARABOLIC_PATH\n",
                requests->size(), found, requests->size() - found);
  }
  std::printf(
      "load: %s per level, %lld warmup calls, %d client thread(s), %d channel(s)\n",
      flags.duration_seconds > 0
          ? absl::StrFormat("%g s", flags.duration_seconds).c_str()
          : absl::StrFormat("%lld calls", static_cast<long long>(flags.calls)).c_str(),
      static_cast<long long>(flags.warmup), flags.client_threads, flags.channels);
  absl::PrintF("%11s %8s %8s %10s %9s %9s %9s %9s %9s %10s %10s %7s  %s\n", "concurrency",
               "calls", "errors", "calls/s", "p50_us", "p90_us", "p99_us", "max_us",
               "plan_us", "cli_cpu_us", "srv_cpu_us", "others",
               "server RSS MiB start / mid / end");

  std::vector<LevelResult> levels;
  bool clean = true;
  Workload work;
  work.requests = &*requests;
  work.expected = &expected;
  for (const int concurrency : flags.concurrency) {
    levels.push_back(RunLevel(stubs, &work, flags, concurrency, server.get()));
    PrintLevel(levels.back());
    clean = clean && levels.back().errors.empty() && levels.back().warmup_errors == 0;
  }
  // RSS growth from the first level's start (after its warm-up) to the end.
  std::string rss_growth = "null";
  if (server != nullptr && !levels.empty() && levels.front().rss_start_kib >= 0 &&
      levels.back().rss_end_kib >= 0) {
    const double base = static_cast<double>(levels.front().rss_start_kib);
    const double end = static_cast<double>(levels.back().rss_end_kib);
    const double percent = base > 0 ? (end - base) / base * 100.0 : 0.0;
    std::string verdict;
    bool within = true;
    if (flags.max_rss_growth_percent >= 0) {
      const double bound = base * (1.0 + flags.max_rss_growth_percent / 100.0) +
                           flags.max_rss_growth_mib * 1024.0;
      within = end <= bound;
      verdict = absl::StrFormat(", bound %.1f MiB (+%g%% + %g MiB): %s", bound / 1024.0,
                                flags.max_rss_growth_percent, flags.max_rss_growth_mib,
                                within ? "within" : "EXCEEDED");
    }
    std::printf("server RSS: %.1f MiB after warm-up, %.1f MiB at the end (%+.1f%%)%s\n",
                base / 1024.0, end / 1024.0, percent, verdict.c_str());
    rss_growth = absl::StrFormat("%.2f", percent);
    clean = clean && within;
  }
  const int client_threads = OwnThreads();

  std::string server_exit = "null";
  if (server != nullptr) {
    stubs.clear();
    const int code = server->Stop();
    server_exit = std::to_string(code);
    std::printf("server exit code: %d\n", code);
    clean = clean && code == 0;
    if (code == 0 && flags.server_log.empty()) unlink(log_path.c_str());
  }

  std::vector<std::string> level_json;
  for (const LevelResult& l : levels) level_json.push_back(LevelJson(l));
  std::printf(
      "{\"target\":%s,\"request\":%s,\"scene_id\":%s,\"theta_slices\":%u,"
      "\"client_threads\":%d,\"channels\":%d,\"client_os_threads\":%d,"
      "\"server_threads\":%s,\"levels\":[%s],\"server_rss_growth_percent\":%s,"
      "\"server_exit_code\":%s}\n",
      JsonString(target).c_str(), JsonString(source).c_str(),
      scene_id.empty() ? "null" : JsonString(scene_id).c_str(), slices,
      flags.client_threads, flags.channels, client_threads,
      server != nullptr ? std::to_string(flags.server_threads).c_str() : "null",
      absl::StrJoin(level_json, ",").c_str(), rss_growth.c_str(), server_exit.c_str());
  return clean ? 0 : 3;
}

}  // namespace
}  // namespace parapath

int main(int argc, char** argv) {
  parapath::Flags flags;
  CLI::App app{"parapath_loadgen: closed-loop PlanPath load against parapath_server"};
  app.add_option("--target", flags.target,
                 "Server HOST:PORT; when absent, start --server-binary on 127.0.0.1:0");
  auto* request =
      app.add_option("--request", flags.request_path, "PlanPathRequest JSON file")
          ->capture_default_str();
  auto* scene = app.add_option("--scene", flags.scene_path,
                               "Scene JSON file; the request is one query of --queries");
  app.add_option("--queries", flags.queries_path,
                 "QuerySet JSON file (default: --scene with .queries.json)")
      ->needs(scene);
  app.add_option("--query-index", flags.query_index, "Which query of --queries")
      ->needs(scene)
      ->capture_default_str();
  request->excludes(scene);
  app.add_flag("--scene-id", flags.scene_id,
               "PutScene the scene first and send calls by scene_id");
  app.add_option("--slices", flags.slices, "Override options.theta_slices (0: keep)")
      ->capture_default_str();
  app.add_option("--concurrency", flags.concurrency, "Calls in flight, one level each")
      ->delimiter(',')
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  auto* calls = app.add_option("--calls", flags.calls, "Measured calls per level")
                    ->check(CLI::PositiveNumber)
                    ->capture_default_str();
  app.add_option("--duration", flags.duration_seconds,
                 "Seconds per level, instead of --calls")
      ->check(CLI::PositiveNumber)
      ->excludes(calls);
  app.add_option("--warmup", flags.warmup, "Uncounted calls before each level")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  app.add_option("--client-threads", flags.client_threads,
                 "Threads driving the completion queues")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  app.add_option("--channels", flags.channels, "gRPC channels (connections)")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  app.add_option("--deadline-ms", flags.deadline_ms, "Deadline of each call")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  app.add_option("--server-binary", flags.server_binary,
                 "parapath_server to start without --target")
      ->capture_default_str();
  app.add_option("--server-threads", flags.server_threads,
                 "--threads of the started server (mapper pool)")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  app.add_option(
         "--server-arg", flags.server_args,
         "More arguments for the started server, e.g. --server-arg=--log-level=warn")
      ->allow_extra_args(false);
  app.add_option(
      "--server-log", flags.server_log,
      "The started server's stderr (default: a temporary file, removed after a "
      "clean run)");
  app.add_flag("--all-queries", flags.all_queries,
               "Every query of --queries is a request; calls take them in turn")
      ->needs(scene);
  app.add_option("--rss-sample-ms", flags.rss_sample_ms,
                 "Period of the server VmRSS samples (a server started here)")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  auto* growth = app.add_option("--max-rss-growth-percent", flags.max_rss_growth_percent,
                                "Fail (exit 3) when the server's final RSS exceeds the "
                                "first level's after warm-up by more than this percent "
                                "plus --max-rss-growth-mib");
  app.add_option("--max-rss-growth-mib", flags.max_rss_growth_mib,
                 "The fixed part of that bound, MiB")
      ->needs(growth)
      ->capture_default_str();
  CLI11_PARSE(app, argc, argv);
  std::setvbuf(stdout, nullptr, _IOLBF, 0);  // Lines appear as levels finish.
  return parapath::Run(flags);
}
