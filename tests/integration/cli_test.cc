// Runs the real `parapath` binary and checks what it prints and how it exits:
// in embedded mode, and with --server against a real parapath_server
// subprocess, whose output must be the embedded mode's apart from PlanStats
// timings.

#include <fcntl.h>
#include <pty.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <initializer_list>
#include <optional>
#include <regex>
#include <sstream>
#include <string>
#include <vector>

#include "absl/strings/match.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_join.h"
#include "absl/strings/str_split.h"
#include "absl/strings/strip.h"
#include "google/protobuf/util/message_differencer.h"
#include "gtest/gtest.h"
#include "parapath/v1/cps.pb.h"
#include "parapath/v1/plan.pb.h"
#include "parapath/v1/queries.pb.h"
#include "proto/json.h"
#include "tests/integration/test_certificates.h"
#include "tests/unit/render/svg_dom.h"

#ifndef PARAPATH_CLI
#error "PARAPATH_CLI must name the parapath binary"
#endif
#ifndef PARAPATH_SERVER
#error "PARAPATH_SERVER must name the parapath_server binary"
#endif

namespace parapath {
namespace {

namespace fs = std::filesystem;

struct CliRun {
  int exit_code = -1;
  std::string out;
  std::string err;
};

std::string ReadAll(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

std::string Quote(const std::string& arg) {
  std::string q = "'";
  for (char c : arg) {
    if (c == '\'') {
      q += "'\\''";
    } else {
      q += c;
    }
  }
  return q + "'";
}

// Runs `parapath args...`, capturing stdout, stderr and the exit code.
CliRun RunCli(const std::vector<std::string>& args) {
  static int counter = 0;
  const std::string base =
      absl::StrCat(testing::TempDir(), "cli_test_", ::getpid(), "_", counter++);
  std::string command = Quote(PARAPATH_CLI);
  for (const std::string& a : args) absl::StrAppend(&command, " ", Quote(a));
  absl::StrAppend(&command, " >", Quote(base + ".out"), " 2>", Quote(base + ".err"));
  const int status = std::system(command.c_str());
  CliRun run;
  run.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  run.out = ReadAll(base + ".out");
  run.err = ReadAll(base + ".err");
  fs::remove(base + ".out");
  fs::remove(base + ".err");
  return run;
}

std::string Example(const std::string& name) {
  return absl::StrCat(PARAPATH_SOURCE_DIR, "/examples/", name);
}

std::string WriteTemp(const std::string& name, const std::string& text) {
  const std::string path = testing::TempDir() + name;
  std::ofstream(path) << text;
  return path;
}

std::vector<std::string> Lines(const std::string& text) {
  std::vector<std::string> lines = absl::StrSplit(text, '\n', absl::SkipEmpty());
  return lines;
}

// Timing fields differ from run to run; everything else must not.
template <typename Response>  // PlanPathResponse or PlanBatchResponse.
void ClearTimings(Response* r) {
  r->mutable_stats()->clear_map_seconds();
  r->mutable_stats()->clear_select_seconds();
}

template <typename Response>
bool SameIgnoringTimings(Response a, Response b) {
  ClearTimings(&a);
  ClearTimings(&b);
  return google::protobuf::util::MessageDifferencer::Equals(a, b);
}

TEST(CliPlan, AnswersEveryExample) {
  std::vector<fs::path> files;
  for (const auto& entry :
       fs::directory_iterator(absl::StrCat(PARAPATH_SOURCE_DIR, "/examples"))) {
    if (absl::EndsWith(entry.path().filename().string(), ".request.json")) {
      files.push_back(entry.path());
    }
  }
  ASSERT_GE(files.size(), 5u);
  for (const fs::path& file : files) {
    SCOPED_TRACE(file.string());
    const CliRun run = RunCli({"plan", file.string()});
    EXPECT_EQ(run.exit_code, 0) << run.err;
    v1::PlanPathResponse response;
    ASSERT_TRUE(ParseJson(run.out, "stdout", &response).ok()) << run.out;
    const bool blocked = file.filename() == "blocked.request.json";
    EXPECT_EQ(response.status(),
              blocked ? v1::PLAN_STATUS_NO_PARABOLIC_PATH : v1::PLAN_STATUS_FOUND);
    EXPECT_EQ(response.has_path(), !blocked);
    EXPECT_GT(response.stats().theta_slices(), 0u);
    if (!blocked) {
      EXPECT_GE(response.path().clearance(), 0.0);
      EXPECT_GT(response.path().length(), 0.0);
    }
  }
}

TEST(CliPlan, PrintsProtoFieldNamesPretty) {
  const CliRun run = RunCli({"plan", Example("two_boxes.request.json")});
  ASSERT_EQ(run.exit_code, 0) << run.err;
  EXPECT_TRUE(absl::StrContains(run.out, "\"max_curvature\"")) << run.out;
  EXPECT_TRUE(absl::StrContains(run.out, "\"theta_slices\"")) << run.out;
  EXPECT_GT(Lines(run.out).size(), 10u);
}

TEST(CliPlan, HonoursSlices) {
  const CliRun run =
      RunCli({"plan", Example("two_boxes.request.json"), "--slices", "90"});
  ASSERT_EQ(run.exit_code, 0) << run.err;
  v1::PlanPathResponse response;
  ASSERT_TRUE(ParseJson(run.out, "stdout", &response).ok()) << run.out;
  EXPECT_EQ(response.stats().theta_slices(), 90u);

  // Before the subcommand too.
  const CliRun before =
      RunCli({"--slices", "90", "plan", Example("two_boxes.request.json")});
  ASSERT_EQ(before.exit_code, 0) << before.err;
  v1::PlanPathResponse response_before;
  ASSERT_TRUE(ParseJson(before.out, "stdout", &response_before).ok()) << before.out;
  EXPECT_TRUE(SameIgnoringTimings(response, response_before));
}

TEST(CliPlan, SameAnswerAtOneAndTwoThreads) {
  for (const char* name : {"two_boxes.request.json", "walls.request.json",
                           "hexagon_workspace.request.json"}) {
    SCOPED_TRACE(name);
    const CliRun one = RunCli({"plan", Example(name), "--threads", "1"});
    const CliRun two = RunCli({"plan", Example(name), "--threads", "2"});
    ASSERT_EQ(one.exit_code, 0) << one.err;
    ASSERT_EQ(two.exit_code, 0) << two.err;
    v1::PlanPathResponse a;
    v1::PlanPathResponse b;
    ASSERT_TRUE(ParseJson(one.out, "one", &a).ok());
    ASSERT_TRUE(ParseJson(two.out, "two", &b).ok());
    EXPECT_TRUE(SameIgnoringTimings(a, b)) << one.out << "\n---\n" << two.out;
  }
}

TEST(CliCps, PrintsEverySlice) {
  const CliRun run = RunCli({"cps", Example("two_boxes.request.json")});
  ASSERT_EQ(run.exit_code, 0) << run.err;
  v1::CpsGrid grid;
  ASSERT_TRUE(ParseJson(run.out, "stdout", &grid).ok()) << run.out.substr(0, 500);
  EXPECT_EQ(grid.theta_slices(), 360u);
  ASSERT_EQ(grid.slices_size(), 360);
  for (int k = 0; k < 360; ++k) {
    EXPECT_NEAR(grid.slices(k).theta(), 2 * M_PI * k / 360, 1e-12);
  }
  EXPECT_GT(grid.max_control_distance(), 0.0);
  EXPECT_EQ(grid.rho_cells(), 0u);
}

TEST(CliCps, HonoursSlicesAndRhoCells) {
  const CliRun run = RunCli(
      {"cps", Example("two_boxes.request.json"), "--slices", "48", "--rho-cells", "10"});
  ASSERT_EQ(run.exit_code, 0) << run.err;
  v1::CpsGrid grid;
  ASSERT_TRUE(ParseJson(run.out, "stdout", &grid).ok()) << run.out.substr(0, 500);
  EXPECT_EQ(grid.theta_slices(), 48u);
  EXPECT_EQ(grid.slices_size(), 48);
  EXPECT_EQ(grid.rho_cells(), 10u);
  EXPECT_EQ(grid.raster().size(), 480u);
}

TEST(CliCps, PrintsAFullGridWhenBlocked) {
  const CliRun run = RunCli({"cps", Example("blocked.request.json")});
  ASSERT_EQ(run.exit_code, 0) << run.err;
  v1::CpsGrid grid;
  ASSERT_TRUE(ParseJson(run.out, "stdout", &grid).ok());
  ASSERT_EQ(grid.slices_size(), 360);
  for (const v1::CpsSlice& s : grid.slices()) EXPECT_EQ(s.clear_size(), 0);
}

TEST(CliCps, SameGridAtOneAndTwoThreads) {
  const CliRun one = RunCli({"cps", Example("walls.request.json"), "--threads", "1"});
  const CliRun two = RunCli({"cps", Example("walls.request.json"), "--threads", "2"});
  ASSERT_EQ(one.exit_code, 0) << one.err;
  ASSERT_EQ(two.exit_code, 0) << two.err;
  EXPECT_EQ(one.out, two.out);
}

class CliBatchOmpl : public testing::Test {
 protected:
  void SetUp() override {
    const std::string dir = absl::StrCat(PARAPATH_SHARED_SCENES, "/ompl");
    scene_ = dir + "/BugTrap.scene.json";
    queries_ = dir + "/BugTrap.queries.json";
    if (!fs::exists(scene_) || !fs::exists(queries_)) {
      GTEST_SKIP() << "shared OMPL scenes not found under " << dir;
    }
  }
  std::string scene_;
  std::string queries_;
};

TEST_F(CliBatchOmpl, PrintsOneResponseAQuery) {
  v1::QuerySet queries;
  ASSERT_TRUE(ReadJsonFile(queries_, &queries).ok());
  ASSERT_EQ(queries.queries_size(), 40);

  const CliRun run = RunCli({"batch", scene_, queries_});
  EXPECT_EQ(run.exit_code, 0) << run.err;
  const std::vector<std::string> lines = Lines(run.out);
  ASSERT_EQ(lines.size(), 40u);
  int found = 0;
  for (size_t i = 0; i < lines.size(); ++i) {
    SCOPED_TRACE(i);
    v1::PlanBatchResponse response;
    ASSERT_TRUE(ParseJson(lines[i], "line", &response).ok()) << lines[i];
    EXPECT_NE(response.status(), v1::PLAN_STATUS_UNSPECIFIED);
    if (response.status() == v1::PLAN_STATUS_FOUND) {
      ++found;
      // In input order: line i answers queries[i].
      EXPECT_EQ(response.path().start().x(),
                queries.queries(static_cast<int>(i)).start().x());
      EXPECT_EQ(response.path().goal().y(),
                queries.queries(static_cast<int>(i)).goal().y());
    }
  }
  EXPECT_GT(found, 0);
}

TEST_F(CliBatchOmpl, SameAnswersAtOneAndTwoThreads) {
  const CliRun one =
      RunCli({"batch", scene_, queries_, "--threads", "1", "--slices", "120"});
  const CliRun two =
      RunCli({"batch", scene_, queries_, "--threads", "2", "--slices", "120"});
  ASSERT_EQ(one.exit_code, 0) << one.err;
  ASSERT_EQ(two.exit_code, 0) << two.err;
  const std::vector<std::string> a = Lines(one.out);
  const std::vector<std::string> b = Lines(two.out);
  ASSERT_EQ(a.size(), 40u);
  ASSERT_EQ(b.size(), 40u);
  for (size_t i = 0; i < a.size(); ++i) {
    SCOPED_TRACE(i);
    v1::PlanBatchResponse ra;
    v1::PlanBatchResponse rb;
    ASSERT_TRUE(ParseJson(a[i], "one", &ra).ok());
    ASSERT_TRUE(ParseJson(b[i], "two", &rb).ok());
    EXPECT_EQ(ra.stats().theta_slices(), 120u);
    EXPECT_TRUE(SameIgnoringTimings(ra, rb));
  }
}

TEST_F(CliBatchOmpl, TakesOptionsFromFlags) {
  const CliRun run =
      RunCli({"batch", scene_, queries_, "--objective", "SAFEST", "--robot-radius",
              "0.25", "--include-cps", "--slices", "36", "--path-samples", "4"});
  ASSERT_EQ(run.exit_code, 0) << run.err;
  const std::vector<std::string> lines = Lines(run.out);
  ASSERT_EQ(lines.size(), 40u);
  for (const std::string& line : lines) {
    v1::PlanBatchResponse r;
    ASSERT_TRUE(ParseJson(line, "line", &r).ok());
    EXPECT_EQ(r.cps().slices_size(), 36);
    EXPECT_GT(r.stats().kernel_edges(), r.stats().scene_edges());  // Grown by the radius.
    if (r.status() == v1::PLAN_STATUS_FOUND) {
      EXPECT_GE(r.path().clearance(), 0.25);
      EXPECT_EQ(r.path().samples_size(), 4);
    }
  }
}

constexpr char kSquareScene[] =
    R"({"workspace": {"points": [{"x": 0, "y": 0}, {"x": 10, "y": 0},
                                 {"x": 10, "y": 10}, {"x": 0, "y": 10}]},
        "obstacles": [{"points": [{"x": 4, "y": 4}, {"x": 6, "y": 4},
                                  {"x": 6, "y": 6}, {"x": 4, "y": 6}]}]})";

