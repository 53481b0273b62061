#include "client/cli/planner_backend.h"

#include <utility>

namespace parapath::cli {

absl::StatusOr<v1::CpsGrid> PlannerBackend::ComputeCps(const v1::PlanPathRequest& request,
                                                       const Progress& progress) {
  v1::PlanPathRequest with_cps = request;
  with_cps.mutable_options()->set_include_cps(true);
  absl::StatusOr<v1::PlanPathResponse> response = Plan(with_cps);
  if (!response.ok()) return response.status();
  return std::move(*response->mutable_cps());
}

}  // namespace parapath::cli
