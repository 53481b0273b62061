#include "core/map/grid_polygons.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <numbers>
#include <string>
#include <unordered_map>
#include <utility>
#include <vector>

#include "absl/strings/str_cat.h"
#include "core/scene_validation.h"
#include "core/status_macros.h"

namespace parapath {
namespace {

// Rings are built in fixed point on the lattice: one cell is 2^20 units, so
// every vertex (a lattice point, or one moved along a cell edge by the corner
// join) is an exact integer and every predicate below (orientation, segment
// intersection, point in ring) is exact in 128-bit arithmetic. Lattice
// coordinates stay below 2^32 cells, so coordinates stay below 2^52 units and
// products of differences below 2^106.
constexpr int kFixedBits = 20;
constexpr int64_t kCell = int64_t{1} << kFixedBits;
constexpr int64_t kHalfCell = kCell / 2;

// The longest run of ring vertices one simplification chord may replace; it
// bounds the (quadratic) cost of checking a chord.
constexpr size_t kMaxRun = 128;
// How many of the longest allowed chords from one vertex are checked against
// the other edges before the vertex's own edge is kept.
constexpr size_t kMaxTries = 16;
constexpr double kHalfPi = std::numbers::pi / 2;
constexpr double kSlack = 1e-9;  // Radians.

__extension__ typedef __int128 Wide;  // NOLINT: GCC/Clang builtin, pedantic-safe.

struct FPoint {
  int64_t x = 0;
  int64_t y = 0;
  friend bool operator==(FPoint a, FPoint b) { return a.x == b.x && a.y == b.y; }
  friend bool operator!=(FPoint a, FPoint b) { return !(a == b); }
};

Wide Cross(int64_t ax, int64_t ay, int64_t bx, int64_t by) {
  return static_cast<Wide>(ax) * by - static_cast<Wide>(ay) * bx;
}
// > 0 when c is left of a->b.
Wide Orient(FPoint a, FPoint b, FPoint c) {
  return Cross(b.x - a.x, b.y - a.y, c.x - a.x, c.y - a.y);
}
Wide Dot(int64_t ax, int64_t ay, int64_t bx, int64_t by) {
  return static_cast<Wide>(ax) * bx + static_cast<Wide>(ay) * by;
}
int Sign(Wide w) { return (w > 0) - (w < 0); }

// c on the closed segment a-b, given that it is collinear with it.
bool WithinBox(FPoint a, FPoint b, FPoint c) {
  return std::min(a.x, b.x) <= c.x && c.x <= std::max(a.x, b.x) &&
         std::min(a.y, b.y) <= c.y && c.y <= std::max(a.y, b.y);
}

// The closed segments p-q and a-b share a point.
bool SegmentsMeet(FPoint p, FPoint q, FPoint a, FPoint b) {
  const int o1 = Sign(Orient(p, q, a));
  const int o2 = Sign(Orient(p, q, b));
  const int o3 = Sign(Orient(a, b, p));
  const int o4 = Sign(Orient(a, b, q));
  if (o1 != o2 && o3 != o4) return true;  // Crossing, or touching not all collinear.
  if (o1 == 0 && WithinBox(p, q, a)) return true;
  if (o2 == 0 && WithinBox(p, q, b)) return true;
  if (o3 == 0 && WithinBox(a, b, p)) return true;
  if (o4 == 0 && WithinBox(a, b, q)) return true;
  return false;
}

enum class Side { kInside, kOutside, kBoundary };

// Even-odd classification of p against the closed ring `ring` (exact).
Side ClassifyFixed(const std::vector<FPoint>& ring, FPoint p) {
  bool inside = false;
  const size_t n = ring.size();
  for (size_t i = 0, j = n - 1; i < n; j = i++) {
    FPoint a = ring[j];
    FPoint b = ring[i];
    if (Orient(a, b, p) == 0 && WithinBox(a, b, p)) return Side::kBoundary;
    if ((a.y > p.y) != (b.y > p.y)) {
      if (a.y > b.y) std::swap(a, b);  // upward, so the sign test below is uniform
      if (Orient(a, b, p) > 0) inside = !inside;
    }
  }
  return inside ? Side::kInside : Side::kOutside;
}

// Directions, counter-clockwise from east.
constexpr int kEast = 0;
constexpr int kWest = 2;
constexpr int64_t kDx[4] = {1, 0, -1, 0};
constexpr int64_t kDy[4] = {0, 1, 0, -1};

// The cells the rule blocks, with a one-cell border of unblocked cells (the
// outside of the map) so that every lookup at a lattice vertex is in range.
class BlockedMask {
 public:
  BlockedMask(const OccupancyGrid& grid, const CellRule& rule)
      : width_(grid.width()), height_(grid.height()), stride_(width_ + 2) {
    bits_.assign(static_cast<size_t>(stride_) * (height_ + 2), 0);
    bool lut[256];
    for (int x = 0; x < 256; ++x) lut[x] = rule.Blocked(static_cast<int8_t>(x - 128));
    const std::vector<int8_t>& cells = grid.cells();
    for (int64_t r = 0; r < height_; ++r) {
      uint8_t* out = &bits_[static_cast<size_t>((r + 1) * stride_ + 1)];
      const int8_t* in = &cells[static_cast<size_t>(r * width_)];
      for (int64_t c = 0; c < width_; ++c) {
        const bool b = lut[in[c] + 128];
        out[c] = b ? 1 : 0;
        blocked_ += b ? 1 : 0;
      }
    }
  }
  // REQUIRES: -1 <= row <= height, -1 <= col <= width.
  [[nodiscard]] bool at(int64_t row, int64_t col) const {
    return bits_[static_cast<size_t>((row + 1) * stride_ + col + 1)] != 0;
  }
  [[nodiscard]] int64_t width() const { return width_; }
  [[nodiscard]] int64_t height() const { return height_; }
  [[nodiscard]] size_t blocked() const { return blocked_; }

