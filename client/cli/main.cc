// `parapath`: plans collision-free parabolic paths (docs/design.md section 3).
//
//   parapath plan  REQUEST.json [--svg OUT.svg [--svg-bundle]]
//                                             prints the PlanPathResponse JSON
//   parapath cps   REQUEST.json [--svg OUT.svg]
//                                             prints the CpsGrid JSON
//   parapath batch SCENE.json QUERIES.json    one PlanBatchResponse JSON a line
//   parapath import MAP.yaml|MESH -o SCENE.json
//                                             a map or mesh file as a Scene (Scene3)
//   parapath plan --map MAP.yaml --start X,Y --goal X,Y [...]
//                                             imports, then plans on the map
//                                             (client/cli/map_commands.h)
//
// 3D files (PlanPath3Request; Scene3 and QuerySet3) are recognised by content and
// planned by phi-plane slicing (client/cli/commands3.h), with --phi-slices,
// and plan --html OUT.html for the three.js viewer.
//
// The planner runs in-process (embedded mode) on a pool of --threads threads,
// or, with --server HOST:PORT, on a parapath_server reached over gRPC
// (client/cli/server_backend.h); the output is the same either way, apart
// from PlanStats timings. With --server, --tls-ca (and --tls-cert/--tls-key
// for mutual TLS) connect over TLS and --auth-token-file sends a bearer token
// (client/credentials.h), for 2D and 3D files alike (one ClientOptions,
// ServerClientOptions); a file that cannot be read exits 1. The --server
// target is checked first (client/server_target.h): one gRPC cannot use is a
// usage error, exit 2. Exit codes and error output: client/cli/commands.h.
// --svg draws the answer (scene, path, CPS) from the response messages
// (client/render/svg_render.h), so it draws the same in both modes.

#include <unistd.h>

#include <cstdint>
#include <exception>
#include <iostream>
#include <memory>
#include <string>
#include <utility>

#include "CLI/CLI.hpp"
#include "client/cli/commands.h"
#include "client/cli/commands3.h"
#include "client/cli/embedded_backend.h"
#include "client/cli/map_backend.h"
#include "client/cli/map_commands.h"
#include "client/cli/server_backend.h"
#include "client/credentials.h"
#include "client/server_target.h"
#include "core/planner.h"
#include "core/thread_pool.h"
#include "parapath/v1/plan.pb.h"
#include "proto/json.h"
#include "version/build_info.h"

