// An independent checker of the polygons of an occupancy grid, for the tests.
//
// It shares no code with core/map: it works on the raw cells and the output
// rings only, with its own transform back to the lattice, its own even-odd
// point location, its own segment predicates and its own connected
// components. What it checks:
//  (a) every sample point of every non-free cell is inside an obstacle ring
//      or on its boundary;
//  (b) every sample point of a free cell farther than `free_distance` cells
//      from every non-free cell is outside every obstacle ring;
//  (c) the rings are simple apart from their slits (two copies of one
//      segment, reversed) and touch no other ring (exact, in fixed point,
//      for grids whose pose maps the lattice exactly);
//  and the counts: one ring per 8-connected component of non-free cells,
//  each component inside its own ring, holes = enclosed 4-connected free
//  regions, corner joins = 2 x 2 blocks with only a diagonal pair blocked.
//
// Test-only; not thread-safe (plain functions on values are).

#ifndef PARAPATH_TESTS_UNIT_MAP_GRID_CHECKER_H_
#define PARAPATH_TESTS_UNIT_MAP_GRID_CHECKER_H_

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <functional>
#include <map>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include "absl/strings/str_cat.h"
#include "core/geometry.h"

namespace parapath::testing_map {

struct LPoint {
  double u = 0;
  double v = 0;
};

// The raw grid as the checker sees it: row-major, row 0 at the bottom.
struct RawGrid {
  int64_t width = 0;
  int64_t height = 0;
  std::vector<uint8_t> blocked;  // 1 = not free.
  [[nodiscard]] bool At(int64_t row, int64_t col) const {
    if (row < 0 || col < 0 || row >= height || col >= width) return false;
    return blocked[static_cast<size_t>(row * width + col)] != 0;
  }
};

// World to lattice by the map_server pose, written out here on its own.
inline LPoint WorldToLatticeRef(Point2 w, double ox, double oy, double yaw, double res) {
  const double dx = w.x - ox;
  const double dy = w.y - oy;
  const double c = std::cos(yaw);
  const double s = std::sin(yaw);
  return {(c * dx + s * dy) / res, (-s * dx + c * dy) / res};
}

enum class Where { kIn, kOut, kOn };

// Even-odd point location against a set of rings, with an edge list per
// unit band of v so that a query looks at few edges.
class RingLocator {
 public:
  RingLocator(const std::vector<std::vector<LPoint>>& rings, double eps)
      : rings_(rings), eps_(eps) {
    double vmin = 0;
    double vmax = 1;
    for (const auto& r : rings_) {
      for (const LPoint& p : r) {
        vmin = std::min(vmin, p.v);
        vmax = std::max(vmax, p.v);
      }
    }
    band0_ = static_cast<int64_t>(std::floor(vmin - 1));
    const auto bands = static_cast<size_t>(std::floor(vmax + 1) - band0_ + 1);
    bands_.resize(rings_.size());
    boxes_.resize(rings_.size());
    for (size_t r = 0; r < rings_.size(); ++r) {
      bands_[r].assign(bands, {});
      std::array<double, 4> box = {1e300, 1e300, -1e300, -1e300};
      const auto& ring = rings_[r];
      for (size_t i = 0; i < ring.size(); ++i) {
        const LPoint a = ring[i];
        const LPoint b = ring[(i + 1) % ring.size()];
        box = {std::min(box[0], a.u), std::min(box[1], a.v), std::max(box[2], a.u),
               std::max(box[3], a.v)};
        const int64_t k0 = Band(std::min(a.v, b.v) - eps_);
        const int64_t k1 = Band(std::max(a.v, b.v) + eps_);
        for (int64_t k = k0; k <= k1; ++k) {
          bands_[r][static_cast<size_t>(k - band0_)].push_back(static_cast<uint32_t>(i));
        }
      }
      boxes_[r] = box;
    }
  }

