// `parapath import` and `parapath plan --map` (docs/design.md section 3): robots'
// maps in, conservatively (docs/maps.md). Output, exit codes and error lines
// are as in commands.h.
//
//   parapath import MAP.yaml -o SCENE.json [--simplify TOL]
//                   [--occupied-threshold N] [--allow-unknown]
//       A map_server map (YAML and its image) as a Scene of conservative
//       obstacle polygons, in proto JSON. Prints to stderr one line:
//       "parapath import: MAP.yaml: cells=N (W x H) blocked=N polygons=N
//        holes=N edges=N (exact N) seconds=S -> SCENE.json".
//   parapath import MESH.stl|.obj|.ply|.dae|... -o SCENE3.json [--scale S]
//                   [--up-axis z|y|x]
//       A mesh file as a Scene3: meshes [the mesh], workspace the mesh's
//       bounds grown on every side by 5% of their largest side. Prints
//       "parapath import: MESH: triangles=N vertices=N faces=N seconds=S ->
//        SCENE3.json".
//       A file is a map when its name ends in .yaml or .yml; anything else is
//       read as a mesh (assimp decides by the extension and content).
//   parapath plan --map MAP.yaml --start X,Y --goal X,Y [--objective O]
//                 [--robot-radius R] [--allow-chain] [--slices N]
//                 [--simplify TOL] [--occupied-threshold N] [--allow-unknown]
//                 [--svg OUT.svg] [--server A]
//       Imports the map (in-process, or ImportMap on the server) and plans one
//       query on it by its scene id; prints the PlanPathResponse like `plan`, and
//       the import's numbers to stderr. A start or goal in a cell that is not
//       free is INVALID_ARGUMENT (exit 2) naming the cell. --svg draws the
//       cells, the polygons and the path (client/render/map_render.h).
//
// Thread-compatible.

#ifndef PARAPATH_CLIENT_CLI_MAP_COMMANDS_H_
#define PARAPATH_CLIENT_CLI_MAP_COMMANDS_H_

#include <ostream>
#include <string>

#include "absl/status/statusor.h"
#include "client/cli/map_backend.h"
#include "core/io/mesh_file.h"
#include "parapath/v1/map.pb.h"
#include "parapath/v1/plan.pb.h"

namespace parapath::cli {

// The workspace margin of an imported mesh, as a fraction of its bounds'
// largest side.
inline constexpr double kMeshWorkspaceMargin = 0.05;

// True for a map_server YAML file name (.yaml or .yml, any case).
[[nodiscard]] bool IsMapYamlPath(const std::string& path);

// A map_server YAML file and its image as one ImportMapRequest (the image
// file's bytes and the YAML's fields), with `options`. Errors name the file:
// "office.yaml: resolution: missing", "office.yaml: image: cannot read ...".
[[nodiscard]] absl::StatusOr<v1::ImportMapRequest> ReadMapRequest(
    const std::string& yaml_path, const v1::MapImportOptions& options);

struct ImportArgs {
  std::string input;   // MAP.yaml or a mesh file.
  std::string output;  // -o SCENE.json
  v1::MapImportOptions map_options;
  MeshImportOptions mesh_options;
};

[[nodiscard]] int RunImport(const ImportArgs& args, std::ostream& err);

struct MapPlanArgs {
  std::string map_path;  // --map MAP.yaml
  std::string start;     // --start X,Y
  std::string goal;      // --goal X,Y
  v1::MapImportOptions map_options;
  v1::PlanOptions plan_options;
  std::string svg_path;  // --svg OUT.svg; empty: no drawing.
};

[[nodiscard]] int RunPlanOnMap(MapBackend& backend, const MapPlanArgs& args,
                               std::ostream& out, std::ostream& err);

}  // namespace parapath::cli

#endif  // PARAPATH_CLIENT_CLI_MAP_COMMANDS_H_