namespace parapath::cli {
namespace {

// The --objective flag's value: SHORTEST, SAFEST, ... (the enum value names
// without their OBJECTIVE_ prefix, proto/json.h's FindEnumValue).
bool ParseObjective(const std::string& name, v1::Objective* objective) {
  const google::protobuf::EnumValueDescriptor* value =
      FindEnumValue(*v1::Objective_descriptor(), name);
  if (value == nullptr) return false;
  *objective = static_cast<v1::Objective>(value->number());
  return true;
}

constexpr char kFooter[] =
    "Exit codes: 0 answered (FOUND or NO_PARABOLIC_PATH); 2 the input was refused:\n"
    "a field that fails validation or a size over a limit (INVALID_ARGUMENT,\n"
    "OUT_OF_RANGE or RESOURCE_EXHAUSTED; the message names the field or the limit,\n"
    "e.g. scene.obstacles[0].points, --max-slices), or a usage error (e.g. a\n"
    "--server address without a port); 1 other errors (e.g. a --server that cannot\n"
    "be reached, an unreadable file).\n"
    "batch: line i answers queries[i]; a query that fails prints\n"
    "{\"index\": i, \"error\": {\"code\": ..., \"message\": ...}} on its line and to\n"
    "stderr, and the others still run. The exit code is the worst over the\n"
    "queries: 2 if any query was refused as above, else 1 if any failed otherwise,\n"
    "else 0.";

int Main(int argc, char** argv) {
  CLI::App app{"parapath: collision-free parabolic paths by Geometry Mapping",
               "parapath"};
  app.footer(kFooter);
  app.set_version_flag("--version", VersionLine("parapath"),
                       "Print the version, git commit and build type, and exit");
  app.require_subcommand(1);
  app.fallthrough();  // Common flags may follow the subcommand.

  int threads = ThreadPool::HardwareThreads();
  uint32_t slices = 0;
  std::string server;
  CLI::Option* server_flag =
      app.add_option("--server", server,
                     "Plan on the parapath_server at HOST:PORT instead of in-process");
  TlsClientFiles tls;
  std::string tls_server_name;
  std::string token_file;
  CLI::Option* tls_ca_flag =
      app.add_option("--tls-ca", tls.ca,
                     "Connect with TLS, trusting the CA certificates in this PEM file")
          ->needs(server_flag);
  CLI::Option* tls_cert_flag =
      app.add_option("--tls-cert", tls.cert,
                     "Client certificate (PEM) for a server that asks for one (mutual "
                     "TLS); implies TLS, with the system's CAs unless --tls-ca")
          ->needs(server_flag);
  CLI::Option* tls_key_flag =
      app.add_option("--tls-key", tls.key, "Private key (PEM) of --tls-cert")
          ->needs(server_flag);
  tls_cert_flag->needs(tls_key_flag);
  tls_key_flag->needs(tls_cert_flag);
  CLI::Option* tls_name_flag =
      app.add_option("--tls-server-name", tls_server_name,
                     "Name the server's certificate must carry, when not the host of "
                     "--server; implies TLS")
          ->needs(server_flag);
  app.add_option("--auth-token-file", token_file,
                 "Send the bearer token in this file (its first line) with every call")
      ->needs(server_flag);
  app.add_option("--threads", threads, "Threads of the embedded planner's pool")
      ->check(CLI::Range(1, 1024))
      ->capture_default_str();
  uint32_t max_slices = kDefaultMaxSlices;
  app.add_option("--max-slices", max_slices,
                 "Embedded planner: the largest options.theta_slices, as "
                 "parapath_server's --max-slices (with --server, the server's own "
                 "limit holds)")
      ->check(CLI::Range(kMinThetaSlices, kMaxThetaSlices))
      ->capture_default_str();
  CLI::Option* slices_flag =
      app.add_option("--slices", slices,
                     "Theta-slices of the CPS; overrides options.theta_slices "
                     "(0 means 360)");

  uint32_t phi_slices = 0;
  CLI::Option* phi_flag = app.add_option(
      "--phi-slices", phi_slices,
      "3D files: phi-slices (cutting planes); overrides options.phi_slices (0 means 36)");
  std::string html_path;

  std::string request_path;
  CLI::App* plan =
      app.add_subcommand("plan", "Plan one request; print the PlanPathResponse");
  plan->add_option("REQUEST", request_path, "PlanPathRequest JSON file (not with --map)")
      ->check(CLI::ExistingFile);
  SvgOutput svg;
  CLI::Option* plan_svg = plan->add_option(
      "--svg", svg.path,
      "Also draw the scene, path and CPS to this SVG file (the CPS is fetched for "
      "the drawing; the printed JSON is unchanged); with --map, the map's cells, "
      "its polygons and the path");
  plan->add_option("--html", html_path,
                   "3D requests: also write a self-contained three.js viewer page");
  plan->add_flag("--svg-bundle", svg.bundle,
                 "In the SVG, also draw the bundle of parabolas of the path's theta")
      ->needs(plan_svg);

  // plan --map and import (client/cli/map_commands.h).
  MapPlanArgs map_plan;
  ImportArgs import_args;
  std::string map_objective = "SHORTEST";
  double map_robot_radius = 0.0;
  bool map_allow_chain = false;
  double simplify = 0.0;
  uint32_t occupied_threshold = 0;
  bool allow_unknown = false;
  CLI::Option* map_flag =
      plan->add_option("--map", map_plan.map_path,
                       "Plan on this map_server map (MAP.yaml and its image) instead of "
                       "a request file: import it, then plan by its scene id")
          ->check(CLI::ExistingFile)
          ->excludes(plan->get_option("REQUEST"));
  plan->add_option("--start", map_plan.start, "With --map: the start, X,Y in world units")
      ->needs(map_flag);
  plan->add_option("--goal", map_plan.goal, "With --map: the goal, X,Y in world units")
      ->needs(map_flag);
  plan->add_option("--objective", map_objective, "With --map: options.objective")
      ->check(CLI::IsMember(
          {"SHORTEST", "SAFEST", "CPS_CENTER", "WIDEST_RANGE", "FIRST_FOUND"}))
      ->needs(map_flag)
      ->capture_default_str();
  plan->add_option("--robot-radius", map_robot_radius,
                   "With --map: options.robot_radius, world units")
      ->needs(map_flag);
  plan->add_flag("--allow-chain", map_allow_chain,
                 "With --map: options.allow_chain (a G1 chain of parabolas when no "
                 "single one fits)")
      ->needs(map_flag);
  CLI::App* import = app.add_subcommand(
      "import",
      "Convert a map (MAP.yaml) or a mesh file into a Scene / Scene3 JSON file");
  import
      ->add_option(
          "INPUT", import_args.input,
          "map_server YAML (.yaml/.yml) or a mesh file (.stl .obj .ply .dae ...)")
      ->required()
      ->check(CLI::ExistingFile);
  import
      ->add_option("-o,--output", import_args.output, "Scene (Scene3) JSON file to write")
      ->required();
  std::string up_axis = "z";
  import
      ->add_option("--scale", import_args.mesh_options.scale,
                   "Meshes: multiply every coordinate (e.g. 0.001 for millimetres)")
      ->capture_default_str();
  import->add_option("--up-axis", up_axis, "Meshes: the file's up axis, made +z")
      ->check(CLI::IsMember({"z", "y", "x"}))
      ->capture_default_str();
  for (CLI::App* command : {plan, import}) {
    CLI::Option* simplify_flag = command->add_option(
        "--simplify", simplify,
        "Maps: simplification tolerance, world units (obstacles only grow, by at most "
        "this; 0 keeps the exact cell boundaries)");
    CLI::Option* threshold_flag = command->add_option(
        "--occupied-threshold", occupied_threshold,
        "Maps: a cell of at least this occupancy (1..100) is blocked (default 65)");
    CLI::Option* unknown_flag =
        command->add_flag("--allow-unknown", allow_unknown,
                          "Maps: unknown cells are free (default: blocked)");
    if (command == plan) {
      simplify_flag->needs(map_flag);
      threshold_flag->needs(map_flag);
      unknown_flag->needs(map_flag);
    }
  }

  uint32_t rho_cells = 0;
  CLI::App* cps = app.add_subcommand("cps", "Map one request's CPS; print the CpsGrid");
  cps->add_option("REQUEST", request_path, "PlanPathRequest JSON file")
      ->required()
      ->check(CLI::ExistingFile);
  CLI::Option* rho_cells_flag = cps->add_option(
      "--rho-cells", rho_cells,
      "Add a raster with this many rho cells a slice (options.cps_raster_rho_cells)");
  cps->add_option("--svg", svg.path, "Also draw the scene and CPS to this SVG file");

  std::string scene_path;
  std::string queries_path;
  std::string objective = "SHORTEST";
  double robot_radius = 0.0;
  bool include_cps = false;
  uint32_t path_samples = 0;
  bool allow_chain = false;
  double max_curvature = 0.0;
  CLI::App* batch = app.add_subcommand(
      "batch", "Plan many queries against one scene; print one PlanBatchResponse a line");
  batch->add_option("SCENE", scene_path, "Scene JSON file")
      ->required()
      ->check(CLI::ExistingFile);
  batch->add_option("QUERIES", queries_path, "QuerySet JSON file")
      ->required()
      ->check(CLI::ExistingFile);
  batch->add_option("--objective", objective, "options.objective")
      ->check(CLI::IsMember(
          {"SHORTEST", "SAFEST", "CPS_CENTER", "WIDEST_RANGE", "FIRST_FOUND"}))
      ->capture_default_str();
  batch->add_option("--robot-radius", robot_radius, "options.robot_radius, world units")
      ->capture_default_str();
  batch->add_flag("--include-cps", include_cps, "options.include_cps");
  batch->add_option("--path-samples", path_samples, "options.path_samples")
      ->capture_default_str();
  batch->add_flag("--allow-chain", allow_chain,
                  "options.allow_chain: a G1 chain of parabolas when no single one fits");
  CLI::Option* max_curvature_flag = batch->add_option(
      "--max-curvature", max_curvature, "options.max_curvature, 1 / world units");

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);
    return code == 0 ? kExitOk : kExitBadInput;
  }

