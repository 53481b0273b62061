// The one conversion unit between the parapath.v1 messages and core values
// (docs/design.md sections 2 and 3). The server and the CLI's embedded mode both use
// it; nothing else touches both kinds of type.
//
// Requests become core values through the *FromProto functions, which
// validate every field. Every error is INVALID_ARGUMENT, or RESOURCE_EXHAUSTED
// for a size over a limit, and its message starts with the path of the
// offending field in the request, e.g.
//   "scene.obstacles[3].points: has 2 points, fewer than 3"
//   "start: inside scene.obstacles[0]"
//   "options.theta_slices: 100000000 is outside [4, 1000000]"
// Core results become messages through the ToProto overloads, which cannot
// fail.
//
// Pure functions; thread-safe.

#ifndef PARAPATH_PROTO_CONVERT_H_
#define PARAPATH_PROTO_CONVERT_H_

#include <cstdint>
#include <memory>
#include <string>

#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "absl/strings/string_view.h"
#include "core/cps.h"
#include "core/geometry.h"
#include "core/path_selection.h"
#include "core/planner.h"
#include "core/scene.h"
#include "core/scene_validation.h"
#include "parapath/v1/cps.pb.h"
#include "parapath/v1/geometry.pb.h"
#include "parapath/v1/plan.pb.h"
#include "parapath/v1/queries.pb.h"
#include "parapath/v1/scene.pb.h"

