// Runs the real `parapath` binary on 3D files (recognised by content):
// plan, cps and batch with --phi-slices, plan --svg (the chosen plane's
// cross-section and CPS) and --html (the three.js viewer), and the viewer in
// headless Chromium with a screenshot (skipped without /usr/bin/chromium).

#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "absl/strings/match.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_split.h"
#include "absl/strings/strip.h"
#include "gtest/gtest.h"
#include "parapath/v1/plan3.pb.h"
#include "proto/json.h"

namespace parapath {
namespace {

namespace fs = std::filesystem;

std::string ReadAll(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

void WriteAll(const std::string& path, const std::string& text) {
  std::ofstream(path, std::ios::binary) << text;
}

struct CliRun {
  int exit_code = -1;
  std::string out;
  std::string err;
};

// Runs `command` through the shell with stdout and stderr captured.
CliRun Shell(const std::string& command) {
  static int counter = 0;
  const std::string base =
      absl::StrCat(testing::TempDir(), "cli3_", ::getpid(), "_", counter++);
  const int status =
      std::system(absl::StrCat(command, " >", base, ".out 2>", base, ".err").c_str());
  CliRun r;
  r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  r.out = ReadAll(base + ".out");
  r.err = ReadAll(base + ".err");
  return r;
}

CliRun Cli(const std::string& args) {
  return Shell(absl::StrCat(PARAPATH_CLI, " ", args));
}

constexpr char kScene[] = R"({"workspace": {"min": {"x": 0, "y": 0, "z": 0},
  "max": {"x": 10, "y": 10, "z": 10}},
  "boxes": [{"min": {"x": 4, "y": 4, "z": 4}, "max": {"x": 6, "y": 6, "z": 6}}]})";

class Cli3Test : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = absl::StrCat(testing::TempDir(), "cli3_files_", ::getpid());
    fs::create_directories(dir_);
    request_ = dir_ + "/cube.request3.json";
    WriteAll(request_, absl::StrCat(R"({"scene": )", kScene,
                                    R"(, "start": {"x": 1, "y": 5, "z": 5},
                                    "goal": {"x": 9, "y": 5, "z": 5}})"));
    scene_ = dir_ + "/cube.scene3.json";
    WriteAll(scene_, kScene);
    queries_ = dir_ + "/cube.queries3.json";
    WriteAll(queries_, R"({"queries": [
      {"start": {"x": 1, "y": 2, "z": 5}, "goal": {"x": 9, "y": 8, "z": 5}},
      {"start": {"x": 5, "y": 5, "z": 5}, "goal": {"x": 9, "y": 5, "z": 5}},
      {"start": {"x": 1, "y": 8, "z": 2}, "goal": {"x": 9, "y": 2, "z": 8}}]})");
  }

  std::string dir_, request_, scene_, queries_;
};

TEST_F(Cli3Test, PlanRecognisesA3DRequestAndTakesPhiSlices) {
  const CliRun r = Cli(absl::StrCat("plan ", request_, " --threads 2 --phi-slices 5"));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  v1::PlanPath3Response response;
  ASSERT_TRUE(ParseJson(r.out, "stdout", &response).ok()) << r.out;
  EXPECT_EQ(response.status(), v1::PLAN_STATUS_FOUND);
  EXPECT_EQ(response.stats().phi_slices(), 5u);
  EXPECT_GT(response.path().clearance(), 0.0);
  EXPECT_FALSE(response.has_cps());
}

TEST_F(Cli3Test, CpsPrintsEveryPlane) {
  const CliRun r = Cli(absl::StrCat("cps ", request_, " --phi-slices 4 --slices 36"));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  v1::Cps3Grid grid;
  ASSERT_TRUE(ParseJson(r.out, "stdout", &grid).ok());
  EXPECT_EQ(grid.phi_slices(), 4u);
  ASSERT_EQ(grid.planes_size(), 4);
  EXPECT_EQ(grid.planes(0).grid().slices_size(), 36);
}

TEST_F(Cli3Test, BatchPrintsOneLineAQueryAndNamesABadOne) {
  const CliRun r = Cli(absl::StrCat("batch ", scene_, " ", queries_, " --phi-slices 6"));
  EXPECT_EQ(r.exit_code, 2) << r.err;  // queries[1] starts inside the box.
  const std::vector<std::string> lines = absl::StrSplit(r.out, '\n', absl::SkipEmpty());
  ASSERT_EQ(lines.size(), 3u) << r.out;
  v1::PlanBatch3Response first;
  ASSERT_TRUE(ParseJson(lines[0], "line 0", &first).ok());
  EXPECT_EQ(first.status(), v1::PLAN_STATUS_FOUND);
  // The refused query's line parses back too: its index and a google.rpc.Status.
  v1::PlanBatch3Response refused;
  ASSERT_TRUE(ParseJson(lines[1], "line 1", &refused).ok()) << lines[1];
  EXPECT_EQ(refused.index(), 1u);
  EXPECT_EQ(refused.error().code(), static_cast<int>(absl::StatusCode::kInvalidArgument));
  EXPECT_TRUE(absl::StartsWith(refused.error().message(), "queries[1].start"))
      << lines[1];
  EXPECT_TRUE(
      absl::StrContains(r.err, "queries[1].start: (5, 5, 5) is inside scene.boxes[0]"))
      << r.err;
}

TEST_F(Cli3Test, BadFieldIsExitCode2WithItsPath) {
  const std::string bad = dir_ + "/bad.request3.json";
  WriteAll(bad, absl::StrCat(R"({"scene": )", kScene,
                             R"(, "start": {"x": 1, "y": 5, "z": 5},
                             "goal": {"x": 19, "y": 5, "z": 5}})"));
  const CliRun r = Cli(absl::StrCat("plan ", bad));
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_TRUE(
      absl::StrContains(r.err, "goal: (19, 5, 5) is not strictly inside scene.workspace"))
      << r.err;
}

