// The `parapath plan|cps|batch` subcommands for 3D files (PlanPath3Request,
// Scene3 + QuerySet3), which the CLI recognises by content (IsPlanRequest3File,
// IsScene3File). Output, exit codes and error lines are as in commands.h.
//
//   plan  REQUEST3.json [--phi-slices M] [--slices N] [--svg OUT.svg]
//                       [--html OUT.html]
//   cps   REQUEST3.json [--phi-slices M] [--slices N]   prints the Cps3Grid
//   batch SCENE3.json QUERIES3.json [--phi-slices M]    one PlanBatch3Response a line
//
// --svg draws the chosen plane's cross-section, the path and that plane's CPS
// (client/render/svg_render3.h); --html writes the self-contained three.js
// viewer (client/render/viewer3d.h). Both ask the planner for the CPS; the
// printed JSON is what the request's own options ask for.

#ifndef PARAPATH_CLIENT_CLI_COMMANDS3_H_
#define PARAPATH_CLIENT_CLI_COMMANDS3_H_

#include <cstdint>
#include <optional>
#include <ostream>
#include <string>

#include "client/cli/planner3_backend.h"
#include "parapath/v1/plan3.pb.h"

namespace parapath::cli {

// True when the file parses as a PlanPath3Request (a Scene3) and has a "z"
// coordinate, which no 2D file can have.
[[nodiscard]] bool IsPlanRequest3File(const std::string& path);
[[nodiscard]] bool IsScene3File(const std::string& path);

struct Request3Overrides {
  std::optional<uint32_t> theta_slices;  // --slices
  std::optional<uint32_t> phi_slices;    // --phi-slices
};

struct Picture3Output {
  std::string svg_path;   // --svg
  std::string html_path;  // --html
};

[[nodiscard]] int RunPlan3(Planner3Backend& backend, const std::string& request_path,
                           const Request3Overrides& overrides, std::ostream& out,
                           std::ostream& err, const Picture3Output& pictures = {});
[[nodiscard]] int RunCps3(Planner3Backend& backend, const std::string& request_path,
                          const Request3Overrides& overrides, std::ostream& out,
                          std::ostream& err);
[[nodiscard]] int RunBatch3(Planner3Backend& backend, const std::string& scene_path,
                            const std::string& queries_path,
                            const v1::PlanOptions3& options, std::ostream& out,
                            std::ostream& err);

// three.js's classic build inlined at build time; empty when the build did not
// find tools/viewer/node_modules (scripts/install-node-deps.sh).
[[nodiscard]] const std::string& ThreeJsSource();

}  // namespace parapath::cli

#endif  // PARAPATH_CLIENT_CLI_COMMANDS3_H_
