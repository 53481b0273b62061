// For tests and benchmarks: big synthetic scenes (tens of thousands to a
// million edges) and fixed-seed queries on them.
//
//  - Warehouse: a grid of rectangular shelves with aisles, some aisle
//    crossings closed by short walls so that routes detour (maze-like).
//  - Blobs: many small digitized discs, each a staircase polygon along cell
//    edges, like the obstacles of an occupancy-grid import.
//  - LocalAndFar: a fixed local room around the same queries (an S-bend that no
//    single parabola passes, and a box that a single parabola goes around),
//    plus `far_edges` edges of small squares far away; a local query's path
//    needs only the room, whatever the size of the scene.
//
// Every scene passes ValidateScene; every query passes ValidateEndpoint with
// radius 0 (the generators check it). Draws use std::mt19937 mapped to
// doubles here, so a seed gives the same scene with any standard library.

#ifndef PARAPATH_TESTS_BIG_SCENES_H_
#define PARAPATH_TESTS_BIG_SCENES_H_

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <random>
#include <vector>

#include "core/geometry.h"
#include "core/scene.h"
#include "core/scene_validation.h"

namespace parapath::big_scenes {

class Rng {
 public:
  explicit Rng(uint32_t seed) : gen_(seed) {}
  // In [lo, hi).
  double Uniform(double lo, double hi) {
    return lo + (hi - lo) * (static_cast<double>(gen_()) / 4294967296.0);
  }
  // In [lo, hi].
  int UniformInt(int lo, int hi) {
    return lo + static_cast<int>(gen_() % static_cast<uint32_t>(hi - lo + 1));
  }

