// Tests of core/map/grid_polygons.h on small hand-drawn grids: the exact
// rings of single cells, corner touches, rooms (holes) with islands, nested
// rooms, one-cell corridors, the pose, simplification, and the option errors.
// The random grids are in grid_polygons_property_test.cc.

#include "core/map/grid_polygons.h"

#include <cmath>
#include <numbers>
#include <string>
#include <vector>

#include "absl/status/status.h"
#include "absl/strings/match.h"
#include "core/geometry.h"
#include "core/map/occupancy_grid.h"
#include "core/scene.h"
#include "core/scene_validation.h"
#include "gtest/gtest.h"
#include "tests/unit/map/grid_checker.h"

namespace parapath {
namespace {

// A grid drawn as text, top row first: '#' occupied (100), '?' unknown (-1),
// '.' free (0), '+' occupancy 50.
OccupancyGrid Drawn(const std::vector<std::string>& rows, double resolution = 1.0,
                    GridPose origin = {}) {
  const auto height = static_cast<uint32_t>(rows.size());
  const auto width = static_cast<uint32_t>(rows[0].size());
  std::vector<int8_t> cells(static_cast<size_t>(width) * height);
  for (uint32_t r = 0; r < height; ++r) {
    const std::string& line = rows[height - 1 - r];
    EXPECT_EQ(line.size(), width);
    for (uint32_t c = 0; c < width; ++c) {
      const char ch = line[c];
      cells[static_cast<size_t>(r) * width + c] = ch == '#'   ? 100
                                                  : ch == '?' ? -1
                                                  : ch == '+' ? 50
                                                              : 0;
    }
  }
  absl::StatusOr<OccupancyGrid> grid =
      OccupancyGrid::Create(width, height, resolution, origin, std::move(cells));
  EXPECT_TRUE(grid.ok()) << grid.status();
  return *std::move(grid);
}

GridScene Polygons(const OccupancyGrid& grid, const GridPolygonOptions& options = {}) {
  absl::StatusOr<GridScene> scene = GridToPolygons(grid, options);
  EXPECT_TRUE(scene.ok()) << scene.status();
  EXPECT_TRUE(ValidateScene(scene->workspace, scene->obstacles, {}).ok());
  return *std::move(scene);
}

// Inside (even-odd, core/geometry.h) some obstacle, or on one.
bool Blocked(const GridScene& scene, Point2 p) {
  for (const Polygon2& o : scene.obstacles) {
    if (ClassifyPoint(o, p) != RingSide::kOutside) return true;
  }
  return false;
}

void ExpectRing(const Polygon2& ring, const std::vector<Point2>& expected) {
  ASSERT_EQ(ring.points.size(), expected.size());
  for (size_t i = 0; i < expected.size(); ++i) {
    EXPECT_DOUBLE_EQ(ring.points[i].x, expected[i].x) << "point " << i;
    EXPECT_DOUBLE_EQ(ring.points[i].y, expected[i].y) << "point " << i;
  }
}

TEST(GridPolygons, FreeGridHasNoObstaclesAndTheGridAsWorkspace) {
  const GridScene scene = Polygons(Drawn({"...", "..."}, 0.5, {1, 2, 0}));
  EXPECT_TRUE(scene.obstacles.empty());
  ExpectRing(scene.workspace, {{1, 2}, {2.5, 2}, {2.5, 3}, {1, 3}});
  EXPECT_EQ(scene.stats.cells, 6u);
  EXPECT_EQ(scene.stats.blocked_cells, 0u);
  EXPECT_EQ(scene.stats.edges, 0u);
}

TEST(GridPolygons, OneCellIsItsSquareCounterClockwise) {
  // Row 0 is the bottom: the '#' is cell (row 0, col 1).
  const GridScene scene = Polygons(Drawn({"...", ".#."}));
  ASSERT_EQ(scene.obstacles.size(), 1u);
  ExpectRing(scene.obstacles[0], {{2, 0}, {2, 1}, {1, 1}, {1, 0}});
  EXPECT_GT(SignedArea(scene.obstacles[0]), 0);
  EXPECT_EQ(scene.stats.components, 1u);
  EXPECT_EQ(scene.stats.edges_exact, 4u);
  EXPECT_DOUBLE_EQ(scene.stats.free_area_lost, 0);
}

TEST(GridPolygons, CollinearCellEdgesAreMerged) {
  const GridScene scene = Polygons(Drawn({"####", "####", "...."}));
  ASSERT_EQ(scene.obstacles.size(), 1u);
  EXPECT_EQ(scene.obstacles[0].points.size(), 4u);
  EXPECT_DOUBLE_EQ(SignedArea(scene.obstacles[0]), 8);
}

TEST(GridPolygons, FullyBlockedGridIsOneRectangle) {
  const GridScene scene = Polygons(Drawn({"#?#", "?#?"}));
  ASSERT_EQ(scene.obstacles.size(), 1u);
  EXPECT_EQ(scene.obstacles[0].points.size(), 4u);
  EXPECT_DOUBLE_EQ(SignedArea(scene.obstacles[0]), 6);
}

TEST(GridPolygons, CornerTouchIsJoinedAcrossBothFreeCorners) {
  // Cells (0, 0) and (1, 1) touch at lattice point (1, 1) only.
  GridPolygonOptions options;
  options.corner_join = 0.25;
  const GridScene scene = Polygons(Drawn({".#", "#."}), options);
  ASSERT_EQ(scene.obstacles.size(), 1u);
  ExpectRing(scene.obstacles[0], {{1, 0},
                                  {1, 0.75},
                                  {1.25, 1},
                                  {2, 1},
                                  {2, 2},
                                  {1, 2},
                                  {1, 1.25},
                                  {0.75, 1},
                                  {0, 1},
                                  {0, 0}});
  EXPECT_EQ(scene.stats.corner_joins, 1u);
  EXPECT_DOUBLE_EQ(scene.stats.free_area_lost, 0.25 * 0.25);
  // The touching point is inside the obstacle (no zero-width gap), the free
  // cells' centres are not.
  EXPECT_EQ(ClassifyPoint(scene.obstacles[0], {1, 1}), RingSide::kInside);
  EXPECT_FALSE(Blocked(scene, {0.5, 1.5}));
  EXPECT_FALSE(Blocked(scene, {1.5, 0.5}));
  EXPECT_FALSE(Blocked(scene, {0.8, 1.1}));  // Beyond the cut (L1 0.3 from the corner).
  EXPECT_TRUE(Blocked(scene, {0.9, 1.05}));  // Within it.
  // The ring does not touch itself.
  size_t e1 = 0;
  size_t e2 = 0;
  EXPECT_FALSE(FindSelfIntersection(scene.obstacles[0], &e1, &e2));
}

TEST(GridPolygons, DiagonalLineIsOneObstacle) {
  const GridScene scene = Polygons(Drawn({"...#", "..#.", ".#..", "#..."}));
  EXPECT_EQ(scene.obstacles.size(), 1u);
  EXPECT_EQ(scene.stats.corner_joins, 3u);
  size_t e1 = 0;
  size_t e2 = 0;
  EXPECT_FALSE(FindSelfIntersection(scene.obstacles[0], &e1, &e2));
}

TEST(GridPolygons, RoomInsideUnknownIsAHoleReachedByOneSlit) {
  const OccupancyGrid grid = Drawn({
      "???????",
      "?.....?",
      "?.....?",
      "?.....?",
      "???????",
  });
  const GridScene scene = Polygons(grid);
  ASSERT_EQ(scene.obstacles.size(), 1u);
  EXPECT_EQ(scene.stats.holes, 1u);
  const Polygon2& ring = scene.obstacles[0];
  // 4 outer + 4 hole corners + the slit's two ends, each passed twice.
  EXPECT_EQ(ring.points.size(), 12u);
  // The slit runs up the middle of column 1, from the room's top-left cell
  // (row 3, col 1) to the map's top edge.
  int top = 0;
  int bottom = 0;
  for (const Point2 p : ring.points) {
    top += p == Point2{1.5, 5};
    bottom += p == Point2{1.5, 4};
  }
  EXPECT_EQ(top, 2);
  EXPECT_EQ(bottom, 2);
  for (double x = 1.1; x < 6; x += 0.4) {
    for (double y = 1.1; y < 4; y += 0.4) {
      EXPECT_EQ(ClassifyPoint(ring, {x, y}), RingSide::kOutside) << x << ", " << y;
    }
  }
  EXPECT_EQ(ClassifyPoint(ring, {0.5, 0.5}), RingSide::kInside);
  EXPECT_EQ(ClassifyPoint(ring, {1.2, 4.5}), RingSide::kInside);      // Beside the slit.
  EXPECT_EQ(ClassifyPoint(ring, {1.5, 4.5}), RingSide::kOnBoundary);  // On it.
  EXPECT_DOUBLE_EQ(SignedArea(ring), 35 - 15);
}

TEST(GridPolygons, IslandInARoomIsItsOwnObstacle) {
  const GridScene scene = Polygons(Drawn({
      "#######",
      "#.....#",
      "#..#..#",
      "#.....#",
      "#######",
  }));
  ASSERT_EQ(scene.obstacles.size(), 2u);
  EXPECT_EQ(scene.stats.holes, 1u);
  EXPECT_EQ(scene.stats.components, 2u);
  EXPECT_FALSE(Blocked(scene, {1.5, 1.5}));
  EXPECT_FALSE(Blocked(scene, {2.5, 2.5}));
  EXPECT_TRUE(Blocked(scene, {3.5, 2.5}));  // The island.
  // The island's ring is its cell.
  bool found = false;
  for (const Polygon2& o : scene.obstacles) {
    if (o.points.size() == 4 && std::abs(SignedArea(o) - 1) < 1e-12) found = true;
  }
  EXPECT_TRUE(found);
}

TEST(GridPolygons, StackedAndNestedRoomsAllComeOutFree) {
  // Two rooms one above the other in one wall block (the lower room's slit
  // ends in the upper room, which has its own), a room inside a room's
  // island, and a room whose top-left cell is below a corner touch.
  const std::vector<std::string> rows = {
      "###########", "#...#######", "#...#.....#", "#####.###.#", "#...#.#.#.#",
      "#...#.###.#", "#####.....#", "#.#.#######", "###########",
  };
  const OccupancyGrid grid = Drawn(rows);
  const GridScene scene = Polygons(grid);
  // Components: the outer block, the ring of column 6..8 rows 3..5 (an
  // island in the right room, with a one-cell room inside).
  EXPECT_EQ(scene.stats.components, 2u);
  EXPECT_EQ(scene.stats.holes, 6u);
  for (size_t r = 0; r < rows.size(); ++r) {
    for (size_t c = 0; c < rows[r].size(); ++c) {
      const Point2 centre{static_cast<double>(c) + 0.5,
                          static_cast<double>(rows.size() - 1 - r) + 0.5};
      const Point2 off{centre.x - 0.2, centre.y + 0.1};
      EXPECT_EQ(Blocked(scene, off), rows[r][c] == '#') << "row " << r << " col " << c;
    }
  }
}

TEST(GridPolygons, OneCellCorridorStaysFree) {
  const GridScene scene = Polygons(Drawn({
      "#########",
      ".........",
      "#########",
  }));
  EXPECT_EQ(scene.obstacles.size(), 2u);
  for (double x = 0.05; x < 9; x += 0.1) {
    EXPECT_FALSE(Blocked(scene, {x, 1.5})) << x;
    EXPECT_FALSE(Blocked(scene, {x, 1.01})) << x;
    EXPECT_FALSE(Blocked(scene, {x, 1.99})) << x;
  }
}

TEST(GridPolygons, DiagonalCorridorIsClosedWhereItsCellsTouchOnlyAtCorners) {
  // The free cells of the anti-diagonal touch only at corners; the blocked
  // cells on both sides join there, so there is no zero-width passage.
  const GridScene scene = Polygons(Drawn({
      "##.",
      "#.#",
      ".##",
  }));
  EXPECT_EQ(scene.obstacles.size(), 1u);
  EXPECT_EQ(scene.stats.corner_joins, 2u);
  EXPECT_TRUE(Blocked(scene, {1, 1}));
  EXPECT_TRUE(Blocked(scene, {2, 2}));
  EXPECT_FALSE(Blocked(scene, {1.5, 1.5}));
}

TEST(GridPolygons, UnknownCellsAreFreeWhenTheRuleSaysSo) {
  const OccupancyGrid grid = Drawn({"??#", "?+."});
  GridPolygonOptions options;
  EXPECT_EQ(Polygons(grid, options).stats.blocked_cells, 4u);
  options.rule.unknown_is_blocked = false;
  EXPECT_EQ(Polygons(grid, options).stats.blocked_cells, 1u);
  options.rule.occupied_threshold = 50;
  EXPECT_EQ(Polygons(grid, options).stats.blocked_cells, 2u);
}

TEST(GridPolygons, PoseRotatesAndScalesTheRings) {
  const GridPose origin{10, -5, std::numbers::pi / 2};
  const GridScene scene = Polygons(Drawn({"#."}, 0.5, origin));
  ASSERT_EQ(scene.obstacles.size(), 1u);
  // Lattice (u, v) -> (10 - 0.5 v, -5 + 0.5 u).
  const std::vector<Point2> expected = {{10, -4.5}, {9.5, -4.5}, {9.5, -5}, {10, -5}};
  ASSERT_EQ(scene.obstacles[0].points.size(), expected.size());
  for (size_t i = 0; i < expected.size(); ++i) {
    EXPECT_NEAR(scene.obstacles[0].points[i].x, expected[i].x, 1e-12);
    EXPECT_NEAR(scene.obstacles[0].points[i].y, expected[i].y, 1e-12);
  }
  EXPECT_GT(SignedArea(scene.obstacles[0]), 0);
  EXPECT_GT(SignedArea(scene.workspace), 0);
  EXPECT_NEAR(scene.workspace.points[2].x, 9.5, 1e-12);
  EXPECT_NEAR(scene.workspace.points[2].y, -4, 1e-12);
}

TEST(GridPolygons, SimplificationOfAStaircaseOnlyGrowsIt) {
  std::vector<std::string> rows;
  for (int r = 0; r < 12; ++r) {
    std::string line(12, '.');
    for (int c = 0; c <= r; ++c) line[static_cast<size_t>(c)] = '#';
    rows.push_back(line);
  }
  // A binary resolution keeps world coordinates exact, so that the exact
  // vertices on the chords classify as on them.
  const OccupancyGrid grid = Drawn(rows, 0.125);
  const GridScene exact = Polygons(grid);
  GridPolygonOptions options;
  options.simplify_tolerance = 0.125;  // One cell.
  const GridScene simple = Polygons(grid, options);
  ASSERT_EQ(simple.obstacles.size(), 1u);
  EXPECT_EQ(simple.stats.edges_exact, exact.stats.edges);
  // The 11 steps become one chord: bottom, right side, chord, top cell, left.
  EXPECT_EQ(exact.stats.edges, 26u);
  EXPECT_EQ(simple.stats.edges, 5u);
  // Contains the exact ring; loses at most the tolerance band.
  for (const Point2 p : exact.obstacles[0].points) {
    EXPECT_NE(ClassifyPoint(simple.obstacles[0], p), RingSide::kOutside);
  }
  EXPECT_GT(simple.stats.free_area_lost, 0);
  EXPECT_NEAR(simple.stats.free_area_lost,
              SignedArea(simple.obstacles[0]) - SignedArea(exact.obstacles[0]), 1e-12);
  // Half a cell is too little for a 45-degree staircase (its inner corners
  // are 0.71 cells from the line through its outer ones).
  options.simplify_tolerance = 0.0625;
  EXPECT_EQ(Polygons(grid, options).stats.edges, exact.stats.edges);
}

TEST(GridPolygons, SimplificationNeverCutsIntoANeighbour) {
  // A staircase with an island one cell off its free side: chords that
  // would cross the island are refused.
  const std::vector<std::string> rows = {
      "#.......", "##......", "###..#..", "####....", "#####...", "######..",
  };
  GridPolygonOptions options;
  options.simplify_tolerance = 3;
  const OccupancyGrid grid = Drawn(rows);
  const GridScene scene = Polygons(grid, options);
  ASSERT_EQ(scene.obstacles.size(), 2u);
  testing_map::RawGrid raw;
  raw.width = 8;
  raw.height = 6;
  for (size_t r = 0; r < rows.size(); ++r) {
    for (const char ch : rows[rows.size() - 1 - r]) raw.blocked.push_back(ch == '#');
  }
  std::vector<std::vector<testing_map::LPoint>> lattice;
  for (const Polygon2& o : scene.obstacles) {
    lattice.emplace_back();
    for (const Point2 p : o.points) lattice.back().push_back({p.x, p.y});
  }
  std::vector<std::vector<testing_map::IPoint>> fixed;
  ASSERT_TRUE(testing_map::ToFixed(lattice, 24, &fixed));
  EXPECT_EQ(testing_map::CheckSimple(fixed), "");
  const testing_map::RingLocator locator(lattice, 1e-9);
  EXPECT_EQ(testing_map::CheckComponents(raw, testing_map::CountGrid(raw), locator), "");
}

TEST(GridPolygons, ResultBuildsAScene) {
  const GridScene scene = Polygons(Drawn({"#..#", ".##.", "#..#"}));
  const Scene built = Scene::Build(scene.workspace, scene.obstacles, {});
  EXPECT_EQ(built.num_edges(), 4 + scene.stats.edges);
}

TEST(GridPolygons, TooManyEdgesIsResourceExhaustedNamingTheLimit) {
  const OccupancyGrid grid = Drawn({"#.#.#", ".....", "#.#.#"});  // 6 squares, 24 edges.
  GridPolygonOptions options;
  options.max_edges = 24;
  EXPECT_TRUE(GridToPolygons(grid, options).ok());
  options.max_edges = 23;
  absl::StatusOr<GridScene> scene = GridToPolygons(grid, options);
  ASSERT_FALSE(scene.ok());
  EXPECT_EQ(scene.status().code(), absl::StatusCode::kResourceExhausted);
  EXPECT_TRUE(
      absl::StartsWith(scene.status().message(), "grid: its polygons have 24 edges"))
      << scene.status();
  EXPECT_TRUE(absl::StrContains(scene.status().message(), "max_edges = 23"))
      << scene.status();
  options.simplify_tolerance = 0.5;  // Squares stay squares.
  scene = GridToPolygons(grid, options);
  ASSERT_FALSE(scene.ok());
  EXPECT_EQ(scene.status().code(), absl::StatusCode::kResourceExhausted);
  EXPECT_TRUE(absl::StrContains(scene.status().message(), "after simplification"));
}

TEST(GridPolygons, BadOptionsNameTheOption) {
  const OccupancyGrid grid = Drawn({"#."});
  struct Bad {
    GridPolygonOptions options;
    std::string prefix;
  };
  std::vector<Bad> cases;
  cases.push_back({{}, "options.simplify_tolerance: "});
  cases.back().options.simplify_tolerance = -1;
  cases.push_back({{}, "options.simplify_tolerance: "});
  cases.back().options.simplify_tolerance = std::nan("");
  cases.push_back({{}, "options.corner_join: "});
  cases.back().options.corner_join = 0;
  cases.push_back({{}, "options.corner_join: "});
  cases.back().options.corner_join = 0.5;
  cases.push_back({{}, "options.corner_join: "});
  cases.back().options.corner_join = 1e-9;
  cases.push_back({{}, "options.rule.occupied_threshold: "});
  cases.back().options.rule.occupied_threshold = 0;
  cases.push_back({{}, "options.rule.occupied_threshold: "});
  cases.back().options.rule.occupied_threshold = 101;
  for (const Bad& bad : cases) {
    const absl::StatusOr<GridScene> scene = GridToPolygons(grid, bad.options);
    ASSERT_FALSE(scene.ok()) << bad.prefix;
    EXPECT_EQ(scene.status().code(), absl::StatusCode::kInvalidArgument);
    EXPECT_TRUE(absl::StartsWith(scene.status().message(), bad.prefix)) << scene.status();
  }
}

}  // namespace
}  // namespace parapath