 private:
  int64_t width_;
  int64_t height_;
  int64_t stride_;
  size_t blocked_ = 0;
  std::vector<uint8_t> bits_;
};

// One traced boundary ring, with the blocked cells on its left: outer rings
// counter-clockwise, hole rings clockwise.
struct TracedRing {
  size_t first = 0;  // Into Tracer::vertices.
  size_t count = 0;
  bool hole = false;
  // Holes: the top edge of the hole's topmost-leftmost cell (lattice), and the
  // number of ring vertices emitted before its midpoint.
  int64_t top_u = 0;
  int64_t top_v = -1;
  size_t top_pos = 0;
};

// A westward unit edge at lattice (u, v) -> (u - 1, v), met while tracing:
// where on its ring its midpoint lies. (A slit ends on one of these.)
struct WestEdge {
  uint64_t edge = 0;  // v * width + u - 1
  uint32_t ring = 0;
  size_t pos = 0;
};

// Traces every boundary between blocked and unblocked cells along cell
// edges. Blocked cells are 8-connected: at a vertex where two blocked cells
// touch only at a corner, the ring turns so that they stay joined, and cuts
// across the free corner by `corner` units (it passes each such vertex twice,
// once across each free corner). Only turns emit vertices, so collinear unit
// edges are merged.
class Tracer {
 public:
  Tracer(const BlockedMask& mask, int64_t corner)
      : mask_(mask),
        width_(mask.width()),
        height_(mask.height()),
        corner_(corner),
        hflags_(static_cast<size_t>(width_ * (height_ + 1)), 0),
        vflags_(static_cast<size_t>((width_ + 1) * height_), 0) {}

  void TraceAll() {
    for (int64_t v = 0; v <= height_; ++v) {
      for (int64_t u = 0; u < width_; ++u) {
        const bool below = mask_.at(v - 1, u);
        const bool above = mask_.at(v, u);
        if (below == above || (hflags_[HEdge(u, v)] & kVisited) != 0) continue;
        // The first edge of a ring in this scan is one of its lowest: blocked
        // above it means an outer ring (eastward, counter-clockwise), blocked
        // below a hole (westward, clockwise).
        if (above) {
          Trace(u, v, kEast, /*hole=*/false);
        } else {
          Trace(u + 1, v, kWest, /*hole=*/true);
        }
      }
    }
  }

  [[nodiscard]] size_t HEdge(int64_t u, int64_t v) const {
    return static_cast<size_t>(v * width_ + u);
  }
  void MarkPortal(size_t hedge) { hflags_[hedge] |= kPortal; }
  [[nodiscard]] bool IsPortal(size_t hedge) const {
    return (hflags_[hedge] & kPortal) != 0;
  }

  std::vector<FPoint> vertices;
  std::vector<TracedRing> rings;
  std::vector<WestEdge> west_edges;
  size_t saddle_passes = 0;

 private:
  static constexpr uint8_t kVisited = 1;
  static constexpr uint8_t kPortal = 2;

  [[nodiscard]] size_t VEdge(int64_t u, int64_t v) const {
    return static_cast<size_t>(v * (width_ + 1) + u);
  }

  void Emit(int64_t x, int64_t y) { vertices.push_back({x, y}); }

