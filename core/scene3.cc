#include "core/scene3.h"

#include <cmath>
#include <limits>
#include <utility>

#include "absl/strings/str_cat.h"
#include "core/status_macros.h"

namespace parapath {
namespace {

std::string PointText(Point3 p) {
  return absl::StrCat("(", p.x, ", ", p.y, ", ", p.z, ")");
}

absl::Status CheckPoint(Point3 p, double max_abs, const std::string& field) {
  if (!IsFinite(p)) {
    return absl::InvalidArgumentError(
        absl::StrCat(field, ": coordinates must be finite"));
  }
  if (std::abs(p.x) > max_abs || std::abs(p.y) > max_abs || std::abs(p.z) > max_abs) {
    return absl::InvalidArgumentError(
        absl::StrCat(field, ": a coordinate's magnitude exceeds ", max_abs));
  }
  return absl::OkStatus();
}

// The 12 triangles of a box's surface (two per face).
void AppendBoxTriangles(const Aabb3& b, std::vector<Triangle3>* out) {
  auto corner = [&](int i) {
    return Point3{(i & 1) != 0 ? b.max.x : b.min.x, (i & 2) != 0 ? b.max.y : b.min.y,
                  (i & 4) != 0 ? b.max.z : b.min.z};
  };
  // Faces as corner quadruples in cyclic order.
  static constexpr int kFaces[6][4] = {{0, 2, 6, 4}, {1, 3, 7, 5}, {0, 1, 5, 4},
                                       {2, 3, 7, 6}, {0, 1, 3, 2}, {4, 5, 7, 6}};
  for (const auto& f : kFaces) {
    out->push_back({{corner(f[0]), corner(f[1]), corner(f[2])}});
    out->push_back({{corner(f[0]), corner(f[2]), corner(f[3])}});
  }
}

}  // namespace

absl::Status ValidateScene3(const Aabb3& workspace, const std::vector<Mesh3>& meshes,
                            const std::vector<Aabb3>& boxes, const Scene3Limits& limits,
                            absl::string_view field) {
  const std::string f(field);
  const double max_abs = limits.max_abs_coordinate;
  RETURN_IF_ERROR(CheckPoint(workspace.min, max_abs, f + "workspace.min"));
  RETURN_IF_ERROR(CheckPoint(workspace.max, max_abs, f + "workspace.max"));
  if (!(workspace.min.x < workspace.max.x && workspace.min.y < workspace.max.y &&
        workspace.min.z < workspace.max.z)) {
    return absl::InvalidArgumentError(
        absl::StrCat(f, "workspace: min ", PointText(workspace.min),
                     " must be below max ", PointText(workspace.max), " on every axis"));
  }
  size_t triangles = 12 * boxes.size();
  for (size_t i = 0; i < meshes.size(); ++i) {
    const Mesh3& m = meshes[i];
    const std::string mf = absl::StrCat(f, "meshes[", i, "]");
    if (m.triangles.size() % 3 != 0) {
      return absl::InvalidArgumentError(absl::StrCat(
          mf, ".triangles: ", m.triangles.size(), " indices is not a multiple of 3"));
    }
    for (size_t j = 0; j < m.vertices.size(); ++j) {
      RETURN_IF_ERROR(
          CheckPoint(m.vertices[j], max_abs, absl::StrCat(mf, ".vertices[", j, "]")));
    }
    for (size_t j = 0; j < m.triangles.size(); ++j) {
      if (m.triangles[j] >= m.vertices.size()) {
        return absl::InvalidArgumentError(
            absl::StrCat(mf, ".triangles[", j, "]: vertex index ", m.triangles[j],
                         " is out of range (", m.vertices.size(), " vertices)"));
      }
    }
    triangles += m.triangles.size() / 3;
  }
  for (size_t i = 0; i < boxes.size(); ++i) {
    const std::string bf = absl::StrCat(f, "boxes[", i, "]");
    RETURN_IF_ERROR(CheckPoint(boxes[i].min, max_abs, bf + ".min"));
    RETURN_IF_ERROR(CheckPoint(boxes[i].max, max_abs, bf + ".max"));
    if (!(boxes[i].min.x <= boxes[i].max.x && boxes[i].min.y <= boxes[i].max.y &&
          boxes[i].min.z <= boxes[i].max.z)) {
      return absl::InvalidArgumentError(
          absl::StrCat(bf, ": min must not exceed max on any axis"));
    }
  }
  if (triangles > limits.max_triangles) {
    return absl::ResourceExhaustedError(
        absl::StrCat(f.empty() ? "scene" : f.substr(0, f.size() - 1), ": ", triangles,
                     " triangles exceed the limit of ", limits.max_triangles));
  }
  return absl::OkStatus();
}

Scene3 Scene3::Build(const Aabb3& workspace, const std::vector<Mesh3>& meshes,
                     const std::vector<Aabb3>& boxes) {
  Scene3 scene;
  scene.workspace_ = OrientedBox3::FromAabb(workspace.min, workspace.max);
  for (size_t i = 0; i < meshes.size(); ++i) {
    const Mesh3& m = meshes[i];
    for (size_t j = 0; j + 2 < m.triangles.size(); j += 3) {
      scene.triangles_.push_back(
          {{m.vertices[m.triangles[j]], m.vertices[m.triangles[j + 1]],
            m.vertices[m.triangles[j + 2]]}});
      scene.sources_.push_back({static_cast<int32_t>(i), static_cast<uint32_t>(j / 3)});
    }
  }
  for (size_t i = 0; i < boxes.size(); ++i) {
    AppendBoxTriangles(boxes[i], &scene.triangles_);
    for (int k = 0; k < 12; ++k) scene.sources_.push_back({-1, static_cast<uint32_t>(i)});
  }
  scene.boxes_ = boxes;
  scene.bvh_ = TriangleBvh::Build(scene.triangles_);
  return scene;
}

Scene3 Scene3::FromTriangles(const OrientedBox3& workspace,
                             std::vector<Triangle3> triangles) {
  Scene3 scene;
  scene.workspace_ = workspace;
  scene.triangles_ = std::move(triangles);
  for (size_t j = 0; j < scene.triangles_.size(); ++j) {
    scene.sources_.push_back({0, static_cast<uint32_t>(j)});
  }
  scene.bvh_ = TriangleBvh::Build(scene.triangles_);
  return scene;
}

std::string Scene3::TriangleOwner(size_t i) const {
  const Source& s = sources_[i];
  if (s.mesh < 0) return absl::StrCat("boxes[", s.index, "]");
  return absl::StrCat("meshes[", s.mesh, "].triangles[", s.index, "]");
}

size_t Scene3::ByteSize() const {
  return sizeof(Scene3) + triangles_.size() * (sizeof(Triangle3) + sizeof(Source)) +
         boxes_.size() * sizeof(Aabb3) + bvh_.ByteSize();
}

double NearestTriangleDistance(const Scene3& scene, Point3 p, size_t* nearest) {
  double best = std::numeric_limits<double>::infinity();
  size_t best_i = 0;
  const Aabb3 q{p, p};
  scene.bvh().Visit([&](const Aabb3& box) { return AabbGap(box, q) < best; },
                    [&](uint32_t t) {
                      const double d = PointTriangleDistance(p, scene.triangles()[t]);
                      if (d < best || (d == best && t < best_i)) {
                        best = d;
                        best_i = t;
                      }
                    });
  if (nearest != nullptr) *nearest = best_i;
  return best;
}

absl::Status ValidateEndpoint3(const Scene3& scene, Point3 p, absl::string_view field,
                               double robot_radius, absl::string_view scene_prefix) {
  if (!IsFinite(p)) {
    return absl::InvalidArgumentError(
        absl::StrCat(field, ": coordinates must be finite"));
  }
  const double margin = scene.workspace().InsideMargin(p);
  if (!(margin > robot_radius)) {
    return absl::InvalidArgumentError(
        robot_radius > 0.0
            ? absl::StrCat(field, ": ", PointText(p), " is not more than robot_radius ",
                           robot_radius, " inside ", scene_prefix, "workspace")
            : absl::StrCat(field, ": ", PointText(p), " is not strictly inside ",
                           scene_prefix, "workspace"));
  }
  for (size_t i = 0; i < scene.boxes().size(); ++i) {
    const Aabb3& b = scene.boxes()[i];
    if (p.x > b.min.x && p.x < b.max.x && p.y > b.min.y && p.y < b.max.y &&
        p.z > b.min.z && p.z < b.max.z) {
      return absl::InvalidArgumentError(absl::StrCat(
          field, ": ", PointText(p), " is inside ", scene_prefix, "boxes[", i, "]"));
    }
  }
  size_t nearest = 0;
  const double d = NearestTriangleDistance(scene, p, &nearest);
  if (!(d > robot_radius)) {
    return absl::InvalidArgumentError(
        d == 0.0 ? absl::StrCat(field, ": ", PointText(p), " lies on ", scene_prefix,
                                scene.TriangleOwner(nearest))
                 : absl::StrCat(field, ": ", PointText(p), " is within robot_radius ",
                                robot_radius, " of ", scene_prefix,
                                scene.TriangleOwner(nearest), " (distance ", d, ")"));
  }
  return absl::OkStatus();
}

}  // namespace parapath
