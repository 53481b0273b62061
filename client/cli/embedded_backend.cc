#include "client/cli/embedded_backend.h"

#include <cstdint>
#include <utility>

#include "absl/strings/str_cat.h"
#include "core/planner.h"
#include "core/status_macros.h"
#include "proto/convert.h"

namespace parapath::cli {

absl::Status CheckEmbeddedSliceLimit(uint32_t theta_slices, uint32_t max_slices) {
  if (theta_slices <= max_slices) return absl::OkStatus();
  return absl::ResourceExhaustedError(absl::StrCat("options.theta_slices: ", theta_slices,
                                                   " is over the limit of ", max_slices,
                                                   " (--max-slices)"));
}

EmbeddedBackend::EmbeddedBackend(int num_threads, const SceneLimits& limits,
                                 uint32_t max_slices)
    : limits_(limits), max_slices_(max_slices), pool_(num_threads) {}

absl::StatusOr<v1::PlanPathResponse> EmbeddedBackend::Plan(
    const v1::PlanPathRequest& request) {
  ASSIGN_OR_RETURN(PlanQuery query, InlinePlanQueryFromProto(request, limits_));
  RETURN_IF_ERROR(CheckEmbeddedSliceLimit(query.options.plan.theta_slices, max_slices_));
  ASSIGN_OR_RETURN(
      PlanResult result,
      parapath::Plan(*query.scene, query.start, query.goal, query.options.plan, &pool_));
  return ToProto(result, query.options);
}

absl::Status EmbeddedBackend::PlanBatch(const v1::Scene& scene,
                                        const v1::QuerySet& queries,
                                        const v1::PlanOptions& options,
                                        const BatchSink& sink) {
  ASSIGN_OR_RETURN(Scene core_scene, SceneFromProto(scene, limits_));
  ASSIGN_OR_RETURN(RequestOptions core_options, OptionsFromProto(options));
  RETURN_IF_ERROR(CheckEmbeddedSliceLimit(core_options.plan.theta_slices, max_slices_));
  for (int i = 0; i < queries.queries_size(); ++i) {
    const size_t index = static_cast<size_t>(i);
    absl::StatusOr<Endpoints> endpoints =
        QueryFromProto(queries.queries(i), core_scene, core_options.plan,
                       absl::StrCat("queries[", i, "]"));
    if (!endpoints.ok()) {
      sink(index, endpoints.status());
      continue;
    }
    absl::StatusOr<PlanResult> result = parapath::Plan(
        core_scene, endpoints->start, endpoints->goal, core_options.plan, &pool_);
    if (!result.ok()) {
      sink(index,
           absl::Status(result.status().code(),
                        absl::StrCat("queries[", i, "]: ", result.status().message())));
      continue;
    }
    // As in a PlanBatch stream.
    sink(index,
         ToBatchResponse(ToProto(*result, core_options), static_cast<uint32_t>(i)));
  }
  return absl::OkStatus();
}

}  // namespace parapath::cli
