// Helpers for tests that run the real `parapath` and `parapath_server`
// binaries (PARAPATH_CLI, PARAPATH_SERVER): run the CLI with its output
// captured, and a server child process on a free port.
//
// Header-only. RunCli is thread-compatible (one counter for file names);
// ServerProcess owns one child.

#ifndef PARAPATH_TESTS_INTEGRATION_CLI_TEST_UTIL_H_
#define PARAPATH_TESTS_INTEGRATION_CLI_TEST_UTIL_H_

#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "absl/strings/str_cat.h"
#include "absl/strings/strip.h"
#include "gtest/gtest.h"

#ifndef PARAPATH_CLI
#error "PARAPATH_CLI must name the parapath binary"
#endif
#ifndef PARAPATH_SERVER
#error "PARAPATH_SERVER must name the parapath_server binary"
#endif

namespace parapath::integration {

struct CliRun {
  int exit_code = -1;
  std::string out;
  std::string err;
};

inline std::string ReadAll(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

inline void WriteAll(const std::string& path, const std::string& bytes) {
  std::ofstream(path, std::ios::binary) << bytes;
}

// `arg` in single quotes for the shell.
inline std::string ShellQuote(const std::string& arg) {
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
inline CliRun RunCli(const std::vector<std::string>& args) {
  static int counter = 0;
  const std::string base =
      absl::StrCat(::testing::TempDir(), "cli_run_", ::getpid(), "_", counter++);
  std::string command = ShellQuote(PARAPATH_CLI);
  for (const std::string& a : args) absl::StrAppend(&command, " ", ShellQuote(a));
  absl::StrAppend(&command, " >", ShellQuote(base + ".out"), " 2>",
                  ShellQuote(base + ".err"));
  const int status = std::system(command.c_str());
  CliRun run;
  run.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  run.out = ReadAll(base + ".out");
  run.err = ReadAll(base + ".err");
  std::filesystem::remove(base + ".out");
  std::filesystem::remove(base + ".err");
  return run;
}

// parapath_server --listen 127.0.0.1:0 `flags`... as a child process; the
// address is read from its "parapath_server listening on HOST:PORT" line.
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

  // "127.0.0.1:PORT"; empty when the server did not start.
  [[nodiscard]] const std::string& target() const { return target_; }

 private:
  pid_t pid_ = -1;
  int out_ = -1;
  std::string target_;
};

}  // namespace parapath::integration

#endif  // PARAPATH_TESTS_INTEGRATION_CLI_TEST_UTIL_H_
