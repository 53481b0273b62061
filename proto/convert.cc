#include "proto/convert.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <utility>
#include <vector>

#include "absl/strings/str_cat.h"
#include "core/status_macros.h"

namespace parapath {
namespace {

// The same code, with `prefix` before the message (which already starts with
// a field path relative to what `prefix` names).
absl::Status Prefixed(absl::string_view prefix, const absl::Status& status) {
  if (status.ok()) return status;
  return absl::Status(status.code(), absl::StrCat(prefix, status.message()));
}

std::vector<Point2> PointsFromProto(
    const google::protobuf::RepeatedPtrField<v1::Point2>& points) {
  std::vector<Point2> out;
  out.reserve(points.size());
  for (const v1::Point2& p : points) out.push_back({p.x(), p.y()});
  return out;
}

uint32_t Saturate32(size_t n) {
  return static_cast<uint32_t>(std::min<size_t>(n, std::numeric_limits<uint32_t>::max()));
}

// Checks the request's start and goal fields: present and finite.
absl::Status EndpointsFromProto(const v1::Point2* start, const v1::Point2* goal,
                                absl::string_view prefix, Endpoints* out) {
  if (start == nullptr) {
    return absl::InvalidArgumentError(absl::StrCat(prefix, "start: missing"));
  }
  if (goal == nullptr) {
    return absl::InvalidArgumentError(absl::StrCat(prefix, "goal: missing"));
  }
  ASSIGN_OR_RETURN(Point2 s, PointFromProto(*start, absl::StrCat(prefix, "start")));
  ASSIGN_OR_RETURN(Point2 g, PointFromProto(*goal, absl::StrCat(prefix, "goal")));
  out->start = s;
  out->goal = g;
  return absl::OkStatus();
}

}  // namespace

absl::StatusOr<Point2> PointFromProto(const v1::Point2& point, absl::string_view field) {
  const Point2 p{point.x(), point.y()};
  if (!IsFinite(p)) {
    return absl::InvalidArgumentError(
        absl::StrCat(field, ": coordinate is not a finite number"));
  }
  return p;
}

absl::StatusOr<Scene> SceneFromProto(const v1::Scene& scene, const SceneLimits& limits) {
  Polygon2 workspace{PointsFromProto(scene.workspace().points())};
  std::vector<Polygon2> obstacles;
  obstacles.reserve(scene.obstacles_size());
  for (const v1::Polygon2& o : scene.obstacles()) {
    obstacles.push_back({PointsFromProto(o.points())});
  }
  std::vector<Polyline2> walls;
  walls.reserve(scene.walls_size());
  for (const v1::Polyline2& w : scene.walls())
    walls.push_back({PointsFromProto(w.points())});
  RETURN_IF_ERROR(ValidateScene(workspace, obstacles, walls, limits, "scene"));
  return Scene::Build(std::move(workspace), std::move(obstacles), std::move(walls));
}

absl::StatusOr<Objective> ObjectiveFromProto(v1::Objective objective,
                                             absl::string_view field) {
  switch (objective) {
    case v1::OBJECTIVE_UNSPECIFIED:
    case v1::OBJECTIVE_SHORTEST:
      return Objective::kShortest;
    case v1::OBJECTIVE_SAFEST:
      return Objective::kSafest;
    case v1::OBJECTIVE_CPS_CENTER:
      return Objective::kCpsCenter;
    case v1::OBJECTIVE_WIDEST_RANGE:
      return Objective::kWidestRange;
    case v1::OBJECTIVE_FIRST_FOUND:
      return Objective::kFirstFound;
    default:
      break;
  }
  return absl::InvalidArgumentError(absl::StrCat(
      field, ": unknown value ", static_cast<int>(objective),
      " (expected OBJECTIVE_SHORTEST, OBJECTIVE_SAFEST, OBJECTIVE_CPS_CENTER, "
      "OBJECTIVE_WIDEST_RANGE or OBJECTIVE_FIRST_FOUND)"));
}

absl::StatusOr<RequestOptions> OptionsFromProto(const v1::PlanOptions& options) {
  RequestOptions out;
  out.plan.theta_slices =
      options.theta_slices() == 0 ? kDefaultThetaSlices : options.theta_slices();
  if (out.plan.theta_slices < kMinThetaSlices ||
      out.plan.theta_slices > kMaxThetaSlices) {
    return absl::InvalidArgumentError(absl::StrCat(
        "options.theta_slices: ", out.plan.theta_slices, " is outside [", kMinThetaSlices,
        ", ", kMaxThetaSlices, "] (0 means ", kDefaultThetaSlices, ")"));
  }
  ASSIGN_OR_RETURN(out.plan.objective, ObjectiveFromProto(options.objective()));
  out.plan.robot_radius = options.robot_radius();
  if (!std::isfinite(out.plan.robot_radius) || out.plan.robot_radius < 0.0) {
    return absl::InvalidArgumentError(
        absl::StrCat("options.robot_radius: must be a finite number >= 0, got ",
                     out.plan.robot_radius));
  }
  out.plan.path_samples = options.path_samples();
  if (out.plan.path_samples == 1 || out.plan.path_samples > kMaxPathSamples) {
    return absl::InvalidArgumentError(
        absl::StrCat("options.path_samples: ", out.plan.path_samples,
                     " is neither 0 nor in [2, ", kMaxPathSamples, "]"));
  }
  if (options.has_start_heading()) out.plan.start_heading = options.start_heading();
  if (options.has_goal_heading()) out.plan.goal_heading = options.goal_heading();
  for (const auto& [value, name] :
       {std::pair{out.plan.start_heading, "options.start_heading"},
        std::pair{out.plan.goal_heading, "options.goal_heading"}}) {
    if (value.has_value() && !std::isfinite(*value)) {
      return absl::InvalidArgumentError(
          absl::StrCat(name, ": must be a finite number of radians, got ", *value));
    }
  }
  if (options.has_max_curvature()) {
    out.plan.max_curvature = options.max_curvature();
    if (!(std::isfinite(*out.plan.max_curvature) && *out.plan.max_curvature > 0.0)) {
      return absl::InvalidArgumentError(
          absl::StrCat("options.max_curvature: must be a finite number > 0, got ",
                       *out.plan.max_curvature));
    }
  }
  out.plan.allow_chain = options.allow_chain();
  out.include_cps = options.include_cps();
  // FIRST_FOUND stops mapping at its first path unless the CPS is asked for.
  out.plan.full_cps = out.include_cps;
  out.cps_raster_rho_cells = options.cps_raster_rho_cells();
  if (out.cps_raster_rho_cells > kMaxCpsRasterRhoCells) {
    return absl::InvalidArgumentError(
        absl::StrCat("options.cps_raster_rho_cells: ", out.cps_raster_rho_cells,
                     " is over the limit of ", kMaxCpsRasterRhoCells));
  }
  const uint64_t cells = uint64_t{out.cps_raster_rho_cells} * out.plan.theta_slices;
  if (cells > kMaxCpsRasterCells) {
    return absl::ResourceExhaustedError(absl::StrCat(
        "options.cps_raster_rho_cells: a raster of ", out.plan.theta_slices, " x ",
        out.cps_raster_rho_cells, " cells is over the limit of ", kMaxCpsRasterCells));
  }
  return out;
}

absl::Status ValidateSceneId(absl::string_view scene_id) {
  if (scene_id.empty()) return absl::InvalidArgumentError("scene_id: empty");
  if (scene_id.size() > kMaxSceneIdBytes) {
    return absl::InvalidArgumentError(absl::StrCat("scene_id: ", scene_id.size(),
                                                   " bytes long, over the limit of ",
                                                   kMaxSceneIdBytes));
  }
  return absl::OkStatus();
}

namespace {

// PlanQueryFromProto for any of the three requests with PlanPathRequest's
// fields.
template <typename Request>
absl::StatusOr<PlanQuery> QueryOfRequest(const Request& request,
                                         const SceneLimits& limits) {
  PlanQuery query;
  switch (request.scene_source_case()) {
    case Request::kScene: {
      ASSIGN_OR_RETURN(Scene scene, SceneFromProto(request.scene(), limits));
      query.scene = std::make_shared<const Scene>(std::move(scene));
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
  Endpoints endpoints;
  RETURN_IF_ERROR(EndpointsFromProto(request.has_start() ? &request.start() : nullptr,
                                     request.has_goal() ? &request.goal() : nullptr, "",
                                     &endpoints));
  query.start = endpoints.start;
  query.goal = endpoints.goal;
  if (query.scene != nullptr) {
    RETURN_IF_ERROR(ValidateQuery(*query.scene, query.start, query.goal,
                                  query.options.plan, "scene."));
  }
  return query;
}

template <typename Request>
absl::StatusOr<PlanQuery> InlineQueryOfRequest(const Request& request,
                                               const SceneLimits& limits) {
  if (request.scene_source_case() == Request::kSceneId) {
    return absl::InvalidArgumentError(
        "scene_id: stored scenes need a server; send the scene inline");
  }
  return QueryOfRequest(request, limits);
}

// `to` gets `from`'s fields (the same in every request with PlanPathRequest's
// fields), moved.
template <typename To>
To MoveQueryFields(v1::PlanPathRequest* from) {
  To to;
  switch (from->scene_source_case()) {
    case v1::PlanPathRequest::kScene:
      to.mutable_scene()->Swap(from->mutable_scene());
      break;
    case v1::PlanPathRequest::kSceneId:
      to.set_scene_id(std::move(*from->mutable_scene_id()));
      break;
    case v1::PlanPathRequest::SCENE_SOURCE_NOT_SET:
      break;
  }
  if (from->has_start()) to.mutable_start()->Swap(from->mutable_start());
  if (from->has_goal()) to.mutable_goal()->Swap(from->mutable_goal());
  if (from->has_options()) to.mutable_options()->Swap(from->mutable_options());
  return to;
}

}  // namespace

absl::StatusOr<PlanQuery> PlanQueryFromProto(const v1::PlanPathRequest& request,
                                             const SceneLimits& limits) {
  return QueryOfRequest(request, limits);
}

absl::StatusOr<PlanQuery> PlanQueryFromProto(const v1::ComputeCpsRequest& request,
                                             const SceneLimits& limits) {
  return QueryOfRequest(request, limits);
}

absl::StatusOr<PlanQuery> PlanQueryFromProto(const v1::StreamCpsRequest& request,
                                             const SceneLimits& limits) {
  return QueryOfRequest(request, limits);
}

absl::StatusOr<PlanQuery> InlinePlanQueryFromProto(const v1::PlanPathRequest& request,
                                                   const SceneLimits& limits) {
  return InlineQueryOfRequest(request, limits);
}

absl::StatusOr<PlanQuery> InlinePlanQueryFromProto(const v1::ComputeCpsRequest& request,
                                                   const SceneLimits& limits) {
  return InlineQueryOfRequest(request, limits);
}

v1::ComputeCpsRequest ToComputeCpsRequest(v1::PlanPathRequest request) {
  return MoveQueryFields<v1::ComputeCpsRequest>(&request);
}

v1::StreamCpsRequest ToStreamCpsRequest(v1::PlanPathRequest request) {
  return MoveQueryFields<v1::StreamCpsRequest>(&request);
}

absl::Status AttachScene(std::shared_ptr<const Scene> scene, PlanQuery* query) {
  RETURN_IF_ERROR(
      ValidateQuery(*scene, query->start, query->goal, query->options.plan, "scene."));
  query->scene = std::move(scene);
  return absl::OkStatus();
}

absl::StatusOr<Endpoints> QueryFromProto(const v1::Query& query, const Scene& scene,
                                         const PlanOptions& options,
                                         absl::string_view field) {
  const std::string prefix = absl::StrCat(field, ".");
  Endpoints out;
  RETURN_IF_ERROR(EndpointsFromProto(query.has_start() ? &query.start() : nullptr,
                                     query.has_goal() ? &query.goal() : nullptr, prefix,
                                     &out));
  if (absl::Status s = ValidateQuery(scene, out.start, out.goal, options, "scene.");
      !s.ok()) {
    return Prefixed(prefix, s);
  }
  return out;
}

v1::Point2 ToProto(Point2 point) {
  v1::Point2 out;
  out.set_x(point.x);
  out.set_y(point.y);
  return out;
}

v1::Polygon2 ToProto(const Polygon2& ring) {
  v1::Polygon2 out;
  out.mutable_points()->Reserve(static_cast<int>(ring.points.size()));
  for (const Point2& p : ring.points) *out.add_points() = ToProto(p);
  return out;
}

v1::Polyline2 ToProto(const Polyline2& chain) {
  v1::Polyline2 out;
  out.mutable_points()->Reserve(static_cast<int>(chain.points.size()));
  for (const Point2& p : chain.points) *out.add_points() = ToProto(p);
  return out;
}

v1::Scene ToProto(const Scene& scene) {
  v1::Scene out;
  *out.mutable_workspace() = ToProto(scene.workspace());
  for (const Polygon2& o : scene.obstacles()) *out.add_obstacles() = ToProto(o);
  for (const Polyline2& w : scene.walls()) *out.add_walls() = ToProto(w);
  return out;
}

v1::Objective ToProto(Objective objective) {
  switch (objective) {
    case Objective::kShortest:
      return v1::OBJECTIVE_SHORTEST;
    case Objective::kSafest:
      return v1::OBJECTIVE_SAFEST;
    case Objective::kCpsCenter:
      return v1::OBJECTIVE_CPS_CENTER;
    case Objective::kWidestRange:
      return v1::OBJECTIVE_WIDEST_RANGE;
    case Objective::kFirstFound:
      return v1::OBJECTIVE_FIRST_FOUND;
  }
  return v1::OBJECTIVE_SHORTEST;
}

v1::PlanOptions ToProto(const RequestOptions& options) {
  v1::PlanOptions out;
  out.set_theta_slices(options.plan.theta_slices);
  out.set_objective(ToProto(options.plan.objective));
  out.set_robot_radius(options.plan.robot_radius);
  out.set_include_cps(options.include_cps);
  out.set_path_samples(options.plan.path_samples);
  out.set_cps_raster_rho_cells(options.cps_raster_rho_cells);
  if (options.plan.start_heading) out.set_start_heading(*options.plan.start_heading);
  if (options.plan.goal_heading) out.set_goal_heading(*options.plan.goal_heading);
  if (options.plan.max_curvature) out.set_max_curvature(*options.plan.max_curvature);
  out.set_allow_chain(options.plan.allow_chain);
  return out;
}

v1::PlanStatus ToProto(PlanStatus status) {
  switch (status) {
    case PlanStatus::kFound:
      return v1::PLAN_STATUS_FOUND;
    case PlanStatus::kNoParabolicPath:
      return v1::PLAN_STATUS_NO_PARABOLIC_PATH;
    case PlanStatus::kFoundChain:
      return v1::PLAN_STATUS_FOUND_CHAIN;
  }
  return v1::PLAN_STATUS_UNSPECIFIED;
}

v1::Path ToProto(const PlannedPath& path) {
  v1::Path out;
  *out.mutable_start() = ToProto(path.start);
  *out.mutable_control() = ToProto(path.control);
  *out.mutable_goal() = ToProto(path.goal);
  out.set_theta(path.theta);
  out.set_rho(path.rho);
  out.set_length(path.length);
  out.set_clearance(path.clearance);
  out.set_max_curvature(path.max_curvature);
  out.mutable_samples()->Reserve(static_cast<int>(path.samples.size()));
  for (const Point2& p : path.samples) *out.add_samples() = ToProto(p);
  out.mutable_segments()->Reserve(static_cast<int>(path.segments.size()));
  for (const PathSegment& leg : path.segments) {
    v1::PathSegment* seg = out.add_segments();
    *seg->mutable_start() = ToProto(leg.start);
    *seg->mutable_control() = ToProto(leg.control);
    *seg->mutable_goal() = ToProto(leg.goal);
  }
  return out;
}

v1::PlanStats ToProto(const PlanStats& stats) {
  v1::PlanStats out;
  out.set_theta_slices(stats.theta_slices);
  out.set_scene_edges(Saturate32(stats.scene_edges));
  out.set_kernel_edges(Saturate32(stats.kernel_edges));
  out.set_clear_fraction(stats.clear_fraction);
  out.set_candidates_checked(stats.candidates_checked);
  out.set_map_seconds(stats.map_seconds);
  out.set_select_seconds(stats.select_seconds);
  out.set_route_lower_bound(stats.route_lower_bound);
  out.set_chain_seconds(stats.chain_seconds);
  out.set_slices_mapped(stats.slices_mapped);
  return out;
}

v1::CpsSlice ToProto(const CpsSlice& slice) {
  v1::CpsSlice s;
  s.set_theta(slice.theta);
  s.mutable_clear()->Reserve(static_cast<int>(slice.clear.size()));
  for (const Interval& iv : slice.clear.intervals()) {
    v1::Interval* i = s.add_clear();
    i->set_lo(iv.lo);
    i->set_hi(iv.hi);
  }
  return s;
}

v1::CpsGrid FrameToProto(const Cps& cps) {
  v1::CpsGrid out;
  out.set_theta_slices(cps.theta_slices());
  const QueryFrame& frame = cps.frame();
  *out.mutable_start() = ToProto(frame.start());
  *out.mutable_goal() = ToProto(frame.goal());
  *out.mutable_center() = ToProto(frame.center());
  out.set_max_control_distance(2.0 * frame.r_star());
  out.set_straight_clear(cps.straight_clear());
  return out;
}

v1::CpsGrid ToProto(const Cps& cps, uint32_t raster_rho_cells) {
  v1::CpsGrid out = FrameToProto(cps);
  out.mutable_slices()->Reserve(static_cast<int>(cps.slices().size()));
  for (const CpsSlice& slice : cps.slices()) *out.add_slices() = ToProto(slice);
  if (raster_rho_cells > 0) {
    const CpsRaster raster = cps.Raster(raster_rho_cells);
    out.set_rho_cells(raster.rho_cells);
    out.set_raster(std::string(raster.clear.begin(), raster.clear.end()));
  }
  return out;
}

v1::PlanPathResponse ToProto(const PlanResult& result, const RequestOptions& options) {
  v1::PlanPathResponse out;
  out.set_status(ToProto(result.status));
  if ((result.status == PlanStatus::kFound || result.status == PlanStatus::kFoundChain) &&
      result.path.has_value()) {
    *out.mutable_path() = ToProto(*result.path);
  }
  if (options.include_cps) {
    *out.mutable_cps() = ToProto(result.cps, options.cps_raster_rho_cells);
  }
  *out.mutable_stats() = ToProto(result.stats);
  return out;
}

v1::PlanBatchResponse ToBatchResponse(v1::PlanPathResponse response, uint32_t index) {
  v1::PlanBatchResponse out;
  out.set_status(response.status());
  if (response.has_path()) out.mutable_path()->Swap(response.mutable_path());
  if (response.has_cps()) out.mutable_cps()->Swap(response.mutable_cps());
  if (response.has_stats()) out.mutable_stats()->Swap(response.mutable_stats());
  out.set_index(index);
  return out;
}

v1::PlanBatchResponse BatchErrorResponse(uint32_t index, const absl::Status& error) {
  v1::PlanBatchResponse out;
  out.set_index(index);
  out.mutable_error()->set_code(static_cast<int32_t>(error.code()));
  out.mutable_error()->set_message(std::string(error.message()));
  return out;
}

}  // namespace parapath