  void Trace(int64_t u0, int64_t v0, int d0, bool hole) {
    TracedRing ring;
    ring.first = vertices.size();
    ring.hole = hole;
    const auto ring_index = static_cast<uint32_t>(rings.size());
    int64_t u = u0;
    int64_t v = v0;
    int d = d0;
    do {
      const size_t pos = vertices.size() - ring.first;
      switch (d) {
        case 0:  // east
          hflags_[HEdge(u, v)] |= kVisited;
          if (v > ring.top_v || (v == ring.top_v && u < ring.top_u)) {
            ring.top_v = v;
            ring.top_u = u;
            ring.top_pos = pos;
          }
          break;
        case 1:  // north
          vflags_[VEdge(u, v)] |= kVisited;
          break;
        case 2:  // west
          hflags_[HEdge(u - 1, v)] |= kVisited;
          west_edges.push_back({HEdge(u - 1, v), ring_index, pos});
          break;
        default:  // south
          vflags_[VEdge(u, v - 1)] |= kVisited;
          break;
      }
      u += kDx[d];
      v += kDy[d];
      // The four cells around vertex (u, v), counter-clockwise from
      // north-east: ahead-left of direction d is quadrant d, ahead-right is
      // quadrant d - 1.
      const bool quadrant[4] = {mask_.at(v, u), mask_.at(v, u - 1),
                                mask_.at(v - 1, u - 1), mask_.at(v - 1, u)};
      const bool ahead_left = quadrant[d];
      const bool ahead_right = quadrant[(d + 3) & 3];
      int next = d;
      if (ahead_right) {
        next = (d + 3) & 3;  // right turn
        if (!ahead_left) {
          // Blocked behind-left and ahead-right, free between: a corner
          // touch. Cut across the free corner behind-right.
          ++saddle_passes;
          Emit(u * kCell - corner_ * kDx[d], v * kCell - corner_ * kDy[d]);
          Emit(u * kCell + corner_ * kDx[next], v * kCell + corner_ * kDy[next]);
        } else {
          Emit(u * kCell, v * kCell);
        }
      } else if (!ahead_left) {
        next = (d + 1) & 3;  // left turn
        Emit(u * kCell, v * kCell);
      }
      d = next;
    } while (u != u0 || v != v0 || d != d0);
    ring.count = vertices.size() - ring.first;
    rings.push_back(ring);
  }

