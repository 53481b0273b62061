// G1 chains of parabolas, for queries where no single parabola fits (a full
// CPS: the paper's conclusion says a curve with more control points is then
// needed). A chain S -> W1 -> ... -> T is a list of quadratic Bezier legs; at
// every joint W_i the neighbouring control points Q_i, W_i, Q_{i+1} are
// collinear with W_i between them, so the tangent direction is continuous.
//
// The route:
//  1. The bound: the shortest path from S to T among the scene's edges, by an
//     exact any-angle search on the scene's navigation mesh (Polyanya,
//     any_angle_search.h; the mesh is built once per scene, nav_mesh.h). Its
//     length is a lower bound on the length of any free path from S to T
//     (stats.route_lower_bound is this true shortest-path length). No path
//     means S and T lie in different free regions: no chain. The search's
//     work follows the part of the map whose lower bounds are below the
//     answer, not the whole scene.
//  2. The string for the robot: the same search with the passages narrower
//     than the robot's diameter closed (radius 0: the bound's path).
//  3. The route (taut_route.h): the string's corners pushed out by the robot
//     radius plus a margin that follows the free space around each corner
//     (half of what is left to the nearest other edge, at most 10% of the
//     string's segments beside it; with max_curvature at least
//     1.25 / max_curvature - radius, so that wrapping around a corner bends
//     less than the bound), on arcs whose points and links keep an exact
//     clearance checked through the scene's index: a free polyline S, P1,
//     ..., Pk, T. Margins that do not fit are cut locally; when the route or
//     its legs still fail, every margin is cut by 16, twice. When that fails
//     too, on scenes of at most kVisibilityFallbackEdges edges, the route of
//     a visibility graph over every corner pushed out by a margin
//     (visibility_graph.h, O(corners^2)), as a last resort.
// The legs: corner i gets the leg (P_i - d_in a_in, P_i, P_i + d_out a_out),
// a_in and a_out the unit directions of the route before and after P_i, with
// d_in = d_out (a lopsided leg bends hard at its short end) at most half of
// the route segments they sit on (all of the first and last segments). The leg's start
// heading is a_in, fixed by the leg before (which ends along a_in), and it is found by
// Geometry Mapping on its heading ray (heading_kernel.h, on the edges that meet the
// leg's control triangle, from the scene's index: no other edge can touch the curve):
// the control point at the corner (lambda = d_in) must be clear in the ray's exact
// clear set, then the leg is verified in closed form against every edge (CheckCurve:
// clearance >= RequiredClearance, which holds the robot radius exactly, and curvature
// <= max_curvature). When it is not, the leg is split: d_in
// and d_out are halved (down to kMinCornerFraction of their maximum), which pulls it onto
// the route, which is free. Between two corner legs a straight leg along the route
// (control point at its middle) fills any gap. Long legs cut corners most, so the largest
// passing d is kept: the chain is the route with each corner rounded as far as the
// obstacles allow.
//
// Headings: a start heading h adds legs from S that join the route at a
// point W of its first segments, arriving along the route: one leg whose
// control point is where the ray S + lambda u(h) meets the route's line
// behind W (one exact check per W), or else two legs (S, Q1, J), (J, Q2, W)
// with Q1 on the heading ray, Q2 on the route's line behind W and J the
// middle of Q1 Q2, over a small set of arm lengths. A goal heading does the
// same from T backwards. Each of these legs, too, is checked on its heading
// ray by Geometry Mapping first.
//
// Pure functions; thread-safe.

#ifndef PARAPATH_CORE_CHAIN_PLANNER_H_
#define PARAPATH_CORE_CHAIN_PLANNER_H_

#include <cstddef>
#include <cstdint>
#include <optional>

#include "absl/status/statusor.h"
#include "core/planner.h"
#include "core/scene.h"
#include "core/stop_token.h"

namespace parapath {

inline constexpr double kMinCornerFraction = 1.0 / 4096.0;

struct ChainResult {
  std::optional<PlannedPath> path;  // Set when a chain was found (segments set).
  // The length of the shortest free path from S to T (the any-angle search's
  // answer, a lower bound on every free path); 0 when unreachable.
  double lower_bound = 0.0;
  bool connected = false;       // S and T lie in one free region.
  uint64_t nodes_expanded = 0;  // Search nodes of the any-angle searches.
  // lower_bound is the true shortest-path length (the exact search ended
  // within kExactRouteNodes nodes); otherwise it is the exact search's least
  // f when it stopped, and the string came from a weighted search.
  bool exact_bound = false;
  // The taut string's routes failed and the visibility graph's was tried
  // (small scenes only, PlanChain).
  bool visibility_fallback = false;
};

// The route's searches (any_angle_search.h, ShortestOrBoundedPath): exact
// within this many nodes, then weighted A* with this weight. On maps with
// many paths of nearly the same length (a grid of shelves) the exact search
// takes hundreds of thousands of nodes; the weighted one heads for the goal.
inline constexpr uint64_t kExactRouteNodes = 20000;
inline constexpr double kRouteWeight = 1.25;

// PlanChain falls back to a visibility graph's route (O(corners^2)) only on
// scenes of at most this many edges.
inline constexpr size_t kVisibilityFallbackEdges = 4000;

// REQUIRES: ValidateQuery passed for these options.
[[nodiscard]] absl::StatusOr<ChainResult> PlanChain(const Scene& scene, Point2 start,
                                                    Point2 goal,
                                                    const PlanOptions& options,
                                                    const StopToken& stop);

// The largest angle, radians, between the end tangent of one leg and the
// start tangent of the next, over every joint of `segments`.
[[nodiscard]] double MaxTangentJump(const std::vector<PathSegment>& segments);

}  // namespace parapath

#endif  // PARAPATH_CORE_CHAIN_PLANNER_H_
