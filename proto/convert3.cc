#include "proto/convert3.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <utility>
#include <vector>

#include "absl/strings/str_cat.h"
#include "core/planner.h"
#include "core/status_macros.h"
#include "proto/convert.h"

namespace parapath {
namespace {

absl::Status Prefixed(absl::string_view prefix, const absl::Status& status) {
  if (status.ok()) return status;
  return absl::Status(status.code(), absl::StrCat(prefix, status.message()));
}

uint32_t Saturate32(size_t n) {
  return static_cast<uint32_t>(std::min<size_t>(n, std::numeric_limits<uint32_t>::max()));
}

Point3 Raw(const v1::Point3& p) { return {p.x(), p.y(), p.z()}; }

Aabb3 BoxFromProto(const v1::Box3& b) { return {Raw(b.min()), Raw(b.max())}; }

absl::Status EndpointsFromProto(const v1::Point3* start, const v1::Point3* goal,
                                absl::string_view prefix, Endpoints3* out) {
  if (start == nullptr) {
    return absl::InvalidArgumentError(absl::StrCat(prefix, "start: missing"));
  }
  if (goal == nullptr) {
    return absl::InvalidArgumentError(absl::StrCat(prefix, "goal: missing"));
  }
  ASSIGN_OR_RETURN(Point3 s, PointFromProto(*start, absl::StrCat(prefix, "start")));
  ASSIGN_OR_RETURN(Point3 g, PointFromProto(*goal, absl::StrCat(prefix, "goal")));
  out->start = s;
  out->goal = g;
  return absl::OkStatus();
}

}  // namespace

absl::StatusOr<Point3> PointFromProto(const v1::Point3& point, absl::string_view field) {
  const Point3 p = Raw(point);
  if (!IsFinite(p)) {
    return absl::InvalidArgumentError(
        absl::StrCat(field, ": coordinate is not a finite number"));
  }
  return p;
}

absl::StatusOr<Scene3> Scene3FromProto(const v1::Scene3& scene,
                                       const Scene3Limits& limits) {
  if (!scene.has_workspace()) {
    return absl::InvalidArgumentError("scene.workspace: missing");
  }
  const Aabb3 workspace = BoxFromProto(scene.workspace());
  std::vector<Mesh3> meshes(scene.meshes_size());
  for (int i = 0; i < scene.meshes_size(); ++i) {
    const v1::Mesh3& m = scene.meshes(i);
    meshes[i].vertices.reserve(m.vertices_size());
    for (const v1::Point3& p : m.vertices()) meshes[i].vertices.push_back(Raw(p));
    meshes[i].triangles.assign(m.triangles().begin(), m.triangles().end());
  }
  std::vector<Aabb3> boxes;
  boxes.reserve(scene.boxes_size());
  for (const v1::Box3& b : scene.boxes()) boxes.push_back(BoxFromProto(b));
  RETURN_IF_ERROR(ValidateScene3(workspace, meshes, boxes, limits, "scene."));
  return Scene3::Build(workspace, meshes, boxes);
}

absl::StatusOr<RequestOptions3> OptionsFromProto(const v1::PlanOptions3& options3) {
  const v1::PlanOptions& options = options3.plan();
  // The 2D-only options (proto/parapath/v1/plan3.proto): set is refused, not
  // ignored, so that a request never means more than the plan does.
  if (options.cps_raster_rho_cells() != 0) {
    return absl::InvalidArgumentError(
        "options.plan.cps_raster_rho_cells: is for 2D requests only (must be 0)");
  }
  if (options.has_start_heading()) {
    return absl::InvalidArgumentError(
        "options.plan.start_heading: is for 2D requests only (must be unset)");
  }
  if (options.has_goal_heading()) {
    return absl::InvalidArgumentError(
        "options.plan.goal_heading: is for 2D requests only (must be unset)");
  }
  if (options.has_max_curvature()) {
    return absl::InvalidArgumentError(
        "options.plan.max_curvature: is for 2D requests only (must be unset)");
  }
  if (options.allow_chain()) {
    return absl::InvalidArgumentError(
        "options.plan.allow_chain: is for 2D requests only (must be false)");
  }
  RequestOptions3 out;
  out.plan.theta_slices =
      options.theta_slices() == 0 ? kDefaultThetaSlices : options.theta_slices();
  if (out.plan.theta_slices < kMinThetaSlices ||
      out.plan.theta_slices > kMaxThetaSlices) {
    return absl::InvalidArgumentError(absl::StrCat(
        "options.plan.theta_slices: ", out.plan.theta_slices, " is outside [",
        kMinThetaSlices, ", ", kMaxThetaSlices, "] (0 means ", kDefaultThetaSlices, ")"));
  }
  out.plan.phi_slices =
      options3.phi_slices() == 0 ? kDefaultPhiSlices : options3.phi_slices();
  if (out.plan.phi_slices > kMaxPhiSlices) {
    return absl::InvalidArgumentError(
        absl::StrCat("options.phi_slices: ", out.plan.phi_slices, " is outside [1, ",
                     kMaxPhiSlices, "] (0 means ", kDefaultPhiSlices, ")"));
  }
  if (static_cast<uint64_t>(out.plan.phi_slices) * out.plan.theta_slices >
      kMaxCps3Slices) {
    return absl::ResourceExhaustedError(absl::StrCat(
        "options.phi_slices: ", out.plan.phi_slices, " x options.plan.theta_slices ",
        out.plan.theta_slices, " exceeds the limit of ", kMaxCps3Slices, " slices"));
  }
  ASSIGN_OR_RETURN(Objective objective,
                   ObjectiveFromProto(options.objective(), "options.plan.objective"));
  if (objective == Objective::kFirstFound) {
    // The 3D planner maps every phi-plane before it ranks; it has no lazy
    // mapping to stop early.
    return absl::InvalidArgumentError(
        "options.plan.objective: OBJECTIVE_FIRST_FOUND is for 2D requests only (use "
        "OBJECTIVE_SHORTEST)");
  }
  out.plan.objective = objective;
  out.plan.robot_radius = options.robot_radius();
  if (!std::isfinite(out.plan.robot_radius) || out.plan.robot_radius < 0.0) {
    return absl::InvalidArgumentError(
        absl::StrCat("options.plan.robot_radius: must be a finite number >= 0, got ",
                     out.plan.robot_radius));
  }
  out.plan.path_samples = options.path_samples();
  if (out.plan.path_samples == 1 || out.plan.path_samples > kMaxPathSamples) {
    return absl::InvalidArgumentError(
        absl::StrCat("options.plan.path_samples: ", out.plan.path_samples,
                     " is neither 0 nor in [2, ", kMaxPathSamples, "]"));
  }
  if (options3.has_reference_normal()) {
    ASSIGN_OR_RETURN(
        out.plan.reference_normal,
        PointFromProto(options3.reference_normal(), "options.reference_normal"));
  }
  out.include_cps = options.include_cps();
  out.plan.full_cps = out.include_cps;  // SHORTEST maps lazily otherwise.
  return out;
}

namespace {

// PlanQuery3FromProto for either request with PlanPath3Request's fields.
template <typename Request>
absl::StatusOr<PlanQuery3> QueryOfRequest3(const Request& request,
                                           const Scene3Limits& limits) {
  PlanQuery3 query;
  switch (request.scene_source_case()) {
    case Request::kScene: {
      ASSIGN_OR_RETURN(Scene3 scene, Scene3FromProto(request.scene(), limits));
      query.scene = std::make_shared<const Scene3>(std::move(scene));
      break;
    }
    case Request::kSceneId:
      RETURN_IF_ERROR(ValidateSceneId(request.scene_id()));
      query.scene_id = request.scene_id();
      break;
    case Request::SCENE_SOURCE_NOT_SET:
      return absl::InvalidArgumentError("scene: missing (give scene or scene_id)");
  }
  ASSIGN_OR_RETURN(query.options, OptionsFromProto(request.options()));
  Endpoints3 endpoints;
  RETURN_IF_ERROR(EndpointsFromProto(request.has_start() ? &request.start() : nullptr,
                                     request.has_goal() ? &request.goal() : nullptr, "",
                                     &endpoints));
  query.start = endpoints.start;
  query.goal = endpoints.goal;
  if (query.scene != nullptr) {
    RETURN_IF_ERROR(ValidateQuery3(*query.scene, query.start, query.goal,
                                   query.options.plan, "scene."));
  }
  return query;
}

template <typename Request>
absl::StatusOr<PlanQuery3> InlineQueryOfRequest3(const Request& request,
                                                 const Scene3Limits& limits) {
  if (request.scene_source_case() == Request::kSceneId) {
    return absl::InvalidArgumentError(
        "scene_id: stored scenes need a server; send the scene inline");
  }
  return QueryOfRequest3(request, limits);
}

}  // namespace

absl::StatusOr<PlanQuery3> PlanQuery3FromProto(const v1::PlanPath3Request& request,
                                               const Scene3Limits& limits) {
  return QueryOfRequest3(request, limits);
}

absl::StatusOr<PlanQuery3> PlanQuery3FromProto(const v1::ComputeCps3Request& request,
                                               const Scene3Limits& limits) {
  return QueryOfRequest3(request, limits);
}

absl::StatusOr<PlanQuery3> InlinePlanQuery3FromProto(const v1::PlanPath3Request& request,
                                                     const Scene3Limits& limits) {
  return InlineQueryOfRequest3(request, limits);
}

absl::StatusOr<PlanQuery3> InlinePlanQuery3FromProto(
    const v1::ComputeCps3Request& request, const Scene3Limits& limits) {
  return InlineQueryOfRequest3(request, limits);
}

v1::ComputeCps3Request ToComputeCps3Request(v1::PlanPath3Request request) {
  v1::ComputeCps3Request out;
  switch (request.scene_source_case()) {
    case v1::PlanPath3Request::kScene:
      out.mutable_scene()->Swap(request.mutable_scene());
      break;
    case v1::PlanPath3Request::kSceneId:
      out.set_scene_id(std::move(*request.mutable_scene_id()));
      break;
    case v1::PlanPath3Request::SCENE_SOURCE_NOT_SET:
      break;
  }
  if (request.has_start()) out.mutable_start()->Swap(request.mutable_start());
  if (request.has_goal()) out.mutable_goal()->Swap(request.mutable_goal());
  if (request.has_options()) out.mutable_options()->Swap(request.mutable_options());
  return out;
}

absl::Status AttachScene3(std::shared_ptr<const Scene3> scene, PlanQuery3* query) {
  RETURN_IF_ERROR(
      ValidateQuery3(*scene, query->start, query->goal, query->options.plan, "scene."));
  query->scene = std::move(scene);
  return absl::OkStatus();
}

absl::StatusOr<Endpoints3> Query3FromProto(const v1::Query3& query, const Scene3& scene,
                                           const PlanOptions3& options,
                                           absl::string_view field) {
  const std::string prefix = absl::StrCat(field, ".");
  Endpoints3 out;
  RETURN_IF_ERROR(EndpointsFromProto(query.has_start() ? &query.start() : nullptr,
                                     query.has_goal() ? &query.goal() : nullptr, prefix,
                                     &out));
  if (absl::Status s = ValidateQuery3(scene, out.start, out.goal, options, "scene.");
      !s.ok()) {
    return Prefixed(prefix, s);
  }
  return out;
}

v1::Point3 ToProto(Point3 point) {
  v1::Point3 out;
  out.set_x(point.x);
  out.set_y(point.y);
  out.set_z(point.z);
  return out;
}

v1::Path3 ToProto(const PlannedPath3& path) {
  v1::Path3 out;
  *out.mutable_start() = ToProto(path.start);
  *out.mutable_control() = ToProto(path.control);
  *out.mutable_goal() = ToProto(path.goal);
  out.set_phi(path.phi);
  out.set_phi_index(path.phi_index);
  out.set_theta(path.theta);
  out.set_rho(path.rho);
  *out.mutable_plane_normal() = ToProto(path.plane_normal);
  out.set_length(path.length);
  out.set_clearance(path.clearance);
  out.set_max_curvature(path.max_curvature);
  out.mutable_samples()->Reserve(static_cast<int>(path.samples.size()));
  for (const Point3& p : path.samples) *out.add_samples() = ToProto(p);
  return out;
}

v1::PlanStats3 ToProto(const Plan3Stats& stats) {
  v1::PlanStats3 out;
  out.set_phi_slices(stats.phi_slices);
  out.set_theta_slices(stats.theta_slices);
  out.set_scene_triangles(Saturate32(stats.scene_triangles));
  out.set_triangles_visited(stats.triangles_visited);
  out.set_triangles_cut(stats.triangles_cut);
  out.set_kernel_edges(stats.kernel_edges);
  out.set_clear_fraction(stats.clear_fraction);
  out.set_candidates_checked(stats.candidates_checked);
  out.set_map_seconds(stats.map_seconds);
  out.set_select_seconds(stats.select_seconds);
  return out;
}

v1::Cps3Grid ToProto(const Cps3& cps) {
  v1::Cps3Grid out;
  out.set_phi_slices(static_cast<uint32_t>(cps.planes.size()));
  out.set_theta_slices(cps.planes.empty() ? 0 : cps.planes.front().cps.theta_slices());
  out.set_max_control_distance(2.0 * cps.r_star);
  *out.mutable_reference_normal() = ToProto(cps.reference_normal);
  for (const PlaneCps& p : cps.planes) {
    v1::CpsPlane* plane = out.add_planes();
    plane->set_phi(p.plane.phi);
    *plane->mutable_normal() = ToProto(p.plane.normal);
    *plane->mutable_v_axis() = ToProto(p.plane.v);
    *plane->mutable_grid() = ToProto(p.cps);
    for (const Point2& q : p.workspace.points)
      *plane->add_workspace_section() = ToProto(q);
    plane->set_triangles_cut(Saturate32(p.triangles_cut));
    for (size_t e = p.workspace.points.size(); e < p.edges.num_edges(); ++e) {
      const Segment2 seg = p.edges.edge(e);
      v1::Polyline2* chain = plane->add_cut();
      *chain->add_points() = ToProto(seg.a);
      *chain->add_points() = ToProto(seg.b);
    }
  }
  return out;
}

v1::PlanPath3Response ToProto(const Plan3Result& result, const RequestOptions3& options) {
  v1::PlanPath3Response out;
  out.set_status(result.status == PlanStatus3::kFound
                     ? v1::PLAN_STATUS_FOUND
                     : v1::PLAN_STATUS_NO_PARABOLIC_PATH);
  if (result.status == PlanStatus3::kFound && result.path.has_value()) {
    *out.mutable_path() = ToProto(*result.path);
  }
  if (options.include_cps) *out.mutable_cps() = ToProto(result.cps);
  *out.mutable_stats() = ToProto(result.stats);
  return out;
}

v1::PlanBatch3Response ToBatchResponse(v1::PlanPath3Response response, uint32_t index) {
  v1::PlanBatch3Response out;
  out.set_status(response.status());
  if (response.has_path()) out.mutable_path()->Swap(response.mutable_path());
  if (response.has_cps()) out.mutable_cps()->Swap(response.mutable_cps());
  if (response.has_stats()) out.mutable_stats()->Swap(response.mutable_stats());
  out.set_index(index);
  return out;
}

v1::PlanBatch3Response Batch3ErrorResponse(uint32_t index, const absl::Status& error) {
  v1::PlanBatch3Response out;
  out.set_index(index);
  out.mutable_error()->set_code(static_cast<int32_t>(error.code()));
  out.mutable_error()->set_message(std::string(error.message()));
  return out;
}

}  // namespace parapath