  v1::MapImportOptions map_options;
  map_options.set_simplify_tolerance(simplify);
  map_options.set_occupied_threshold(occupied_threshold);
  map_options.set_allow_unknown(allow_unknown);
  if (import->parsed()) {
    if (!server.empty()) {
      std::cerr << "parapath: import: --server is not used (import runs in-process and "
                   "writes a file)\n";
      return kExitBadInput;
    }
    import_args.map_options = map_options;
    import_args.mesh_options.up_axis = up_axis == "y"   ? UpAxis::kY
                                       : up_axis == "x" ? UpAxis::kX
                                                        : UpAxis::kZ;
    return RunImport(import_args, std::cerr);
  }
  const bool plan_on_map = plan->parsed() && map_flag->count() > 0;
  if (plan_on_map) {
    if (map_plan.start.empty() || map_plan.goal.empty()) {
      std::cerr << "parapath: plan --map: needs --start X,Y and --goal X,Y\n";
      return kExitBadInput;
    }
    if (svg.bundle || !html_path.empty()) {
      std::cerr
          << "parapath: plan --map: --svg-bundle and --html are not drawn on maps\n";
      return kExitBadInput;
    }
  } else if (plan->parsed() && request_path.empty()) {
    std::cerr << "parapath: plan: needs a REQUEST file or --map MAP.yaml\n";
    return kExitBadInput;
  }

