// What answers the CLI's subcommands: an interface over "plan this request"
// and "plan these queries against one scene", in parapath.v1 messages, so that
// `parapath plan|cps|batch` run the same code whether the planner is in-process
// (EmbeddedBackend) or behind a server (ServerBackend, a gRPC client).
//
// A backend returns the same statuses as the service would: INVALID_ARGUMENT
// (or RESOURCE_EXHAUSTED for a size over a limit) with a message that starts
// with the field path, e.g. "scene.obstacles[3].points: ...".
//
// Implementations say how they may be shared; see each one.

#ifndef PARAPATH_CLIENT_CLI_PLANNER_BACKEND_H_
#define PARAPATH_CLIENT_CLI_PLANNER_BACKEND_H_

#include <cstddef>
#include <cstdint>
#include <functional>

#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "parapath/v1/cps.pb.h"
#include "parapath/v1/plan.pb.h"
#include "parapath/v1/queries.pb.h"
#include "parapath/v1/scene.pb.h"

namespace parapath::cli {

class PlannerBackend {
 public:
  // Receives the answer to queries[index], or why that query has none.
  using BatchSink = std::function<void(
      size_t index, const absl::StatusOr<v1::PlanBatchResponse>& response)>;
  // Told how far mapping a CPS has got: `done` of `total` slices.
  using Progress = std::function<void(uint32_t done, uint32_t total)>;

  virtual ~PlannerBackend() = default;

  // Plans one request. FOUND and NO_PARABOLIC_PATH are both OK responses.
  [[nodiscard]] virtual absl::StatusOr<v1::PlanPathResponse> Plan(
      const v1::PlanPathRequest& request) = 0;

  // Maps one request's CPS (with a raster when
  // options.cps_raster_rho_cells > 0), calling `progress` (may be empty) as
  // slices are mapped when the backend can tell. The default plans the
  // request with include_cps set and returns the response's CpsGrid.
  [[nodiscard]] virtual absl::StatusOr<v1::CpsGrid> ComputeCps(
      const v1::PlanPathRequest& request, const Progress& progress);

  // Plans every query of `queries` against `scene` with `options`, calling
  // `sink` once per query in input order. A non-OK return means the whole
  // batch failed (a bad scene or bad options: messages name "scene." or
  // "options." fields) and `sink` was not called; per-query problems go to
  // `sink` with messages starting "queries[i].".
  [[nodiscard]] virtual absl::Status PlanBatch(const v1::Scene& scene,
                                               const v1::QuerySet& queries,
                                               const v1::PlanOptions& options,
                                               const BatchSink& sink) = 0;
};

}  // namespace parapath::cli

#endif  // PARAPATH_CLIENT_CLI_PLANNER_BACKEND_H_
