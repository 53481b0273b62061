// An occupancy grid, as ROS nav_msgs/OccupancyGrid carries it, and the rule
// that says which of its cells a path must avoid.
//
// Cells are row-major, row 0 at the origin (the map's bottom edge: an image's
// last row), column 0 at the origin's side. A cell value is -1 (unknown) or an
// occupancy 0..100. Lattice coordinates (u, v) in cells: cell (row, col)
// covers [col, col + 1] x [row, row + 1]. World coordinates are
//   origin.(x, y) + R(origin.yaw) * resolution * (u, v)
// so yaw rotates the map about its origin, as map_server's origin does.
//
// An OccupancyGrid is an immutable value; const methods are thread-safe.

#ifndef PARAPATH_CORE_MAP_OCCUPANCY_GRID_H_
#define PARAPATH_CORE_MAP_OCCUPANCY_GRID_H_

#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "absl/strings/string_view.h"
#include "core/geometry.h"

namespace parapath {

// The world pose of cell (0, 0)'s outer corner: map_server's `origin`.
struct GridPose {
  double x = 0.0;
  double y = 0.0;
  double yaw = 0.0;  // Radians, counter-clockwise.
};

inline constexpr int8_t kUnknownCell = -1;

struct GridLimits {
  uint64_t max_cells = 64'000'000;  // width * height over it: RESOURCE_EXHAUSTED.
};

// A cell's row and column.
struct GridCell {
  int64_t row = 0;
  int64_t col = 0;
};

class OccupancyGrid {
 public:
  // Validates and builds. Errors are INVALID_ARGUMENT naming the field below
  // `field` (e.g. "grid."): width/height 0, resolution not finite or <= 0, an
  // origin coordinate or yaw not finite, cells.size() != width * height
  // ("grid.cells: 99 values, width * height is 100"), a value outside
  // -1..100 ("grid.cells[7]: 101 is not -1 (unknown) or 0..100"). Over
  // limits.max_cells: RESOURCE_EXHAUSTED naming the limit.
  [[nodiscard]] static absl::StatusOr<OccupancyGrid> Create(
      uint32_t width, uint32_t height, double resolution, GridPose origin,
      std::vector<int8_t> cells, const GridLimits& limits = GridLimits(),
      absl::string_view field = "");

  [[nodiscard]] uint32_t width() const { return width_; }
  [[nodiscard]] uint32_t height() const { return height_; }
  [[nodiscard]] double resolution() const { return resolution_; }
  [[nodiscard]] const GridPose& origin() const { return origin_; }
  [[nodiscard]] const std::vector<int8_t>& cells() const { return cells_; }
  // REQUIRES: row < height, col < width.
  [[nodiscard]] int8_t at(uint32_t row, uint32_t col) const {
    return cells_[static_cast<size_t>(row) * width_ + col];
  }

  // Lattice (u, v) in cells to world, and back.
  [[nodiscard]] Point2 LatticeToWorld(double u, double v) const;
  [[nodiscard]] Point2 WorldToLattice(Point2 world) const;
  // The cell holding a world point; nullopt outside the grid. A point on a
  // cell boundary belongs to the cell above / to the right (floor).
  [[nodiscard]] std::optional<GridCell> CellAt(Point2 world) const;

  // Approximate heap footprint, for caches bounded in bytes.
  [[nodiscard]] size_t ByteSize() const { return cells_.capacity() + sizeof(*this); }

 private:
  uint32_t width_ = 0;
  uint32_t height_ = 0;
  double resolution_ = 0.0;
  GridPose origin_;
  std::vector<int8_t> cells_;
};

// Which cells a path must avoid. Nav2's defaults: a cell is blocked when its
// occupancy is at least 65, and unknown cells are blocked (Nav2's
// allow_unknown = false).
struct CellRule {
  int occupied_threshold = 65;  // 1..100 (0 would block every cell).
  bool unknown_is_blocked = true;

  [[nodiscard]] bool Blocked(int8_t value) const {
    return value < 0 ? unknown_is_blocked : value >= occupied_threshold;
  }
};

// INVALID_ARGUMENT naming `field` ("options.occupied_threshold: ...") when the
// threshold is outside 1..100.
[[nodiscard]] absl::Status ValidateCellRule(const CellRule& rule,
                                            absl::string_view field);

// Checks a start or goal (named `field`) against the cells: OK when p lies in
// a cell that `rule` does not block, and, when p is within 1e-9 cells of a
// cell boundary, every cell that touches p is free too. Otherwise
// INVALID_ARGUMENT naming the cell and why, e.g.
//   "start: (1.25, 3.5) is in cell (row 70, col 25), occupied (100 >= 65)"
//   "goal: (0.5, 0.5) is in cell (row 10, col 10), unknown (-1)"
//   "start: (-3, 1) is outside the map (2000 x 2000 cells)"
[[nodiscard]] absl::Status CheckEndpointCell(const OccupancyGrid& grid,
                                             const CellRule& rule, Point2 p,
                                             absl::string_view field);

}  // namespace parapath

#endif  // PARAPATH_CORE_MAP_OCCUPANCY_GRID_H_