  [[nodiscard]] Where Locate(size_t r, LPoint p) const {
    const auto& box = boxes_[r];
    if (p.u < box[0] - eps_ || p.v < box[1] - eps_ || p.u > box[2] + eps_ ||
        p.v > box[3] + eps_) {
      return Where::kOut;
    }
    const auto& ring = rings_[r];
    const int64_t k = Band(p.v);
    if (k < band0_ || k - band0_ >= static_cast<int64_t>(bands_[r].size()))
      return Where::kOut;
    bool inside = false;
    for (const uint32_t i : bands_[r][static_cast<size_t>(k - band0_)]) {
      LPoint a = ring[i];
      LPoint b = ring[(i + 1) % ring.size()];
      if (p.u >= std::min(a.u, b.u) - eps_ && p.u <= std::max(a.u, b.u) + eps_ &&
          SquaredDistanceToSegment(p, a, b) <= eps_ * eps_) {
        return Where::kOn;
      }
      if ((a.v > p.v) != (b.v > p.v)) {
        if (a.v > b.v) std::swap(a, b);  // The same arithmetic for either direction.
        const double u = a.u + (p.v - a.v) * (b.u - a.u) / (b.v - a.v);
        if (u > p.u) inside = !inside;
      }
    }
    return inside ? Where::kIn : Where::kOut;
  }

  // kIn or kOn for some ring: kIn/kOn; else kOut. `ring` gets the ring.
  [[nodiscard]] Where LocateAny(LPoint p, size_t* ring = nullptr) const {
    Where best = Where::kOut;
    for (size_t r = 0; r < rings_.size(); ++r) {
      const Where w = Locate(r, p);
      if (w == Where::kIn) {
        if (ring != nullptr) *ring = r;
        return w;
      }
      if (w == Where::kOn) best = Where::kOn;
    }
    return best;
  }

  [[nodiscard]] size_t size() const { return rings_.size(); }

  static double SquaredDistanceToSegment(LPoint p, LPoint a, LPoint b) {
    const double dx = b.u - a.u;
    const double dy = b.v - a.v;
    const double len2 = dx * dx + dy * dy;
    double t = len2 > 0 ? ((p.u - a.u) * dx + (p.v - a.v) * dy) / len2 : 0;
    t = std::clamp(t, 0.0, 1.0);
    const double ex = p.u - (a.u + t * dx);
    const double ey = p.v - (a.v + t * dy);
    return ex * ex + ey * ey;
  }

 private:
  [[nodiscard]] int64_t Band(double v) const {
    return static_cast<int64_t>(std::floor(v));
  }

