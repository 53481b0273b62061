#include "core/scene_validation.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "absl/strings/str_cat.h"
#include "core/status_macros.h"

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
  RETURN_IF_ERROR(CheckPoints(workspace.points, ws, 3, true, limits));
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
    RETURN_IF_ERROR(CheckPoints(obstacles[i].points,
                                Join(field, absl::StrCat("obstacles[", i, "]")), 3, true,
                                limits));
  }
  for (size_t i = 0; i < walls.size(); ++i) {
    RETURN_IF_ERROR(CheckPoints(
        walls[i].points, Join(field, absl::StrCat("walls[", i, "]")), 2, false, limits));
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
    RETURN_IF_ERROR(check_reach(obstacles[i].points,
                                Join(field, absl::StrCat("obstacles[", i, "]"))));
  }
  for (size_t i = 0; i < walls.size(); ++i) {
    RETURN_IF_ERROR(
        check_reach(walls[i].points, Join(field, absl::StrCat("walls[", i, "]"))));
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

namespace {

absl::Status NotFinite(absl::string_view field) {
  return absl::InvalidArgumentError(
      absl::StrCat(field, ": coordinate is not a finite number"));
}

absl::Status WorkspaceError(RingSide side, absl::string_view field,
                            absl::string_view scene_prefix) {
  switch (side) {
    case RingSide::kOutside:
      return absl::InvalidArgumentError(
          absl::StrCat(field, ": outside ", scene_prefix, "workspace"));
    case RingSide::kOnBoundary:
      return absl::InvalidArgumentError(
          absl::StrCat(field, ": on the boundary of ", scene_prefix, "workspace"));
    case RingSide::kInside:
      break;
  }
  return absl::OkStatus();
}

absl::Status InsideObstacle(size_t i, absl::string_view field,
                            absl::string_view scene_prefix) {
  return absl::InvalidArgumentError(
      absl::StrCat(field, ": inside ", scene_prefix, "obstacles[", i, "]"));
}

// The edge checks of ValidateEndpoint over `candidates` (ascending edge
// indices; every edge whose box lies within `reach` of p in x and in y must
// be among them): the first that holds p, else the least distance and the
// first edge at it.
absl::Status CheckEdges(const Scene& scene, Point2 p, absl::string_view field,
                        double robot_radius, absl::string_view scene_prefix,
                        double tolerance, double reach,
                        const std::vector<uint32_t>* candidates) {
  const EdgeArrays& e = scene.edges();
  double best = std::numeric_limits<double>::infinity();
  size_t best_edge = 0;
  // The squared distance, without PointSegmentDistance's (correctly rounded,
  // slow) hypot, screens the edges: only one within a relative 1e-6 of the
  // least square so far can have the least distance, so the result is the
  // same edge and the same distance as with hypot for every edge.
  double best_squared = std::numeric_limits<double>::infinity();
  const size_t n = candidates != nullptr ? candidates->size() : e.num_edges();
  for (size_t k = 0; k < n; ++k) {
    const size_t i = candidates != nullptr ? (*candidates)[k] : k;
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

// Only an edge within `reach` of p can fail the edge checks (p on it, closer
// than the tolerance or than the robot radius), and when none does, the least
// distance is not needed. An edge whose box is farther than reach (with a
// relative slack of 1e-9 over rounding) is skipped: the first edge that holds
// p and the nearest edge within reach are the same as over every edge.
double Reach(const Scene& scene, double robot_radius, double* tolerance) {
  *tolerance = kEndpointEdgeTolerance * WorkspaceExtent(scene.workspace());
  return std::max(*tolerance, robot_radius) * (1.0 + 1e-9);
}

}  // namespace

absl::Status ValidateEndpointByScan(const Scene& scene, Point2 p, absl::string_view field,
                                    double robot_radius, absl::string_view scene_prefix) {
  if (!IsFinite(p)) return NotFinite(field);
  RETURN_IF_ERROR(
      WorkspaceError(ClassifyPoint(scene.workspace(), p), field, scene_prefix));
  for (size_t i = 0; i < scene.obstacles().size(); ++i) {
    if (ClassifyPoint(scene.obstacles()[i], p) == RingSide::kInside) {
      return InsideObstacle(i, field, scene_prefix);
    }
  }
  double tolerance = 0.0;
  const double reach = Reach(scene, robot_radius, &tolerance);
  return CheckEdges(scene, p, field, robot_radius, scene_prefix, tolerance, reach,
                    nullptr);
}

absl::Status ValidateEndpoint(const Scene& scene, Point2 p, absl::string_view field,
                              double robot_radius, absl::string_view scene_prefix) {
  const EdgeArrays& edges = scene.edges();
  if (!edges.has_index()) {
    return ValidateEndpointByScan(scene, p, field, robot_radius, scene_prefix);
  }
  if (!IsFinite(p)) return NotFinite(field);
  const EdgeIndex& index = edges.index;
  // ClassifyPoint's verdict on a ring comes from the edges that hold p or
  // cross the ray from p towards +x (ClassifyAgainstEdge); every such edge
  // has p.y in its y-range and reaches at least p.x - slack in x (the
  // crossing's abscissa exceeds the edge's by a few ulps at most), so a box
  // query along the ray finds all of them, and the verdict is the same.
  const double slack = index.Slack(std::abs(p.x));
  const double inf = std::numeric_limits<double>::infinity();
  const size_t workspace_edges = scene.workspace().num_edges();
  if (workspace_edges <= 64) {
    // A small ring (the usual rectangle) is cheaper to classify directly.
    RETURN_IF_ERROR(
        WorkspaceError(ClassifyPoint(scene.workspace(), p), field, scene_prefix));
  } else {
    bool on_edge = false;
    bool inside = false;
    index.ForEachInBox(Box2{p.x - slack, p.y, inf, p.y}, [&](uint32_t i) {
      if (i >= workspace_edges) return;
      const Segment2 s = edges.edge(i);
      const EdgeVerdict v = ClassifyAgainstEdge(s.a, s.b, p);
      on_edge |= v.on_edge;
      inside ^= v.crosses;
    });
    const RingSide side = on_edge  ? RingSide::kOnBoundary
                          : inside ? RingSide::kInside
                                   : RingSide::kOutside;
    RETURN_IF_ERROR(WorkspaceError(side, field, scene_prefix));
  }
  // Obstacles: only one whose box holds p (to the slack in x) can hold p: to
  // its left every edge that straddles p.y is crossed, and a closed ring has
  // an even number of those. The edges along the ray up to the right end of
  // those boxes decide each of them.
  std::vector<uint32_t> near;
  double right = -inf;
  scene.obstacle_boxes().SearchBox(Box2{p.x - slack, p.y, p.x + slack, p.y},
                                   [&](uint32_t i, const Box2& box) {
                                     near.push_back(i);
                                     right = std::max(right, box.x1);
                                   });
  if (!near.empty()) {
    std::sort(near.begin(), near.end());
    std::vector<EdgeVerdict> verdicts(near.size());
    index.ForEachInBox(Box2{p.x - slack, p.y, right + slack, p.y}, [&](uint32_t e) {
      const size_t o = scene.ObstacleOfEdge(e);
      const auto it = std::lower_bound(near.begin(), near.end(), o);
      if (it == near.end() || *it != o) return;
      const Segment2 s = edges.edge(e);
      const EdgeVerdict v = ClassifyAgainstEdge(s.a, s.b, p);
      EdgeVerdict& w = verdicts[static_cast<size_t>(it - near.begin())];
      w.on_edge |= v.on_edge;
      w.crosses ^= v.crosses;
    });
    for (size_t k = 0; k < near.size(); ++k) {
      if (!verdicts[k].on_edge && verdicts[k].crosses) {
        return InsideObstacle(near[k], field, scene_prefix);
      }
    }
  }
  double tolerance = 0.0;
  const double reach = Reach(scene, robot_radius, &tolerance);
  std::vector<uint32_t> candidates;
  const double r = reach * (1.0 + kIndexRelativeSlack) +
                   index.Slack(std::max(std::abs(p.x), std::abs(p.y)));
  index.ForEachInBox(Box2{p.x - r, p.y - r, p.x + r, p.y + r},
                     [&](uint32_t i) { candidates.push_back(i); });
  std::sort(candidates.begin(), candidates.end());
  return CheckEdges(scene, p, field, robot_radius, scene_prefix, tolerance, reach,
                    &candidates);
}

}  // namespace parapath