TEST(CliBatch, ReportsABadQueryOnItsOwnLine) {
  const std::string scene = WriteTemp("square.scene.json", kSquareScene);
  const std::string queries = WriteTemp("mixed.queries.json", R"({"queries": [
      {"start": {"x": 1, "y": 1}, "goal": {"x": 9, "y": 1}},
      {"start": {"x": 5, "y": 5}, "goal": {"x": 9, "y": 1}},
      {"start": {"x": 1, "y": 9}, "goal": {"x": 9, "y": 9}}]})");
  const CliRun run = RunCli({"batch", scene, queries});
  EXPECT_EQ(run.exit_code, 2);
  const std::vector<std::string> lines = Lines(run.out);
  ASSERT_EQ(lines.size(), 3u) << run.out;
  // Every line, the refused query's too, is a PlanBatchResponse in proto JSON.
  std::vector<v1::PlanBatchResponse> answers(lines.size());
  for (size_t i = 0; i < lines.size(); ++i) {
    ASSERT_TRUE(ParseJson(lines[i], absl::StrCat("line ", i), &answers[i]).ok())
        << lines[i];
    EXPECT_EQ(answers[i].index(), i) << lines[i];
  }
  EXPECT_EQ(answers[0].status(), v1::PLAN_STATUS_FOUND);
  EXPECT_EQ(answers[2].status(), v1::PLAN_STATUS_FOUND);
  EXPECT_FALSE(answers[0].has_error());
  EXPECT_EQ(answers[1].status(), v1::PLAN_STATUS_UNSPECIFIED);
  ASSERT_TRUE(answers[1].has_error()) << lines[1];
  EXPECT_EQ(answers[1].error().code(),
            static_cast<int>(absl::StatusCode::kInvalidArgument))
      << lines[1];
  EXPECT_EQ(answers[1].error().message(), "queries[1].start: inside scene.obstacles[0]")
      << lines[1];
  EXPECT_TRUE(absl::StrContains(run.err, "queries[1].start: inside scene.obstacles[0]"))
      << run.err;
}

