// A free route for a chain of parabolas from a taut string (a shortest path,
// any_angle_search.h): each bend of the string is a corner of the scene; the
// route passes around it on the outside, on an arc of radius
// c = radius + margin through points at most pi/4 apart, and the straight
// links between consecutive points keep an exact clearance of at least
// radius + margin / 8 (RouteClearance), checked in closed form against every
// edge near them through the scene's index.
//
// The margin of a corner follows the free space around it: half of what is
// left between the robot's radius and the nearest edge that does not touch
// the corner, and at most 10% of the string's segments beside it (so that an
// open field does not make a long detour), times `margin_scale`;
// with a curvature bound, at least min_margin. Links from S and T keep half
// of the endpoint's spare clearance instead (their own clearance bounds
// theirs). A point or link that fails its clearance has its corners'
// margins cut by 4, up to three times, before the route is given up.
//
// Pure functions; thread-safe.

#ifndef PARAPATH_CORE_TAUT_ROUTE_H_
#define PARAPATH_CORE_TAUT_ROUTE_H_

#include <optional>
#include <vector>

#include "core/geometry.h"
#include "core/scene.h"

namespace parapath {

struct Route {
  std::vector<Point2> points;  // S, corners..., T.
  double length = 0.0;         // World units.
};

// The clearance a route's points and links keep around a corner of margin m.
[[nodiscard]] inline double RouteClearance(double radius, double margin) {
  return radius + margin / 8.0;
}

struct TautRouteOptions {
  double radius = 0.0;        // Robot radius, >= 0.
  double margin_scale = 1.0;  // (0, 1]: the margins' fraction of their maximum.
  double min_margin = 0.0;    // A floor for every margin (curvature bound), >= 0.
};

// The route around `taut` (S, corners..., T, as ShortestMeshPath returns it),
// or nullopt when some point or link cannot be given its clearance.
// REQUIRES: taut.size() >= 2, the ends at least `radius` from every edge.
[[nodiscard]] std::optional<Route> RouteAroundTautPath(const EdgeArrays& edges,
                                                       const std::vector<Point2>& taut,
                                                       const TautRouteOptions& options);

}  // namespace parapath

#endif  // PARAPATH_CORE_TAUT_ROUTE_H_