  const BlockedMask& mask_;
  int64_t width_;
  int64_t height_;
  int64_t corner_;
  std::vector<uint8_t> hflags_;  // Horizontal unit edges: v * width + u.
  std::vector<uint8_t> vflags_;  // Vertical unit edges: v * (width + 1) + u.
};

// One zero-width cut from a hole up to its component's outside (or to a hole
// above it that has its own cut).
struct Slit {
  uint32_t hole = 0;  // Ring index.
  FPoint bottom;      // Midpoint of the top edge of the hole's topmost-leftmost cell.
  FPoint top;         // Midpoint of the bottom edge of the first unblocked cell above.
  uint32_t parent = std::numeric_limits<uint32_t>::max();  // Ring that `top` lies on.
  size_t parent_pos = 0;
  size_t parent_order = 0;  // Tracing order, for tops on one straight run.
};

// A point inserted into a traced ring before its vertex `pos`.
struct Insertion {
  size_t pos = 0;
  uint32_t slit = 0;
  bool top = false;  // The slit's top (a way down into its hole), else its bottom.
};

struct OutputRing {
  std::vector<FPoint> points;
  std::vector<uint8_t> fixed;  // Slit ends: simplification keeps them.
};

// Splices every hole into its component's outer ring through its slit:
// ... top, bottom, <the hole ring from bottom round to bottom>, bottom, top ...
// Holes whose slits end on a hole are spliced into that hole first, so the
// result is one ring per component.
std::vector<OutputRing> SpliceRings(const Tracer& tracer,
                                    const std::vector<Slit>& slits) {
  const size_t num_rings = tracer.rings.size();
  std::vector<std::vector<Insertion>> inserts(num_rings);
  // Slit tops in tracing order (several may lie on one straight run); each
  // hole's own bottom is merged in after.
  std::vector<uint32_t> slit_of_hole(num_rings, std::numeric_limits<uint32_t>::max());
  for (size_t s = 0; s < slits.size(); ++s) {
    slit_of_hole[slits[s].hole] = static_cast<uint32_t>(s);
  }
  std::vector<std::vector<std::pair<size_t, uint32_t>>> tops(num_rings);
  for (size_t s = 0; s < slits.size(); ++s) {
    tops[slits[s].parent].push_back({slits[s].parent_order, static_cast<uint32_t>(s)});
  }
  std::vector<size_t> bottom_index(num_rings, 0);
  for (size_t r = 0; r < num_rings; ++r) {
    std::sort(tops[r].begin(), tops[r].end());
    std::vector<Insertion>& list = inserts[r];
    list.reserve(tops[r].size() + 1);
    for (const auto& [order, s] : tops[r]) list.push_back({slits[s].parent_pos, s, true});
    if (tracer.rings[r].hole) {
      const Insertion bottom{tracer.rings[r].top_pos, slit_of_hole[r], false};
      auto at = std::upper_bound(
          list.begin(), list.end(), bottom.pos,
          [](size_t pos, const Insertion& ins) { return pos < ins.pos; });
      bottom_index[r] = static_cast<size_t>(at - list.begin());
      list.insert(at, bottom);
    }
  }

  // A walk over one ring's merged sequence of vertices and insertions.
  struct Cursor {
    uint32_t ring = 0;
    size_t vi = 0;                                         // Next vertex.
    size_t ii = 0;                                         // Next insertion.
    size_t remaining = 0;                                  // Elements still to emit.
    uint32_t slit = std::numeric_limits<uint32_t>::max();  // To close, for holes.
  };
  std::vector<OutputRing> out;
  std::vector<Cursor> stack;
  for (uint32_t r = 0; r < num_rings; ++r) {
    if (tracer.rings[r].hole) continue;
    OutputRing ring;
    auto push = [&ring](FPoint p, bool fixed) {
      ring.points.push_back(p);
      ring.fixed.push_back(fixed ? 1 : 0);
    };
    stack.push_back({r, 0, 0, tracer.rings[r].count + inserts[r].size()});
    while (!stack.empty()) {
      Cursor& c = stack.back();
      if (c.remaining == 0) {
        if (c.slit != std::numeric_limits<uint32_t>::max()) {
          push(slits[c.slit].bottom, true);
          push(slits[c.slit].top, true);
        }
        stack.pop_back();
        continue;
      }
      const TracedRing& tr = tracer.rings[c.ring];
      const std::vector<Insertion>& list = inserts[c.ring];
      --c.remaining;
      if (c.ii < list.size() && list[c.ii].pos == c.vi) {
        const Insertion ins = list[c.ii++];
        if (c.vi == tr.count && c.ii == list.size()) c.vi = c.ii = 0;  // wrap
        // Bottoms are never met: a hole's walk starts just after its own.
        const Slit& s = slits[ins.slit];
        push(s.top, true);
        push(s.bottom, true);
        const uint32_t hole = s.hole;
        const size_t start = bottom_index[hole] + 1;
        Cursor next{hole, tracer.rings[hole].top_pos, start,
                    tracer.rings[hole].count + inserts[hole].size() - 1, ins.slit};
        if (next.vi == tracer.rings[hole].count && next.ii == inserts[hole].size()) {
          next.vi = next.ii = 0;
        }
        stack.push_back(next);  // invalidates c
        continue;
      }
      push(tracer.vertices[tr.first + c.vi], false);
      ++c.vi;
      if (c.vi == tr.count && c.ii == list.size()) c.vi = c.ii = 0;  // wrap
    }
    out.push_back(std::move(ring));
  }
  return out;
}

// A uniform grid of buckets over the map holding the current ring edges, so
// that a simplification chord is checked against the edges near it only.
class EdgeHash {
 public:
  EdgeHash(int64_t width_units, int64_t height_units, int64_t bucket)
      : bucket_(bucket),
        nx_(width_units / bucket + 1),
        ny_(height_units / bucket + 1),
        buckets_(static_cast<size_t>(nx_ * ny_)) {}

  uint32_t Add(FPoint a, FPoint b) {
    const auto id = static_cast<uint32_t>(a_.size());
    a_.push_back(a);
    b_.push_back(b);
    alive_.push_back(1);
    stamp_.push_back(0);
    ForBuckets(std::min(a.x, b.x), std::min(a.y, b.y), std::max(a.x, b.x),
               std::max(a.y, b.y),
               [&](std::vector<uint32_t>& bucket) { bucket.push_back(id); });
    return id;
  }
  void Remove(uint32_t id) { alive_[id] = 0; }
  [[nodiscard]] FPoint a(uint32_t id) const { return a_[id]; }
  [[nodiscard]] FPoint b(uint32_t id) const { return b_[id]; }

  // Marks edges to skip in the next Near() call.
  void BeginQuery() { ++query_; }
  void Skip(uint32_t id) { stamp_[id] = query_; }

