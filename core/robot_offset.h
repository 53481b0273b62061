// Growing edges by a robot radius, for Geometry Mapping of a disc robot.
//
// Each edge is replaced by the boundary of an octagon that contains the
// edge's capsule (all points within r of it): two sides parallel to the edge
// at distance r, and at each end half of a regular octagon whose apothem is r.
// The octagon sticks out of the capsule by at most r (1 / cos(pi/8) - 1), about
// 0.082 r, so the offset is conservative: a curve that touches no octagon has
// clearance >= r from every original edge.
//
// Pure functions; thread-safe.

#ifndef PARAPATH_CORE_ROBOT_OFFSET_H_
#define PARAPATH_CORE_ROBOT_OFFSET_H_

#include "core/scene.h"

namespace parapath {

inline constexpr size_t kGrownEdgesPerEdge = 8;

// The octagon boundaries of every edge grown by r (kGrownEdgesPerEdge edges
// per input edge).
// REQUIRES: r > 0, no zero-length edges.
[[nodiscard]] EdgeArrays GrowEdges(const EdgeArrays& edges, double r);

}  // namespace parapath

#endif  // PARAPATH_CORE_ROBOT_OFFSET_H_
