// Conversion between the parapath.v1 3D messages (scene3.proto, plan3.proto)
// and core 3D values (core/scene3.h, core/planner3.h), beside convert.h and
// with the same contract: *FromProto validates every field and names it in
// its error ("scene.meshes[0].triangles[7]: vertex index 90 is out of range
// (46 vertices)", "options.phi_slices: ..."); ToProto cannot fail.
//
// Pure functions; thread-safe.

#ifndef PARAPATH_PROTO_CONVERT3_H_
#define PARAPATH_PROTO_CONVERT3_H_

#include <cstdint>
#include <memory>
#include <string>

#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "absl/strings/string_view.h"
#include "core/planner3.h"
#include "core/scene3.h"
#include "parapath/v1/plan3.pb.h"
#include "parapath/v1/scene3.pb.h"

namespace parapath {

// The options of one 3D request in core terms, plus what the response carries.
struct RequestOptions3 {
  PlanOptions3 plan;  // theta_slices and phi_slices already defaulted.
  bool include_cps = false;
};

// A converted PlanPath3Request: `scene` set (inline, endpoints validated) or
// `scene_id` set (the caller looks it up and calls AttachScene3).
struct PlanQuery3 {
  std::shared_ptr<const Scene3> scene;
  std::string scene_id;
  Point3 start;
  Point3 goal;
  RequestOptions3 options;
};

struct Endpoints3 {
  Point3 start;
  Point3 goal;
};

[[nodiscard]] absl::StatusOr<Point3> PointFromProto(const v1::Point3& point,
                                                    absl::string_view field);

// Converts and validates a scene (core ValidateScene3, with "scene." names),
// flattening its triangles and building the BVH.
[[nodiscard]] absl::StatusOr<Scene3> Scene3FromProto(
    const v1::Scene3& scene, const Scene3Limits& limits = Scene3Limits());

// Options alone; 0 slices become 360 (theta) and kDefaultPhiSlices (phi). The
// 2D-only options of options.plan (cps_raster_rho_cells, headings,
// max_curvature, allow_chain) are INVALID_ARGUMENT when set.
[[nodiscard]] absl::StatusOr<RequestOptions3> OptionsFromProto(
    const v1::PlanOptions3& options);

// The requests of PlanPath3 and ComputeCps3 have the same fields and convert
// alike.
[[nodiscard]] absl::StatusOr<PlanQuery3> PlanQuery3FromProto(
    const v1::PlanPath3Request& request, const Scene3Limits& limits = Scene3Limits());
[[nodiscard]] absl::StatusOr<PlanQuery3> PlanQuery3FromProto(
    const v1::ComputeCps3Request& request, const Scene3Limits& limits = Scene3Limits());

// For planners without stored scenes (the CLI's embedded mode).
[[nodiscard]] absl::StatusOr<PlanQuery3> InlinePlanQuery3FromProto(
    const v1::PlanPath3Request& request, const Scene3Limits& limits = Scene3Limits());
[[nodiscard]] absl::StatusOr<PlanQuery3> InlinePlanQuery3FromProto(
    const v1::ComputeCps3Request& request, const Scene3Limits& limits = Scene3Limits());

// The ComputeCps3 request for the query of a PlanPath3 request (the same
// fields), taking them from `request` without copying.
[[nodiscard]] v1::ComputeCps3Request ToComputeCps3Request(v1::PlanPath3Request request);

// Completes a scene_id query with the stored scene and validates the
// endpoints. REQUIRES: scene != nullptr, query != nullptr.
[[nodiscard]] absl::Status AttachScene3(std::shared_ptr<const Scene3> scene,
                                        PlanQuery3* query);

// One query of a batch; messages prefixed with `field` ("queries[3]").
[[nodiscard]] absl::StatusOr<Endpoints3> Query3FromProto(const v1::Query3& query,
                                                         const Scene3& scene,
                                                         const PlanOptions3& options,
                                                         absl::string_view field);

[[nodiscard]] v1::Point3 ToProto(Point3 point);
[[nodiscard]] v1::Path3 ToProto(const PlannedPath3& path);
[[nodiscard]] v1::PlanStats3 ToProto(const Plan3Stats& stats);
[[nodiscard]] v1::Cps3Grid ToProto(const Cps3& cps);
[[nodiscard]] v1::PlanPath3Response ToProto(const Plan3Result& result,
                                            const RequestOptions3& options);

// One answer of a 3D batch: query `index`'s response, taken without copying.
[[nodiscard]] v1::PlanBatch3Response ToBatchResponse(v1::PlanPath3Response response,
                                                     uint32_t index);

// One refused query of a 3D batch: its index and error (google.rpc.Status).
// REQUIRES: !error.ok().
[[nodiscard]] v1::PlanBatch3Response Batch3ErrorResponse(uint32_t index,
                                                         const absl::Status& error);

}  // namespace parapath

#endif  // PARAPATH_PROTO_CONVERT3_H_