  // Calls f(id) once for every live, unskipped edge in buckets that meet the
  // box; stops early when f returns false. Returns false if it stopped.
  template <typename F>
  bool Near(int64_t x0, int64_t y0, int64_t x1, int64_t y1, F f) {
    bool go_on = true;
    ForBuckets(x0, y0, x1, y1, [&](std::vector<uint32_t>& bucket) {
      size_t k = 0;
      while (go_on && k < bucket.size()) {
        const uint32_t id = bucket[k];
        if (alive_[id] == 0) {
          bucket[k] = bucket.back();  // Drop dead edges as they are met.
          bucket.pop_back();
          continue;
        }
        ++k;
        if (stamp_[id] == query_) continue;
        stamp_[id] = query_;
        go_on = f(id);
      }
    });
    return go_on;
  }

 private:
  template <typename F>
  void ForBuckets(int64_t x0, int64_t y0, int64_t x1, int64_t y1, F f) {
    const int64_t bx0 = std::clamp<int64_t>(x0 / bucket_, 0, nx_ - 1);
    const int64_t by0 = std::clamp<int64_t>(y0 / bucket_, 0, ny_ - 1);
    const int64_t bx1 = std::clamp<int64_t>(x1 / bucket_, 0, nx_ - 1);
    const int64_t by1 = std::clamp<int64_t>(y1 / bucket_, 0, ny_ - 1);
    for (int64_t by = by0; by <= by1; ++by) {
      for (int64_t bx = bx0; bx <= bx1; ++bx)
        f(buckets_[static_cast<size_t>(by * nx_ + bx)]);
    }
  }

  int64_t bucket_;
  int64_t nx_;
  int64_t ny_;
  std::vector<std::vector<uint32_t>> buckets_;
  std::vector<FPoint> a_;
  std::vector<FPoint> b_;
  std::vector<uint8_t> alive_;
  std::vector<uint32_t> stamp_;
  uint32_t query_ = 0;
};

// Simplifies the rings one after another. A chord from V[i] to V[j] replaces
// the ring's run V[i..j] when
//  - every V[k] is on the chord's left (the obstacle's side) or on it, at most
//    `tolerance` from its line, and the run never steps backwards along the
//    chord: so the region Q between run and chord lies on the run's free
//    side and every point of Q is within `tolerance` of the run;
//  - no other current edge (of any ring, chords included) meets the chord or
//    lies inside Q, apart from the edges that end at V[i] or V[j] touching it
//    there: so Q was free, and the ring stays simple and crosses no other.
// The new ring is then the old one plus Q: it contains the exact obstacle, and
// adds only points within the tolerance of it. Runs are taken from the exact
// rings only (each vertex is passed once), so "within the tolerance of the
// run" is within the tolerance of the exact obstacle.
class Simplifier {
 public:
  Simplifier(int64_t width_units, int64_t height_units, double tolerance_units)
      : tolerance_(tolerance_units),
        hash_(width_units, height_units,
              std::max<int64_t>(8 * kCell, static_cast<int64_t>(2 * tolerance_units))) {}

  void AddRings(const std::vector<OutputRing>& rings) {
    edge_ids_.resize(rings.size());
    for (size_t r = 0; r < rings.size(); ++r) {
      const std::vector<FPoint>& p = rings[r].points;
      for (size_t i = 0; i < p.size(); ++i) {
        edge_ids_[r].push_back(hash_.Add(p[i], p[(i + 1) % p.size()]));
      }
    }
  }

  std::vector<FPoint> Simplify(size_t r, const OutputRing& ring) {
    const std::vector<FPoint>& p = ring.points;
    const size_t n = p.size();
    std::vector<size_t> anchors;
    for (size_t i = 0; i < n; ++i) {
      if (ring.fixed[i] != 0) anchors.push_back(i);
    }
    if (anchors.empty()) {
      // The lexicographically first and last vertices: convex corners that
      // any containing ring keeps.
      size_t first = 0;
      size_t last = 0;
      auto less = [](FPoint s, FPoint t) { return s.x != t.x ? s.x < t.x : s.y < t.y; };
      for (size_t i = 1; i < n; ++i) {
        if (less(p[i], p[first])) first = i;
        if (less(p[last], p[i])) last = i;
      }
      anchors = {std::min(first, last), std::max(first, last)};
    }
    std::vector<FPoint> out;
    out.reserve(n);
    for (size_t k = 0; k < anchors.size(); ++k) {
      const size_t a = anchors[k];
      const size_t b = anchors[(k + 1) % anchors.size()];
      const size_t m = (b + n - a - 1) % n + 1;  // Edges from a to b.
      run_.clear();
      run_edges_.clear();
      for (size_t t = 0; t <= m; ++t) run_.push_back(p[(a + t) % n]);
      for (size_t t = 0; t < m; ++t) run_edges_.push_back(edge_ids_[r][(a + t) % n]);
      SimplifySection(&out);
    }
    return out;
  }

