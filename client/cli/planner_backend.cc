#include "client/cli/planner_backend.h"

#include <utility>

#include "core/status_macros.h"

namespace parapath::cli {

absl::StatusOr<v1::CpsGrid> PlannerBackend::ComputeCps(const v1::PlanPathRequest& request,
                                                       const Progress& progress) {
  v1::PlanPathRequest with_cps = request;
  with_cps.mutable_options()->set_include_cps(true);
  ASSIGN_OR_RETURN(v1::PlanPathResponse response, Plan(with_cps));
  return std::move(*response.mutable_cps());
}

}  // namespace parapath::cli
