// Growing edges by a robot radius, for Geometry Mapping of a disc robot.
//
// The region to keep a curve out of is U, every point within r of an edge.
// Its boundary is made of offset lines (points at distance r from an edge's
// inside, on one of its two sides) and arcs of radius r around vertices, each
// over the directions in which the vertex is the nearest point of its edges
// (at a vertex joining edges e and f: between their normals on the convex
// side of the turn; at the end of an open chain: the half circle beyond it).
// GrowEdges returns, per edge and per side that needs one:
//  - the offset segment at distance r,
//  - at its end, when the turn to the next edge is convex on that side, the
//    arc as a circumscribed polygon of k sides (k = ceil(turn / 0.281)): its
//    vertices lie at r / cos(turn / 2k) <= 1.01 r from the vertex, so the
//    offset sticks out of U by at most 1% of r (the octagon of each edge that
//    this replaces stuck out by 8.2%, r (1 / cos(pi / 8) - 1)), and its first
//    and last sides lie on the two offset lines (the offsets are extended to
//    meet it; a small turn needs one vertex, where the offsets meet);
//  - nothing at a concave turn (the offsets cross each other there).
// Sides: each edge of a closed ring whose interior the start cannot reach
// (EdgeArrays::free_sides, set by Scene::Build: the outside of a simple
// obstacle ring, the inside of the workspace) needs only that side; every
// other edge (walls, rings that touch or cross themselves, edge soups) gets
// both, an open chain going round both sides and its ends.
// Pieces that lie wholly within distance r(1 - 1e-9) of one edge nearby in the
// same chain (its capsule is convex, so both ends inside means all of it) are
// left out: on a staircase of grid cells most offsets and arcs are inside the
// capsules of the neighbouring steps.
//
// Why this is conservative: a curve from S (outside U) that comes within r of
// an edge first touches U at a point y of U's boundary; y lies on an offset
// segment, or on an arc, whose circumscribed polygon the curve must cross to
// reach it, at a point not inside U (it would have touched U before). Pieces
// inside U are never that point. On a side that S cannot reach (inside an
// obstacle, outside the workspace) the curve never comes. So a curve whose
// ends are outside the grown region and that touches no grown edge has
// clearance >= r; the planner's returned clearance is still computed exactly
// against the original edges.
//
// The output's chains (EdgeArrays::chains) are set: consecutive pieces share
// their vertices, so the mapper does not weld them again.
//
// Pure functions; thread-safe.

#ifndef PARAPATH_CORE_ROBOT_OFFSET_H_
#define PARAPATH_CORE_ROBOT_OFFSET_H_

#include <cstddef>
#include <cstdint>
#include <vector>

#include "core/scene.h"

namespace parapath {

// The largest distance, relative to r, by which the grown edges stick out of
// the exact offset of the edges by r.
inline constexpr double kMaxOffsetExcess = 0.01;

// EdgeArrays::free_sides bits.
inline constexpr uint8_t kLeftSide = 1;   // Left of the edge's direction.
inline constexpr uint8_t kRightSide = 2;  // Right of it.

// The edges of `edges` grown by r (see above).
// REQUIRES: r > 0, no zero-length edges.
[[nodiscard]] EdgeArrays GrowEdges(const EdgeArrays& edges, double r);

// The free sides of a built scene's edges (EdgeArrays::free_sides): the
// workspace's inside; the outside of each obstacle ring that is simple (no
// two of its edges meet except neighbours at their shared vertex, found
// through the scene's index); both sides of every other edge.
[[nodiscard]] std::vector<uint8_t> FreeSides(const Scene& scene);

}  // namespace parapath

#endif  // PARAPATH_CORE_ROBOT_OFFSET_H_
