// The subcommands of the `parapath` CLI (docs/design.md section 3), over any
// PlannerBackend. Each reads its JSON files (protobuf JSON mapping), asks the
// backend, prints JSON with the proto field names to `out` and problems to
// `err`, and returns the process's exit code:
//
//   0  every request was answered (FOUND and NO_PARABOLIC_PATH both count);
//   2  bad input: INVALID_ARGUMENT, OUT_OF_RANGE or RESOURCE_EXHAUSTED (a file
//      that is not the expected message, a field that fails validation, a size
//      over a limit), and command-line usage errors;
//   1  anything else (an unreadable file, an internal or transport error).
//
// Errors print as one line "parapath: <where>: <status message>", the message
// starting with the field path (e.g. "scene.obstacles[0].points: ...").
//
// batch: line i of `out` answers queries[i], so no query is ever dropped;
// every line is a PlanBatchResponse in proto JSON. A query that fails gets
// {"index": i, "error": {"code": 3, "message": "queries[i]...."}} (error is a
// google.rpc.Status: the numeric code) instead of a plan, and the same
// message goes to `err`; the other queries are still planned, and the exit code
// is the worst one over all queries (2 before 1 before 0). A bad scene or bad
// options fail the whole batch before any line is printed.
//
// Thread-compatible: the functions share nothing but the backend and streams.

#ifndef PARAPATH_CLIENT_CLI_COMMANDS_H_
#define PARAPATH_CLIENT_CLI_COMMANDS_H_

#include <cstdint>
#include <optional>
#include <ostream>
#include <string>

#include "absl/status/status.h"
#include "client/cli/planner_backend.h"
#include "parapath/v1/plan.pb.h"

namespace parapath::cli {

inline constexpr int kExitOk = 0;
inline constexpr int kExitError = 1;
inline constexpr int kExitBadInput = 2;

// kExitOk for OK, kExitBadInput for the input-error codes above, else
// kExitError.
[[nodiscard]] int ExitCodeFor(const absl::Status& status);

// Command-line values that replace fields of a request file's options.
struct RequestOverrides {
  std::optional<uint32_t> theta_slices;          // --slices
  std::optional<uint32_t> cps_raster_rho_cells;  // cps --rho-cells
};

// Where to draw the answer as SVG (plan/cps --svg; client/render/svg_render.h).
struct SvgOutput {
  std::string path;     // --svg OUT.svg; empty: no drawing.
  bool bundle = false;  // plan --svg-bundle: the bundle of the path's theta.
};

// `parapath plan REQUEST.json`: prints the PlanPathResponse, pretty.
//
// With svg.path set, the request goes to the backend with
// options.include_cps set, so that the drawing has the CPS even when the
// answer is NO_PARABOLIC_PATH; the printed JSON is still what the request's
// own options ask for (no cps unless options.include_cps was set). The SVG is
// written before anything is printed: a file that cannot be written is
// exit code 1 with nothing on `out`.
[[nodiscard]] int RunPlan(PlannerBackend& backend, const std::string& request_path,
                          const RequestOverrides& overrides, std::ostream& out,
                          std::ostream& err, const SvgOutput& svg = {});

// `parapath cps REQUEST.json`: maps the request's CPS (backend.ComputeCps)
// and prints the CpsGrid, pretty. With `draw_progress` (for a terminal), a
// progress bar "mapping [#####.....] 180/360 slices" is redrawn on `err` as
// the backend reports slices, and ended with a newline. With svg.path set,
// the grid is also drawn there (before printing, as for plan).
[[nodiscard]] int RunCps(PlannerBackend& backend, const std::string& request_path,
                         const RequestOverrides& overrides, std::ostream& out,
                         std::ostream& err, bool draw_progress = false,
                         const SvgOutput& svg = {});

// `parapath batch SCENE.json QUERIES.json`: a Scene and a QuerySet, planned
// with `options` (from flags); prints one compact JSON line per query.
[[nodiscard]] int RunBatch(PlannerBackend& backend, const std::string& scene_path,
                           const std::string& queries_path,
                           const v1::PlanOptions& options, std::ostream& out,
                           std::ostream& err);

}  // namespace parapath::cli

#endif  // PARAPATH_CLIENT_CLI_COMMANDS_H_