TEST(CliBatch, ABadSceneFailsTheBatch) {
  const std::string scene =
      WriteTemp("bad.scene.json",
                R"({"workspace": {"points": [{"x": 0, "y": 0}, {"x": 1, "y": 0}]}})");
  const std::string queries = WriteTemp(
      "one.queries.json",
      R"({"queries": [{"start": {"x": 1, "y": 1}, "goal": {"x": 2, "y": 2}}]})");
  const CliRun run = RunCli({"batch", scene, queries});
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_TRUE(run.out.empty()) << run.out;
  EXPECT_TRUE(
      absl::StrContains(run.err, scene + ": scene.workspace.points: has 2 points"))
      << run.err;
}

TEST(CliBatch, AcceptsFirstFound) {
  const std::string scene = WriteTemp("square.scene.json", kSquareScene);
  const std::string queries = WriteTemp("ff.queries.json", R"({"queries": [
      {"start": {"x": 1, "y": 1}, "goal": {"x": 9, "y": 1}},
      {"start": {"x": 1, "y": 5}, "goal": {"x": 9, "y": 5}},
      {"start": {"x": 5, "y": 1}, "goal": {"x": 5, "y": 9}}]})");
  for (const bool include_cps : {false, true}) {
    SCOPED_TRACE(include_cps);
    std::vector<std::string> args = {"batch", scene, queries, "--objective",
                                     "FIRST_FOUND"};
    if (include_cps) args.push_back("--include-cps");
    const CliRun run = RunCli(args);
    ASSERT_EQ(run.exit_code, 0) << run.err;
    const std::vector<std::string> lines = Lines(run.out);
    ASSERT_EQ(lines.size(), 3u) << run.out;
    for (size_t i = 0; i < lines.size(); ++i) {
      SCOPED_TRACE(i);
      v1::PlanBatchResponse r;
      ASSERT_TRUE(ParseJson(lines[i], "line", &r).ok()) << lines[i];
      EXPECT_EQ(r.status(), v1::PLAN_STATUS_FOUND);
      EXPECT_GT(r.path().clearance(), 0.0);
      EXPECT_EQ(r.stats().theta_slices(), 360u);
      if (include_cps) {
        EXPECT_EQ(r.stats().slices_mapped(), 360u);
        EXPECT_EQ(r.cps().slices_size(), 360);
      } else {
        EXPECT_LT(r.stats().slices_mapped(), 360u);  // Stopped at its first path.
        EXPECT_FALSE(r.has_cps());
      }
    }
  }
}

TEST(CliPlan, AcceptsFirstFoundInTheRequest) {
  const std::string request =
      WriteTemp("ff.request.json", absl::StrCat(R"({"scene": )", kSquareScene,
                                                R"(, "start": {"x": 1, "y": 5},
                                                   "goal": {"x": 9, "y": 5},
                                                   "options": {"objective": "FIRST_FOUND"}})"));
  const CliRun run = RunCli({"plan", request});
  ASSERT_EQ(run.exit_code, 0) << run.err;
  v1::PlanPathResponse r;
  ASSERT_TRUE(ParseJson(run.out, "out", &r).ok()) << run.out;
  EXPECT_EQ(r.status(), v1::PLAN_STATUS_FOUND);
  EXPECT_GT(r.stats().slices_mapped(), 0u);
  EXPECT_LT(r.stats().slices_mapped(), 360u);
}

TEST(CliErrors, BadInputNamesTheFieldAndExitsWithTwo) {
  struct Case {
    std::string name;
    std::string json;
    std::string expected;  // In stderr.
  };
  const std::string workspace =
      R"("workspace": {"points": [{"x": 0, "y": 0}, {"x": 10, "y": 0}, {"x": 10, "y": 10}]})";
  const std::vector<Case> cases = {
      {"two-point obstacle",
       absl::StrCat(R"({"scene": {)", workspace,
                    R"(, "obstacles": [{"points": [{"x": 1, "y": 1}, {"x": 2, "y": 2}]}]},
                        "start": {"x": 5, "y": 1}, "goal": {"x": 8, "y": 2}})"),
       "scene.obstacles[0].points: has 2 points, fewer than 3"},
      {"start outside",
       absl::StrCat(R"({"scene": {)", workspace,
                    R"(}, "start": {"x": -5, "y": 1}, "goal": {"x": 8, "y": 2}})"),
       "start: outside scene.workspace"},
      {"theta slices",
       absl::StrCat(R"({"scene": {)", workspace,
                    R"(}, "start": {"x": 5, "y": 1}, "goal": {"x": 8, "y": 2},
                        "options": {"theta_slices": 2}})"),
       "options.theta_slices: 2 is outside"},
      {"typo", R"({"scene": {}, "strat": {"x": 1}})", "strat"},
      {"not JSON", "{{", "not a valid parapath.v1.PlanPathRequest"},
      {"scene_id", R"({"scene_id": "abc", "start": {"x": 1}, "goal": {"x": 2}})",
       "scene_id: stored scenes need a server"},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.name);
    const std::string path = WriteTemp("bad.request.json", c.json);
    for (const char* command : {"plan", "cps"}) {
      SCOPED_TRACE(command);
      const CliRun run = RunCli({command, path});
      EXPECT_EQ(run.exit_code, 2);
      EXPECT_TRUE(run.out.empty()) << run.out;
      EXPECT_TRUE(absl::StrContains(run.err, c.expected)) << run.err;
      EXPECT_TRUE(absl::StrContains(run.err, path)) << run.err;
    }
  }
}

TEST(CliErrors, UsageErrorsExitWithTwo) {
  const std::vector<std::vector<std::string>> cases = {
      {},
      {"plan"},
      {"plan", "/no/such/file.json"},
      {"render", Example("two_boxes.request.json")},
      {"plan", Example("two_boxes.request.json"), "--threads", "0"},
      {"batch", Example("two_boxes.request.json")},
      {"batch", Example("two_boxes.request.json"), Example("two_boxes.request.json"),
       "--objective", "FASTEST"},
  };
  for (const auto& args : cases) {
    SCOPED_TRACE(absl::StrJoin(args, " "));
    const CliRun run = RunCli(args);
    EXPECT_EQ(run.exit_code, 2) << run.err;
    EXPECT_FALSE(run.err.empty());
  }
}

