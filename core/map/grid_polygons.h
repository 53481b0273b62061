// Conservative polygons of an occupancy grid: a Scene whose obstacles cover
// every cell that is not free.
//
// The blocked cells (CellRule) are grouped into 8-connected components, so
// that cells touching only at a corner belong to one obstacle. Each
// component's boundary is traced along cell edges, with the blocked cells on
// the left (outer rings counter-clockwise). Where two blocked cells meet only
// at a corner, the ring cuts across both free corners by `corner_join` cells,
// so the obstacle is one simple ring with no zero-width gap. A component that
// encloses free space (a room inside an unknown region) gets one zero-width
// slit per hole, along a column of its own blocked cells from the hole to the
// component's outside, so every obstacle is one ring whose inside (even-odd)
// is exactly the component, and a point in the room is outside it.
//
// Simplification (simplify_tolerance > 0) replaces runs of ring vertices by
// chords that lie outside the run (on the free side) and within the tolerance
// of it, and that meet no other ring: a simplified obstacle contains the
// exact one, and free space is lost only within the tolerance of an obstacle.
//
// The workspace is the grid's rectangle. The result satisfies ValidateScene.
//
// Pure functions; thread-safe.

#ifndef PARAPATH_CORE_MAP_GRID_POLYGONS_H_
#define PARAPATH_CORE_MAP_GRID_POLYGONS_H_

#include <cstddef>
#include <vector>

#include "absl/status/statusor.h"
#include "core/geometry.h"
#include "core/map/occupancy_grid.h"

namespace parapath {

struct GridPolygonOptions {
  CellRule rule;
  // World units; 0 keeps the exact cell boundaries (collinear runs merged).
  double simplify_tolerance = 0.0;
  // Cells (0 < corner_join < 0.5): how far the ring cuts across a free corner
  // where two blocked cells touch only at that corner. Rings are built in
  // fixed point (2^-20 cells), so it is rounded down to a multiple of 2^-20
  // (and must be at least that).
  double corner_join = 0.05;
  // Obstacle edges in the result (after simplification) over it:
  // RESOURCE_EXHAUSTED naming the limit. The default is SceneLimits'.
  size_t max_edges = 2'000'000;
};

struct GridPolygonStats {
  size_t cells = 0;           // width * height.
  size_t blocked_cells = 0;   // Cells the rule blocks.
  size_t components = 0;      // 8-connected blocked components = obstacles.
  size_t holes = 0;           // Free regions enclosed by a component (slits).
  size_t corner_joins = 0;    // Corners where blocked cells touch diagonally.
  size_t edges_exact = 0;     // Obstacle edges before simplification.
  size_t edges = 0;           // Obstacle edges after simplification.
  double free_area_lost = 0;  // World area turned from free into obstacle.
};

struct GridScene {
  Polygon2 workspace;               // The grid's rectangle, counter-clockwise.
  std::vector<Polygon2> obstacles;  // One ring per blocked component.
  GridPolygonStats stats;
};

// INVALID_ARGUMENT naming the option ("options.simplify_tolerance: ...") for a
// negative or non-finite tolerance, a corner_join outside (0, 0.5) or a bad
// rule; RESOURCE_EXHAUSTED naming max_edges for too many edges (without
// simplification this is found right after tracing, before the rings are
// assembled).
[[nodiscard]] absl::StatusOr<GridScene> GridToPolygons(const OccupancyGrid& grid,
                                                       const GridPolygonOptions& options);

}  // namespace parapath

#endif  // PARAPATH_CORE_MAP_GRID_POLYGONS_H_