  // 3D files (PlanPath3Request, Scene3), recognised by content.
  Request3Overrides overrides3;
  if (slices_flag->count() > 0) overrides3.theta_slices = slices;
  if (phi_flag->count() > 0) overrides3.phi_slices = phi_slices;
  // --server: one ClientOptions for the 2D and the 3D backend alike.
  ClientOptions server_options;
  if (server_flag->count() > 0) {
    if (absl::Status s = CheckServerTarget(server); !s.ok()) {
      std::cerr << "parapath: --server " << server << ": " << s.message() << '\n';
      return kExitBadInput;
    }
    ServerFlags flags;
    flags.tls = tls;
    flags.tls_server_name = tls_server_name;
    flags.use_tls = tls_ca_flag->count() > 0 || tls_cert_flag->count() > 0 ||
                    tls_name_flag->count() > 0;
    flags.token_file = token_file;
    absl::StatusOr<ClientOptions> options = ServerClientOptions(flags);
    if (!options.ok()) {
      std::cerr << "parapath: " << options.status().message() << '\n';
      return kExitError;
    }
    server_options = *std::move(options);
  }

  const bool is3d = plan_on_map                         ? false
                    : (plan->parsed() || cps->parsed()) ? IsPlanRequest3File(request_path)
                                                        : IsScene3File(scene_path);
  if (is3d) {
    std::unique_ptr<Planner3Backend> backend3 =
        server.empty() ? MakeEmbedded3Backend(threads, max_slices)
                       : MakeServer3Backend(server, server_options);
    if (plan->parsed()) {
      return RunPlan3(*backend3, request_path, overrides3, std::cout, std::cerr,
                      {svg.path, html_path});
    }
    if (cps->parsed()) {
      return RunCps3(*backend3, request_path, overrides3, std::cout, std::cerr);
    }
    v1::PlanOptions3 options3;
    v1::Objective objective3 = v1::OBJECTIVE_SHORTEST;
    if (!ParseObjective(objective, &objective3)) {
      std::cerr << "parapath: --objective: unknown value " << objective << '\n';
      return kExitBadInput;
    }
    options3.mutable_plan()->set_objective(objective3);
    options3.mutable_plan()->set_robot_radius(robot_radius);
    options3.mutable_plan()->set_include_cps(include_cps);
    options3.mutable_plan()->set_path_samples(path_samples);
    if (overrides3.theta_slices.has_value()) {
      options3.mutable_plan()->set_theta_slices(*overrides3.theta_slices);
    }
    if (overrides3.phi_slices.has_value()) {
      options3.set_phi_slices(*overrides3.phi_slices);
    }
    return RunBatch3(*backend3, scene_path, queries_path, options3, std::cout, std::cerr);
  }
  if (!html_path.empty()) {
    std::cerr << "parapath: --html: only for 3D requests\n";
    return kExitBadInput;
  }