 private:
  // Appends the kept vertices of run_, all but its last (the next section's
  // first).
  void SimplifySection(std::vector<FPoint>* out) {
    const size_t m = run_.size() - 1;
    size_t i = 0;
    while (i < m) {
      out->push_back(run_[i]);
      Candidates(i);
      size_t chosen = i + 1;
      size_t tries = 0;
      for (auto it = candidates_.rbegin(); it != candidates_.rend() && tries < kMaxTries;
           ++it, ++tries) {
        if (FitsTolerance(i, *it) && IsClear(i, *it)) {
          chosen = *it;
          break;
        }
      }
      if (chosen > i + 1) {
        for (size_t t = i; t < chosen; ++t) hash_.Remove(run_edges_[t]);
        hash_.Add(run_[i], run_[chosen]);
      }
      i = chosen;
    }
  }

  // The ends j > i + 1 of chords from run_[i] whose direction the run allows,
  // found by narrowing the cone of allowed directions vertex by vertex (in
  // floating point, with a little slack: FitsTolerance decides exactly).
  // Every vertex before j must lie left of the chord and within the
  // tolerance of its line, and every edge before j must not point backwards
  // along it; each of these allows an arc of directions, and the arcs only
  // narrow the cone as j grows, so the scan stops when it is empty.
  void Candidates(size_t i) {
    candidates_.clear();
    const size_t m = run_.size() - 1;
    const FPoint a = run_[i];
    const double ref = Angle(a, run_[i + 1]);
    double lo = -kHalfPi;  // Relative to ref: the first edge's own arc.
    double hi = kHalfPi;
    for (size_t j = i + 2; j <= m && j - i <= kMaxRun; ++j) {
      const FPoint w = run_[j - 1];
      const double len =
          std::hypot(static_cast<double>(w.x - a.x), static_cast<double>(w.y - a.y));
      if (len > 0) {
        const double phi = Near(Angle(a, w) - ref, 0.5 * (lo + hi));
        const double alpha = len <= tolerance_ ? kHalfPi : std::asin(tolerance_ / len);
        lo = std::max(lo, phi - alpha);
        hi = std::min(hi, phi);
      }
      const double psi = Near(Angle(run_[j - 1], run_[j]) - ref, 0.5 * (lo + hi));
      lo = std::max(lo, psi - kHalfPi);
      hi = std::min(hi, psi + kHalfPi);
      if (lo > hi + kSlack) break;
      if (run_[j] == a) continue;
      const double theta = Near(Angle(a, run_[j]) - ref, 0.5 * (lo + hi));
      if (theta >= lo - kSlack && theta <= hi + kSlack) candidates_.push_back(j);
    }
  }

  static double Angle(FPoint from, FPoint to) {
    return std::atan2(static_cast<double>(to.y - from.y),
                      static_cast<double>(to.x - from.x));
  }
  // x + 2 pi k nearest to c.
  static double Near(double x, double c) {
    return x - 2 * std::numbers::pi * std::round((x - c) / (2 * std::numbers::pi));
  }

  bool FitsTolerance(size_t i, size_t j) const {
    const FPoint a = run_[i];
    const FPoint b = run_[j];
    if (a == b) return false;
    const int64_t dx = b.x - a.x;
    const int64_t dy = b.y - a.y;
    const double limit = tolerance_ *
                         std::hypot(static_cast<double>(dx), static_cast<double>(dy)) *
                         (1 - 1e-12);
    for (size_t k = i; k < j; ++k) {
      if (Dot(dx, dy, run_[k + 1].x - run_[k].x, run_[k + 1].y - run_[k].y) < 0)
        return false;
      if (k > i) {
        const Wide cross = Cross(dx, dy, run_[k].x - a.x, run_[k].y - a.y);
        if (cross < 0 || static_cast<double>(cross) > limit) return false;
      }
    }
    return true;
  }