TEST(CliErrors, HelpExitsWithZero) {
  const CliRun run = RunCli({"--help"});
  EXPECT_EQ(run.exit_code, 0);
  EXPECT_TRUE(absl::StrContains(run.out, "batch")) << run.out;
  // The exit codes, batch's among them, are documented.
  EXPECT_TRUE(absl::StrContains(run.out, "The exit code is the worst over the\nqueries"))
      << run.out;
}

TEST(CliErrors, VersionNamesTheVersionCommitAndBuildType) {
  const CliRun run = RunCli({"--version"});
  EXPECT_EQ(run.exit_code, 0) << run.err;
  std::smatch m;
  ASSERT_TRUE(std::regex_match(
      run.out, m,
      std::regex(R"(parapath (\S+) \(commit ([0-9a-f]{12}|unknown), (\w+) build\)\n)")))
      << run.out;
  EXPECT_EQ(m[1].str(), PARAPATH_VERSION);
  EXPECT_EQ(m[3].str(), PARAPATH_BUILD_TYPE);
}

// ---- --server: the same commands against a parapath_server subprocess ---------

// parapath_server --listen 127.0.0.1:0 `flags`... as a child process; the
// port is read from its "parapath_server listening on HOST:PORT" line.
// SIGTERM at the end.
class ServerProcess {
 public:
  explicit ServerProcess(const std::vector<std::string>& flags = {}) {
    std::vector<std::string> args = {PARAPATH_SERVER, "--listen", "127.0.0.1:0",
                                     "--threads",     "2",        "--log-level",
                                     "warn"};
    args.insert(args.end(), flags.begin(), flags.end());
    std::vector<char*> argv;
    for (std::string& arg : args) argv.push_back(arg.data());
    argv.push_back(nullptr);
    int out[2];
    if (pipe(out) != 0) return;
    pid_ = fork();
    if (pid_ == 0) {
      dup2(out[1], STDOUT_FILENO);
      close(out[0]);
      close(out[1]);
      execv(PARAPATH_SERVER, argv.data());
      _exit(127);
    }
    close(out[1]);
    if (pid_ < 0) {
      close(out[0]);
      return;
    }
    out_ = out[0];  // Kept open while the server runs: it may print more.
    // The first line, however long the server takes to bind.
    std::string line;
    char c = 0;
    while (read(out_, &c, 1) == 1 && c != '\n') line += c;
    constexpr absl::string_view kPrefix = "parapath_server listening on ";
    absl::string_view address = line;
    if (absl::ConsumePrefix(&address, kPrefix)) {
      target_ = std::string(address);
      port_ = std::atoi(std::string(address.substr(address.rfind(':') + 1)).c_str());
    }
    first_line_ = line;
  }

  ~ServerProcess() {
    if (pid_ <= 0) return;
    kill(pid_, SIGTERM);
    int status = 0;
    waitpid(pid_, &status, 0);
    if (out_ >= 0) close(out_);
  }

  ServerProcess(const ServerProcess&) = delete;
  ServerProcess& operator=(const ServerProcess&) = delete;

  // "127.0.0.1:PORT"; empty when the server did not start.
  [[nodiscard]] const std::string& target() const { return target_; }
  [[nodiscard]] int port() const { return port_; }
  [[nodiscard]] const std::string& first_line() const { return first_line_; }

 private:
  pid_t pid_ = -1;
  int out_ = -1;  // The read end of the server's stdout.
  std::string target_;
  int port_ = 0;
  std::string first_line_;
};

// The output with the PlanStats timings (which differ from run to run) zeroed,
// in the pretty and the compact form alike.
std::string WithoutTimings(const std::string& text) {
  static const std::regex kTiming(R"re("(map|select)_seconds":\s*[-+0-9.eE]+)re");
  return std::regex_replace(text, kTiming, "\"$1_seconds\":0");
}

// Every *.request.json of the examples and of the shared OMPL worlds.
std::vector<std::string> RequestFiles() {
  std::vector<std::string> files;
  for (const std::string& dir : {absl::StrCat(PARAPATH_SOURCE_DIR, "/examples"),
                                 absl::StrCat(PARAPATH_SHARED_SCENES, "/ompl")}) {
    if (!fs::is_directory(dir)) continue;
    for (const auto& entry : fs::directory_iterator(dir)) {
      if (absl::EndsWith(entry.path().filename().string(), ".request.json")) {
        files.push_back(entry.path().string());
      }
    }
  }
  std::sort(files.begin(), files.end());
  return files;
}

class CliServer : public testing::Test {
 protected:
  static void SetUpTestSuite() { server_ = new ServerProcess(); }
  static void TearDownTestSuite() {
    delete server_;
    server_ = nullptr;
  }

  void SetUp() override {
    ASSERT_FALSE(server_->target().empty())
        << "parapath_server did not start; its first line: " << server_->first_line();
  }

  // `args` with --server appended.
  static CliRun RunServer(std::vector<std::string> args) {
    args.push_back("--server");
    args.push_back(server_->target());
    return RunCli(args);
  }

  // Runs `args` embedded and with --server; both must exit and print the same,
  // timings aside.
  static void ExpectSameAsEmbedded(const std::vector<std::string>& args) {
    SCOPED_TRACE(absl::StrJoin(args, " "));
    const CliRun embedded = RunCli(args);
    const CliRun served = RunServer(args);
    EXPECT_EQ(served.exit_code, embedded.exit_code) << served.err;
    EXPECT_EQ(WithoutTimings(served.out), WithoutTimings(embedded.out));
    EXPECT_EQ(served.err, embedded.err);
  }

  static ServerProcess* server_;
};

ServerProcess* CliServer::server_ = nullptr;

TEST_F(CliServer, PlanPrintsWhatEmbeddedPrints) {
  const std::vector<std::string> files = RequestFiles();
  ASSERT_GE(files.size(), 5u);
  if (!fs::is_directory(absl::StrCat(PARAPATH_SHARED_SCENES, "/ompl"))) {
    std::cerr << "note: shared OMPL scenes not found; examples only\n";
  }
  for (const std::string& file : files) {
    ExpectSameAsEmbedded({"plan", file});
  }
  ExpectSameAsEmbedded({"plan", Example("walls.request.json"), "--slices", "90"});
}

TEST_F(CliServer, CpsPrintsWhatEmbeddedPrints) {
  for (const std::string& file : RequestFiles()) {
    ExpectSameAsEmbedded({"cps", file});
  }
  // With a raster, which comes in the stream's last chunk.
  ExpectSameAsEmbedded(
      {"cps", Example("two_boxes.request.json"), "--slices", "48", "--rho-cells", "10"});
}

TEST_F(CliServer, BatchPrintsWhatEmbeddedPrints) {
  // Each example as a one-scene batch of its own query and its reverse.
  for (const std::string& file : RequestFiles()) {
    if (!absl::StartsWith(file, absl::StrCat(PARAPATH_SOURCE_DIR, "/examples"))) continue;
    SCOPED_TRACE(file);
    v1::PlanPathRequest request;
    ASSERT_TRUE(ReadJsonFile(file, &request).ok());
    v1::QuerySet queries;
    v1::Query* forth = queries.add_queries();
    *forth->mutable_start() = request.start();
    *forth->mutable_goal() = request.goal();
    v1::Query* back = queries.add_queries();
    *back->mutable_start() = request.goal();
    *back->mutable_goal() = request.start();
    const std::string stem = fs::path(file).stem().stem().string();
    const std::string scene_path =
        WriteTemp(stem + ".scene.json", *ToJson(request.scene(), JsonStyle::kCompact));
    const std::string queries_path =
        WriteTemp(stem + ".queries.json", *ToJson(queries, JsonStyle::kCompact));
    ExpectSameAsEmbedded({"batch", scene_path, queries_path});
  }
}

