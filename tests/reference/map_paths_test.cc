// Paths planned on imported occupancy grids never touch a cell that is not
// free. Many seeded random grids (random_grids.h) are imported and planned on
// through the CLI's embedded map backend (the same conversion as the server's
// ImportMap and plan by id), SHORTEST alone and with allow_chain, and every
// returned path is sampled densely and checked against the raw cells by
// grid_path_check.h, which shares no code with the import.

#include <cmath>
#include <cstdio>
#include <random>
#include <string>
#include <vector>

#include "absl/strings/str_cat.h"
#include "client/cli/map_backend.h"
#include "gtest/gtest.h"
#include "parapath/v1/map.pb.h"
#include "parapath/v1/plan.pb.h"
#include "tests/reference/grid_path_check.h"
#include "tests/reference/random_grids.h"

namespace parapath {
namespace {

using reference::CheckGridPath;
using reference::GridPathReport;
using reference::Leg;
using reference::RandomGrid;
using reference::RawGrid;

constexpr int kGrids = 240;
constexpr int kMaxSide = 80;
constexpr int kQueriesPerGrid = 4;

v1::ImportMapRequest RequestOf(const RandomGrid& random) {
  const RawGrid& g = random.grid;
  v1::ImportMapRequest request;
  v1::OccupancyGrid* grid = request.mutable_grid();
  grid->set_width(g.width);
  grid->set_height(g.height);
  grid->set_resolution(g.resolution);
  grid->mutable_origin()->set_x(g.origin_x);
  grid->mutable_origin()->set_y(g.origin_y);
  grid->mutable_origin()->set_yaw(g.yaw);
  grid->set_data(
      std::string(reinterpret_cast<const char*>(g.cells.data()), g.cells.size()));
  request.mutable_options()->set_occupied_threshold(
      static_cast<uint32_t>(g.occupied_threshold));
  request.mutable_options()->set_allow_unknown(g.unknown_is_free);
  request.mutable_options()->set_simplify_tolerance(random.simplify);
  return request;
}

// The world point at lattice (u, v), by this test's own transform.
v1::Point2 LatticePoint(const RawGrid& g, double u, double v) {
  const double c = std::cos(g.yaw);
  const double s = std::sin(g.yaw);
  v1::Point2 p;
  p.set_x(g.origin_x + g.resolution * (c * u - s * v));
  p.set_y(g.origin_y + g.resolution * (s * u + c * v));
  return p;
}

std::vector<Leg> LegsOf(const v1::Path& path) {
  std::vector<Leg> legs;
  if (path.segments_size() == 0) {
    legs.push_back({path.start().x(), path.start().y(), path.control().x(),
                    path.control().y(), path.goal().x(), path.goal().y()});
  }
  for (const v1::PathSegment& s : path.segments()) {
    legs.push_back({s.start().x(), s.start().y(), s.control().x(), s.control().y(),
                    s.goal().x(), s.goal().y()});
  }
  return legs;
}

TEST(GridPathCheck, FlagsASegmentThroughABlockedCellOfARotatedGrid) {
  RawGrid g;
  g.width = 5;
  g.height = 3;
  g.resolution = 0.5;
  g.origin_x = 2.0;
  g.origin_y = -1.0;
  g.yaw = 0.7;
  g.cells.assign(15, 0);
  g.cells[1 * 5 + 2] = 100;  // Row 1, col 2: the middle.
  const v1::Point2 a = LatticePoint(g, 0.5, 1.5);
  const v1::Point2 b = LatticePoint(g, 4.5, 1.5);
  const v1::Point2 m = LatticePoint(g, 2.5, 1.5);
  const Leg through{a.x(), a.y(), m.x(), m.y(), b.x(), b.y()};
  GridPathReport report = CheckGridPath(g, {through});
  EXPECT_TRUE(report.touches);
  EXPECT_EQ(report.touch_row, 1);
  EXPECT_EQ(report.touch_col, 2);
  // Row 0 is free all along: a segment along it touches nothing.
  const v1::Point2 c = LatticePoint(g, 0.5, 0.5);
  const v1::Point2 d = LatticePoint(g, 4.5, 0.5);
  const v1::Point2 e = LatticePoint(g, 2.5, 0.5);
  report = CheckGridPath(g, {{c.x(), c.y(), e.x(), e.y(), d.x(), d.y()}});
  EXPECT_FALSE(report.touches);
  EXPECT_NEAR(report.min_distance, 0.5 * g.resolution, 1e-12);
  // Touching the blocked cell's corner counts.
  const v1::Point2 corner = LatticePoint(g, 2.0, 1.0);
  const v1::Point2 f = LatticePoint(g, 1.0, 0.0);
  report = CheckGridPath(g, {{f.x(), f.y(), f.x(), f.y(), corner.x(), corner.y()}});
  EXPECT_TRUE(report.touches);
}

TEST(MapPaths, NoPathOnRandomGridsTouchesACellThatIsNotFree) {
  std::unique_ptr<cli::MapBackend> backend = cli::MakeEmbeddedMapBackend(2);
  struct Counts {
    int found = 0, chain = 0, none = 0, refused = 0, touching = 0, connected = 0,
        connected_unanswered = 0;
  };
  Counts single;
  Counts chained;
  int grids = 0;
  double least_gap_cells = HUGE_VAL;
  for (uint64_t seed = 1; seed <= kGrids; ++seed) {
    const RandomGrid random = reference::MakeRandomGrid(seed, kMaxSide);
    const RawGrid& g = random.grid;
    SCOPED_TRACE(absl::StrCat("seed ", seed, " (", random.kind, ", ", g.width, " x ",
                              g.height, ", yaw ", g.yaw, ", simplify ", random.simplify,
                              ")"));
    std::vector<std::pair<int64_t, int64_t>> free_cells;
    for (uint32_t r = 0; r < g.height; ++r) {
      for (uint32_t c = 0; c < g.width; ++c) {
        if (g.Free(r, c)) free_cells.emplace_back(r, c);
      }
    }
    if (free_cells.size() < 2 || free_cells.size() == g.cells.size()) continue;
    absl::StatusOr<v1::ImportMapResponse> imported =
        backend->ImportMap(RequestOf(random));
    ASSERT_TRUE(imported.ok()) << imported.status();
    ++grids;
    std::mt19937_64 rng(seed);
    std::uniform_int_distribution<size_t> pick(0, free_cells.size() - 1);
    std::uniform_real_distribution<double> offset(0.15, 0.85);
    for (int q = 0; q < kQueriesPerGrid; ++q) {
      const auto [ra, ca] = free_cells[pick(rng)];
      const auto [rb, cb] = free_cells[pick(rng)];
      if (ra == rb && ca == cb) continue;
      v1::PlanPathRequest request;
      request.set_scene_id(imported->scene_id());
      *request.mutable_start() = LatticePoint(g, ca + offset(rng), ra + offset(rng));
      *request.mutable_goal() = LatticePoint(g, cb + offset(rng), rb + offset(rng));
      const bool connected =
          random.simplify == 0.0 && reference::FreeConnected(g, ra, ca, rb, cb);
      for (const bool allow_chain : {false, true}) {
        Counts& counts = allow_chain ? chained : single;
        request.mutable_options()->set_allow_chain(allow_chain);
        absl::StatusOr<v1::PlanPathResponse> response = backend->Plan(request);
        if (connected) ++counts.connected;
        if (!response.ok()) {
          // Start or goal inside a grown obstacle: a refusal, not a path.
          // Anything else is a failure.
          EXPECT_EQ(response.status().code(), absl::StatusCode::kInvalidArgument)
              << response.status();
          // Only simplification grows obstacles into free cells; on the
          // exact polygons a point of a free cell 0.15 cells inside it is
          // always accepted.
          EXPECT_GT(random.simplify, 0.0) << response.status();
          ++counts.refused;
          if (connected) ++counts.connected_unanswered;
          continue;
        }
        if (response->status() == v1::PLAN_STATUS_NO_PARABOLIC_PATH) {
          ++counts.none;
          if (connected) {
            ++counts.connected_unanswered;
            if (allow_chain) {
              std::printf(
                  "unanswered, connected: seed %llu (%s) query %d, (%.17g, %.17g) "
                  "to (%.17g, %.17g)\n",
                  static_cast<unsigned long long>(seed), random.kind.c_str(), q,
                  request.start().x(), request.start().y(), request.goal().x(),
                  request.goal().y());
            }
          }
          continue;
        }
        ASSERT_TRUE(response->status() == v1::PLAN_STATUS_FOUND ||
                    response->status() == v1::PLAN_STATUS_FOUND_CHAIN);
        ++(response->status() == v1::PLAN_STATUS_FOUND ? counts.found : counts.chain);
        const GridPathReport report = CheckGridPath(g, LegsOf(response->path()));
        least_gap_cells = std::min(least_gap_cells, report.min_distance / g.resolution);
        if (report.touches) {
          ++counts.touching;
          ADD_FAILURE() << "path touches cell (row " << report.touch_row << ", col "
                        << report.touch_col << ") at (" << report.touch_x << ", "
                        << report.touch_y << "), allow_chain " << allow_chain;
        }
      }
    }
  }
  for (const auto& [name, c] :
       {std::pair{"SHORTEST", single}, std::pair{"SHORTEST + allow_chain", chained}}) {
    std::printf(
        "%s on %d grids: FOUND %d, FOUND_CHAIN %d, NO_PARABOLIC_PATH %d, refused %d; "
        "touching %d; 4-connected queries (no simplification) %d, of them unanswered "
        "%d\n",
        name, grids, c.found, c.chain, c.none, c.refused, c.touching, c.connected,
        c.connected_unanswered);
  }
  std::printf("least gap between a path sample and a non-free cell: %.4g cells\n",
              least_gap_cells);
  EXPECT_EQ(single.touching + chained.touching, 0);
  EXPECT_GE(grids, 200);
  // Not vacuous: both kinds of answer occur.
  EXPECT_GT(single.found, 0);
  EXPECT_GT(chained.chain, 0);
  // A chain is tried exactly when no single parabola fits.
  EXPECT_EQ(chained.found, single.found);
  // Every query whose cells are joined through free cells (exact polygons)
  // is answered once chains are allowed.
  EXPECT_EQ(chained.connected_unanswered, 0);
}

}  // namespace
}  // namespace parapath