  bool IsClear(size_t i, size_t j) {
    const FPoint a = run_[i];
    const FPoint b = run_[j];
    region_.clear();
    int64_t x0 = a.x;
    int64_t y0 = a.y;
    int64_t x1 = a.x;
    int64_t y1 = a.y;
    for (size_t k = i; k <= j; ++k) {
      // Doubled, so that edge midpoints are lattice points too.
      region_.push_back({2 * run_[k].x, 2 * run_[k].y});
      x0 = std::min(x0, run_[k].x);
      y0 = std::min(y0, run_[k].y);
      x1 = std::max(x1, run_[k].x);
      y1 = std::max(y1, run_[k].y);
    }
    const int64_t dx = b.x - a.x;
    const int64_t dy = b.y - a.y;
    const Wide length2 = Dot(dx, dy, dx, dy);
    // Twice the tolerance times the chord's length, with room for rounding.
    const double strip_width =
        2 * tolerance_ * std::hypot(static_cast<double>(dx), static_cast<double>(dy)) *
            (1 + 1e-9) +
        1;
    hash_.BeginQuery();
    for (size_t t = i; t < j; ++t) hash_.Skip(run_edges_[t]);
    return hash_.Near(x0, y0, x1, y1, [&](uint32_t id) {
      const FPoint p = hash_.a(id);
      const FPoint q = hash_.b(id);
      if (std::max(p.x, q.x) < x0 || std::min(p.x, q.x) > x1 || std::max(p.y, q.y) < y0 ||
          std::min(p.y, q.y) > y1) {
        return true;
      }
      if (SegmentsMeet(p, q, a, b)) {
        // Only an edge ending at a chord end may touch it, and only there.
        FPoint shared;
        FPoint other;
        if (p == a || p == b) {
          shared = p;
          other = q;
        } else if (q == a || q == b) {
          shared = q;
          other = p;
        } else {
          return false;
        }
        if (other == a || other == b) return false;  // The chord itself.
        const FPoint far = shared == a ? b : a;
        if (Orient(a, b, other) == 0 && Dot(other.x - shared.x, other.y - shared.y,
                                            far.x - shared.x, far.y - shared.y) > 0) {
          return false;  // Overlaps the chord.
        }
      }
      // The edge's midpoint (doubled) decides whether the edge lies in Q.
      // Q lies in the chord's strip (its run is within the tolerance of the
      // chord, on its left, between its ends), so a midpoint outside the
      // strip is outside Q without the full test.
      const FPoint mid{p.x + q.x, p.y + q.y};
      const int64_t mx = mid.x - 2 * a.x;
      const int64_t my = mid.y - 2 * a.y;
      const Wide along = Dot(dx, dy, mx, my);
      const Wide across = Cross(dx, dy, mx, my);
      if (along < 0 || along > 2 * length2 || across < 0 ||
          static_cast<double>(across) > strip_width) {
        return true;
      }
      return ClassifyFixed(region_, mid) == Side::kOutside;
    });
  }