TEST_F(CliServer, BatchOfEveryOmplWorldPrintsWhatEmbeddedPrints) {
  const std::string dir = absl::StrCat(PARAPATH_SHARED_SCENES, "/ompl");
  if (!fs::is_directory(dir))
    GTEST_SKIP() << "shared OMPL scenes not found under " << dir;
  int worlds = 0;
  for (const auto& entry : fs::directory_iterator(dir)) {
    const std::string name = entry.path().filename().string();
    if (!absl::EndsWith(name, ".scene.json")) continue;
    const std::string stem(absl::StripSuffix(name, ".scene.json"));
    const std::string queries = absl::StrCat(dir, "/", stem, ".queries.json");
    if (!fs::exists(queries)) continue;
    ++worlds;
    ExpectSameAsEmbedded({"batch", entry.path().string(), queries});
    ExpectSameAsEmbedded({"batch", entry.path().string(), queries, "--objective",
                          "SAFEST", "--robot-radius", "0.1", "--slices", "72",
                          "--path-samples", "3", "--include-cps"});
  }
  EXPECT_GE(worlds, 1);
}

TEST_F(CliServer, BatchReportsABadQueryOnItsOwnLine) {
  const std::string scene = WriteTemp("square.scene.json", kSquareScene);
  const std::string queries = WriteTemp("mixed.queries.json", R"({"queries": [
      {"start": {"x": 1, "y": 1}, "goal": {"x": 9, "y": 1}},
      {"start": {"x": 5, "y": 5}, "goal": {"x": 9, "y": 1}},
      {"start": {"x": 1, "y": 9}, "goal": {"x": 9, "y": 9}},
      {"start": {"x": 1, "y": 9}, "goal": {"x": 1, "y": 9}}]})");
  ExpectSameAsEmbedded({"batch", scene, queries});
  const CliRun run = RunServer({"batch", scene, queries});
  EXPECT_EQ(run.exit_code, 2);
  const std::vector<std::string> lines = Lines(run.out);
  ASSERT_EQ(lines.size(), 4u) << run.out;
  EXPECT_TRUE(absl::StrContains(lines[1], "queries[1].start: inside scene.obstacles[0]"))
      << lines[1];
  v1::PlanBatchResponse refused;
  ASSERT_TRUE(ParseJson(lines[3], "line 3", &refused).ok()) << lines[3];
  EXPECT_EQ(refused.index(), 3u);
  ASSERT_TRUE(refused.has_error()) << lines[3];
  EXPECT_EQ(refused.error().code(), static_cast<int>(absl::StatusCode::kInvalidArgument));
}

TEST_F(CliServer, BadInputReadsAsInEmbeddedMode) {
  const std::string workspace =
      R"("workspace": {"points": [{"x": 0, "y": 0}, {"x": 10, "y": 0}, {"x": 10, "y": 10}]})";
  const std::vector<std::string> requests = {
      absl::StrCat(R"({"scene": {)", workspace,
                   R"(, "obstacles": [{"points": [{"x": 1, "y": 1}, {"x": 2, "y": 2}]}]},
                       "start": {"x": 5, "y": 1}, "goal": {"x": 8, "y": 2}})"),
      absl::StrCat(R"({"scene": {)", workspace,
                   R"(}, "start": {"x": -5, "y": 1}, "goal": {"x": 8, "y": 2}})"),
      absl::StrCat(R"({"scene": {)", workspace,
                   R"(}, "start": {"x": 5, "y": 1}, "goal": {"x": 8, "y": 2},
                       "options": {"theta_slices": 2}})"),
      absl::StrCat(R"({"scene": {)", workspace,
                   R"(}, "start": {"x": 5, "y": 1}, "goal": {"x": 5, "y": 1}})"),
      absl::StrCat(R"({"start": {"x": 5, "y": 1}, "goal": {"x": 8, "y": 2}})"),
      R"({"scene": {}, "strat": {"x": 1}})",
      "{{",
  };
  for (size_t i = 0; i < requests.size(); ++i) {
    const std::string path =
        WriteTemp(absl::StrCat("bad", i, ".request.json"), requests[i]);
    for (const char* command : {"plan", "cps"}) {
      ExpectSameAsEmbedded({command, path});
      EXPECT_EQ(RunServer({command, path}).exit_code, 2);
    }
  }
  const std::string bad_scene =
      WriteTemp("bad.scene.json",
                R"({"workspace": {"points": [{"x": 0, "y": 0}, {"x": 1, "y": 0}]}})");
  const std::string queries = WriteTemp(
      "one.queries.json",
      R"({"queries": [{"start": {"x": 1, "y": 1}, "goal": {"x": 2, "y": 2}}]})");
  ExpectSameAsEmbedded({"batch", bad_scene, queries});
  const std::string scene = WriteTemp("square.scene.json", kSquareScene);
  ExpectSameAsEmbedded({"batch", scene, queries, "--slices", "3"});
}

TEST_F(CliServer, SendsAStoredSceneIdToTheServer) {
  // Embedded mode refuses a scene_id; the server looks it up (and knows none).
  const std::string path =
      WriteTemp("scene_id.request.json",
                R"({"scene_id": "sha256:0123", "start": {"x": 1}, "goal": {"x": 2}})");
  const CliRun run = RunServer({"plan", path});
  EXPECT_EQ(run.exit_code, 1);
  EXPECT_TRUE(run.out.empty()) << run.out;
  EXPECT_TRUE(absl::StrContains(run.err, "scene_id: no scene \"sha256:0123\""))
      << run.err;
  EXPECT_TRUE(absl::StrContains(run.err, "[NOT_FOUND]")) << run.err;
}

TEST_F(CliServer, ServerFlagGoesBeforeOrAfterTheSubcommand) {
  const CliRun after = RunServer({"plan", Example("two_boxes.request.json")});
  const CliRun before =
      RunCli({"--server", server_->target(), "plan", Example("two_boxes.request.json")});
  ASSERT_EQ(after.exit_code, 0) << after.err;
  ASSERT_EQ(before.exit_code, 0) << before.err;
  EXPECT_EQ(WithoutTimings(before.out), WithoutTimings(after.out));
}

TEST_F(CliServer, DrawsNoProgressWhenStderrIsNotATerminal) {
  const CliRun run = RunServer({"cps", Example("two_boxes.request.json")});
  ASSERT_EQ(run.exit_code, 0);
  EXPECT_TRUE(run.err.empty()) << run.err;
}