  const std::vector<std::vector<LPoint>>& rings_;
  double eps_;
  int64_t band0_ = 0;
  std::vector<std::vector<std::vector<uint32_t>>> bands_;
  std::vector<std::array<double, 4>> boxes_;
};

// Sample offsets inside a cell, per axis: near both edges, and inside.
inline const std::vector<double>& SampleOffsets() {
  static const std::vector<double> offsets = {1e-6, 0.013, 0.3,     0.5,
                                              0.7,  0.987, 1 - 1e-6};
  return offsets;
}

// (a) and (b), on the cells that `which` selects (all by default). Returns
// "" or the first failure.
inline std::string CheckCoverage(
    const RawGrid& grid, const RingLocator& locator, double free_distance,
    const std::function<bool(int64_t row, int64_t col)>& which = nullptr) {
  const auto& offsets = SampleOffsets();
  const auto reach = static_cast<int64_t>(std::ceil(free_distance)) + 1;
  for (int64_t row = 0; row < grid.height; ++row) {
    for (int64_t col = 0; col < grid.width; ++col) {
      if (which && !which(row, col)) continue;
      if (grid.At(row, col)) {
        for (const double du : offsets) {
          for (const double dv : offsets) {
            const LPoint p{static_cast<double>(col) + du, static_cast<double>(row) + dv};
            if (locator.LocateAny(p) == Where::kOut) {
              return absl::StrCat("(a) point (", p.u, ", ", p.v,
                                  ") of non-free cell (row ", row, ", col ", col,
                                  ") is outside every obstacle");
            }
          }
        }
        continue;
      }
      // Non-free cells near enough to matter.
      std::vector<std::pair<int64_t, int64_t>> near;
      for (int64_t r = row - reach; r <= row + reach; ++r) {
        for (int64_t c = col - reach; c <= col + reach; ++c) {
          if (grid.At(r, c)) near.push_back({r, c});
        }
      }
      for (const double du : offsets) {
        for (const double dv : offsets) {
          const LPoint p{static_cast<double>(col) + du, static_cast<double>(row) + dv};
          // Squared distance to the nearest non-free cell, stopping as soon
          // as one is within the free distance.
          const double limit = (free_distance + 1e-7) * (free_distance + 1e-7);
          double d2 = 1e300;
          for (const auto& [r, c] : near) {
            const double ex = std::max(
                {static_cast<double>(c) - p.u, 0.0, p.u - static_cast<double>(c + 1)});
            const double ey = std::max(
                {static_cast<double>(r) - p.v, 0.0, p.v - static_cast<double>(r + 1)});
            d2 = std::min(d2, ex * ex + ey * ey);
            if (d2 <= limit) break;
          }
          if (d2 <= limit) continue;
          const double d = std::sqrt(d2);
          if (const Where w = locator.LocateAny(p); w != Where::kOut) {
            return absl::StrCat("(b) point (", p.u, ", ", p.v, ") of free cell (row ",
                                row, ", col ", col, "), ", d,
                                " cells from every non-free cell, is ",
                                w == Where::kIn ? "inside" : "on", " an obstacle");
          }
        }
      }
    }
  }
  return "";
}

struct GridCounts {
  size_t components = 0;  // 8-connected non-free.
  size_t holes = 0;       // 4-connected free regions that do not reach the map edge.
  size_t corner_joins = 0;
  std::vector<int32_t> component;  // Per cell, -1 for free.
};

inline GridCounts CountGrid(const RawGrid& grid) {
  GridCounts out;
  const int64_t w = grid.width;
  const int64_t h = grid.height;
  out.component.assign(static_cast<size_t>(w * h), -1);
  std::vector<int32_t> free_label(static_cast<size_t>(w * h), -1);
  std::vector<std::pair<int64_t, int64_t>> todo;
  for (int64_t r = 0; r < h; ++r) {
    for (int64_t c = 0; c < w; ++c) {
      const size_t i = static_cast<size_t>(r * w + c);
      if (grid.At(r, c) && out.component[i] < 0) {
        const auto id = static_cast<int32_t>(out.components++);
        out.component[i] = id;
        todo = {{r, c}};
        while (!todo.empty()) {
          const auto [rr, cc] = todo.back();
          todo.pop_back();
          for (int64_t dr = -1; dr <= 1; ++dr) {
            for (int64_t dc = -1; dc <= 1; ++dc) {
              const int64_t nr = rr + dr;
              const int64_t nc = cc + dc;
              if (!grid.At(nr, nc)) continue;
              const size_t j = static_cast<size_t>(nr * w + nc);
              if (out.component[j] < 0) {
                out.component[j] = id;
                todo.push_back({nr, nc});
              }
            }
          }
        }
      }
      if (!grid.At(r, c) && free_label[i] < 0) {
        free_label[i] = 1;
        bool reaches_edge = false;
        todo = {{r, c}};
        while (!todo.empty()) {
          const auto [rr, cc] = todo.back();
          todo.pop_back();
          if (rr == 0 || cc == 0 || rr == h - 1 || cc == w - 1) reaches_edge = true;
          const std::array<std::pair<int64_t, int64_t>, 4> steps = {
              {{1, 0}, {-1, 0}, {0, 1}, {0, -1}}};
          for (const auto& [dr, dc] : steps) {
            const int64_t nr = rr + dr;
            const int64_t nc = cc + dc;
            if (nr < 0 || nc < 0 || nr >= h || nc >= w || grid.At(nr, nc)) continue;
            const size_t j = static_cast<size_t>(nr * w + nc);
            if (free_label[j] < 0) {
              free_label[j] = 1;
              todo.push_back({nr, nc});
            }
          }
        }
        if (!reaches_edge) ++out.holes;
      }
    }
  }
  for (int64_t r = 0; r + 1 < h; ++r) {
    for (int64_t c = 0; c + 1 < w; ++c) {
      const bool a = grid.At(r, c);
      const bool b = grid.At(r, c + 1);
      const bool d = grid.At(r + 1, c);
      const bool e = grid.At(r + 1, c + 1);
      if ((a && e && !b && !d) || (b && d && !a && !e)) ++out.corner_joins;
    }
  }
  return out;
}

// Each component's cells inside exactly one ring, its own: a bijection.
inline std::string CheckComponents(const RawGrid& grid, const GridCounts& counts,
                                   const RingLocator& locator) {
  if (locator.size() != counts.components) {
    return absl::StrCat(locator.size(), " rings for ", counts.components, " components");
  }
  std::map<int32_t, size_t> ring_of;
  std::set<size_t> used;
  for (int64_t r = 0; r < grid.height; ++r) {
    for (int64_t c = 0; c < grid.width; ++c) {
      const int32_t comp = counts.component[static_cast<size_t>(r * grid.width + c)];
      if (comp < 0) continue;
      // Off the cell's centre lines (a slit runs up the middle of a column).
      const LPoint p{static_cast<double>(c) + 0.3, static_cast<double>(r) + 0.6};
      size_t hits = 0;
      size_t ring = 0;
      for (size_t k = 0; k < locator.size(); ++k) {
        if (locator.Locate(k, p) != Where::kOut) {
          ++hits;
          ring = k;
        }
      }
      if (hits != 1) {
        return absl::StrCat("cell (row ", r, ", col ", c, ") is in ", hits, " rings");
      }
      auto [it, inserted] = ring_of.insert({comp, ring});
      if (!inserted && it->second != ring) {
        return absl::StrCat("component ", comp, " spans rings ", it->second, " and ",
                            ring);
      }
      if (inserted && !used.insert(ring).second) {
        return absl::StrCat("ring ", ring, " holds two components");
      }
    }
  }
  return "";
}

// (c), exact: coordinates in units of 2^-kBits cells must be integers.
__extension__ typedef __int128 CheckWide;  // NOLINT

struct IPoint {
  int64_t x = 0;
  int64_t y = 0;
  bool operator==(const IPoint& o) const { return x == o.x && y == o.y; }
  bool operator<(const IPoint& o) const { return x != o.x ? x < o.x : y < o.y; }
};

inline int OrientSign(IPoint a, IPoint b, IPoint c) {
  const CheckWide v = static_cast<CheckWide>(b.x - a.x) * (c.y - a.y) -
                      static_cast<CheckWide>(b.y - a.y) * (c.x - a.x);
  return (v > 0) - (v < 0);
}

inline bool OnSegment(IPoint a, IPoint b, IPoint p) {
  return std::min(a.x, b.x) <= p.x && p.x <= std::max(a.x, b.x) &&
         std::min(a.y, b.y) <= p.y && p.y <= std::max(a.y, b.y);
}

inline bool Meet(IPoint a, IPoint b, IPoint c, IPoint d) {
  const int o1 = OrientSign(a, b, c);
  const int o2 = OrientSign(a, b, d);
  const int o3 = OrientSign(c, d, a);
  const int o4 = OrientSign(c, d, b);
  if (o1 * o2 < 0 && o3 * o4 < 0) return true;
  return (o1 == 0 && OnSegment(a, b, c)) || (o2 == 0 && OnSegment(a, b, d)) ||
         (o3 == 0 && OnSegment(c, d, a)) || (o4 == 0 && OnSegment(c, d, b));
}

// Converts lattice rings to fixed point; false when a coordinate is not a
// multiple of 2^-bits.
inline bool ToFixed(const std::vector<std::vector<LPoint>>& rings, int bits,
                    std::vector<std::vector<IPoint>>* out) {
  const double scale = std::ldexp(1.0, bits);
  out->clear();
  for (const auto& ring : rings) {
    out->emplace_back();
    for (const LPoint& p : ring) {
      const double x = p.u * scale;
      const double y = p.v * scale;
      if (x != std::round(x) || y != std::round(y)) return false;
      out->back().push_back({static_cast<int64_t>(x), static_cast<int64_t>(y)});
    }
  }
  return true;
}

inline std::string CheckSimple(const std::vector<std::vector<IPoint>>& rings) {
  struct Edge {
    size_t ring;
    size_t index;
    IPoint a;
    IPoint b;
    int64_t x0;
    int64_t x1;
  };
  std::vector<Edge> edges;
  std::vector<std::map<IPoint, int>> uses(rings.size());
  for (size_t r = 0; r < rings.size(); ++r) {
    const auto& ring = rings[r];
    for (size_t i = 0; i < ring.size(); ++i) {
      const IPoint a = ring[i];
      const IPoint b = ring[(i + 1) % ring.size()];
      if (a == b) return absl::StrCat("ring ", r, " repeats point ", i);
      edges.push_back({r, i, a, b, std::min(a.x, b.x), std::max(a.x, b.x)});
      ++uses[r][a];
    }
  }
  std::sort(edges.begin(), edges.end(),
            [](const Edge& p, const Edge& q) { return p.x0 < q.x0; });
  for (size_t i = 0; i < edges.size(); ++i) {
    const Edge& e = edges[i];
    for (size_t k = i + 1; k < edges.size() && edges[k].x0 <= e.x1; ++k) {
      const Edge& f = edges[k];
      if (std::max(e.a.y, e.b.y) < std::min(f.a.y, f.b.y) ||
          std::max(f.a.y, f.b.y) < std::min(e.a.y, e.b.y)) {
        continue;
      }
      if (!Meet(e.a, e.b, f.a, f.b)) continue;
      const double sc = 1.0 / 16777216.0;
      const std::string what =
          absl::StrCat("edges ", e.index, " of ring ", e.ring, " and ", f.index,
                       " of ring ", f.ring, " meet: (", e.a.x * sc, ", ", e.a.y * sc,
                       ")-(", e.b.x * sc, ", ", e.b.y * sc, ") and (", f.a.x * sc, ", ",
                       f.a.y * sc, ")-(", f.b.x * sc, ", ", f.b.y * sc, ")");
      if (e.ring != f.ring) return what;
      const size_t n = rings[e.ring].size();
      if ((e.index + 1) % n == f.index || (f.index + 1) % n == e.index) {
        // Adjacent: they may only share their common vertex.
        const IPoint shared = (e.index + 1) % n == f.index ? e.b : e.a;
        const IPoint ea = shared == e.a ? e.b : e.a;
        const IPoint fa = shared == f.a ? f.b : f.a;
        if (OrientSign(shared, ea, fa) == 0 &&
            static_cast<CheckWide>(ea.x - shared.x) * (fa.x - shared.x) +
                    static_cast<CheckWide>(ea.y - shared.y) * (fa.y - shared.y) >
                0) {
          return absl::StrCat(what, " (adjacent, folding back)");
        }
        continue;
      }
      if (e.a == f.b && e.b == f.a) continue;  // The two sides of a slit.
      // Otherwise only at one shared endpoint that the ring passes twice.
      IPoint shared;
      if (e.a == f.a || e.a == f.b) {
        shared = e.a;
      } else if (e.b == f.a || e.b == f.b) {
        shared = e.b;
      } else {
        return what;
      }
      const IPoint eo = shared == e.a ? e.b : e.a;
      const IPoint fo = shared == f.a ? f.b : f.a;
      if (OrientSign(shared, eo, fo) == 0 &&
          static_cast<CheckWide>(eo.x - shared.x) * (fo.x - shared.x) +
                  static_cast<CheckWide>(eo.y - shared.y) * (fo.y - shared.y) >
              0) {
        return absl::StrCat(what, " (overlapping)");
      }
      if (uses[e.ring][shared] < 2) return absl::StrCat(what, " at a vertex passed once");
    }
  }
  return "";
}

}  // namespace parapath::testing_map

#endif  // PARAPATH_TESTS_UNIT_MAP_GRID_CHECKER_H_
