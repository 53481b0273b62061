// A navigation mesh of a scene: the constrained Delaunay triangulation of all
// its edges (CGAL's Constrained_Delaunay_triangulation_2 with exact
// predicates and constructions; edges that cross or overlap are split where
// they meet), kept as
// flat arrays of vertices and triangles. Every scene edge is a union of
// constrained triangle sides, so a path that crosses only unconstrained sides
// touches no edge except where it passes through a vertex. The free region of
// a start point is the set of triangles reachable from its triangle across
// unconstrained sides (obstacle interiors and the outside of the workspace
// are walled off by their rings).
//
// For the any-angle search of any_angle_search.h (Polyanya). Points are
// located by a walk from a triangle at the nearest scene edge (found through
// the scene's EdgeIndex), so the mesh keeps no index of its own.
//
// CGAL is header-only here (CGAL_DISABLE_GMP: its exact fallback uses
// Boost.Multiprecision), so core gains no run-time library. Intersection
// points of crossing edges are exact during the triangulation and rounded to
// doubles in the mesh.
//
// An immutable value once built; const methods may be called from many
// threads without synchronisation.

#ifndef PARAPATH_CORE_NAV_MESH_H_
#define PARAPATH_CORE_NAV_MESH_H_

#include <cstddef>
#include <cstdint>
#include <vector>

#include "core/geometry.h"

namespace parapath {

struct EdgeArrays;

class NavMesh {
 public:
  // Counter-clockwise. Side i runs from v[i] to v[(i + 1) % 3]; the triangle
  // across it is neighbour[i] (-1 beyond the convex hull of the vertices).
  struct Triangle {
    uint32_t v[3];
    int32_t neighbour[3];
    uint8_t constrained;  // Bit i: side i lies on a scene edge.
  };

  // Where a point lies: the triangles whose closure holds it (one, two on a
  // side, more at a vertex), empty when outside every triangle.
  struct Location {
    std::vector<int32_t> triangles;
  };

  // REQUIRES: edges.has_index() for Locate to be fast (it scans otherwise).
  [[nodiscard]] static NavMesh Build(const EdgeArrays& edges);

  [[nodiscard]] size_t num_vertices() const { return vertices_.size(); }
  [[nodiscard]] size_t num_triangles() const { return triangles_.size(); }
  [[nodiscard]] Point2 vertex(uint32_t i) const { return vertices_[i]; }
  [[nodiscard]] const Triangle& triangle(int32_t t) const {
    return triangles_[static_cast<size_t>(t)];
  }
  [[nodiscard]] bool traversable(int32_t t, int side) const {
    const Triangle& tri = triangle(t);
    return tri.neighbour[side] >= 0 && ((tri.constrained >> side) & 1) == 0;
  }

  // Every triangle whose closed interior holds p (orientation tests in
  // doubles). `edges` are the edges the mesh was built from.
  [[nodiscard]] Location Locate(Point2 p, const EdgeArrays& edges) const;

  // Heap bytes held, plus the object itself.
  [[nodiscard]] size_t ByteSize() const;

 private:
  // True when the closed triangle t holds p.
  [[nodiscard]] bool Holds(int32_t t, Point2 p) const;

  std::vector<Point2> vertices_;
  std::vector<Triangle> triangles_;
  std::vector<uint32_t> vertex_of_point_;  // Scene vertex -> mesh vertex.
  std::vector<int32_t> vertex_triangle_;   // Mesh vertex -> a triangle at it.
};

}  // namespace parapath

#endif  // PARAPATH_CORE_NAV_MESH_H_
