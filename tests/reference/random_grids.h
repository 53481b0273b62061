// Seeded random occupancy grids for the map tests: blobs, noise, rooms with
// islands in an unknown region, cells that touch only at a corner, one-cell
// corridors and scale-mode occupancies, on random resolutions, origins and
// yaws. Built from the seed alone (std::mt19937_64), so a failing seed can be
// rerun; shares no code with the import.
//
// Pure functions; thread-safe.

#ifndef PARAPATH_TESTS_REFERENCE_RANDOM_GRIDS_H_
#define PARAPATH_TESTS_REFERENCE_RANDOM_GRIDS_H_

#include <cstdint>
#include <string>

#include "tests/reference/grid_path_check.h"

namespace parapath::reference {

struct RandomGrid {
  RawGrid grid;           // Cells, frame and rule.
  double simplify = 0.0;  // Simplification tolerance, world units.
  std::string kind;       // "blobs", "noise", "rooms", "diagonal", "corridors", "scale".
};

// A grid of at most max_side x max_side cells (at least 6 x 6).
[[nodiscard]] RandomGrid MakeRandomGrid(uint64_t seed, int max_side);

}  // namespace parapath::reference

#endif  // PARAPATH_TESTS_REFERENCE_RANDOM_GRIDS_H_
