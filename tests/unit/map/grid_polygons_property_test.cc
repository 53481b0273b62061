// Property test of core/map/grid_polygons.h on many seeded random grids
// (blobs, noise, diagonal touches, rooms with islands, nested rooms), each
// checked by the independent checker of grid_checker.h against the raw cells:
// coverage of every non-free cell, free space kept beyond the stated
// distance, simple rings apart from slits, one ring per component, and a
// scene that ValidateScene accepts and Scene::Build builds.

#include <cmath>
#include <cstdint>
#include <numbers>
#include <random>
#include <string>
#include <vector>

#include "absl/strings/match.h"
#include "absl/strings/str_cat.h"
#include "core/map/grid_polygons.h"
#include "core/map/occupancy_grid.h"
#include "core/scene.h"
#include "core/scene_validation.h"
#include "gtest/gtest.h"
#include "tests/unit/map/grid_checker.h"

namespace parapath {
namespace {

using testing_map::CheckComponents;
using testing_map::CheckCoverage;
using testing_map::CheckSimple;
using testing_map::CountGrid;
using testing_map::GridCounts;
using testing_map::IPoint;
using testing_map::LPoint;
using testing_map::RawGrid;
using testing_map::RingLocator;
using testing_map::ToFixed;
using testing_map::WorldToLatticeRef;

constexpr int kCases = 400;

struct Case {
  uint32_t width = 1;
  uint32_t height = 1;
  std::vector<int8_t> cells;
  GridPose origin;
  double resolution = 1;
  bool exact_pose = true;  // The lattice maps to world coordinates exactly.
  CellRule rule;
  double corner_join = 0.05;
};

// A random occupancy value that `rule` blocks (or not).
int8_t Value(std::mt19937_64& rng, bool blocked, const CellRule& rule) {
  std::uniform_int_distribution<int> pick(0, 9);
  if (blocked) {
    if (rule.unknown_is_blocked && pick(rng) < 3) return kUnknownCell;
    return static_cast<int8_t>(
        std::uniform_int_distribution<int>(rule.occupied_threshold, 100)(rng));
  }
  if (!rule.unknown_is_blocked && pick(rng) < 3) return kUnknownCell;
  if (rule.occupied_threshold == 1) return 0;
  return static_cast<int8_t>(
      std::uniform_int_distribution<int>(0, rule.occupied_threshold - 1)(rng));
}

Case MakeCase(uint64_t seed) {
  std::mt19937_64 rng(seed);
  auto uniform = [&rng](double a, double b) {
    return std::uniform_real_distribution<double>(a, b)(rng);
  };
  auto integer = [&rng](int a, int b) {
    return std::uniform_int_distribution<int>(a, b)(rng);
  };
  Case c;
  c.width = static_cast<uint32_t>(integer(1, 60));
  c.height = static_cast<uint32_t>(integer(1, 60));
  c.rule.occupied_threshold = integer(0, 3) == 0 ? integer(1, 100) : 65;
  c.rule.unknown_is_blocked = integer(0, 3) != 0;
  c.corner_join = integer(0, 1) == 0 ? 0.05 : uniform(0.001, 0.49);
  switch (integer(0, 2)) {
    case 0:
      break;  // Unit cells at the origin.
    case 1:
      c.resolution = std::ldexp(1.0, integer(-4, 2));
      break;
    default:
      c.resolution = uniform(0.01, 0.2);
      c.origin = {
          uniform(-50, 50), uniform(-50, 50),
          integer(0, 1) == 0 ? uniform(-std::numbers::pi, std::numbers::pi) : 0.0};
      c.exact_pose = false;
      break;
  }
  const int w = static_cast<int>(c.width);
  const int h = static_cast<int>(c.height);
  std::vector<uint8_t> blocked(static_cast<size_t>(w) * h, 0);
  auto set = [&](int r, int col, bool b) {
    if (r >= 0 && col >= 0 && r < h && col < w)
      blocked[static_cast<size_t>(r) * w + col] = b;
  };
  const int kind = integer(0, 4);
  if (kind == 0) {
    // Noise.
    const double p = uniform(0.05, 0.7);
    for (auto& b : blocked) b = uniform(0, 1) < p;
  } else if (kind == 1) {
    // Blobs: rectangles and discs, some of them carved free again.
    const int n = integer(1, 12);
    for (int k = 0; k < n; ++k) {
      const bool carve = integer(0, 3) == 0;
      const int r0 = integer(0, h - 1);
      const int c0 = integer(0, w - 1);
      const int rad = integer(0, 8);
      const bool disc = integer(0, 1) == 0;
      for (int r = r0 - rad; r <= r0 + rad; ++r) {
        for (int col = c0 - rad; col <= c0 + rad; ++col) {
          if (!disc || (r - r0) * (r - r0) + (col - c0) * (col - c0) <= rad * rad) {
            set(r, col, !carve);
          }
        }
      }
    }
  } else if (kind == 2) {
    // Diagonal touches: checkerboard patches and diagonal lines.
    const int n = integer(1, 8);
    for (int k = 0; k < n; ++k) {
      const int r0 = integer(0, h - 1);
      const int c0 = integer(0, w - 1);
      const int size = integer(1, 12);
      if (integer(0, 1) == 0) {
        for (int r = r0; r < r0 + size; ++r) {
          for (int col = c0; col < c0 + size; ++col) set(r, col, ((r + col) & 1) == 0);
        }
      } else {
        const int dir = integer(0, 1) == 0 ? 1 : -1;
        for (int t = 0; t < size * 2; ++t) set(r0 + t, c0 + dir * t, true);
      }
    }
  } else {
    // Rooms: walls round free rooms, islands inside, rooms in rooms, some
    // with one-cell corridors between them.
    if (kind == 4) {
      for (auto& b : blocked) b = 1;  // Everything unknown/occupied around.
    }
    const int n = integer(1, 6);
    for (int k = 0; k < n; ++k) {
      const int r0 = integer(0, h - 1);
      const int c0 = integer(0, w - 1);
      const int rh = integer(3, 20);
      const int rw = integer(3, 20);
      const int wall = integer(1, 2);
      for (int r = r0; r < r0 + rh; ++r) {
        for (int col = c0; col < c0 + rw; ++col) {
          const bool edge = r < r0 + wall || r >= r0 + rh - wall || col < c0 + wall ||
                            col >= c0 + rw - wall;
          set(r, col, edge);
        }
      }
      const int islands = integer(0, 3);
      for (int i = 0; i < islands; ++i) {
        set(integer(r0 + wall + 1, r0 + rh - wall - 2),
            integer(c0 + wall + 1, c0 + rw - wall - 2), true);
      }
      if (integer(0, 2) == 0) {
        // A door, or a diagonal gap the corner join closes.
        set(r0 + rh / 2, c0, false);
        if (wall == 1 && integer(0, 1) == 0) {
          set(r0, c0 + rw / 2, false);
          set(r0 + 1, c0 + rw / 2 + 1, false);
        }
      }
    }
  }
  c.cells.resize(blocked.size());
  for (size_t i = 0; i < blocked.size(); ++i)
    c.cells[i] = Value(rng, blocked[i] != 0, c.rule);
  return c;
}

RawGrid Raw(const Case& c) {
  RawGrid raw;
  raw.width = c.width;
  raw.height = c.height;
  raw.blocked.resize(c.cells.size());
  for (size_t i = 0; i < c.cells.size(); ++i) {
    const int8_t v = c.cells[i];
    raw.blocked[i] =
        (v < 0 ? c.rule.unknown_is_blocked : v >= c.rule.occupied_threshold) ? 1 : 0;
  }
  return raw;
}

std::vector<std::vector<LPoint>> ToLattice(const GridScene& scene, const Case& c) {
  std::vector<std::vector<LPoint>> rings;
  for (const Polygon2& polygon : scene.obstacles) {
    rings.emplace_back();
    for (const Point2 p : polygon.points) {
      rings.back().push_back(
          WorldToLatticeRef(p, c.origin.x, c.origin.y, c.origin.yaw, c.resolution));
    }
  }
  return rings;
}

TEST(GridPolygonsProperty, RandomGridsPassTheIndependentChecks) {
  const std::vector<double> tolerances = {0.0, 0.3, 0.5, 1.0, 2.5};  // Cells.
  size_t checked = 0;
  size_t edges_exact = 0;
  std::vector<size_t> edges_at(tolerances.size(), 0);
  std::vector<double> lost_cells_at(tolerances.size(), 0);  // Free area lost, in cells.
  size_t free_cells = 0;
  for (int k = 0; k < kCases; ++k) {
    const uint64_t seed = 0x9e3779b97f4a7c15ULL * static_cast<uint64_t>(k + 1);
    const Case c = MakeCase(seed);
    SCOPED_TRACE(absl::StrCat("case ", k, " seed ", seed, ": ", c.width, " x ", c.height,
                              ", resolution ", c.resolution, ", yaw ", c.origin.yaw,
                              ", corner_join ", c.corner_join));
    absl::StatusOr<OccupancyGrid> grid =
        OccupancyGrid::Create(c.width, c.height, c.resolution, c.origin, c.cells);
    ASSERT_TRUE(grid.ok()) << grid.status();
    const RawGrid raw = Raw(c);
    const GridCounts counts = CountGrid(raw);
    std::vector<std::vector<LPoint>> exact_rings;
    for (size_t t = 0; t < tolerances.size(); ++t) {
      SCOPED_TRACE(absl::StrCat("simplify_tolerance ", tolerances[t], " cells"));
      GridPolygonOptions options;
      options.rule = c.rule;
      options.corner_join = c.corner_join;
      options.simplify_tolerance = tolerances[t] * c.resolution;
      absl::StatusOr<GridScene> scene = GridToPolygons(*grid, options);
      ASSERT_TRUE(scene.ok()) << scene.status();
      // (d) a valid scene.
      ASSERT_TRUE(ValidateScene(scene->workspace, scene->obstacles, {}).ok());
      const Scene built = Scene::Build(scene->workspace, scene->obstacles, {});
      EXPECT_EQ(built.num_edges(), 4 + scene->stats.edges);
      EXPECT_GT(SignedArea(scene->workspace), 0);
      for (const Polygon2& o : scene->obstacles) EXPECT_GT(SignedArea(o), 0);

      EXPECT_EQ(scene->stats.components, counts.components);
      EXPECT_EQ(scene->stats.holes, counts.holes);
      EXPECT_EQ(scene->stats.corner_joins, counts.corner_joins);
      EXPECT_EQ(
          scene->stats.blocked_cells,
          static_cast<size_t>(std::count(raw.blocked.begin(), raw.blocked.end(), 1)));
      EXPECT_LE(scene->stats.edges, scene->stats.edges_exact);

      const std::vector<std::vector<LPoint>> rings = ToLattice(*scene, c);
      const RingLocator locator(rings, 1e-9);
      // (a), (b): the free distance is the corner join (exact), plus the
      // tolerance (simplified).
      const double free_distance = c.corner_join + tolerances[t];
      EXPECT_EQ(CheckCoverage(raw, locator, free_distance), "");
      EXPECT_EQ(CheckComponents(raw, counts, locator), "");
      // (c) exactly, where the pose keeps the lattice exact.
      if (c.exact_pose) {
        std::vector<std::vector<IPoint>> fixed;
        ASSERT_TRUE(ToFixed(rings, 24, &fixed));
        EXPECT_EQ(CheckSimple(fixed), "");
      }
      if (t == 0) {
        exact_rings = rings;
        edges_exact += scene->stats.edges_exact;
        // The corner joins are the only free area taken: c^2 cells each.
        const double c2 = c.corner_join * c.corner_join;
        EXPECT_NEAR(
            scene->stats.free_area_lost,
            static_cast<double>(counts.corner_joins) * c2 * c.resolution * c.resolution,
            static_cast<double>(counts.corner_joins) * 3e-6 * c.resolution *
                    c.resolution +
                1e-9);
        EXPECT_EQ(scene->stats.edges, scene->stats.edges_exact);
      } else {
        // The simplified obstacles contain the exact ones: every exact vertex
        // is inside or on one of them.
        for (const auto& ring : exact_rings) {
          for (const LPoint& p : ring) {
            ASSERT_NE(locator.LocateAny(p), testing_map::Where::kOut)
                << "exact vertex (" << p.u << ", " << p.v << ") is outside";
          }
        }
      }
      edges_at[t] += scene->stats.edges;
      lost_cells_at[t] += scene->stats.free_area_lost / (c.resolution * c.resolution);
      if (t == 0) free_cells += scene->stats.cells - scene->stats.blocked_cells;
      ++checked;
    }
  }
  std::string summary =
      absl::StrCat(checked, " scenes from ", kCases, " grids (", free_cells,
                   " free cells); edges exact ", edges_exact, " (corner joins take ",
                   absl::SixDigits(lost_cells_at[0]), " cells)");
  for (size_t t = 1; t < tolerances.size(); ++t) {
    absl::StrAppend(&summary, "; at ", tolerances[t], " cells ", edges_at[t], " edges, ",
                    absl::SixDigits(lost_cells_at[t]), " free cells lost");
  }
  std::printf("%s\n", summary.c_str());
}

// The checker itself can fail: it catches an uncovered cell, free space
// taken far from any non-free cell, a crossing, and a ring shared by two
// components.
TEST(GridPolygonsProperty, CheckerRejectsBrokenPolygons) {
  RawGrid raw;
  raw.width = 5;
  raw.height = 3;
  raw.blocked = {1, 0, 0, 0, 1,  //
                 0, 0, 0, 0, 0,  //
                 0, 0, 0, 0, 0};
  const std::vector<LPoint> left = {{0, 0}, {1, 0}, {1, 1}, {0, 1}};
  const std::vector<LPoint> right = {{4, 0}, {5, 0}, {5, 1}, {4, 1}};
  const GridCounts counts = CountGrid(raw);
  {
    const std::vector<std::vector<LPoint>> rings = {left, right};
    const RingLocator locator(rings, 1e-9);
    EXPECT_EQ(CheckCoverage(raw, locator, 0.05), "");
    EXPECT_EQ(CheckComponents(raw, counts, locator), "");
  }
  {
    const std::vector<std::vector<LPoint>> rings = {left};
    const RingLocator locator(rings, 1e-9);
    EXPECT_TRUE(absl::StartsWith(CheckCoverage(raw, locator, 0.05), "(a)"));
    EXPECT_NE(CheckComponents(raw, counts, locator), "");
  }
  {
    // A ring a hair smaller than its cell.
    const std::vector<std::vector<LPoint>> rings = {
        {{0, 0}, {1 - 1e-5, 0}, {1 - 1e-5, 1}, {0, 1}}, right};
    const RingLocator locator(rings, 1e-9);
    EXPECT_TRUE(absl::StartsWith(CheckCoverage(raw, locator, 0.05), "(a)"));
  }
  {
    // One ring over both cells takes the free cells between them.
    const std::vector<std::vector<LPoint>> rings = {{{0, 0}, {5, 0}, {5, 1}, {0, 1}}};
    const RingLocator locator(rings, 1e-9);
    EXPECT_TRUE(absl::StartsWith(CheckCoverage(raw, locator, 0.05), "(b)"));
    EXPECT_NE(CheckComponents(raw, counts, locator), "");
    // Unless the free distance allows it.
    EXPECT_EQ(CheckCoverage(raw, locator, 3.5), "");
  }
  {
    // A bow tie crosses itself; a slit (one segment twice, reversed) does not.
    const std::vector<std::vector<IPoint>> bow = {{{0, 0}, {4, 4}, {4, 0}, {0, 4}}};
    EXPECT_NE(CheckSimple(bow), "");
    const std::vector<std::vector<IPoint>> slit = {{{0, 0},
                                                    {8, 0},
                                                    {8, 8},
                                                    {5, 8},
                                                    {5, 6},
                                                    {6, 6},
                                                    {6, 2},
                                                    {2, 2},
                                                    {2, 6},
                                                    {5, 6},
                                                    {5, 8},
                                                    {0, 8}}};
    EXPECT_EQ(CheckSimple(slit), "");
    const std::vector<std::vector<IPoint>> touching = {{{0, 0}, {2, 0}, {2, 2}, {0, 2}},
                                                       {{2, 2}, {3, 2}, {3, 3}}};
    EXPECT_NE(CheckSimple(touching), "");
  }
}

}  // namespace
}  // namespace parapath