  double tolerance_;
  EdgeHash hash_;
  std::vector<std::vector<uint32_t>> edge_ids_;
  std::vector<FPoint> run_;
  std::vector<uint32_t> run_edges_;
  std::vector<size_t> candidates_;
  std::vector<FPoint> region_;
};

// Twice the signed area, in fixed units squared, as a double.
double TwiceArea(const std::vector<FPoint>& ring) {
  double sum = 0;
  const FPoint o = ring[0];
  for (size_t i = 1; i + 1 < ring.size(); ++i) {
    sum += static_cast<double>(Cross(ring[i].x - o.x, ring[i].y - o.y,
                                     ring[i + 1].x - o.x, ring[i + 1].y - o.y));
  }
  return sum;
}

}  // namespace

absl::StatusOr<GridScene> GridToPolygons(const OccupancyGrid& grid,
                                         const GridPolygonOptions& options) {
  RETURN_IF_ERROR(ValidateCellRule(options.rule, "options.rule."));
  if (!(std::isfinite(options.simplify_tolerance) && options.simplify_tolerance >= 0)) {
    return absl::InvalidArgumentError(
        absl::StrCat("options.simplify_tolerance: must be finite and >= 0, is ",
                     options.simplify_tolerance));
  }
  if (!(options.corner_join > 0 && options.corner_join < 0.5)) {
    return absl::InvalidArgumentError(absl::StrCat(
        "options.corner_join: must be in (0, 0.5) cells, is ", options.corner_join));
  }
  // Rounded down to the fixed-point grid, so the join never reaches farther.
  const auto corner = static_cast<int64_t>(std::floor(options.corner_join * kCell));
  if (corner < 1) {
    return absl::InvalidArgumentError(
        absl::StrCat("options.corner_join: must be at least 2^-", kFixedBits,
                     " cells, is ", options.corner_join));
  }

  GridScene result;
  GridPolygonStats& stats = result.stats;
  stats.cells = static_cast<size_t>(grid.width()) * grid.height();

  const BlockedMask mask(grid, options.rule);
  stats.blocked_cells = mask.blocked();
  Tracer tracer(mask, corner);
  tracer.TraceAll();
  stats.corner_joins = tracer.saddle_passes / 2;

  // One slit per hole, from the middle of the top edge of its topmost-leftmost
  // cell straight up through the blocked cells above, to the first unblocked
  // cell (or the map's top edge). That cell is outside the component or in a
  // hole whose top is higher, so the slits form a tree rooted at the outer
  // ring.
  std::vector<Slit> slits;
  std::unordered_map<size_t, uint32_t> slit_of_edge;
  for (size_t r = 0; r < tracer.rings.size(); ++r) {
    const TracedRing& ring = tracer.rings[r];
    if (!ring.hole) continue;
    int64_t k = ring.top_v;
    while (k < mask.height() && mask.at(k, ring.top_u)) ++k;
    Slit slit;
    slit.hole = static_cast<uint32_t>(r);
    slit.bottom = {ring.top_u * kCell + kHalfCell, ring.top_v * kCell};
    slit.top = {ring.top_u * kCell + kHalfCell, k * kCell};
    const size_t edge = tracer.HEdge(ring.top_u, k);
    tracer.MarkPortal(edge);
    slit_of_edge[edge] = static_cast<uint32_t>(slits.size());
    slits.push_back(slit);
  }
  for (size_t i = 0; i < tracer.west_edges.size(); ++i) {
    const WestEdge& w = tracer.west_edges[i];
    if (!tracer.IsPortal(w.edge)) continue;
    Slit& slit = slits[slit_of_edge[w.edge]];
    slit.parent = w.ring;
    slit.parent_pos = w.pos;
    slit.parent_order = i;
  }
  for (const Slit& slit : slits) {
    if (slit.parent == std::numeric_limits<uint32_t>::max()) {
      return absl::InternalError("GridToPolygons: a slit ends on no traced ring");
    }
  }
  stats.holes = slits.size();
  // Each slit adds its two ends twice.
  const size_t exact_edges = tracer.vertices.size() + 4 * slits.size();
  auto too_many = [&options](size_t edges, absl::string_view what) {
    return absl::ResourceExhaustedError(absl::StrCat(
        "grid: its polygons have ", edges, " edges", what,
        ", over the limit max_edges = ", options.max_edges,
        " (a simplify_tolerance of a cell or so removes most staircase edges)"));
  };
  if (options.simplify_tolerance == 0 && exact_edges > options.max_edges) {
    return too_many(exact_edges, "");
  }

  const std::vector<OutputRing> exact = SpliceRings(tracer, slits);
  stats.components = exact.size();
  std::vector<std::vector<FPoint>> rings;
  rings.reserve(exact.size());
  for (const OutputRing& ring : exact) stats.edges_exact += ring.points.size();

  const double tolerance_units = options.simplify_tolerance / grid.resolution() * kCell;
  if (tolerance_units >= 1) {
    Simplifier simplifier(mask.width() * kCell, mask.height() * kCell, tolerance_units);
    simplifier.AddRings(exact);
    for (size_t r = 0; r < exact.size(); ++r)
      rings.push_back(simplifier.Simplify(r, exact[r]));
  } else {
    for (const OutputRing& ring : exact) rings.push_back(ring.points);
  }

  double twice_area = 0;
  for (const std::vector<FPoint>& ring : rings) {
    stats.edges += ring.size();
    twice_area += TwiceArea(ring);
  }
  if (stats.edges > options.max_edges)
    return too_many(stats.edges, " after simplification");
  const double res = grid.resolution();
  const double cell_area = static_cast<double>(kCell) * static_cast<double>(kCell);
  stats.free_area_lost = std::max(0.0, twice_area / 2 / cell_area -
                                           static_cast<double>(stats.blocked_cells)) *
                         res * res;

  // To world coordinates, by the formula of OccupancyGrid::LatticeToWorld.
  const GridPose& origin = grid.origin();
  const double c = std::cos(origin.yaw);
  const double s = std::sin(origin.yaw);
  auto world = [&](double u, double v) {
    return Point2{origin.x + res * (c * u - s * v), origin.y + res * (s * u + c * v)};
  };
  constexpr double kInvCell = 1.0 / static_cast<double>(kCell);
  const auto w = static_cast<double>(grid.width());
  const auto h = static_cast<double>(grid.height());
  result.workspace.points = {world(0, 0), world(w, 0), world(w, h), world(0, h)};
  result.obstacles.reserve(rings.size());
  for (const std::vector<FPoint>& ring : rings) {
    Polygon2 polygon;
    polygon.points.reserve(ring.size());
    for (const FPoint p : ring) {
      polygon.points.push_back(world(static_cast<double>(p.x) * kInvCell,
                                     static_cast<double>(p.y) * kInvCell));
    }
    result.obstacles.push_back(std::move(polygon));
  }
  SceneLimits limits;
  limits.max_edges = options.max_edges + result.workspace.points.size();
  if (absl::Status st = ValidateScene(result.workspace, result.obstacles, {}, limits);
      !st.ok()) {
    // Coordinates that rounding collapses or that are out of range.
    return absl::Status(st.code(),
                        absl::StrCat("grid: its polygons do not form a valid scene "
                                     "(check resolution and origin): ",
                                     st.message()));
  }
  return result;
}

}  // namespace parapath
