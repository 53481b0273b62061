// Tests of core/map/occupancy_grid.h: validation messages that name the
// field, the pose (yaw rotates about the origin), the cell of a point, and
// the start/goal check with its reasons.

#include "core/map/occupancy_grid.h"

#include <cmath>
#include <limits>
#include <numbers>
#include <string>
#include <vector>

#include "absl/status/status.h"
#include "absl/strings/match.h"
#include "gtest/gtest.h"

namespace parapath {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

void ExpectError(const absl::Status& status, absl::StatusCode code,
                 const std::string& prefix) {
  EXPECT_EQ(status.code(), code) << status;
  EXPECT_TRUE(absl::StartsWith(status.message(), prefix))
      << "message: " << status.message() << "\nexpected prefix: " << prefix;
}

TEST(OccupancyGrid, CreateKeepsTheValues) {
  absl::StatusOr<OccupancyGrid> grid =
      OccupancyGrid::Create(3, 2, 0.05, {1, 2, 0.5}, {0, 100, -1, 65, 64, 0});
  ASSERT_TRUE(grid.ok()) << grid.status();
  EXPECT_EQ(grid->width(), 3u);
  EXPECT_EQ(grid->height(), 2u);
  EXPECT_EQ(grid->at(0, 1), 100);
  EXPECT_EQ(grid->at(1, 0), 65);
  EXPECT_EQ(grid->at(0, 2), -1);
  EXPECT_GE(grid->ByteSize(), 6u);
}

TEST(OccupancyGrid, CreateNamesTheBadField) {
  const GridPose o;
  ExpectError(OccupancyGrid::Create(0, 2, 1, o, {}, {}, "grid.").status(),
              absl::StatusCode::kInvalidArgument, "grid.width: ");
  ExpectError(OccupancyGrid::Create(2, 0, 1, o, {}, {}, "grid.").status(),
              absl::StatusCode::kInvalidArgument, "grid.height: ");
  ExpectError(OccupancyGrid::Create(1, 1, 0, o, {0}, {}, "grid.").status(),
              absl::StatusCode::kInvalidArgument, "grid.resolution: ");
  ExpectError(OccupancyGrid::Create(1, 1, -0.1, o, {0}, {}, "grid.").status(),
              absl::StatusCode::kInvalidArgument, "grid.resolution: ");
  ExpectError(OccupancyGrid::Create(1, 1, kNaN, o, {0}, {}, "grid.").status(),
              absl::StatusCode::kInvalidArgument, "grid.resolution: ");
  ExpectError(OccupancyGrid::Create(1, 1, 1, {kNaN, 0, 0}, {0}, {}, "grid.").status(),
              absl::StatusCode::kInvalidArgument, "grid.origin.x: ");
  ExpectError(OccupancyGrid::Create(1, 1, 1, {0, HUGE_VAL, 0}, {0}, {}, "grid.").status(),
              absl::StatusCode::kInvalidArgument, "grid.origin.y: ");
  ExpectError(OccupancyGrid::Create(1, 1, 1, {0, 0, kNaN}, {0}, {}, "grid.").status(),
              absl::StatusCode::kInvalidArgument, "grid.origin.yaw: ");
  const absl::Status size =
      OccupancyGrid::Create(10, 10, 1, o, std::vector<int8_t>(99, 0), {}, "grid.")
          .status();
  ExpectError(size, absl::StatusCode::kInvalidArgument, "grid.cells: 99 values");
  EXPECT_TRUE(absl::StrContains(size.message(), "width * height is 100")) << size;
  std::vector<int8_t> cells(10, 0);
  cells[7] = 101;
  const absl::Status value =
      OccupancyGrid::Create(5, 2, 1, o, cells, {}, "grid.").status();
  ExpectError(value, absl::StatusCode::kInvalidArgument, "grid.cells[7]: 101 ");
  cells[7] = -2;
  ExpectError(OccupancyGrid::Create(5, 2, 1, o, cells, {}, "grid.").status(),
              absl::StatusCode::kInvalidArgument, "grid.cells[7]: -2 ");
  // Without a prefix the field stands alone.
  ExpectError(OccupancyGrid::Create(1, 1, 0, o, {0}).status(),
              absl::StatusCode::kInvalidArgument, "resolution: ");
}

TEST(OccupancyGrid, OverMaxCellsIsResourceExhaustedNamingTheLimit) {
  GridLimits limits;
  limits.max_cells = 100;
  const absl::Status s =
      OccupancyGrid::Create(11, 10, 1, {}, std::vector<int8_t>(110, 0), limits, "grid.")
          .status();
  ExpectError(s, absl::StatusCode::kResourceExhausted, "grid.cells: ");
  EXPECT_TRUE(absl::StrContains(s.message(), "max_cells = 100")) << s;
  // The limit is checked before the cells, so a huge claimed size is refused
  // without its data.
  ExpectError(OccupancyGrid::Create(100000, 100000, 1, {}, {}, {}, "grid.").status(),
              absl::StatusCode::kResourceExhausted, "grid.cells: ");
  EXPECT_TRUE(
      OccupancyGrid::Create(10, 10, 1, {}, std::vector<int8_t>(100, 0), limits).ok());
}

TEST(OccupancyGrid, YawRotatesAboutTheOrigin) {
  absl::StatusOr<OccupancyGrid> grid = OccupancyGrid::Create(
      4, 4, 0.5, {10, 20, std::numbers::pi / 2}, std::vector<int8_t>(16, 0));
  ASSERT_TRUE(grid.ok());
  // Lattice +u points along world +y, lattice +v along world -x.
  const Point2 p = grid->LatticeToWorld(2, 0);
  EXPECT_NEAR(p.x, 10, 1e-12);
  EXPECT_NEAR(p.y, 21, 1e-12);
  const Point2 q = grid->LatticeToWorld(0, 2);
  EXPECT_NEAR(q.x, 9, 1e-12);
  EXPECT_NEAR(q.y, 20, 1e-12);
  for (double u = -1; u < 5; u += 0.37) {
    for (double v = -1; v < 5; v += 0.41) {
      const Point2 back = grid->WorldToLattice(grid->LatticeToWorld(u, v));
      EXPECT_NEAR(back.x, u, 1e-12);
      EXPECT_NEAR(back.y, v, 1e-12);
    }
  }
  const std::optional<GridCell> cell = grid->CellAt({9.9, 21.2});  // lattice (2.4, 0.2)
  ASSERT_TRUE(cell.has_value());
  EXPECT_EQ(cell->row, 0);
  EXPECT_EQ(cell->col, 2);
}

TEST(OccupancyGrid, CellAtTakesTheCellAboveAndRightOnABoundary) {
  absl::StatusOr<OccupancyGrid> grid =
      OccupancyGrid::Create(3, 2, 1, {}, std::vector<int8_t>(6, 0));
  ASSERT_TRUE(grid.ok());
  EXPECT_EQ(grid->CellAt({1, 1})->row, 1);
  EXPECT_EQ(grid->CellAt({1, 1})->col, 1);
  EXPECT_EQ(grid->CellAt({0, 0})->col, 0);
  EXPECT_FALSE(grid->CellAt({3, 0.5}).has_value());
  EXPECT_FALSE(grid->CellAt({0.5, 2}).has_value());
  EXPECT_FALSE(grid->CellAt({-1e-12, 0.5}).has_value());
  EXPECT_FALSE(grid->CellAt({kNaN, 0.5}).has_value());
}

TEST(CheckEndpointCell, GivesTheCellAndWhyItIsBlocked) {
  // 2000 x 2000 like the example; row 70, col 25 occupied, row 10, col 10
  // unknown, at 0.05 m cells.
  std::vector<int8_t> cells(2000 * 2000, 0);
  cells[70 * 2000 + 25] = 100;
  cells[10 * 2000 + 10] = -1;
  cells[5 * 2000 + 5] = 64;
  absl::StatusOr<OccupancyGrid> grid =
      OccupancyGrid::Create(2000, 2000, 0.05, {}, std::move(cells));
  ASSERT_TRUE(grid.ok());
  const CellRule rule;
  ExpectError(CheckEndpointCell(*grid, rule, {1.27, 3.52}, "start"),
              absl::StatusCode::kInvalidArgument,
              "start: (1.27, 3.52) is in cell (row 70, col 25), occupied (100 >= 65)");
  ExpectError(CheckEndpointCell(*grid, rule, {0.52, 0.52}, "goal"),
              absl::StatusCode::kInvalidArgument,
              "goal: (0.52, 0.52) is in cell (row 10, col 10), unknown (-1)");
  ExpectError(CheckEndpointCell(*grid, rule, {-3, 1}, "start"),
              absl::StatusCode::kInvalidArgument,
              "start: (-3, 1) is outside the map (2000 x 2000 cells)");
  ExpectError(CheckEndpointCell(*grid, rule, {kNaN, 1}, "start"),
              absl::StatusCode::kInvalidArgument, "start: ");
  // 64 is free under the default rule, blocked at a threshold of 60.
  EXPECT_TRUE(CheckEndpointCell(*grid, rule, {0.27, 0.27}, "start").ok());
  CellRule strict;
  strict.occupied_threshold = 60;
  ExpectError(CheckEndpointCell(*grid, strict, {0.27, 0.27}, "start"),
              absl::StatusCode::kInvalidArgument,
              "start: (0.27, 0.27) is in cell (row 5, col 5), occupied (64 >= 60)");
  // Unknown is free when the rule allows it.
  CellRule allow_unknown;
  allow_unknown.unknown_is_blocked = false;
  EXPECT_TRUE(CheckEndpointCell(*grid, allow_unknown, {0.52, 0.52}, "goal").ok());
  EXPECT_TRUE(CheckEndpointCell(*grid, rule, {10, 10}, "goal").ok());
}

TEST(CheckEndpointCell, APointOnACellBoundaryNeedsEveryTouchingCellFree) {
  // Cell (row 1, col 1) blocked; the rest free.
  std::vector<int8_t> cells(9, 0);
  cells[1 * 3 + 1] = 100;
  absl::StatusOr<OccupancyGrid> grid =
      OccupancyGrid::Create(3, 3, 1, {}, std::move(cells));
  ASSERT_TRUE(grid.ok());
  const CellRule rule;
  // Within 1e-9 cells of corner (1, 1), in free cell (0, 0) but touching the
  // blocked cell too: refused, naming the blocked cell.
  ExpectError(CheckEndpointCell(*grid, rule, {1 - 1e-12, 1 - 1e-12}, "start"),
              absl::StatusCode::kInvalidArgument, "start: ");
  EXPECT_TRUE(absl::StrContains(
      CheckEndpointCell(*grid, rule, {1 - 1e-12, 1 - 1e-12}, "start").message(),
      "boundary of cell (row 1, col 1), occupied (100 >= 65)"));
  // On the bottom edge of the blocked cell, and on its left edge.
  ExpectError(CheckEndpointCell(*grid, rule, {1.5, 1}, "start"),
              absl::StatusCode::kInvalidArgument, "start: ");
  ExpectError(CheckEndpointCell(*grid, rule, {2, 1.5}, "start"),
              absl::StatusCode::kInvalidArgument, "start: ");
  // 1e-6 cells away it is clear.
  EXPECT_TRUE(CheckEndpointCell(*grid, rule, {1 - 1e-6, 1 - 1e-6}, "start").ok());
  EXPECT_TRUE(CheckEndpointCell(*grid, rule, {0.5, 0.5}, "start").ok());
}

TEST(ValidateCellRule, ThresholdMustBe1To100) {
  CellRule rule;
  EXPECT_TRUE(ValidateCellRule(rule, "options.").ok());
  rule.occupied_threshold = 0;
  ExpectError(ValidateCellRule(rule, "options."), absl::StatusCode::kInvalidArgument,
              "options.occupied_threshold: 0 is outside 1..100");
  rule.occupied_threshold = 101;
  ExpectError(ValidateCellRule(rule, "options."), absl::StatusCode::kInvalidArgument,
              "options.occupied_threshold: ");
}

}  // namespace
}  // namespace parapath