TEST_F(CliServer, DrawsProgressOnATerminal) {
  const std::string out_path =
      absl::StrCat(testing::TempDir(), "cli_test_tty_", ::getpid(), ".out");
  const std::string request = Example("two_boxes.request.json");
  const std::string target = server_->target();
  int master = -1;
  const pid_t pid = forkpty(&master, nullptr, nullptr, nullptr);
  ASSERT_GE(pid, 0);
  if (pid == 0) {  // stdout to a file, stderr on the terminal.
    const int fd = open(out_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    dup2(fd, STDOUT_FILENO);
    close(fd);
    execl(PARAPATH_CLI, PARAPATH_CLI, "cps", request.c_str(), "--slices", "3600",
          "--server", target.c_str(), static_cast<char*>(nullptr));
    _exit(127);
  }
  std::string terminal;
  char buffer[4096];
  for (;;) {
    const ssize_t n = read(master, buffer, sizeof(buffer));
    if (n <= 0) break;  // EIO once the child has gone.
    terminal.append(buffer, static_cast<size_t>(n));
  }
  close(master);
  int status = 0;
  waitpid(pid, &status, 0);
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 0) << terminal;
  EXPECT_TRUE(absl::StrContains(terminal, "\rmapping [")) << terminal;
  EXPECT_TRUE(absl::StrContains(
      terminal, "mapping [##############################] 3600/3600 slices"))
      << terminal;

  // The grid on stdout is the embedded mode's.
  const CliRun embedded =
      RunCli({"cps", Example("two_boxes.request.json"), "--slices", "3600"});
  EXPECT_EQ(ReadAll(out_path), embedded.out);
  fs::remove(out_path);
}

TEST(CliServerErrors, UnreachableServerExitsWithOne) {
  // A port nothing listens on: bind one, then close it.
  std::string target;
  {
    ServerProcess probe;
    ASSERT_FALSE(probe.target().empty()) << probe.first_line();
    target = probe.target();
  }
  for (
      const std::vector<std::string>& args :
      {std::vector<std::string>{"plan", Example("two_boxes.request.json")},
       {"cps", Example("two_boxes.request.json")},
       {"batch", WriteTemp("square.scene.json", kSquareScene),
        WriteTemp(
            "one.queries.json",
            R"({"queries": [{"start": {"x": 1, "y": 1}, "goal": {"x": 9, "y": 1}}]})")}}) {
    SCOPED_TRACE(args[0]);
    std::vector<std::string> with_server = args;
    with_server.push_back("--server");
    with_server.push_back(target);
    const CliRun run = RunCli(with_server);
    EXPECT_EQ(run.exit_code, 1);
    EXPECT_TRUE(run.out.empty()) << run.out;
    EXPECT_TRUE(absl::StrContains(run.err, "cannot reach server at " + target))
        << run.err;
    EXPECT_TRUE(absl::StrContains(run.err, "[UNAVAILABLE]")) << run.err;
  }
}

// --- TLS and bearer tokens (--tls-ca, --tls-cert, --tls-key, --auth-token-file)
// and --server addresses, for 2D and 3D files alike: the 2D and the 3D
// backends are built with the same client options (ServerClientOptions).

// The files of one dimension: a plan request, a scene and queries for batch.
struct Files {
  std::string request;
  std::string scene;
  std::string queries;
};

// A cube in a 10^3 room (3D files are recognised by their content).
constexpr char kCubeScene3[] = R"({"workspace": {"min": {"x": 0, "y": 0, "z": 0},
  "max": {"x": 10, "y": 10, "z": 10}},
  "boxes": [{"min": {"x": 4, "y": 4, "z": 4}, "max": {"x": 6, "y": 6, "z": 6}}]})";

Files FilesOf(bool three_d) {
  if (!three_d) {
    return {
        Example("two_boxes.request.json"), WriteTemp("tls.scene.json", kSquareScene),
        WriteTemp(
            "tls.queries.json",
            R"({"queries": [{"start": {"x": 1, "y": 1}, "goal": {"x": 9, "y": 1}}]})")};
  }
  return {
      WriteTemp("tls.request3.json", absl::StrCat(R"({"scene": )", kCubeScene3,
                                                  R"(, "start": {"x": 1, "y": 5, "z": 5},
                                 "goal": {"x": 9, "y": 5, "z": 5},
                                 "options": {"phi_slices": 6, "theta_slices": 90}})")),
      WriteTemp("tls.scene3.json", kCubeScene3),
      WriteTemp("tls.queries3.json",
                R"({"queries": [{"start": {"x": 1, "y": 2, "z": 5},
                                     "goal": {"x": 9, "y": 8, "z": 5}}]})")};
}

class CliServerSecurity : public testing::TestWithParam<bool> {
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
    files_ = FilesOf(GetParam());
  }
  static integration::TestCertificates* certs_;
  static std::string* error_;
  Files files_;
};

integration::TestCertificates* CliServerSecurity::certs_ = nullptr;
std::string* CliServerSecurity::error_ = nullptr;

INSTANTIATE_TEST_SUITE_P(TwoAndThreeD, CliServerSecurity, testing::Values(false, true),
                         [](const testing::TestParamInfo<bool>& param) {
                           return param.param ? "Files3D" : "Files2D";
                         });

TEST_P(CliServerSecurity, PlansOverTlsWithATokenAndFailsWithoutEither) {
  const std::string token_file =
      certs_->Write("cli-token", "# the fleet's token\ncli-token-0123456789abcdef\n");
  ServerProcess server({"--tls-cert", certs_->Path("server.pem"), "--tls-key",
                        certs_->Path("server.key"), "--auth-token-file", token_file});
  ASSERT_FALSE(server.target().empty()) << server.first_line();
  const std::string& request = files_.request;
  const CliRun embedded = RunCli({"plan", request});
  ASSERT_EQ(embedded.exit_code, 0) << embedded.err;

  const CliRun served = RunCli({"plan", request, "--server", server.target(), "--tls-ca",
                                certs_->Path("ca.pem"), "--auth-token-file", token_file});
  EXPECT_EQ(served.exit_code, 0) << served.err;
  EXPECT_EQ(WithoutTimings(served.out), WithoutTimings(embedded.out));

  // The CPS call and the batch (with its PutScene in 2D) carry the token too.
  const CliRun cps = RunCli({"cps", request, "--server", server.target(), "--tls-ca",
                             certs_->Path("ca.pem"), "--auth-token-file", token_file});
  EXPECT_EQ(cps.exit_code, 0) << cps.err;
  const CliRun batch =
      RunCli({"batch", files_.scene, files_.queries, "--server", server.target(),
              "--tls-ca", certs_->Path("ca.pem"), "--auth-token-file", token_file});
  EXPECT_EQ(batch.exit_code, 0) << batch.err;
  EXPECT_EQ(Lines(batch.out).size(), 1u) << batch.out;

  const CliRun no_token = RunCli(
      {"plan", request, "--server", server.target(), "--tls-ca", certs_->Path("ca.pem")});
  EXPECT_EQ(no_token.exit_code, 1);
  EXPECT_TRUE(absl::StrContains(no_token.err, "[UNAUTHENTICATED]")) << no_token.err;
  EXPECT_TRUE(no_token.out.empty()) << no_token.out;
  const CliRun wrong_token = RunCli(
      {"plan", request, "--server", server.target(), "--tls-ca", certs_->Path("ca.pem"),
       "--auth-token-file", certs_->Write("wrong-token", "not-the-token\n")});
  EXPECT_EQ(wrong_token.exit_code, 1);
  EXPECT_TRUE(absl::StrContains(wrong_token.err, "[UNAUTHENTICATED]")) << wrong_token.err;

  const CliRun no_tls = RunCli(
      {"plan", request, "--server", server.target(), "--auth-token-file", token_file});
  EXPECT_EQ(no_tls.exit_code, 1);
  EXPECT_TRUE(absl::StrContains(no_tls.err, "[UNAVAILABLE]")) << no_tls.err;
  EXPECT_TRUE(absl::StrContains(no_tls.err, "cannot reach server at " + server.target()))
      << no_tls.err;

  const CliRun wrong_ca =
      RunCli({"plan", request, "--server", server.target(), "--tls-ca",
              certs_->Path("other_ca.pem"), "--auth-token-file", token_file});
  EXPECT_EQ(wrong_ca.exit_code, 1);
  EXPECT_TRUE(absl::StrContains(wrong_ca.err, "[UNAVAILABLE]")) << wrong_ca.err;
}

