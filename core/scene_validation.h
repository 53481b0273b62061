// Validation of scenes and queries from outside the program.
//
// Every error is INVALID_ARGUMENT (or RESOURCE_EXHAUSTED for a size over a
// limit) and its message starts with the path of the offending field, in the
// names of the parapath.v1 messages, e.g.
//   "workspace.points[3]: repeats the previous point"
//   "start: inside obstacles[2]"
// A scene's messages name its fields below `field`, the path of the Scene
// itself ("scene" in a PlanRequest; empty for paths relative to the Scene).
//
// Pure functions; thread-safe.

#ifndef PARAPATH_CORE_SCENE_VALIDATION_H_
#define PARAPATH_CORE_SCENE_VALIDATION_H_

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "absl/status/status.h"
#include "absl/strings/string_view.h"
#include "core/geometry.h"
#include "core/scene.h"

namespace parapath {

struct SceneLimits {
  size_t max_edges = 2'000'000;      // Over it: RESOURCE_EXHAUSTED.
  double max_abs_coordinate = 1e15;  // Larger magnitudes: INVALID_ARGUMENT.
  // The workspace's extent (the larger side of its bounding box) must be at
  // least this: orientation tests and areas multiply two coordinate
  // differences, and the verifier up to four (within its own rescaling, see
  // quadratic_bezier.cc), so a smaller scene would underflow. Smaller:
  // INVALID_ARGUMENT.
  double min_extent = 1e-100;
  // Every obstacle and wall point must lie within max_reach times the
  // workspace's extent of the workspace's bounding box. Nothing farther can
  // meet a path, and a vertex at distance D costs the verifier about
  // 1e-16 * D of absolute precision (finding F4, docs/reliability.md): at 100
  // extents that stays 50 times below the rounding margin of 1e-12 R*.
  // Farther: INVALID_ARGUMENT.
  double max_reach = 100.0;
};

// How close a start or goal may come to an edge, relative to the workspace's
// extent: closer counts as on the edge (INVALID_ARGUMENT). The GM kernel
// computes oblique coordinates from differences of frame coordinates up to
// about R* / |L| in size, so an edge within rounding (~1e-16 of the extent)
// of S or T can lose its tangency contact and a crossing curve be mapped clear
// (finding F2, docs/reliability.md); 1e-9 leaves seven orders of magnitude
// above that rounding, and is far below any real robot's accuracy (10 nm in a
// 10 m workspace).
inline constexpr double kEndpointEdgeTolerance = 1e-9;

// The larger side of the workspace's bounding box; 0 for an empty ring.
[[nodiscard]] double WorkspaceExtent(const Polygon2& workspace);

// Checks the raw geometry of a scene:
//  - every coordinate finite and within max_abs_coordinate;
//  - workspace: >= 3 points, no repeated consecutive point, non-zero area,
//    not self-intersecting;
//  - obstacles: >= 3 points each, no repeated consecutive point;
//  - walls: >= 2 points each, no repeated consecutive point (zero-length wall);
//  - the total edge count within max_edges;
//  - the workspace's extent at least min_extent;
//  - obstacle and wall points within max_reach extents of the workspace's
//    bounding box.
[[nodiscard]] absl::Status ValidateScene(const Polygon2& workspace,
                                         const std::vector<Polygon2>& obstacles,
                                         const std::vector<Polyline2>& walls,
                                         const SceneLimits& limits = SceneLimits(),
                                         absl::string_view field = "");

// The Scene field path of the ring or chain that owns edge `edge_index`:
// "workspace", "obstacles[i]" or "walls[j]".
[[nodiscard]] std::string EdgeOwner(const Scene& scene, size_t edge_index);

// Checks a start or goal point (named `field`) against a valid scene: finite,
// strictly inside the workspace, outside every obstacle, farther than
// kEndpointEdgeTolerance * WorkspaceExtent from every edge (closer is "on an
// edge"), and more than robot_radius from every edge. `scene_prefix` is prepended to the
// names of scene fields in messages (e.g. "scene.").
//
// With the scene's spatial index (Scene::Build builds it) only the edges near
// p and along the ray from p towards +x (ClassifyPoint's ray), and only the
// obstacles whose boxes hold p, are looked at: the cost follows the
// neighbourhood of p, not the scene. The answer is the scan's, message for
// message (ValidateEndpointByScan, kept as the reference; the tests compare
// them).
[[nodiscard]] absl::Status ValidateEndpoint(const Scene& scene, Point2 p,
                                            absl::string_view field, double robot_radius,
                                            absl::string_view scene_prefix = "");
// Every obstacle and every edge, in order: the reference for ValidateEndpoint.
[[nodiscard]] absl::Status ValidateEndpointByScan(const Scene& scene, Point2 p,
                                                  absl::string_view field,
                                                  double robot_radius,
                                                  absl::string_view scene_prefix = "");

}  // namespace parapath

#endif  // PARAPATH_CORE_SCENE_VALIDATION_H_
