#include "core/nav_mesh.h"

#include <CGAL/Constrained_Delaunay_triangulation_2.h>
#include <CGAL/Constrained_triangulation_plus_2.h>
#include <CGAL/Exact_predicates_exact_constructions_kernel.h>
#include <CGAL/Triangulation_face_base_with_info_2.h>
#include <CGAL/Triangulation_vertex_base_with_info_2.h>

#include <algorithm>
#include <bit>
#include <unordered_map>
#include <utility>
#include <vector>

#include "core/scene.h"

namespace parapath {
namespace {

// Exact constructions: where edges cross, the crossing point is a new vertex;
// with rounded crossings CGAL can cascade (it hung on OMPL's RandomPolygons).
// Constrained_triangulation_plus_2 computes every crossing from the input
// segments themselves, so the exact numbers stay small (crossings of pieces
// of pieces made them grow without bound on overlapping random stars).
// Coordinates are rounded to doubles once the triangulation is done.
using Kernel = CGAL::Exact_predicates_exact_constructions_kernel;
using VertexBase = CGAL::Triangulation_vertex_base_with_info_2<int64_t, Kernel>;
using FaceBase = CGAL::Triangulation_face_base_with_info_2<
    int64_t, Kernel, CGAL::Constrained_triangulation_face_base_2<Kernel>>;
using Tds = CGAL::Triangulation_data_structure_2<VertexBase, FaceBase>;
using Cdt =
    CGAL::Constrained_triangulation_plus_2<CGAL::Constrained_Delaunay_triangulation_2<
        Kernel, Tds, CGAL::Exact_intersections_tag>>;

struct PointKey {
  uint64_t x, y;
  bool operator==(const PointKey&) const = default;
};
struct PointKeyHash {
  size_t operator()(const PointKey& k) const {
    return std::hash<uint64_t>()(k.x * 0x9E3779B97F4A7C15ull ^ k.y);
  }
};

}  // namespace

NavMesh NavMesh::Build(const EdgeArrays& edges) {
  NavMesh mesh;
  // Distinct points (bit-identical coordinates are one vertex).
  std::unordered_map<PointKey, uint32_t, PointKeyHash> ids;
  ids.reserve(edges.num_vertices());
  std::vector<uint32_t> point_of(edges.num_vertices());
  std::vector<Kernel::Point_2> points;
  for (size_t v = 0; v < edges.num_vertices(); ++v) {
    const PointKey key{std::bit_cast<uint64_t>(edges.x[v]),
                       std::bit_cast<uint64_t>(edges.y[v])};
    const auto [it, inserted] =
        ids.try_emplace(key, static_cast<uint32_t>(points.size()));
    if (inserted) points.emplace_back(edges.x[v], edges.y[v]);
    point_of[v] = it->second;
  }
  if (points.size() < 3) return mesh;
  Cdt cdt;
  cdt.insert(points.begin(), points.end());  // Spatially sorted.
  // The handle of each point: input points convert to doubles exactly.
  std::vector<Cdt::Vertex_handle> handle(points.size());
  for (auto v = cdt.finite_vertices_begin(); v != cdt.finite_vertices_end(); ++v) {
    const PointKey key{std::bit_cast<uint64_t>(CGAL::to_double(v->point().x())),
                       std::bit_cast<uint64_t>(CGAL::to_double(v->point().y()))};
    handle[ids.at(key)] = v;
  }
  for (size_t i = 0; i < edges.num_edges(); ++i) {
    const uint32_t a = point_of[edges.from[i]];
    const uint32_t b = point_of[edges.to[i]];
    if (a != b) cdt.insert_constraint(handle[a], handle[b]);
  }
  // Flat arrays: ids for every finite vertex (constraint crossings add some)
  // and face.
  int64_t n = 0;
  mesh.vertices_.reserve(cdt.number_of_vertices());
  for (auto v = cdt.finite_vertices_begin(); v != cdt.finite_vertices_end(); ++v) {
    v->info() = n++;
    mesh.vertices_.push_back(
        {CGAL::to_double(v->point().x()), CGAL::to_double(v->point().y())});
  }
  n = 0;
  for (auto f = cdt.finite_faces_begin(); f != cdt.finite_faces_end(); ++f)
    f->info() = n++;
  mesh.triangles_.reserve(static_cast<size_t>(n));
  mesh.vertex_triangle_.assign(mesh.vertices_.size(), -1);
  for (auto f = cdt.finite_faces_begin(); f != cdt.finite_faces_end(); ++f) {
    Triangle t{};
    for (int i = 0; i < 3; ++i) {
      t.v[i] = static_cast<uint32_t>(f->vertex(i)->info());
      mesh.vertex_triangle_[t.v[i]] = static_cast<int32_t>(mesh.triangles_.size());
      // CGAL's neighbour i is across from vertex i, that is across our side
      // (i + 1, i + 2); our side i is across from CGAL's vertex i + 2.
      const int opposite = (i + 2) % 3;
      const auto nb = f->neighbor(opposite);
      t.neighbour[i] = cdt.is_infinite(nb) ? -1 : static_cast<int32_t>(nb->info());
      if (f->is_constrained(opposite)) t.constrained |= static_cast<uint8_t>(1u << i);
    }
    mesh.triangles_.push_back(t);
  }
  // Scene vertex -> mesh vertex: the points were inserted first, so their
  // handles still name them.
  mesh.vertex_of_point_.resize(edges.num_vertices());
  for (size_t v = 0; v < edges.num_vertices(); ++v) {
    mesh.vertex_of_point_[v] = static_cast<uint32_t>(handle[point_of[v]]->info());
  }
  return mesh;
}

bool NavMesh::Holds(int32_t t, Point2 p) const {
  const Triangle& tri = triangle(t);
  for (int i = 0; i < 3; ++i) {
    const Point2 a = vertices_[tri.v[i]];
    const Point2 b = vertices_[tri.v[(i + 1) % 3]];
    if (Cross(b - a, p - a) < 0.0) return false;
  }
  return true;
}

NavMesh::Location NavMesh::Locate(Point2 p, const EdgeArrays& edges) const {
  Location out;
  if (triangles_.empty()) return out;
  // Start at a triangle at the nearest edge's first vertex.
  int32_t t = 0;
  if (edges.has_index()) {
    edges.index.tree().NearestFirst(
        [&](const Box2& b) { return PointBoxDistance(p, b); },
        [&](uint32_t e, double) {
          t = vertex_triangle_[vertex_of_point_[edges.from[e]]];
          return -1.0;  // The first is enough.
        });
  }
  // Visibility walk: step across a side that has p strictly outside. A
  // constrained Delaunay triangulation can make a deterministic walk cycle,
  // so the side tried first rotates with the step, and after a generous
  // number of steps every triangle is tested instead.
  const size_t limit = 64 + 8 * triangles_.size() / 16;
  bool found = false;
  for (size_t step = 0; step < limit && t >= 0; ++step) {
    const Triangle& tri = triangle(t);
    int exit = -1;
    for (int k = 0; k < 3 && exit < 0; ++k) {
      const int i = static_cast<int>((step + static_cast<size_t>(k)) % 3);
      const Point2 a = vertices_[tri.v[i]];
      const Point2 b = vertices_[tri.v[(i + 1) % 3]];
      if (Cross(b - a, p - a) < 0.0) exit = i;
    }
    if (exit < 0) {
      found = true;
      break;
    }
    t = tri.neighbour[exit];
  }
  if (!found) {
    // Outside the hull, or a cycle: test every triangle.
    for (size_t k = 0; k < triangles_.size(); ++k) {
      if (Holds(static_cast<int32_t>(k), p))
        out.triangles.push_back(static_cast<int32_t>(k));
    }
    return out;
  }
  // p may lie on sides or vertices of t: gather every triangle around it
  // that holds it too (a flood over neighbours that hold p).
  std::vector<int32_t> stack{t};
  out.triangles.push_back(t);
  while (!stack.empty()) {
    const int32_t u = stack.back();
    stack.pop_back();
    for (int i = 0; i < 3; ++i) {
      const int32_t w = triangle(u).neighbour[i];
      if (w < 0 || std::find(out.triangles.begin(), out.triangles.end(), w) !=
                       out.triangles.end()) {
        continue;
      }
      if (Holds(w, p)) {
        out.triangles.push_back(w);
        stack.push_back(w);
      }
    }
  }
  std::sort(out.triangles.begin(), out.triangles.end());
  return out;
}

size_t NavMesh::ByteSize() const {
  return sizeof(NavMesh) + vertices_.capacity() * sizeof(Point2) +
         triangles_.capacity() * sizeof(Triangle) +
         vertex_of_point_.capacity() * sizeof(uint32_t) +
         vertex_triangle_.capacity() * sizeof(int32_t);
}

}  // namespace parapath
