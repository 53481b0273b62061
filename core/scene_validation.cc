#include "core/scene_validation.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "absl/strings/str_cat.h"

namespace parapath {
namespace {

absl::Status CheckPoints(const std::vector<Point2>& points, absl::string_view path,
                         size_t min_points, bool closed, const SceneLimits& limits) {
  if (points.size() < min_points) {
    return absl::InvalidArgumentError(absl::StrCat(
        path, ".points: has ", points.size(), points.size() == 1 ? " point" : " points",
        ", fewer than ", min_points));
  }
  for (size_t i = 0; i < points.size(); ++i) {
    const Point2 p = points[i];
    if (!IsFinite(p)) {
      return absl::InvalidArgumentError(
          absl::StrCat(path, ".points[", i, "]: coordinate is not a finite number"));
    }
    if (std::abs(p.x) > limits.max_abs_coordinate ||
        std::abs(p.y) > limits.max_abs_coordinate) {
      return absl::InvalidArgumentError(absl::StrCat(path, ".points[", i,
                                                     "]: coordinate magnitude exceeds ",
                                                     limits.max_abs_coordinate));
    }
  }
  for (size_t i = 1; i < points.size(); ++i) {
    if (points[i] == points[i - 1]) {
      return absl::InvalidArgumentError(
          absl::StrCat(path, ".points[", i, "]: repeats the previous point"));
    }
  }
  if (closed && points.front() == points.back()) {
    return absl::InvalidArgumentError(absl::StrCat(
        path, ".points[", points.size() - 1,
        "]: repeats the first point (rings close implicitly; omit the last point)"));
  }
  return absl::OkStatus();
}

// `field`.`sub`, or `sub` alone for an empty field.
std::string Join(absl::string_view field, absl::string_view sub) {
  return field.empty() ? std::string(sub) : absl::StrCat(field, ".", sub);
}

}  // namespace

absl::Status ValidateScene(const Polygon2& workspace,
                           const std::vector<Polygon2>& obstacles,
                           const std::vector<Polyline2>& walls, const SceneLimits& limits,
                           absl::string_view field) {
  // Size first, so that an absurd scene is refused before any O(n) work.
  size_t edges = workspace.points.size();
  for (const Polygon2& o : obstacles) edges += o.points.size();
  for (const Polyline2& w : walls) edges += w.num_edges();
  if (edges > limits.max_edges) {
    return absl::ResourceExhaustedError(
        absl::StrCat(field.empty() ? "scene" : field, ": has ", edges,
                     " edges, over the limit of ", limits.max_edges));
  }
  const std::string ws = Join(field, "workspace");
  if (absl::Status s = CheckPoints(workspace.points, ws, 3, true, limits); !s.ok()) {
    return s;
  }
  if (const double extent = WorkspaceExtent(workspace); !(extent >= limits.min_extent)) {
    return absl::InvalidArgumentError(
        absl::StrCat(ws, ".points: the workspace spans ", extent,
                     ", below the smallest extent ", limits.min_extent,
                     " (its products of coordinates would underflow; use larger "
                     "units)"));
  }
  size_t e1 = 0;
  size_t e2 = 0;
  if (FindSelfIntersection(workspace, &e1, &e2)) {
    return absl::InvalidArgumentError(absl::StrCat(
        ws, ".points: edges ", e1, " and ", e2, " intersect (self-intersecting ring)"));
  }
  if (SignedArea(workspace) == 0.0) {
    return absl::InvalidArgumentError(
        absl::StrCat(ws, ".points: the ring has zero area"));
  }
  for (size_t i = 0; i < obstacles.size(); ++i) {
    if (absl::Status s =
            CheckPoints(obstacles[i].points,
                        Join(field, absl::StrCat("obstacles[", i, "]")), 3, true, limits);
        !s.ok()) {
      return s;
    }
  }
  for (size_t i = 0; i < walls.size(); ++i) {
    if (absl::Status s =
            CheckPoints(walls[i].points, Join(field, absl::StrCat("walls[", i, "]")), 2,
                        false, limits);
        !s.ok()) {
      return s;
    }
  }
  // Reach: distance of each point from the workspace's bounding box.
  double x0 = workspace.points[0].x;
  double x1 = x0;
  double y0 = workspace.points[0].y;
  double y1 = y0;
  for (const Point2& p : workspace.points) {
    x0 = std::min(x0, p.x);
    x1 = std::max(x1, p.x);
    y0 = std::min(y0, p.y);
    y1 = std::max(y1, p.y);
  }
  const double reach = limits.max_reach * std::max(x1 - x0, y1 - y0);
  auto check_reach = [&](const std::vector<Point2>& points,
                         const std::string& path) -> absl::Status {
    for (size_t j = 0; j < points.size(); ++j) {
      const Point2 p = points[j];
      const double out = std::max({x0 - p.x, p.x - x1, y0 - p.y, p.y - y1, 0.0});
      if (out > reach) {
        return absl::InvalidArgumentError(absl::StrCat(
            path, ".points[", j, "]: lies ", out,
            " outside the workspace's bounding box, more than ", limits.max_reach,
            " times the workspace's extent; nothing that far can meet a path, and it "
            "would cost the verifier its precision: clip it to the workspace"));
      }
    }
    return absl::OkStatus();
  };
  for (size_t i = 0; i < obstacles.size(); ++i) {
    if (absl::Status s = check_reach(obstacles[i].points,
                                     Join(field, absl::StrCat("obstacles[", i, "]")));
        !s.ok()) {
      return s;
    }
  }
  for (size_t i = 0; i < walls.size(); ++i) {
    if (absl::Status s =
            check_reach(walls[i].points, Join(field, absl::StrCat("walls[", i, "]")));
        !s.ok()) {
      return s;
    }
  }
  return absl::OkStatus();
}

double WorkspaceExtent(const Polygon2& workspace) {
  if (workspace.points.empty()) return 0.0;
  double x0 = workspace.points[0].x;
  double x1 = x0;
  double y0 = workspace.points[0].y;
  double y1 = y0;
  for (const Point2& p : workspace.points) {
    x0 = std::min(x0, p.x);
    x1 = std::max(x1, p.x);
    y0 = std::min(y0, p.y);
    y1 = std::max(y1, p.y);
  }
  return std::max(x1 - x0, y1 - y0);
}

std::string EdgeOwner(const Scene& scene, size_t edge_index) {
  size_t begin = scene.workspace().num_edges();
  if (edge_index < begin) return "workspace";
  for (size_t i = 0; i < scene.obstacles().size(); ++i) {
    const size_t end = begin + scene.obstacles()[i].num_edges();
    if (edge_index < end) return absl::StrCat("obstacles[", i, "]");
    begin = end;
  }
  for (size_t i = 0; i < scene.walls().size(); ++i) {
    const size_t end = begin + scene.walls()[i].num_edges();
    if (edge_index < end) return absl::StrCat("walls[", i, "]");
    begin = end;
  }
  return "edges";
}

absl::Status ValidateEndpoint(const Scene& scene, Point2 p, absl::string_view field,
                              double robot_radius, absl::string_view scene_prefix) {
  if (!IsFinite(p)) {
    return absl::InvalidArgumentError(
        absl::StrCat(field, ": coordinate is not a finite number"));
  }
  switch (ClassifyPoint(scene.workspace(), p)) {
    case RingSide::kOutside:
      return absl::InvalidArgumentError(
          absl::StrCat(field, ": outside ", scene_prefix, "workspace"));
    case RingSide::kOnBoundary:
      return absl::InvalidArgumentError(
          absl::StrCat(field, ": on the boundary of ", scene_prefix, "workspace"));
    case RingSide::kInside:
      break;
  }
  for (size_t i = 0; i < scene.obstacles().size(); ++i) {
    if (ClassifyPoint(scene.obstacles()[i], p) == RingSide::kInside) {
      return absl::InvalidArgumentError(
          absl::StrCat(field, ": inside ", scene_prefix, "obstacles[", i, "]"));
    }
  }
  const EdgeArrays& e = scene.edges();
  double best = std::numeric_limits<double>::infinity();
  size_t best_edge = 0;
  // The squared distance, without PointSegmentDistance's (correctly rounded,
  // slow) hypot, screens the edges: only one within a relative 1e-6 of the
  // least square so far can have the least distance, so the result is the
  // same edge and the same distance as with hypot for every edge.
  double best_squared = std::numeric_limits<double>::infinity();
  // Only an edge within `reach` of p can fail the query below (p on it,
  // closer than the tolerance or than the robot radius), and when none does,
  // the least distance is not needed. An edge whose box is farther than
  // reach (with a relative slack of 1e-9 over rounding) is skipped: the first
  // edge that holds p and the nearest edge within reach are the same as over
  // every edge.
  const double tolerance = kEndpointEdgeTolerance * WorkspaceExtent(scene.workspace());
  const double reach = std::max(tolerance, robot_radius) * (1.0 + 1e-9);
  for (size_t i = 0; i < e.num_edges(); ++i) {
    const Segment2 s = e.edge(i);
    if (std::max({0.0, std::min(s.a.x, s.b.x) - p.x, p.x - std::max(s.a.x, s.b.x)}) >
            reach ||
        std::max({0.0, std::min(s.a.y, s.b.y) - p.y, p.y - std::max(s.a.y, s.b.y)}) >
            reach) {
      continue;
    }
    if (PointOnSegment(p, s)) {
      return absl::InvalidArgumentError(absl::StrCat(field, ": lies on an edge of ",
                                                     scene_prefix, EdgeOwner(scene, i)));
    }
    const Point2 d = s.b - s.a;
    const double len2 = Dot(d, d);
    const double t = len2 > 0 ? std::clamp(Dot(p - s.a, d) / len2, 0.0, 1.0) : 0.0;
    const Point2 v = p - (s.a + t * d);
    const double squared = Dot(v, v);
    if (squared > best_squared * (1.0 + 1e-6)) continue;
    best_squared = std::min(best_squared, squared);
    const double dist = PointSegmentDistance(p, s);
    if (dist < best) {
      best = dist;
      best_edge = i;
    }
  }
  if (best <= tolerance) {
    return absl::InvalidArgumentError(
        absl::StrCat(field, ": lies on an edge of ", scene_prefix,
                     EdgeOwner(scene, best_edge), " (closer than ", tolerance, ", ",
                     kEndpointEdgeTolerance, " of the workspace's extent)"));
  }
  if (robot_radius > 0.0 && best <= robot_radius) {
    return absl::InvalidArgumentError(absl::StrCat(
        field, ": ", best, " from ", scene_prefix, EdgeOwner(scene, best_edge),
        ", not more than options.robot_radius (", robot_radius, ")"));
  }
  return absl::OkStatus();
}

}  // namespace parapath
