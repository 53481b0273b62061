#include "client/cli/commands3.h"

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "absl/strings/match.h"
#include "absl/strings/str_cat.h"
#include "client/cli/commands.h"
#include "client/render/svg_render3.h"
#include "client/render/viewer3d.h"
#include "core/status_macros.h"
#include "parapath/v1/scene3.pb.h"
#include "proto/convert3.h"
#include "proto/json.h"

namespace parapath::cli {
namespace {

int Fail(std::ostream& err, absl::string_view where, const absl::Status& status) {
  err << "parapath: " << where << (where.empty() ? "" : ": ") << status.message() << " ["
      << absl::StatusCodeToString(status.code()) << "]\n";
  return ExitCodeFor(status);
}

int Print(const google::protobuf::Message& message, JsonStyle style, std::ostream& out,
          std::ostream& err) {
  absl::StatusOr<std::string> json = ToJson(message, style);
  if (!json.ok()) return Fail(err, "", json.status());
  out << *json << '\n';
  out.flush();
  return kExitOk;
}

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

bool HasZ(const std::string& path) {
  std::ifstream file(path, std::ios::binary);
  std::stringstream text;
  text << file.rdbuf();
  return absl::StrContains(text.str(), "\"z\"");
}

absl::StatusOr<v1::PlanPath3Request> ReadRequest3(const std::string& path,
                                                  const Request3Overrides& overrides) {
  v1::PlanPath3Request request;
  RETURN_IF_ERROR(ReadJsonFile(path, &request));
  if (overrides.theta_slices.has_value()) {
    request.mutable_options()->mutable_plan()->set_theta_slices(*overrides.theta_slices);
  }
  if (overrides.phi_slices.has_value()) {
    request.mutable_options()->set_phi_slices(*overrides.phi_slices);
  }
  return request;
}

}  // namespace

bool IsPlanRequest3File(const std::string& path) {
  v1::PlanPath3Request request;
  return ReadJsonFile(path, &request).ok() && HasZ(path);
}

bool IsScene3File(const std::string& path) {
  v1::Scene3 scene;
  return ReadJsonFile(path, &scene).ok() && HasZ(path);
}

int RunPlan3(Planner3Backend& backend, const std::string& request_path,
             const Request3Overrides& overrides, std::ostream& out, std::ostream& err,
             const Picture3Output& pictures) {
  absl::StatusOr<v1::PlanPath3Request> request = ReadRequest3(request_path, overrides);
  if (!request.ok()) return Fail(err, "", request.status());
  const bool draw = !pictures.svg_path.empty() || !pictures.html_path.empty();
  const bool user_cps = request->options().plan().include_cps();
  v1::PlanPath3Request sent = *request;
  if (draw) sent.mutable_options()->mutable_plan()->set_include_cps(true);
  absl::StatusOr<v1::PlanPath3Response> response = backend.Plan(sent);
  if (!response.ok()) return Fail(err, request_path, response.status());
  const std::string title = absl::StrCat(
      "parapath plan ", std::filesystem::path(request_path).filename().string());
  if (!pictures.svg_path.empty()) {
    render::SvgOptions options;
    options.title = title;
    if (absl::Status s = WriteFile(pictures.svg_path,
                                   render::RenderPlane3Svg(*request, *response, options));
        !s.ok()) {
      return Fail(err, pictures.svg_path, s);
    }
  }
  if (!pictures.html_path.empty()) {
    if (ThreeJsSource().empty()) {
      return Fail(
          err, "--html",
          absl::FailedPreconditionError("this parapath was built without three.js (run "
                                        "scripts/install-node-deps.sh, then rebuild)"));
    }
    if (absl::Status s = WriteFile(
            pictures.html_path,
            render::RenderViewerHtml(*request, *response, ThreeJsSource(), title));
        !s.ok()) {
      return Fail(err, pictures.html_path, s);
    }
  }
  if (draw && !user_cps) response->clear_cps();
  return Print(*response, JsonStyle::kPretty, out, err);
}

int RunCps3(Planner3Backend& backend, const std::string& request_path,
            const Request3Overrides& overrides, std::ostream& out, std::ostream& err) {
  absl::StatusOr<v1::PlanPath3Request> request = ReadRequest3(request_path, overrides);
  if (!request.ok()) return Fail(err, "", request.status());
  absl::StatusOr<v1::Cps3Grid> grid = backend.ComputeCps(*request);
  if (!grid.ok()) return Fail(err, request_path, grid.status());
  return Print(*grid, JsonStyle::kPretty, out, err);
}

int RunBatch3(Planner3Backend& backend, const std::string& scene_path,
              const std::string& queries_path, const v1::PlanOptions3& options,
              std::ostream& out, std::ostream& err) {
  v1::PlanBatch3Request request;
  if (absl::Status s = ReadJsonFile(scene_path, request.mutable_scene()); !s.ok()) {
    return Fail(err, "", s);
  }
  v1::QuerySet3 queries;
  if (absl::Status s = ReadJsonFile(queries_path, &queries); !s.ok())
    return Fail(err, "", s);
  *request.mutable_queries() = queries.queries();
  *request.mutable_options() = options;
  int exit_code = kExitOk;
  const absl::Status batch = backend.PlanBatch(
      request, [&](size_t index, const absl::StatusOr<v1::PlanBatch3Response>& response) {
        if (response.ok()) {
          absl::StatusOr<std::string> line = ToJson(*response, JsonStyle::kCompact);
          out << (line.ok() ? *line : std::string("{}")) << '\n';
        } else {
          const int code = Fail(err, "", response.status());
          if (code == kExitBadInput || exit_code == kExitOk) exit_code = code;
          // The refused query's line: a PlanBatch3Response with its index and
          // error (google.rpc.Status), as the server's stream carries it.
          absl::StatusOr<std::string> line =
              ToJson(Batch3ErrorResponse(static_cast<uint32_t>(index), response.status()),
                     JsonStyle::kCompact);
          out << (line.ok() ? *line : std::string("{}")) << '\n';
        }
        out.flush();
      });
  if (!batch.ok()) {
    return Fail(err, absl::StartsWith(batch.message(), "scene.") ? scene_path : "",
                batch);
  }
  return exit_code;
}

}  // namespace parapath::cli