 private:
  std::mt19937 gen_;
};

struct Query {
  Point2 start;
  Point2 goal;
};

inline Polygon2 Rect(double x0, double y0, double x1, double y1) {
  return Polygon2{{{x0, y0}, {x1, y0}, {x1, y1}, {x0, y1}}};
}

// rows x cols shelves of 2 x 1 at a pitch of 3 x 2 (aisles 1 wide), in a
// workspace with a border of 1. Each gap between two neighbouring shelves of a
// row is closed by a wall with probability `closed` (then a robot must go
// around the row). About 4 rows cols edges.
inline Scene Warehouse(int rows, int cols, uint32_t seed, double closed = 0.15) {
  Rng rng(seed);
  std::vector<Polygon2> shelves;
  std::vector<Polyline2> walls;
  const double w = 3.0 * cols + 1.0;
  const double h = 2.0 * rows + 1.0;
  for (int j = 0; j < rows; ++j) {
    for (int i = 0; i < cols; ++i) {
      const double x = 1.0 + 3.0 * i;
      const double y = 1.0 + 2.0 * j;
      shelves.push_back(Rect(x, y, x + 2.0, y + 1.0));
      if (i + 1 < cols && rng.Uniform(0.0, 1.0) < closed) {
        walls.push_back(Polyline2{{{x + 2.5, y + 0.1}, {x + 2.5, y + 0.9}}});
      }
    }
  }
  return Scene::Build(Rect(0.0, 0.0, w, h), std::move(shelves), std::move(walls));
}

// A digitized disc of radius r cells (cell size `cell`) centred on the cell
// corner c: the cells whose centres lie within r, traced along cell edges
// counter-clockwise (a staircase polygon, collinear runs merged).
inline Polygon2 DigitizedDisc(Point2 c, int r, double cell) {
  std::vector<int> top;  // Column i (from -r) holds rows [-top, top).
  for (int i = -r; i < r; ++i) {
    const double xc = i + 0.5;
    const double hh = static_cast<double>(r) * r - xc * xc;
    top.push_back(hh <= 0.25 ? 0 : static_cast<int>(std::floor(std::sqrt(hh) + 0.5)));
  }
  // Trim empty columns at both ends.
  int first = 0;
  while (first < static_cast<int>(top.size()) && top[first] == 0) ++first;
  int last = static_cast<int>(top.size()) - 1;
  while (last > first && top[last] == 0) --last;
  std::vector<Point2> pts;
  auto at = [&](int i, int j) { return Point2{c.x + cell * i, c.y + cell * j}; };
  // Bottom, left to right: at column k the boundary runs at -top[k].
  for (int k = first; k <= last; ++k) {
    const int i = k - r;
    if (k == first) pts.push_back(at(i, -top[k]));
    if (k > first && top[k] != top[k - 1]) pts.push_back(at(i, -top[k]));
    if (k == last || top[k + 1] != top[k]) pts.push_back(at(i + 1, -top[k]));
  }
  // Top, right to left.
  for (int k = last; k >= first; --k) {
    const int i = k - r;
    if (k == last) pts.push_back(at(i + 1, top[k]));
    if (k < last && top[k] != top[k + 1]) pts.push_back(at(i + 1, top[k]));
    if (k == first || top[k - 1] != top[k]) pts.push_back(at(i, top[k]));
  }
  return Polygon2{std::move(pts)};
}

// n x n blobs (digitized discs of radius 3..8 cells of 0.05) on a jittered
// grid of pitch 20 cells: about 40 n^2 edges, in a 1 n x 1 n workspace.
inline Scene Blobs(int n, uint32_t seed) {
  Rng rng(seed);
  constexpr double kCell = 0.05;
  constexpr int kPitch = 20;
  std::vector<Polygon2> blobs;
  for (int j = 0; j < n; ++j) {
    for (int i = 0; i < n; ++i) {
      const int r = rng.UniformInt(3, 8);
      const int slack = kPitch / 2 - r - 1;
      const int ox = rng.UniformInt(-slack, slack);
      const int oy = rng.UniformInt(-slack, slack);
      const Point2 c{kCell * (kPitch * i + kPitch / 2 + ox),
                     kCell * (kPitch * j + kPitch / 2 + oy)};
      blobs.push_back(DigitizedDisc(c, r, kCell));
    }
  }
  const double side = kCell * kPitch * n;
  return Scene::Build(Rect(0.0, 0.0, side, side), std::move(blobs), {});
}

// The local room of LocalAndFar: walls around [-8, 8] x [-6, 6] with a door at
// the top, an S-bend (a wall up from the bottom at x = -1.5, one down from the
// top at x = 1.5) and a small box at (-4.5, -4).
inline constexpr Query kLocalChain{{-5.0, 0.0}, {5.0, 0.0}};        // Needs a chain.
inline constexpr Query kLocalParabola{{-6.5, -4.0}, {-2.5, -4.2}};  // One parabola.

// The room plus squares of side 1 at a pitch of 3 outside [-20, 20]^2 until
// the scene has at least `far_edges` more edges.
inline Scene LocalAndFar(size_t far_edges) {
  std::vector<Polygon2> obstacles;
  std::vector<Polyline2> walls;
  walls.push_back(Polyline2{
      {{1.0, 6.0}, {-8.0, 6.0}, {-8.0, -6.0}, {8.0, -6.0}, {8.0, 6.0}, {3.0, 6.0}}});
  walls.push_back(Polyline2{{{-1.5, -6.0}, {-1.5, 3.0}}});
  walls.push_back(Polyline2{{{1.5, 6.0}, {1.5, -3.0}}});
  obstacles.push_back(Rect(-4.7, -4.6, -4.3, -3.6));
  const size_t squares = (far_edges + 3) / 4;
  // Rings of squares around the room, growing outwards.
  int ring = 7;  // Square k of ring m sits at pitch 3 on the square of half side 3 m.
  size_t placed = 0;
  while (placed < squares) {
    for (int k = -ring; k < ring && placed < squares; ++k) {
      const int cells[4][2] = {{k, -ring}, {ring, k}, {-k, ring}, {-ring, -k}};
      for (const auto& cell : cells) {
        if (placed == squares) break;
        const double x = 3.0 * cell[0];
        const double y = 3.0 * cell[1];
        obstacles.push_back(Rect(x - 0.5, y - 0.5, x + 0.5, y + 0.5));
        ++placed;
      }
    }
    ++ring;
  }
  const double half = 3.0 * ring + 2.0;
  return Scene::Build(Rect(-half, -half, half, half), std::move(obstacles),
                      std::move(walls));
}

// `count` queries with both ends free (ValidateEndpoint with `radius`) drawn
// uniformly from the workspace's box, ends at least `min_length` and at most
// `max_length` apart.
inline std::vector<Query> RandomQueries(const Scene& scene, int count, uint32_t seed,
                                        double min_length, double radius = 0.0,
                                        double max_length = 1e300) {
  Rng rng(seed);
  double x0 = scene.workspace().points[0].x;
  double x1 = x0;
  double y0 = scene.workspace().points[0].y;
  double y1 = y0;
  for (const Point2& p : scene.workspace().points) {
    x0 = std::min(x0, p.x);
    x1 = std::max(x1, p.x);
    y0 = std::min(y0, p.y);
    y1 = std::max(y1, p.y);
  }
  auto free_point = [&]() {
    for (;;) {
      const Point2 p{rng.Uniform(x0, x1), rng.Uniform(y0, y1)};
      if (ValidateEndpoint(scene, p, "p", std::max(radius, 1e-3)).ok()) return p;
    }
  };
  std::vector<Query> out;
  while (static_cast<int>(out.size()) < count) {
    const Point2 s = free_point();
    const Point2 t = free_point();
    const double length = Norm(t - s);
    if (length >= min_length && length <= max_length) out.push_back({s, t});
  }
  return out;
}

}  // namespace parapath::big_scenes

#endif  // PARAPATH_TESTS_BIG_SCENES_H_
