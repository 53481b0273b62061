// A PlannerBackend that runs the core planner in this process on its own
// thread pool: the CLI's default (embedded) mode. Requests are converted and
// validated by proto/convert.h exactly as the server does, and theta_slices
// over `max_slices` (the server's default --max-slices, kDefaultMaxSlices,
// unless told otherwise) is RESOURCE_EXHAUSTED as on the server; stored
// scenes (PlanPathRequest.scene_id) need a server and are INVALID_ARGUMENT here.
//
// Thread-safe: Plan and PlanBatch may be called from several threads at once;
// the calls share the pool.

#ifndef PARAPATH_CLIENT_CLI_EMBEDDED_BACKEND_H_
#define PARAPATH_CLIENT_CLI_EMBEDDED_BACKEND_H_

#include <cstdint>

#include "absl/status/status.h"
#include "client/cli/planner_backend.h"
#include "core/planner.h"
#include "core/scene_validation.h"
#include "core/thread_pool.h"

namespace parapath::cli {

class EmbeddedBackend final : public PlannerBackend {
 public:
  // A pool of `num_threads` threads (the calling thread included; <= 1 plans
  // on the caller alone).
  explicit EmbeddedBackend(int num_threads, const SceneLimits& limits = SceneLimits(),
                           uint32_t max_slices = kDefaultMaxSlices);

  [[nodiscard]] absl::StatusOr<v1::PlanPathResponse> Plan(
      const v1::PlanPathRequest& request) override;
  [[nodiscard]] absl::Status PlanBatch(const v1::Scene& scene,
                                       const v1::QuerySet& queries,
                                       const v1::PlanOptions& options,
                                       const BatchSink& sink) override;

  [[nodiscard]] int num_threads() const { return pool_.num_threads(); }

 private:
  // Constant after construction.
  const SceneLimits limits_;
  const uint32_t max_slices_;
  ThreadPool pool_;
};

// OK, or RESOURCE_EXHAUSTED "options.theta_slices: N is over the limit of
// MAX (--max-slices)" when theta_slices > max_slices: the embedded planners'
// (2D and 3D) copy of the server's check.
[[nodiscard]] absl::Status CheckEmbeddedSliceLimit(uint32_t theta_slices,
                                                   uint32_t max_slices);

}  // namespace parapath::cli

#endif  // PARAPATH_CLIENT_CLI_EMBEDDED_BACKEND_H_
