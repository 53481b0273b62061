#include "client/cli/map_commands.h"

#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "absl/strings/ascii.h"
#include "absl/strings/match.h"
#include "absl/strings/numbers.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_split.h"
#include "absl/strings/strip.h"
#include "client/cli/commands.h"
#include "client/render/map_render.h"
#include "core/io/map_file.h"
#include "core/status_macros.h"
#include "proto/convert.h"
#include "proto/convert3.h"
#include "proto/convert_map.h"
#include "proto/json.h"

namespace parapath::cli {
namespace {

using Clock = std::chrono::steady_clock;

double SecondsSince(Clock::time_point start) {
  return std::chrono::duration<double>(Clock::now() - start).count();
}

// Prints "parapath: [where: ]message [CODE]" and returns the exit code.
int Fail(std::ostream& err, absl::string_view where, const absl::Status& status) {
  err << "parapath: " << where << (where.empty() ? "" : ": ") << status.message() << " ["
      << absl::StatusCodeToString(status.code()) << "]\n";
  return ExitCodeFor(status);
}

// The whole file; NOT_FOUND or UNAVAILABLE naming `field` when it cannot be
// read.
absl::StatusOr<std::string> ReadBytes(const std::string& path, absl::string_view field) {
  std::ifstream file(path, std::ios::binary);
  if (!file) {
    const std::string why = std::strerror(errno);
    const std::string message =
        absl::StrCat(field, ": cannot read \"", path, "\": ", why);
    return errno == ENOENT ? absl::NotFoundError(message)
                           : absl::UnavailableError(message);
  }
  std::ostringstream bytes;
  bytes << file.rdbuf();
  if (file.bad()) {
    return absl::UnavailableError(absl::StrCat(field, ": cannot read \"", path, "\""));
  }
  return std::move(bytes).str();
}

absl::Status WriteBytes(const std::string& path, const std::string& bytes) {
  std::ofstream file(path, std::ios::binary | std::ios::trunc);
  if (file) file << bytes;
  if (file) file.close();
  if (!file) {
    return absl::UnavailableError(
        absl::StrCat("cannot write the file: ", std::strerror(errno)));
  }
  return absl::OkStatus();
}

// "X,Y" as a point; INVALID_ARGUMENT naming `flag`.
absl::StatusOr<v1::Point2> ParsePoint(const std::string& text, absl::string_view flag) {
  std::vector<std::string> parts = absl::StrSplit(text, ',');
  double x = 0.0;
  double y = 0.0;
  if (parts.size() != 2 || !absl::SimpleAtod(parts[0], &x) ||
      !absl::SimpleAtod(parts[1], &y) || !std::isfinite(x) || !std::isfinite(y)) {
    return absl::InvalidArgumentError(
        absl::StrCat(flag, ": expected X,Y (two finite numbers), got \"", text, "\""));
  }
  v1::Point2 p;
  p.set_x(x);
  p.set_y(y);
  return p;
}

// An import error in the names of the YAML file: the request carried the
// YAML's fields as map_image.<field> (the same names) and its image file as
// map_image.image.
absl::Status InFileTerms(const absl::Status& status, const std::string& image_path) {
  absl::string_view message = status.message();
  if (absl::ConsumePrefix(&message, "map_image.image")) {
    return absl::Status(status.code(),
                        absl::StrCat("image \"", image_path, "\"", message));
  }
  if (absl::ConsumePrefix(&message, "map_image.")) {
    return absl::Status(status.code(), message);
  }
  return status;
}

// The image file a request read from `yaml_path` names (for messages).
std::string ImagePath(const std::string& yaml_path) {
  absl::StatusOr<std::string> yaml = ReadBytes(yaml_path, yaml_path);
  if (!yaml.ok()) return "";
  absl::StatusOr<MapMetadata> meta = ParseMapYaml(*yaml, yaml_path);
  return meta.ok() ? meta->image : "";
}

int ImportMap(const ImportArgs& args, std::ostream& err) {
  const Clock::time_point start = Clock::now();
  absl::StatusOr<v1::ImportMapRequest> request =
      ReadMapRequest(args.input, args.map_options);
  if (!request.ok()) return Fail(err, "", request.status());
  absl::StatusOr<MapGrid> grid = MapGridFromProto(*request);
  if (!grid.ok()) {
    return Fail(err, args.input, InFileTerms(grid.status(), ImagePath(args.input)));
  }
  absl::StatusOr<ImportedMap> map = ImportMapScene(*std::move(grid));
  if (!map.ok()) return Fail(err, args.input, map.status());
  map->seconds = SecondsSince(start);
  absl::StatusOr<std::string> json = ToJson(ToProto(map->scene), JsonStyle::kPretty);
  if (!json.ok()) return Fail(err, "", json.status());
  if (absl::Status s = WriteBytes(args.output, *json + "\n"); !s.ok()) {
    return Fail(err, args.output, s);
  }
  const GridPolygonStats& st = map->stats;
  err << "parapath import: " << args.input << ": cells=" << st.cells << " ("
      << map->grid.width() << " x " << map->grid.height()
      << ") blocked=" << st.blocked_cells << " polygons=" << st.components
      << " holes=" << st.holes << " edges=" << st.edges << " (exact " << st.edges_exact
      << ") seconds=" << map->seconds << " -> " << args.output << '\n';
  return kExitOk;
}

int ImportMesh(const ImportArgs& args, std::ostream& err) {
  const Clock::time_point start = Clock::now();
  absl::StatusOr<MeshFile> mesh = LoadMeshFile(args.input, args.mesh_options);
  if (!mesh.ok()) return Fail(err, "", mesh.status());
  const v1::Scene3 scene = MeshSceneToProto(*mesh, kMeshWorkspaceMargin, 1e-6);
  // What plan will accept: the scene must pass the same validation.
  if (absl::StatusOr<Scene3> checked = Scene3FromProto(scene); !checked.ok()) {
    return Fail(err, args.input, checked.status());
  }
  const double seconds = SecondsSince(start);
  absl::StatusOr<std::string> json = ToJson(scene, JsonStyle::kPretty);
  if (!json.ok()) return Fail(err, "", json.status());
  if (absl::Status s = WriteBytes(args.output, *json + "\n"); !s.ok()) {
    return Fail(err, args.output, s);
  }
  err << "parapath import: " << args.input
      << ": triangles=" << mesh->mesh.triangles.size() / 3
      << " vertices=" << mesh->mesh.vertices.size() << " faces=" << mesh->source_faces
      << " seconds=" << seconds << " -> " << args.output << '\n';
  return kExitOk;
}

}  // namespace

bool IsMapYamlPath(const std::string& path) {
  const std::string ext =
      absl::AsciiStrToLower(std::filesystem::path(path).extension().string());
  return ext == ".yaml" || ext == ".yml";
}

absl::StatusOr<v1::ImportMapRequest> ReadMapRequest(const std::string& yaml_path,
                                                    const v1::MapImportOptions& options) {
  ASSIGN_OR_RETURN(std::string yaml, ReadBytes(yaml_path, yaml_path));
  ASSIGN_OR_RETURN(MapMetadata meta, ParseMapYaml(yaml, yaml_path));
  std::filesystem::path image = meta.image;
  if (image.is_relative()) image = std::filesystem::path(yaml_path).parent_path() / image;
  ASSIGN_OR_RETURN(std::string bytes,
                   ReadBytes(image.string(), absl::StrCat(yaml_path, ": image")));
  v1::ImportMapRequest request;
  *request.mutable_map_image() = ToProto(meta, std::move(bytes));
  *request.mutable_options() = options;
  return request;
}

int RunImport(const ImportArgs& args, std::ostream& err) {
  return IsMapYamlPath(args.input) ? ImportMap(args, err) : ImportMesh(args, err);
}

int RunPlanOnMap(MapBackend& backend, const MapPlanArgs& args, std::ostream& out,
                 std::ostream& err) {
  absl::StatusOr<v1::Point2> start = ParsePoint(args.start, "--start");
  if (!start.ok()) return Fail(err, "", start.status());
  absl::StatusOr<v1::Point2> goal = ParsePoint(args.goal, "--goal");
  if (!goal.ok()) return Fail(err, "", goal.status());
  absl::StatusOr<v1::ImportMapRequest> import =
      ReadMapRequest(args.map_path, args.map_options);
  if (!import.ok()) return Fail(err, "", import.status());
  const bool draw = !args.svg_path.empty();
  import->set_include_scene(draw);
  absl::StatusOr<v1::ImportMapResponse> imported = backend.ImportMap(*import);
  if (!imported.ok()) {
    return Fail(err, args.map_path,
                InFileTerms(imported.status(), ImagePath(args.map_path)));
  }
  const v1::ImportMapStats& st = imported->stats();
  err << "parapath plan --map: " << args.map_path << ": cells=" << st.cells() << " ("
      << st.width() << " x " << st.height() << ") blocked=" << st.blocked_cells()
      << " polygons=" << st.obstacles() << " edges=" << st.edges() << " (exact "
      << st.edges_exact() << ") import_seconds=" << st.seconds() << '\n';

  v1::PlanPathRequest request;
  request.set_scene_id(imported->scene_id());
  *request.mutable_start() = *start;
  *request.mutable_goal() = *goal;
  *request.mutable_options() = args.plan_options;
  const Clock::time_point plan_start = Clock::now();
  absl::StatusOr<v1::PlanPathResponse> response = backend.Plan(request);
  if (!response.ok()) return Fail(err, args.map_path, response.status());
  err << "parapath plan --map: " << v1::PlanStatus_Name(response->status())
      << " plan_seconds=" << SecondsSince(plan_start) << '\n';

  if (draw) {
    // The cells for the picture, decoded here (the server keeps its own).
    absl::StatusOr<MapGrid> grid = MapGridFromProto(*import);
    if (!grid.ok()) return Fail(err, args.map_path, grid.status());
    render::MapDrawing drawing;
    drawing.grid = ToProto(grid->grid);
    drawing.occupied_threshold =
        static_cast<uint32_t>(grid->options.rule.occupied_threshold);
    drawing.scene = imported->scene();
    drawing.stats = st;
    drawing.start = *start;
    drawing.goal = *goal;
    drawing.response = &*response;
    render::MapSvgOptions options;
    options.title = absl::StrCat(
        "parapath plan --map ", std::filesystem::path(args.map_path).filename().string());
    absl::StatusOr<std::string> svg = render::RenderMapSvg(drawing, options);
    if (!svg.ok()) return Fail(err, args.svg_path, svg.status());
    if (absl::Status s = WriteBytes(args.svg_path, *svg); !s.ok()) {
      return Fail(err, args.svg_path, s);
    }
  }
  absl::StatusOr<std::string> json = ToJson(*response, JsonStyle::kPretty);
  if (!json.ok()) return Fail(err, "", json.status());
  out << *json << '\n';
  out.flush();
  return kExitOk;
}

}  // namespace parapath::cli