TEST_P(CliServerSecurity, PresentsAClientCertificateForMutualTls) {
  ServerProcess server({"--tls-cert", certs_->Path("server.pem"), "--tls-key",
                        certs_->Path("server.key"), "--tls-client-ca",
                        certs_->Path("ca.pem")});
  ASSERT_FALSE(server.target().empty()) << server.first_line();
  const std::string& request = files_.request;
  const CliRun with_cert =
      RunCli({"plan", request, "--server", server.target(), "--tls-ca",
              certs_->Path("ca.pem"), "--tls-cert", certs_->Path("client.pem"),
              "--tls-key", certs_->Path("client.key")});
  EXPECT_EQ(with_cert.exit_code, 0) << with_cert.err;
  const CliRun without = RunCli(
      {"plan", request, "--server", server.target(), "--tls-ca", certs_->Path("ca.pem")});
  EXPECT_EQ(without.exit_code, 1);
  EXPECT_TRUE(absl::StrContains(without.err, "[UNAVAILABLE]")) << without.err;
}

TEST_P(CliServerSecurity, CredentialFlagErrors) {
  const std::string& request = files_.request;
  const std::string missing = certs_->Path("missing.pem");
  // A file that cannot be read: exit 1, naming the flag.
  CliRun run = RunCli({"plan", request, "--server", "127.0.0.1:1", "--tls-ca", missing});
  EXPECT_EQ(run.exit_code, 1);
  EXPECT_TRUE(absl::StrContains(run.err, "--tls-ca " + missing + ": cannot read"))
      << run.err;
  run =
      RunCli({"plan", request, "--server", "127.0.0.1:1", "--auth-token-file", missing});
  EXPECT_EQ(run.exit_code, 1);
  EXPECT_TRUE(absl::StrContains(run.err, "--auth-token-file " + missing)) << run.err;
  // Usage errors: exit 2.
  run = RunCli({"plan", request, "--tls-ca", certs_->Path("ca.pem")});
  EXPECT_EQ(run.exit_code, 2) << "--tls-ca without --server: " << run.err;
  run = RunCli({"plan", request, "--server", "127.0.0.1:1", "--tls-cert",
                certs_->Path("client.pem")});
  EXPECT_EQ(run.exit_code, 2) << "--tls-cert without --tls-key: " << run.err;
}

// A --server address that gRPC cannot use is a usage error (exit 2) saying
// what is wrong with it, before any connection; gRPC's other target forms
// reach the server.
TEST_P(CliServerSecurity, ServerAddressesAreCheckedBeforeConnecting) {
  const std::string& request = files_.request;
  for (const auto& [target, why] :
       {std::pair<std::string, std::string>{"127.0.0.1", "no port"},
        {"localhost:", "the port is empty"},
        {"http://127.0.0.1:50051", "gRPC targets take no http:// scheme"},
        {"::1", "an IPv6 address needs brackets and a port"},
        {"", "empty"}}) {
    SCOPED_TRACE(target);
    const CliRun run = RunCli({"plan", request, "--server", target});
    EXPECT_EQ(run.exit_code, 2) << run.err;
    EXPECT_TRUE(run.out.empty()) << run.out;
    EXPECT_TRUE(absl::StrContains(run.err, "parapath: --server " + target + ": " + why))
        << run.err;
  }
  ServerProcess server;
  ASSERT_FALSE(server.target().empty()) << server.first_line();
  const CliRun embedded = RunCli({"plan", request});
  for (const std::string& target : {absl::StrCat("dns:///127.0.0.1:", server.port()),
                                    absl::StrCat("ipv4:127.0.0.1:", server.port())}) {
    SCOPED_TRACE(target);
    const CliRun run = RunCli({"plan", request, "--server", target});
    EXPECT_EQ(run.exit_code, 0) << run.err;
    EXPECT_EQ(WithoutTimings(run.out), WithoutTimings(embedded.out));
  }
}

// The embedded planner holds the server's default theta_slices limit
// (--max-slices, 36,000), so a request over it is refused alike, exit 2, in
// both modes, naming the limit; --max-slices raises the embedded one. (The
// embedded mode once planned what every default server refuses.)
TEST_P(CliServerSecurity, EmbeddedModeHoldsTheServersSliceLimit) {
  const std::string request =
      GetParam()
          ? WriteTemp("big.request3.json",
                      absl::StrCat(R"({"scene": )", kCubeScene3,
                                   R"(, "start": {"x": 1, "y": 5, "z": 5},
                                          "goal": {"x": 9, "y": 5, "z": 5},
                                          "options": {"phi_slices": 2,
                                                      "theta_slices": 40000}})"))
          : WriteTemp("big.request.json", R"({"scene": )" + std::string(kSquareScene) +
                                              R"(, "start": {"x": 1, "y": 1},
                                                     "goal": {"x": 9, "y": 1},
                                                     "options": {"theta_slices": 40000}})");
  const CliRun embedded = RunCli({"plan", request});
  EXPECT_EQ(embedded.exit_code, 2) << embedded.err;
  EXPECT_TRUE(absl::StrContains(
      embedded.err,
      "options.theta_slices: 40000 is over the limit of 36000 (--max-slices)"))
      << embedded.err;
  ServerProcess server;
  ASSERT_FALSE(server.target().empty()) << server.first_line();
  const CliRun served = RunCli({"plan", request, "--server", server.target()});
  EXPECT_EQ(served.exit_code, 2) << served.err;
  EXPECT_TRUE(absl::StrContains(served.err, "over this server's limit of 36000"))
      << served.err;
  const CliRun raised = RunCli({"plan", request, "--max-slices", "40000"});
  EXPECT_EQ(raised.exit_code, 0) << raised.err;
}

// --- --svg: the drawing (client/render/svg_render.h) -------------------------

// The SVG file at `path`, parsed; fails the test when it is not well-formed.
testing_svg::Document ReadSvg(const std::string& path) {
  testing_svg::Document doc = testing_svg::ParseXml(ReadAll(path));
  EXPECT_NE(doc.root, nullptr) << path << ": " << doc.error;
  return doc;
}

std::string SvgPath(const std::string& name) {
  const std::string path =
      absl::StrCat(testing::TempDir(), "cli_test_", ::getpid(), "_", name);
  fs::remove(path);
  return path;
}

