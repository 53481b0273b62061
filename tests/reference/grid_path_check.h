// An independent check of paths against the raw cells of an occupancy grid,
// for the map tests and the map benchmark. It shares no code with the import
// it checks (core/map, core/io, proto/convert_map): its own world-to-cell
// transform (with yaw), its own cell rule, and for files its own reader of
// map_server YAML and 8-bit binary PGM (P5) images in trinary mode, so that a
// wrong decoder, a wrong transform or a wrong polygon is caught alike.
//
// A path (quadratic Bezier legs) is sampled in its parameter so densely that
// consecutive samples are at most `max_step_cells` cells apart (bounded by
// the control polygon's length, which is at least the arc length). A sample
// touches a cell when it lies in the cell or within `touch_tolerance` (world
// units) of it; touching a cell that is not free, or leaving the grid, makes
// the path touching.
//
// Pure functions apart from reading files; thread-safe.

#ifndef PARAPATH_TESTS_REFERENCE_GRID_PATH_CHECK_H_
#define PARAPATH_TESTS_REFERENCE_GRID_PATH_CHECK_H_

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace parapath::reference {

// Cells as nav_msgs/OccupancyGrid has them: row-major, row 0 at the origin,
// -1 unknown, 0..100 occupancy; cell (row, col) covers lattice
// [col, col + 1] x [row, row + 1], and lattice (u, v) is the world point
// (origin_x, origin_y) + Rot(yaw) * resolution * (u, v).
struct RawGrid {
  uint32_t width = 0;
  uint32_t height = 0;
  double resolution = 1.0;
  double origin_x = 0.0;
  double origin_y = 0.0;
  double yaw = 0.0;
  std::vector<int8_t> cells;
  // The rule: occupancy >= occupied_threshold is blocked; unknown is blocked
  // unless unknown_is_free.
  int occupied_threshold = 65;
  bool unknown_is_free = false;

  // Outside the grid counts as not free.
  [[nodiscard]] bool Free(int64_t row, int64_t col) const;
};

// A quadratic Bezier leg S, Q, T in world units.
struct Leg {
  double sx, sy, qx, qy, tx, ty;
};

struct GridPathReport {
  bool touches = false;
  size_t samples = 0;
  // The first touching sample and the cell it touches.
  double touch_x = 0.0;
  double touch_y = 0.0;
  int64_t touch_row = 0;
  int64_t touch_col = 0;
  // Least distance, world units, from a sample to a non-free cell within
  // `search_cells` cells of it (larger distances are not looked at).
  double min_distance = 0.0;
};

struct GridPathCheckOptions {
  double max_step_cells = 0.05;
  double touch_tolerance = 1e-9;  // World units.
  int search_cells = 2;
};

[[nodiscard]] GridPathReport CheckGridPath(const RawGrid& grid,
                                           const std::vector<Leg>& legs,
                                           const GridPathCheckOptions& options = {});

// The cell (row, col) holding a world point, by this file's own transform
// (floor of the lattice coordinates; may lie outside the grid).
void WorldToCell(const RawGrid& grid, double x, double y, int64_t* row, int64_t* col);

// Whether two cells are joined by free cells sharing edges (4-connected).
[[nodiscard]] bool FreeConnected(const RawGrid& grid, int64_t row_a, int64_t col_a,
                                 int64_t row_b, int64_t col_b);

// Reads a map_server YAML file (image, resolution, origin, negate,
// occupied_thresh, free_thresh; mode must be absent or trinary) and its
// 8-bit P5 PGM image, as nav2_map_server's trinary mode reads them:
// p = x / 255 when negate, else (255 - x) / 255; p >= occupied_thresh is 100,
// p <= free_thresh is 0, else -1; the image's last row is row 0. On failure
// returns false and says why in *error.
[[nodiscard]] bool ReadRawMap(const std::string& yaml_path, RawGrid* grid,
                              std::string* error);

}  // namespace parapath::reference

#endif  // PARAPATH_TESTS_REFERENCE_GRID_PATH_CHECK_H_
