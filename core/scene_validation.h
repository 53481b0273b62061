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
};

// Checks the raw geometry of a scene:
//  - every coordinate finite and within max_abs_coordinate;
//  - workspace: >= 3 points, no repeated consecutive point, non-zero area,
//    not self-intersecting;
//  - obstacles: >= 3 points each, no repeated consecutive point;
//  - walls: >= 2 points each, no repeated consecutive point (zero-length wall);
//  - the total edge count within max_edges.
[[nodiscard]] absl::Status ValidateScene(const Polygon2& workspace,
                                         const std::vector<Polygon2>& obstacles,
                                         const std::vector<Polyline2>& walls,
                                         const SceneLimits& limits = SceneLimits(),
                                         absl::string_view field = "");

// The Scene field path of the ring or chain that owns edge `edge_index`:
// "workspace", "obstacles[i]" or "walls[j]".
[[nodiscard]] std::string EdgeOwner(const Scene& scene, size_t edge_index);

// Checks a start or goal point (named `field`) against a valid scene: finite,
// strictly inside the workspace, outside every obstacle, on no edge, and more
// than robot_radius from every edge. `scene_prefix` is prepended to the names
// of scene fields in messages (e.g. "scene.").
[[nodiscard]] absl::Status ValidateEndpoint(const Scene& scene, Point2 p,
                                            absl::string_view field, double robot_radius,
                                            absl::string_view scene_prefix = "");

}  // namespace parapath

#endif  // PARAPATH_CORE_SCENE_VALIDATION_H_