TEST(CliSvg, PlanWritesAnSvgThatParses) {
  const std::string svg = SvgPath("two_boxes.svg");
  const CliRun run = RunCli({"plan", Example("two_boxes.request.json"), "--svg", svg});
  ASSERT_EQ(run.exit_code, 0) << run.err;
  const testing_svg::Document doc = ReadSvg(svg);
  ASSERT_NE(doc.root, nullptr);
  EXPECT_EQ(doc.root->name, "svg");
  for (const char* id :
       {"panel-workspace", "panel-cps-polar", "panel-cps-chart", "legend", "path-curve",
        "q-marker-workspace", "q-marker-polar", "q-marker-chart"}) {
    EXPECT_NE(doc.root->FindById(id), nullptr) << id;
  }
  // Q where the printed path's control point maps.
  v1::PlanPathResponse response;
  ASSERT_TRUE(ParseJson(run.out, "stdout", &response).ok()) << run.out;
  ASSERT_EQ(response.status(), v1::PLAN_STATUS_FOUND);
  const testing_svg::Element* panel = doc.root->FindById("panel-workspace");
  const std::optional<testing_svg::Point> q = testing_svg::ParseTranslate(
      doc.root->FindById("q-marker-workspace")->Attr("transform").value_or(""));
  ASSERT_TRUE(q.has_value());
  EXPECT_NEAR(q->x,
              panel->Number("data-origin-x") +
                  panel->Number("data-scale") * response.path().control().x(),
              0.006);
  EXPECT_NEAR(q->y,
              panel->Number("data-origin-y") -
                  panel->Number("data-scale") * response.path().control().y(),
              0.006);
  // The printed JSON is what the request asked for: no cps, as without --svg.
  // Drawing asks for the CPS, so SHORTEST maps every slice instead of only
  // those it needs (core/lazy_shortest.h): the same path, but stats of how
  // much was mapped differ.
  EXPECT_FALSE(response.has_cps());
  const CliRun plain = RunCli({"plan", Example("two_boxes.request.json")});
  v1::PlanPathResponse plain_response;
  ASSERT_TRUE(ParseJson(plain.out, "stdout", &plain_response).ok());
  for (v1::PlanPathResponse* r : {&response, &plain_response}) {
    r->mutable_stats()->clear_slices_mapped();
    r->mutable_stats()->clear_clear_fraction();
  }
  EXPECT_TRUE(SameIgnoringTimings(response, plain_response));
  fs::remove(svg);
}

TEST(CliSvg, PrintsTheCpsWhenTheRequestAsksForIt) {
  const std::string svg = SvgPath("hexagon.svg");
  // hexagon_workspace.request.json sets options.include_cps.
  const CliRun run =
      RunCli({"plan", Example("hexagon_workspace.request.json"), "--svg", svg});
  ASSERT_EQ(run.exit_code, 0) << run.err;
  v1::PlanPathResponse response;
  ASSERT_TRUE(ParseJson(run.out, "stdout", &response).ok());
  EXPECT_EQ(response.cps().slices_size(), 720);
  const testing_svg::Document doc = ReadSvg(svg);
  ASSERT_NE(doc.root, nullptr);
  EXPECT_EQ(doc.root->FindById("panel-cps-chart")->Number("data-theta-slices"), 720);
  fs::remove(svg);
}

TEST(CliSvg, ABlockedPlanStillDrawsTheWholeCps) {
  const std::string svg = SvgPath("blocked.svg");
  const CliRun run = RunCli({"plan", Example("blocked.request.json"), "--svg", svg});
  ASSERT_EQ(run.exit_code, 0) << run.err;
  v1::PlanPathResponse response;
  ASSERT_TRUE(ParseJson(run.out, "stdout", &response).ok());
  EXPECT_EQ(response.status(), v1::PLAN_STATUS_NO_PARABOLIC_PATH);
  EXPECT_FALSE(response.has_cps());
  const testing_svg::Document doc = ReadSvg(svg);
  ASSERT_NE(doc.root, nullptr);
  EXPECT_EQ(doc.root->FindById("panel-cps-chart")->Number("data-theta-slices"), 360);
  EXPECT_NE(doc.root->FindById("cps-polar-blocked"), nullptr);
  EXPECT_NE(doc.root->FindById("cps-chart-blocked"), nullptr);
  EXPECT_EQ(doc.root->FindById("q-marker-polar"), nullptr);
  fs::remove(svg);
}

TEST(CliSvg, CpsWritesAnSvgAndPrintsTheSameGrid) {
  const std::string svg = SvgPath("cps.svg");
  const CliRun run =
      RunCli({"cps", Example("walls.request.json"), "--slices", "90", "--svg", svg});
  ASSERT_EQ(run.exit_code, 0) << run.err;
  const testing_svg::Document doc = ReadSvg(svg);
  ASSERT_NE(doc.root, nullptr);
  EXPECT_EQ(doc.root->FindById("panel-cps-chart")->Number("data-theta-slices"), 90);
  EXPECT_EQ(doc.root->FindById("path-curve"), nullptr);
  EXPECT_EQ(run.out,
            RunCli({"cps", Example("walls.request.json"), "--slices", "90"}).out);
  fs::remove(svg);
}

TEST(CliSvg, BundleDrawsTheBundleAndNeedsSvg) {
  const std::string svg = SvgPath("bundle.svg");
  const CliRun run =
      RunCli({"plan", Example("two_boxes.request.json"), "--svg", svg, "--svg-bundle"});
  ASSERT_EQ(run.exit_code, 0) << run.err;
  const testing_svg::Document doc = ReadSvg(svg);
  ASSERT_NE(doc.root, nullptr);
  EXPECT_NE(doc.root->FindById("bundle"), nullptr);
  fs::remove(svg);

  const CliRun alone =
      RunCli({"plan", Example("two_boxes.request.json"), "--svg-bundle"});
  EXPECT_EQ(alone.exit_code, 2);
  EXPECT_TRUE(alone.out.empty()) << alone.out;
}

TEST(CliSvg, AnUnwritableSvgExitsWithOneAndPrintsNothing) {
  const std::string svg = testing::TempDir() + "no/such/folder/out.svg";
  for (const char* command : {"plan", "cps"}) {
    SCOPED_TRACE(command);
    const CliRun run = RunCli({command, Example("two_boxes.request.json"), "--svg", svg});
    EXPECT_EQ(run.exit_code, 1);
    EXPECT_TRUE(run.out.empty()) << run.out;
    EXPECT_TRUE(absl::StrContains(run.err, svg)) << run.err;
  }
}

// The drawing comes from the response messages: --server draws the same file.
TEST_F(CliServer, SvgIsTheEmbeddedModesSvg) {
  for (const std::vector<std::string>& args :
       {std::vector<std::string>{"plan", Example("two_boxes.request.json"),
                                 "--svg-bundle"},
        {"plan", Example("blocked.request.json")},
        {"cps", Example("hexagon_workspace.request.json")}}) {
    SCOPED_TRACE(absl::StrJoin(args, " "));
    const std::string embedded_svg = SvgPath("embedded.svg");
    const std::string served_svg = SvgPath("served.svg");
    std::vector<std::string> embedded = args;
    embedded.insert(embedded.end(), {"--svg", embedded_svg});
    std::vector<std::string> served = args;
    served.insert(served.end(), {"--svg", served_svg});
    ASSERT_EQ(RunCli(embedded).exit_code, 0);
    const CliRun run = RunServer(served);
    ASSERT_EQ(run.exit_code, 0) << run.err;
    const std::string drawing = ReadAll(served_svg);
    EXPECT_FALSE(drawing.empty());
    EXPECT_EQ(drawing, ReadAll(embedded_svg));
    fs::remove(embedded_svg);
    fs::remove(served_svg);
  }
}

}  // namespace
}  // namespace parapath