  std::unique_ptr<PlannerBackend> backend;
  ClientOptions map_client_options;  // plan --map --server: the same channel options.
  if (server.empty()) {
    backend = std::make_unique<EmbeddedBackend>(threads, SceneLimits(), max_slices);
  } else {
    map_client_options = server_options;
    backend = std::make_unique<ServerBackend>(server, server_options);
  }
  RequestOverrides overrides;
  if (slices_flag->count() > 0) overrides.theta_slices = slices;
  if (rho_cells_flag->count() > 0) overrides.cps_raster_rho_cells = rho_cells;

  if (plan_on_map) {
    map_plan.map_options = map_options;
    v1::Objective map_objective_value = v1::OBJECTIVE_SHORTEST;
    if (!ParseObjective(map_objective, &map_objective_value)) {
      std::cerr << "parapath: --objective: unknown value " << map_objective << '\n';
      return kExitBadInput;
    }
    map_plan.plan_options.set_objective(map_objective_value);
    map_plan.plan_options.set_robot_radius(map_robot_radius);
    map_plan.plan_options.set_allow_chain(map_allow_chain);
    if (overrides.theta_slices.has_value()) {
      map_plan.plan_options.set_theta_slices(*overrides.theta_slices);
    }
    map_plan.svg_path = svg.path;
    if (server.empty()) {
      std::unique_ptr<MapBackend> map_backend = MakeEmbeddedMapBackend(threads);
      return RunPlanOnMap(*map_backend, map_plan, std::cout, std::cerr);
    }
    PlannerClient client(server, map_client_options);
    std::unique_ptr<MapBackend> map_backend = MakeServerMapBackend(&client, server);
    return RunPlanOnMap(*map_backend, map_plan, std::cout, std::cerr);
  }
  if (plan->parsed()) {
    return RunPlan(*backend, request_path, overrides, std::cout, std::cerr, svg);
  }
  if (cps->parsed()) {
    const bool draw_progress = ::isatty(STDERR_FILENO) == 1;
    return RunCps(*backend, request_path, overrides, std::cout, std::cerr, draw_progress,
                  svg);
  }

  v1::PlanOptions options;
  v1::Objective objective_value = v1::OBJECTIVE_SHORTEST;
  if (!ParseObjective(objective, &objective_value)) {  // IsMember checked it.
    std::cerr << "parapath: --objective: unknown value " << objective << '\n';
    return kExitBadInput;
  }
  options.set_objective(objective_value);
  options.set_robot_radius(robot_radius);
  options.set_include_cps(include_cps);
  options.set_path_samples(path_samples);
  options.set_allow_chain(allow_chain);
  if (max_curvature_flag->count() > 0) options.set_max_curvature(max_curvature);
  if (overrides.theta_slices.has_value()) {
    options.set_theta_slices(*overrides.theta_slices);
  }
  return RunBatch(*backend, scene_path, queries_path, options, std::cout, std::cerr);
}

}  // namespace
}  // namespace parapath::cli

int main(int argc, char** argv) {
  // Errors are statuses; this only catches what a library throws (CLI11 on a
  // malformed option definition, std::bad_alloc).
  try {
    return parapath::cli::Main(argc, argv);
  } catch (const std::exception& e) {
    std::cerr << "parapath: internal error: " << e.what() << '\n';
    return parapath::cli::kExitError;
  }
}
