// A 3D planning scene: a box workspace and obstacles as triangles (the
// triangles of every mesh, and every box given as its 12 triangles), plus the
// bounding-volume hierarchy over them that plane cuts and verification use.
//
// The scene is preprocessed once, when it is built (a stored scene keeps it):
// the triangles are flattened and the BVH is built. Each triangle remembers
// its source ("meshes[i].triangles[j]" or "boxes[k]") for messages.
//
// A Scene3 is an immutable value once built; const methods may be called from
// many threads without synchronisation.

#ifndef PARAPATH_CORE_SCENE3_H_
#define PARAPATH_CORE_SCENE3_H_

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "absl/status/status.h"
#include "absl/strings/string_view.h"
#include "core/geometry3.h"
#include "core/triangle_bvh.h"

namespace parapath {

// A triangle mesh: vertices and 3 vertex indices a triangle.
struct Mesh3 {
  std::vector<Point3> vertices;
  std::vector<uint32_t> triangles;
};

struct Scene3Limits {
  size_t max_triangles = 2'000'000;  // Over it: RESOURCE_EXHAUSTED.
  double max_abs_coordinate = 1e15;  // Larger magnitudes: INVALID_ARGUMENT.
};

// Checks raw geometry: coordinates finite and within the limit, the
// workspace's min < max on every axis, every box's min <= max, mesh index
// lists a multiple of 3 and in range, the triangle count within the limit.
// Messages start with the field path below `field` (e.g. "scene."), in the
// names of the parapath.v1 Scene3 message: "scene.meshes[2].triangles[7]: ...".
[[nodiscard]] absl::Status ValidateScene3(const Aabb3& workspace,
                                          const std::vector<Mesh3>& meshes,
                                          const std::vector<Aabb3>& boxes,
                                          const Scene3Limits& limits = Scene3Limits(),
                                          absl::string_view field = "");

class Scene3 {
 public:
  // REQUIRES: the inputs passed ValidateScene3.
  [[nodiscard]] static Scene3 Build(const Aabb3& workspace,
                                    const std::vector<Mesh3>& meshes,
                                    const std::vector<Aabb3>& boxes);
  // A scene from an oriented workspace and loose triangles (rigid motions of
  // a whole scene, tests). REQUIRES: positive half-extents, finite input.
  [[nodiscard]] static Scene3 FromTriangles(const OrientedBox3& workspace,
                                            std::vector<Triangle3> triangles);

  [[nodiscard]] const OrientedBox3& workspace() const { return workspace_; }
  [[nodiscard]] const std::vector<Triangle3>& triangles() const { return triangles_; }
  [[nodiscard]] size_t num_triangles() const { return triangles_.size(); }
  [[nodiscard]] const TriangleBvh& bvh() const { return bvh_; }
  // The boxes as given (their triangles are in triangles() too).
  [[nodiscard]] const std::vector<Aabb3>& boxes() const { return boxes_; }

  // The Scene3 field that triangle i came from, e.g. "meshes[0].triangles[12]"
  // (the triangle's index in its mesh) or "boxes[3]".
  [[nodiscard]] std::string TriangleOwner(size_t i) const;

  // Approximate heap footprint, for caches bounded in bytes.
  [[nodiscard]] size_t ByteSize() const;

 private:
  struct Source {
    int32_t mesh = -1;   // Mesh index, or -1 for a box.
    uint32_t index = 0;  // Triangle index in the mesh, or the box index.
  };

  OrientedBox3 workspace_;
  std::vector<Triangle3> triangles_;
  std::vector<Source> sources_;
  std::vector<Aabb3> boxes_;
  TriangleBvh bvh_;
};

// Checks a start or goal point (named `field`) against a scene: finite,
// inside the workspace by more than robot_radius, outside every box, and more
// than robot_radius (and more than 0) from every triangle. (Meshes are
// triangle soups, not necessarily closed, so "inside a mesh" is not checked;
// a point enclosed by a closed mesh simply has no path out.) `scene_prefix` is prepended
// to scene field names in messages.
[[nodiscard]] absl::Status ValidateEndpoint3(const Scene3& scene, Point3 p,
                                             absl::string_view field, double robot_radius,
                                             absl::string_view scene_prefix = "");

// The least distance from p to any triangle of the scene (+inf with none),
// and the index of that triangle.
[[nodiscard]] double NearestTriangleDistance(const Scene3& scene, Point3 p,
                                             size_t* nearest = nullptr);

}  // namespace parapath

#endif  // PARAPATH_CORE_SCENE3_H_
