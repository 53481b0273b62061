#include "client/cli/commands.h"

#include <algorithm>
#include <cerrno>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <string>
#include <utility>

#include "absl/status/statusor.h"
#include "absl/strings/match.h"
#include "absl/strings/str_cat.h"
#include "client/render/svg_render.h"
#include "core/status_macros.h"
#include "parapath/v1/queries.pb.h"
#include "parapath/v1/scene.pb.h"
#include "proto/convert.h"
#include "proto/json.h"

namespace parapath::cli {
namespace {

// Prints "parapath: [where: ]message" and returns the status's exit code.
int Fail(std::ostream& err, absl::string_view where, const absl::Status& status) {
  err << "parapath: " << where << (where.empty() ? "" : ": ") << status.message() << " ["
      << absl::StatusCodeToString(status.code()) << "]\n";
  return ExitCodeFor(status);
}

// Reads a PlanPathRequest file and applies the command-line overrides.
absl::StatusOr<v1::PlanPathRequest> ReadRequest(const std::string& path,
                                                const RequestOverrides& overrides) {
  v1::PlanPathRequest request;
  RETURN_IF_ERROR(ReadJsonFile(path, &request));
  if (overrides.theta_slices.has_value()) {
    request.mutable_options()->set_theta_slices(*overrides.theta_slices);
  }
  if (overrides.cps_raster_rho_cells.has_value()) {
    request.mutable_options()->set_cps_raster_rho_cells(*overrides.cps_raster_rho_cells);
  }
  return request;
}

int Print(const google::protobuf::Message& message, JsonStyle style, std::ostream& out,
          std::ostream& err) {
  absl::StatusOr<std::string> json = ToJson(message, style);
  if (!json.ok()) return Fail(err, "", json.status());
  out << *json << '\n';
  out.flush();
  return kExitOk;
}

// The batch line of a query that failed: a PlanBatchResponse with its index
// and error (google.rpc.Status: the numeric code and the message).
std::string ErrorLine(size_t index, const absl::Status& status) {
  absl::StatusOr<std::string> json = ToJson(
      BatchErrorResponse(static_cast<uint32_t>(index), status), JsonStyle::kCompact);
  return json.ok() ? *json
                   : absl::StrCat("{\"index\":", index, ",\"error\":{\"code\":",
                                  static_cast<int>(status.code()), "}}");
}

// "mapping [#####.....] 180/360 slices", redrawn in place on a terminal.
class ProgressBar {
 public:
  explicit ProgressBar(std::ostream& err) : err_(err) {}

  void Draw(uint32_t done, uint32_t total) {
    if (total == 0) return;
    done = std::min(done, total);
    const auto filled = static_cast<int>(uint64_t{done} * kWidth / total);
    // Redraw when the bar grows, and once at the end.
    if (drawn_ && (done == done_ || (filled == filled_ && done != total))) return;
    filled_ = filled;
    done_ = done;
    drawn_ = true;
    err_ << "\rmapping [" << std::string(static_cast<size_t>(filled), '#')
         << std::string(static_cast<size_t>(kWidth - filled), '.') << "] " << done << '/'
         << total << " slices" << std::flush;
  }

  // Ends the bar's line, if one was drawn.
  void End() {
    if (drawn_) err_ << '\n' << std::flush;
    drawn_ = false;
  }