TEST_F(Cli3Test, SvgAndHtmlPictures) {
  const std::string svg = dir_ + "/cube.svg";
  const std::string html = dir_ + "/cube.html";
  const CliRun r = Cli(
      absl::StrCat("plan ", request_, " --phi-slices 6 --svg ", svg, " --html ", html));
  if (r.exit_code != 0 && absl::StrContains(r.err, "built without three.js")) {
    GTEST_SKIP() << "parapath was built without three.js: " << r.err;
  }
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const std::string drawing = ReadAll(svg);
  EXPECT_TRUE(absl::StartsWith(drawing, "<svg") || absl::StrContains(drawing, "<svg "));
  EXPECT_TRUE(absl::StrContains(drawing, "plane phi_index"));
  const std::string page = ReadAll(html);
  EXPECT_TRUE(absl::StrContains(page, "PARAPATH_DATA"));
  EXPECT_TRUE(absl::StrContains(page, "WebGLRenderer"));  // three.js, inlined.
  EXPECT_FALSE(absl::StrContains(page, "<script src"));   // Nothing fetched.
  v1::PlanPath3Response response;
  ASSERT_TRUE(ParseJson(r.out, "stdout", &response).ok());
  EXPECT_FALSE(response.has_cps());  // Fetched for the pictures only.

  // The page in headless Chromium: the script must run to its end (it marks
  // the title) and the screenshot must show something.
  if (!fs::exists("/usr/bin/chromium")) GTEST_SKIP() << "no /usr/bin/chromium";
  const std::string profile = dir_ + "/chromium-profile";
  const std::string flags = absl::StrCat(
      "/usr/bin/chromium --headless --no-sandbox --disable-gpu --disable-quic "
      "--no-first-run --disable-background-networking --disable-component-update "
      "--disable-sync --user-data-dir=",
      profile, " --window-size=900,600 --virtual-time-budget=5000 ");
  const CliRun dom =
      Shell(absl::StrCat("timeout 120 ", flags, "--dump-dom file://", html));
  ASSERT_EQ(dom.exit_code, 0) << dom.err;
  EXPECT_TRUE(absl::StrContains(dom.out, "(drawn)</title>")) << dom.out.substr(0, 300);
  const std::string png = dir_ + "/cube.png";
  const CliRun shot =
      Shell(absl::StrCat("timeout 120 ", flags, "--screenshot=", png, " file://", html));
  ASSERT_EQ(shot.exit_code, 0) << shot.err;
  const std::string image = ReadAll(png);
  ASSERT_GT(image.size(), 8u);
  EXPECT_EQ(image.substr(1, 3), "PNG");
  EXPECT_GT(image.size(), 10000u);  // Not a blank page.
}

// parapath_server --listen 127.0.0.1:0 as a child process; the address is read
// from its "parapath_server listening on HOST:PORT" line. SIGTERM at the end.
class ServerProcess {
 public:
  ServerProcess() {
    int out[2];
    if (pipe(out) != 0) return;
    pid_ = fork();
    if (pid_ == 0) {
      dup2(out[1], STDOUT_FILENO);
      close(out[0]);
      close(out[1]);
      execl(PARAPATH_SERVER, PARAPATH_SERVER, "--listen", "127.0.0.1:0", "--threads", "2",
            "--log-level", "warn", static_cast<char*>(nullptr));
      _exit(127);
    }
    close(out[1]);
    if (pid_ < 0) {
      close(out[0]);
      return;
    }
    out_ = out[0];
    std::string line;
    char c = 0;
    while (read(out_, &c, 1) == 1 && c != '\n') line += c;
    absl::string_view address = line;
    if (absl::ConsumePrefix(&address, "parapath_server listening on ")) {
      target_ = std::string(address);
    }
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
  [[nodiscard]] const std::string& target() const { return target_; }

 private:
  pid_t pid_ = -1;
  int out_ = -1;
  std::string target_;
};

TEST_F(Cli3Test, ServerModeAnswersAsEmbeddedMode) {
  ServerProcess server;
  ASSERT_FALSE(server.target().empty());
  const CliRun embedded = Cli(absl::StrCat("plan ", request_, " --phi-slices 5"));
  const CliRun remote =
      Cli(absl::StrCat("plan ", request_, " --phi-slices 5 --server ", server.target()));
  ASSERT_EQ(embedded.exit_code, 0) << embedded.err;
  ASSERT_EQ(remote.exit_code, 0) << remote.err;
  v1::PlanPath3Response a;
  v1::PlanPath3Response b;
  ASSERT_TRUE(ParseJson(embedded.out, "embedded", &a).ok());
  ASSERT_TRUE(ParseJson(remote.out, "remote", &b).ok());
  a.clear_stats();
  b.clear_stats();
  EXPECT_EQ(a.SerializeAsString(), b.SerializeAsString());
  const CliRun batch = Cli(absl::StrCat("batch ", scene_, " ", queries_,
                                        " --phi-slices 6 --server ", server.target()));
  EXPECT_EQ(batch.exit_code, 2) << batch.err;
  EXPECT_EQ(
      std::vector<std::string>(absl::StrSplit(batch.out, '\n', absl::SkipEmpty())).size(),
      3u);
  EXPECT_TRUE(absl::StrContains(batch.err, "queries[1].start")) << batch.err;
}

}  // namespace
}  // namespace parapath