namespace parapath {

// PlanOptions.theta_slices == 0 means this many slices.
inline constexpr uint32_t kDefaultThetaSlices = 360;
// Limits of PlanOptions.cps_raster_rho_cells. Over kMaxCpsRasterRhoCells is
// INVALID_ARGUMENT; a raster of more than kMaxCpsRasterCells cells
// (theta_slices x rho_cells) is RESOURCE_EXHAUSTED.
inline constexpr uint32_t kMaxCpsRasterRhoCells = 4096;
inline constexpr uint64_t kMaxCpsRasterCells = uint64_t{1} << 26;
// Longest accepted PlanPathRequest.scene_id, in bytes.
inline constexpr size_t kMaxSceneIdBytes = 256;

// The options of one request in core terms, plus what the response carries.
struct RequestOptions {
  PlanOptions plan;                   // theta_slices already defaulted (0 -> 360).
  bool include_cps = false;           // PlanPathResponse.cps is filled.
  uint32_t cps_raster_rho_cells = 0;  // 0: no raster in the CpsGrid.
};

// A converted PlanPathRequest. Either `scene` is set (an inline scene; start and
// goal have been validated against it) or `scene_id` is (the caller looks the
// scene up and calls AttachScene before planning).
struct PlanQuery {
  std::shared_ptr<const Scene> scene;
  std::string scene_id;
  Point2 start;
  Point2 goal;
  RequestOptions options;
};

// A start-goal pair of a QuerySet, validated against its scene.
struct Endpoints {
  Point2 start;
  Point2 goal;
};

// ---- Requests: proto -> core (validating) ----

// A finite point; `field` names it in messages ("start: coordinate is not a
// finite number").
[[nodiscard]] absl::StatusOr<Point2> PointFromProto(const v1::Point2& point,
                                                    absl::string_view field);

// Converts and validates a scene (core ValidateScene); every message is
// prefixed with "scene.".
[[nodiscard]] absl::StatusOr<Scene> SceneFromProto(
    const v1::Scene& scene, const SceneLimits& limits = SceneLimits());

// Core objective of a proto enum value (OBJECTIVE_UNSPECIFIED is the default,
// shortest); unknown values (proto3 enums are open) are INVALID_ARGUMENT naming
// `field`.
[[nodiscard]] absl::StatusOr<Objective> ObjectiveFromProto(
    v1::Objective objective, absl::string_view field = "options.objective");

// Validates options on their own (no scene needed); messages start with
// "options.". theta_slices 0 becomes kDefaultThetaSlices.
[[nodiscard]] absl::StatusOr<RequestOptions> OptionsFromProto(
    const v1::PlanOptions& options);

// A scene_id as a request carries it: non-empty, at most kMaxSceneIdBytes.
[[nodiscard]] absl::Status ValidateSceneId(absl::string_view scene_id);

// Converts a whole request: the scene (or its id), options, start and goal,
// and, for an inline scene, the endpoints against the scene (core
// ValidateQuery with "scene." names). A request with neither scene nor
// scene_id is INVALID_ARGUMENT naming "scene". The requests of PlanPath,
// ComputeCps and StreamCps have the same fields and convert alike.
[[nodiscard]] absl::StatusOr<PlanQuery> PlanQueryFromProto(
    const v1::PlanPathRequest& request, const SceneLimits& limits = SceneLimits());
[[nodiscard]] absl::StatusOr<PlanQuery> PlanQueryFromProto(
    const v1::ComputeCpsRequest& request, const SceneLimits& limits = SceneLimits());
[[nodiscard]] absl::StatusOr<PlanQuery> PlanQueryFromProto(
    const v1::StreamCpsRequest& request, const SceneLimits& limits = SceneLimits());

// As PlanQueryFromProto, for planners without stored scenes (the CLI's
// embedded mode): a scene_id is INVALID_ARGUMENT naming "scene_id". The
// result's scene is always set.
[[nodiscard]] absl::StatusOr<PlanQuery> InlinePlanQueryFromProto(
    const v1::PlanPathRequest& request, const SceneLimits& limits = SceneLimits());
[[nodiscard]] absl::StatusOr<PlanQuery> InlinePlanQueryFromProto(
    const v1::ComputeCpsRequest& request, const SceneLimits& limits = SceneLimits());

// The request of ComputeCps or StreamCps for the query of a PlanPath request
// (the same fields), taking them from `request` without copying.
[[nodiscard]] v1::ComputeCpsRequest ToComputeCpsRequest(v1::PlanPathRequest request);
[[nodiscard]] v1::StreamCpsRequest ToStreamCpsRequest(v1::PlanPathRequest request);

// Completes a query converted from a scene_id request with the stored scene
// and validates start and goal against it (messages as PlanQueryFromProto's).
// REQUIRES: scene != nullptr, query != nullptr.
[[nodiscard]] absl::Status AttachScene(std::shared_ptr<const Scene> scene,
                                       PlanQuery* query);

// One query of a QuerySet against its converted scene, with the options the
// batch runs under. Messages are prefixed with `field`, e.g. field
// "queries[3]" gives "queries[3].start: inside scene.obstacles[0]".
// REQUIRES: `options` came from OptionsFromProto (they are not re-reported).
[[nodiscard]] absl::StatusOr<Endpoints> QueryFromProto(const v1::Query& query,
                                                       const Scene& scene,
                                                       const PlanOptions& options,
                                                       absl::string_view field);

// ---- Results: core -> proto ----

[[nodiscard]] v1::Point2 ToProto(Point2 point);
[[nodiscard]] v1::Polygon2 ToProto(const Polygon2& ring);
[[nodiscard]] v1::Polyline2 ToProto(const Polyline2& chain);
[[nodiscard]] v1::Scene ToProto(const Scene& scene);
[[nodiscard]] v1::Objective ToProto(Objective objective);
[[nodiscard]] v1::PlanOptions ToProto(const RequestOptions& options);
[[nodiscard]] v1::PlanStatus ToProto(PlanStatus status);
[[nodiscard]] v1::Path ToProto(const PlannedPath& path);
[[nodiscard]] v1::PlanStats ToProto(const PlanStats& stats);

// One slice: theta and its clear intervals.
[[nodiscard]] v1::CpsSlice ToProto(const CpsSlice& slice);

// The CPS's frame alone (theta_slices, start, goal, centre, 2 R*,
// straight_clear), without slices or raster.
[[nodiscard]] v1::CpsGrid FrameToProto(const Cps& cps);

// The CPS with its frame (start, goal, centre, 2 R*). With raster_rho_cells >
// 0 it also carries Cps::Raster(raster_rho_cells).
// REQUIRES: raster_rho_cells <= kMaxCpsRasterRhoCells.
[[nodiscard]] v1::CpsGrid ToProto(const Cps& cps, uint32_t raster_rho_cells = 0);

// The response to a request with `options`: the path when FOUND, the CpsGrid
// only when options.include_cps, and the stats.
[[nodiscard]] v1::PlanPathResponse ToProto(const PlanResult& result,
                                           const RequestOptions& options);

// One answer of a batch: query `index`'s response, taken without copying.
[[nodiscard]] v1::PlanBatchResponse ToBatchResponse(v1::PlanPathResponse response,
                                                    uint32_t index);

// One refused query of a batch: its index and error (a google.rpc.Status with
// the status's code and message), status PLAN_STATUS_UNSPECIFIED.
// REQUIRES: !error.ok().
[[nodiscard]] v1::PlanBatchResponse BatchErrorResponse(uint32_t index,
                                                       const absl::Status& error);

}  // namespace parapath

#endif  // PARAPATH_PROTO_CONVERT_H_
