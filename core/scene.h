// A planning scene: the workspace polygon (the paper's AWS), obstacle polygons
// and walls, plus the same geometry as flat edge arrays ready for the kernel.
//
// Every boundary is a list of edges: the workspace ring, each obstacle ring and
// each wall chain. Vertices are stored once (structure of arrays), and each
// edge names its two vertices, so a kernel transforms every vertex once and
// shares it between the vertex's edges.
//
// A Scene is an immutable value once built; const methods may be called from
// many threads without synchronisation.

#ifndef PARAPATH_CORE_SCENE_H_
#define PARAPATH_CORE_SCENE_H_

#include <cstdint>
#include <memory>
#include <vector>

#include "core/edge_index.h"
#include "core/geometry.h"
#include "core/nav_mesh.h"
#include "core/packed_rtree.h"

namespace parapath {

struct EdgeArrays;

// The edges of an EdgeArrays walked as chains, for the slice kernel: position j
// of the stream holds vertex `vertex[j]`, and positions j and j + 1 form an edge
// when `link[j]` is 1. Every edge appears once, in its own direction, so a
// kernel that transforms each stream vertex once per slice shares the result
// between the vertex's two edges and reads both ends of an edge from adjacent
// slots (no gathers). Vertices at bit-identical coordinates are welded: in
// OMPL's worlds every wall is its own 2-point chain, but the walls meet end to
// end, and welding turns 2 transforms per edge into about 1. The chains are
// ordered along a Morton curve of their first vertices, so that a run of
// consecutive edges is spatially compact (the kernel culls runs by their
// bounding boxes).
struct EdgeChains {
  std::vector<uint32_t> vertex;
  std::vector<uint8_t> link;  // link.size() == vertex.size()

  // REQUIRES: every from/to index is a valid vertex.
  [[nodiscard]] static EdgeChains Build(const EdgeArrays& edges);
  [[nodiscard]] size_t size() const { return vertex.size(); }
};

// Flat edge arrays: vertex coordinates and, per edge, the indices of its ends.
struct EdgeArrays {
  std::vector<double> x;
  std::vector<double> y;
  std::vector<uint32_t> from;
  std::vector<uint32_t> to;

  [[nodiscard]] size_t num_vertices() const { return x.size(); }
  [[nodiscard]] size_t num_edges() const { return from.size(); }
  [[nodiscard]] Segment2 edge(size_t i) const {
    return {{x[from[i]], y[from[i]]}, {x[to[i]], y[to[i]]}};
  }
  // Appends a closed ring (n edges) or an open chain (n - 1 edges).
  void AppendRing(const std::vector<Point2>& points);
  void AppendChain(const std::vector<Point2>& points);
  void AppendSegment(Point2 a, Point2 b);

  // Optional: the chain order of these edges (EdgeChains::Build), computed once
  // per stored scene by Scene::Build. Empty means "not computed"; the mapper
  // then builds it per call. Must be rebuilt (or cleared) if the edges change.
  EdgeChains chains;

  // Optional: the spatial index of these edges (EdgeIndex::Build), built once
  // per scene by Scene::Build. Users (the verifier, endpoint validation, the
  // chain planner) take it when has_index() and scan every edge otherwise,
  // with the same results. Must be rebuilt (or cleared) if the edges change.
  EdgeIndex index;
  [[nodiscard]] bool has_index() const {
    return !index.empty() && index.size() == num_edges();
  }

  // Optional, per edge: the sides of it that a start point can reach
  // (robot_offset.h: kLeftSide | kRightSide, from FreeSides, set by
  // Scene::Build), so that GrowEdges offsets only those. Empty: both sides of
  // every edge.
  std::vector<uint8_t> free_sides;

  // Heap footprint in bytes of the vectors above (capacities), the index
  // included.
  [[nodiscard]] size_t ByteSize() const;
};

class Scene {
 public:
  // REQUIRES: the inputs passed ValidateScene (scene_validation.h).
  [[nodiscard]] static Scene Build(Polygon2 workspace, std::vector<Polygon2> obstacles,
                                   std::vector<Polyline2> walls);

  [[nodiscard]] const Polygon2& workspace() const { return workspace_; }
  [[nodiscard]] const std::vector<Polygon2>& obstacles() const { return obstacles_; }
  [[nodiscard]] const std::vector<Polyline2>& walls() const { return walls_; }

  // All edges: the workspace ring first, then obstacles, then walls.
  [[nodiscard]] const EdgeArrays& edges() const { return edges_; }
  [[nodiscard]] size_t num_edges() const { return edges_.num_edges(); }

  // Obstacle i's edges are edges()[obstacle_edge_begin(i) ..
  // obstacle_edge_begin(i + 1)); i may be obstacles().size() (the end).
  [[nodiscard]] size_t obstacle_edge_begin(size_t i) const {
    return obstacle_edge_begin_[i];
  }
  // The obstacle that owns edge e, or obstacles().size() for the workspace's
  // and the walls' edges.
  [[nodiscard]] size_t ObstacleOfEdge(size_t e) const;
  // A packed R-tree of the obstacles' bounding boxes (item i: obstacle i).
  [[nodiscard]] const PackedRTree& obstacle_boxes() const { return obstacle_boxes_; }

  // The navigation mesh of the edges (nav_mesh.h), for chains: built on the
  // first call (thread-safe; later calls wait for it, then share it), so a
  // scene that never plans a chain never pays for it. Copies of a scene share
  // one mesh. A store that bounds its bytes calls it before ByteSize, so that
  // the mesh is counted.
  [[nodiscard]] const NavMesh& nav_mesh() const;
  [[nodiscard]] bool has_nav_mesh() const;

  // The edges grown by the robot radius r (GrowEdges, robot_offset.h), with
  // their own index and chains: what Geometry Mapping maps for a disc robot.
  // Built on the first call for r and kept for the last radius asked (a
  // robot's queries keep one radius), so that the queries of one robot on a
  // stored scene grow the edges once, not every time; a call with another
  // radius builds and keeps that one. Thread-safe: concurrent calls for the
  // same radius build once; copies of a scene share the cache. ByteSize
  // counts the kept edges (a store bounded in bytes recounts a scene after
  // a plan on it).
  // REQUIRES: r > 0.
  [[nodiscard]] std::shared_ptr<const EdgeArrays> GrownEdges(double r) const;

  // Heap footprint in bytes (every vector's capacity, the index included), for
  // caches bounded in bytes.
  [[nodiscard]] size_t ByteSize() const;

 private:
  Polygon2 workspace_;
  std::vector<Polygon2> obstacles_;
  std::vector<Polyline2> walls_;
  EdgeArrays edges_;
  std::vector<uint32_t> obstacle_edge_begin_;  // obstacles_.size() + 1 entries.
  PackedRTree obstacle_boxes_;
  struct LazyMesh;
  std::shared_ptr<LazyMesh> mesh_;  // Never null once built by Build.
  struct GrownCache;
  std::shared_ptr<GrownCache> grown_;  // Never null once built by Build.
};

}  // namespace parapath

#endif  // PARAPATH_CORE_SCENE_H_
