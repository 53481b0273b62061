// A PlannerBackend that runs the core planner in this process on its own
// thread pool: the CLI's default (embedded) mode. Requests are converted and
// validated by proto/convert.h exactly as the server does; stored scenes
// (PlanRequest.scene_id) need a server and are INVALID_ARGUMENT here.
//
// Thread-safe: Plan and PlanBatch may be called from several threads at once;
// the calls share the pool.

#ifndef PARAPATH_CLIENT_CLI_EMBEDDED_BACKEND_H_
#define PARAPATH_CLIENT_CLI_EMBEDDED_BACKEND_H_

#include "client/cli/planner_backend.h"
#include "core/scene_validation.h"
#include "core/thread_pool.h"

namespace parapath::cli {

class EmbeddedBackend final : public PlannerBackend {
 public:
  // A pool of `num_threads` threads (the calling thread included; <= 1 plans
  // on the caller alone).
  explicit EmbeddedBackend(int num_threads, const SceneLimits& limits = SceneLimits());

  [[nodiscard]] absl::StatusOr<v1::PlanResponse> Plan(
      const v1::PlanRequest& request) override;
  [[nodiscard]] absl::Status PlanBatch(const v1::Scene& scene,
                                       const v1::QuerySet& queries,
                                       const v1::PlanOptions& options,
                                       const BatchSink& sink) override;

  [[nodiscard]] int num_threads() const { return pool_.num_threads(); }

 private:
  // Constant after construction.
  const SceneLimits limits_;
  ThreadPool pool_;
};

}  // namespace parapath::cli

#endif  // PARAPATH_CLIENT_CLI_EMBEDDED_BACKEND_H_
