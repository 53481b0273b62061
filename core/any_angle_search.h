// Exact any-angle shortest paths on a navigation mesh (nav_mesh.h): Polyanya
// (Cui, Harabor & Grastien, "Compromise-free Pathfinding on a Navigation
// Mesh", IJCAI 2017), on the triangles of the scene's constrained Delaunay
// triangulation.
//
// A search node is an interval I of a triangle side, a root r (the start or
// a mesh vertex) that sees every point of I, and the triangle beyond I. Its
// g is the length of the path to r, its f = g + the length of the shortest
// way from r through I to the goal (the straight line, or through the nearer
// end of I, after reflecting the goal across I's line when it lies on r's
// side), a lower bound of every path the node stands for. Expanding a node
// projects I through its triangle: the part of the far sides that r sees
// through I keeps root r (observable successors); when an end of I is a
// vertex, the part that only that vertex sees (the path wraps around it)
// gets that vertex as its root (non-observable successors). A node whose
// root has been reached more cheaply before is dropped (root-level pruning).
// The first node popped whose triangle holds the goal ends the search: its
// f is then the exact length of a path, and no other node's lower bound is
// below it, so the path is a shortest one. Paths cross only unconstrained
// triangle sides, so they touch the scene's edges at most at the vertices
// where they bend; the length is the infimum over collision-free paths (a
// lower bound of every free path's length; docs/design.md's taut string).
//
// The work follows the part of the mesh whose lower bounds are below the
// answer, not the whole scene.
//
// Pure functions on immutable inputs; thread-safe.

#ifndef PARAPATH_CORE_ANY_ANGLE_SEARCH_H_
#define PARAPATH_CORE_ANY_ANGLE_SEARCH_H_

#include <cstdint>
#include <optional>
#include <vector>

#include "absl/status/statusor.h"
#include "core/geometry.h"
#include "core/nav_mesh.h"
#include "core/stop_token.h"

namespace parapath {

struct EdgeArrays;

struct AnyAnglePath {
  std::vector<Point2> points;   // S, the bends..., T.
  std::vector<int64_t> vertex;  // Mesh vertex of each point (-1 for S and T).
  double length = 0.0;          // World units.
  uint64_t nodes_expanded = 0;  // Search nodes taken off the open list.
  // A lower bound of the shortest path's length: `length` itself when the
  // search was exact (weight 1); otherwise the exact search's least f when it
  // reached its node budget (ShortestOrBoundedPath).
  double lower_bound = 0.0;
  bool exact = true;  // `length` is the shortest path's.
};

struct AnyAngleOptions {
  // Triangle sides shorter than this are walls: a disc of diameter
  // min_side (a robot of radius min_side / 2) cannot pass between the side's
  // ends. 0: every unconstrained side is open.
  double min_side = 0.0;
  // f = g + weight * h (weighted A*): with weight > 1 the search heads for
  // the goal and expands far fewer nodes on maps with many paths of nearly
  // equal length (grids of shelves), and the path it returns is no longer
  // guaranteed shortest (its `exact` is false and its `lower_bound` is 0).
  double weight = 1.0;
  // When > 0: the search stops with RESOURCE_EXHAUSTED after taking this
  // many nodes off the open list, saying the least f there (a lower bound
  // of the shortest path's length: some open node lies on a shortest path,
  // and its f is at most that length).
  uint64_t max_nodes = 0;
};

// The shortest path from s to t through the mesh, or nullopt when t is not
// reachable (s and t in different free regions, or outside the mesh).
// `edges` are the mesh's own edges (for locating s and t).
[[nodiscard]] absl::StatusOr<std::optional<AnyAnglePath>> ShortestMeshPath(
    const NavMesh& mesh, const EdgeArrays& edges, Point2 s, Point2 t,
    const AnyAngleOptions& options = AnyAngleOptions(),
    const StopToken& stop = StopToken());

// The exact shortest path when the exact search (`options` with weight 1)
// ends within `exact_nodes` nodes; otherwise the path of a search weighted
// by `weight` (> 1), whose `lower_bound` is the exact search's least f when
// it stopped (so lower_bound <= the shortest length <= length). The search
// nodes of both are counted.
[[nodiscard]] absl::StatusOr<std::optional<AnyAnglePath>> ShortestOrBoundedPath(
    const NavMesh& mesh, const EdgeArrays& edges, Point2 s, Point2 t,
    const AnyAngleOptions& options, uint64_t exact_nodes, double weight,
    const StopToken& stop = StopToken());

}  // namespace parapath

#endif  // PARAPATH_CORE_ANY_ANGLE_SEARCH_H_
