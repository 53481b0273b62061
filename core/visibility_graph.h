// A visibility graph over the convex corners of a scene's edges: the exact
// shortest path over them (bound mode), the reference that any_angle_search
// is tested against, and a route around pushed-out corners (route mode). It
// costs O(corners^2) link tests and is no longer used by the planner
// (chain_planner.h routes on the navigation mesh).
//
// The scene is a soup of closed segments (workspace ring, obstacle rings,
// walls; cross-sections of meshes include interior edges). At every distinct
// vertex the incident edges split the directions into wedges; a wedge wider
// than pi is a convex corner seen from free space, and only such corners can
// be bends of a shortest path (a taut string wraps around convex corners
// only). A node is a (vertex, wedge) pair, optionally pushed out along the
// wedge (route mode: several points on an arc around the corner, so that a
// route can wrap around it). Two nodes are joined when the segment between
// them is tangent at both (bound mode: both its directions lie in each node's
// closed wedge, so the string does not cut into the corner; route mode: it
// runs nearly along the arc) and
//
//  - bound mode (margin = 0): no edge other than the nodes' own touches it,
//    and straight corners (wedges of pi, collinear walls) are nodes too. A
//    collision-free curve from S to T has clearance > 0, so it is no shorter
//    than the taut string around the corners it passes, which bends only at
//    corners and is a path of this graph: the route length is a lower bound.
//  - route mode (margin > 0): its exact distance to every edge is at least
//    RouteClearance, so the route itself is a free polyline.
//
// Segment queries walk a uniform grid of edge boxes (grown by min_clearance).
// An immutable value once built; const methods are thread-safe.

#ifndef PARAPATH_CORE_VISIBILITY_GRAPH_H_
#define PARAPATH_CORE_VISIBILITY_GRAPH_H_

#include <cstdint>
#include <optional>
#include <vector>

#include "core/geometry.h"
#include "core/scene.h"
#include "core/taut_route.h"

namespace parapath {

class VisibilityGraph {
 public:
  // margin = 0: bound mode (radius ignored). margin > 0: route mode; a
  // corner's arc has radius radius + margin 4^-j (j = 0..3, the first whose
  // points all have exact clearance at least that of a link), and a link
  // needs exact clearance >= RouteClearance(radius, margin) = radius +
  // margin / 8.
  // REQUIRES: radius >= 0, margin >= 0.
  [[nodiscard]] static VisibilityGraph Build(const EdgeArrays& edges, double radius,
                                             double margin);
  [[nodiscard]] static double RouteClearance(double radius, double margin) {
    return parapath::RouteClearance(radius, margin);
  }

  [[nodiscard]] size_t num_nodes() const { return nodes_.size(); }

  // The shortest route from s to t through the graph, or nullopt when t
  // cannot be reached. s and t connect to every node they see (and to each
  // other) under the same test. A* with the straight distance to t; links
  // are tested as the search reaches them, only when they would shorten the
  // way to a node.
  [[nodiscard]] std::optional<Route> ShortestRoute(Point2 s, Point2 t) const;

  // True when the segment a-b passes the graph's test against every edge
  // (bound mode: no proper crossing; route mode: clearance >= min_clearance).
  [[nodiscard]] bool SegmentFree(Point2 a, Point2 b) const;

 private:
  struct Node {
    Point2 p;             // Where the route bends (pushed out in route mode).
    Point2 vertex;        // The corner itself.
    double wedge_lo;      // Free directions: from wedge_lo counter-clockwise
    double wedge_len;     // through wedge_len radians (> pi).
    double normal;        // Route mode: direction from the corner to p.
    double half_spacing;  // Route mode: half the angle to the next arc point.
  };
  struct Grid {
    double x0 = 0.0, y0 = 0.0, cell = 1.0;
    int nx = 1, ny = 1;
    std::vector<uint32_t> start;  // Cell c's edges: index[start[c] .. start[c+1]).
    std::vector<uint32_t> index;
  };

  [[nodiscard]] bool Tangent(const Node& n, Point2 dir) const;
  // Route mode: p's exact distance to every edge is >= min_clearance_.
  [[nodiscard]] bool PointClear(Point2 p) const;
  // Bound mode: +1 when dir runs along the wedge's first edge (the wedge on
  // its left), -1 along its last edge (on its right), 0 otherwise or at a
  // wall's end (its wedge is both sides). A link along an edge joins only
  // nodes on the same side of it, so that a string cannot slide along a wall
  // of zero thickness and come out on its far side.
  [[nodiscard]] int SideAlong(const Node& n, Point2 dir) const;
  [[nodiscard]] bool EdgeBlocks(size_t e, Point2 a, Point2 b) const;

  EdgeArrays edges_;
  bool route_mode_ = false;
  double min_clearance_ = 0.0;
  Grid grid_;
  std::vector<Node> nodes_;
};

}  // namespace parapath

#endif  // PARAPATH_CORE_VISIBILITY_GRAPH_H_