 private:
  static constexpr int kWidth = 30;
  std::ostream& err_;
  bool drawn_ = false;
  int filled_ = 0;
  uint32_t done_ = 0;
};

// Writes `text` to the file at `path`, replacing it.
absl::Status WriteFile(const std::string& path, const std::string& text) {
  std::ofstream file(path, std::ios::binary | std::ios::trunc);
  if (file) file << text;
  if (file) file.close();
  if (!file) {
    return absl::UnavailableError(
        absl::StrCat("cannot write the file: ", std::strerror(errno)));
  }
  return absl::OkStatus();
}

// The drawing's options: its title names the subcommand and the request file.
render::SvgOptions SvgOptionsFor(absl::string_view command,
                                 const std::string& request_path, const SvgOutput& svg) {
  render::SvgOptions options;
  options.title = absl::StrCat("parapath ", command, " ",
                               std::filesystem::path(request_path).filename().string());
  options.bundle = svg.bundle;
  return options;
}

// Orders exit codes by how bad they are: bad input before other errors.
int Worse(int a, int b) {
  auto rank = [](int code) {
    return code == kExitBadInput ? 2 : code == kExitError ? 1 : 0;
  };
  return rank(a) >= rank(b) ? a : b;
}

}  // namespace

int ExitCodeFor(const absl::Status& status) {
  switch (status.code()) {
    case absl::StatusCode::kOk:
      return kExitOk;
    case absl::StatusCode::kInvalidArgument:
    case absl::StatusCode::kOutOfRange:
    case absl::StatusCode::kResourceExhausted:
      return kExitBadInput;
    default:
      return kExitError;
  }
}

int RunPlan(PlannerBackend& backend, const std::string& request_path,
            const RequestOverrides& overrides, std::ostream& out, std::ostream& err,
            const SvgOutput& svg) {
  absl::StatusOr<v1::PlanPathRequest> request = ReadRequest(request_path, overrides);
  if (!request.ok()) return Fail(err, "", request.status());
  const bool draw = !svg.path.empty();
  const bool user_cps = request->options().include_cps();
  v1::PlanPathRequest sent = *request;
  if (draw) sent.mutable_options()->set_include_cps(true);
  absl::StatusOr<v1::PlanPathResponse> response = backend.Plan(sent);
  if (!response.ok()) return Fail(err, request_path, response.status());
  if (draw) {
    const std::string drawing = render::RenderPlanSvg(
        *request, *response, SvgOptionsFor("plan", request_path, svg));
    if (absl::Status s = WriteFile(svg.path, drawing); !s.ok()) {
      return Fail(err, svg.path, s);
    }
    if (!user_cps) response->clear_cps();
  }
  return Print(*response, JsonStyle::kPretty, out, err);
}

int RunCps(PlannerBackend& backend, const std::string& request_path,
           const RequestOverrides& overrides, std::ostream& out, std::ostream& err,
           bool draw_progress, const SvgOutput& svg) {
  absl::StatusOr<v1::PlanPathRequest> request = ReadRequest(request_path, overrides);
  if (!request.ok()) return Fail(err, "", request.status());
  ProgressBar bar(err);
  PlannerBackend::Progress progress;
  if (draw_progress) {
    progress = [&bar](uint32_t done, uint32_t total) { bar.Draw(done, total); };
  }
  absl::StatusOr<v1::CpsGrid> grid = backend.ComputeCps(*request, progress);
  bar.End();
  if (!grid.ok()) return Fail(err, request_path, grid.status());
  if (!svg.path.empty()) {
    const std::string drawing =
        render::RenderCpsSvg(*request, *grid, SvgOptionsFor("cps", request_path, svg));
    if (absl::Status s = WriteFile(svg.path, drawing); !s.ok()) {
      return Fail(err, svg.path, s);
    }
  }
  return Print(*grid, JsonStyle::kPretty, out, err);
}

int RunBatch(PlannerBackend& backend, const std::string& scene_path,
             const std::string& queries_path, const v1::PlanOptions& options,
             std::ostream& out, std::ostream& err) {
  v1::Scene scene;
  if (absl::Status s = ReadJsonFile(scene_path, &scene); !s.ok()) return Fail(err, "", s);
  v1::QuerySet queries;
  if (absl::Status s = ReadJsonFile(queries_path, &queries); !s.ok()) {
    return Fail(err, "", s);
  }
  int exit_code = kExitOk;
  const absl::Status batch = backend.PlanBatch(
      scene, queries, options,
      [&](size_t index, const absl::StatusOr<v1::PlanBatchResponse>& response) {
        // Every query gets its line: a response, or why there is none.
        absl::StatusOr<std::string> line =
            response.ok() ? ToJson(*response, JsonStyle::kCompact) : response.status();
        if (!line.ok()) {
          exit_code = Worse(exit_code, Fail(err, "", line.status()));
          line = ErrorLine(index, line.status());
        }
        out << *line << '\n';
        out.flush();
      });
  if (!batch.ok()) {
    // Name the file a scene problem comes from; option problems come from
    // flags; anything else (e.g. an unreachable server) names itself.
    const absl::string_view where =
        absl::StartsWith(batch.message(), "scene.")     ? absl::string_view(scene_path)
        : absl::StartsWith(batch.message(), "options.") ? "flags"
                                                        : "";
    return Fail(err, where, batch);
  }
  return exit_code;
}

}  // namespace parapath::cli
