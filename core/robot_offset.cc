#include "core/robot_offset.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <vector>

#include "core/edge_index.h"

namespace parapath {
namespace {

constexpr double kPi = std::numbers::pi;
// Chains searched on each side of a piece for an edge whose capsule holds it.
constexpr int kNeighbourhood = 2;

// The largest angle one side of a circumscribed arc polygon may span:
// 1 / cos(step / 2) - 1 <= kMaxOffsetExcess (with a little room for
// rounding).
double MaxStep() {
  static const double step = 2.0 * std::acos(1.0 / (1.0 + 0.99 * kMaxOffsetExcess));
  return step;
}

// Squared distance from p to the segment a-b (no square root: the caller
// compares squares).
double DistanceSquared(Point2 p, Point2 a, Point2 b) {
  const Point2 d = b - a;
  const double len2 = Dot(d, d);
  double t = len2 > 0.0 ? Dot(p - a, d) / len2 : 0.0;
  t = std::clamp(t, 0.0, 1.0);
  const Point2 v = p - (a + t * d);
  return Dot(v, v);
}

// One directed segment of a loop; the loop is offset on its left.
struct Step {
  Point2 a;
  Point2 b;
  double turn;  // Signed turn at b to the next step (a U-turn: -pi).
};

// The directed loops to offset on their left: each ring once per free side
// (forwards for its left side, backwards for its right), each open chain
// once around both its sides and its ends, and every edge that joins no
// chain (a vertex with other than one edge in and one out) as a chain of
// its own.
template <typename Visit>
void ForEachLoop(const EdgeArrays& edges, Visit&& visit) {
  const size_t ne = edges.num_edges();
  const size_t nv = edges.num_vertices();
  std::vector<uint32_t> outgoing(nv, 0);
  std::vector<uint32_t> incoming(nv, 0);
  std::vector<int64_t> out_edge(nv, -1);
  for (size_t e = 0; e < ne; ++e) {
    ++outgoing[edges.from[e]];
    ++incoming[edges.to[e]];
    out_edge[edges.from[e]] = static_cast<int64_t>(e);
  }
  auto simple = [&](uint32_t v) { return outgoing[v] == 1 && incoming[v] == 1; };
  auto next = [&](size_t e) -> int64_t {
    const uint32_t v = edges.to[e];
    return simple(v) ? out_edge[v] : -1;
  };
  std::vector<int64_t> in_edge(nv, -1);
  for (size_t e = 0; e < ne; ++e) in_edge[edges.to[e]] = static_cast<int64_t>(e);
  auto prev = [&](size_t e) -> int64_t {
    const uint32_t v = edges.from[e];
    return simple(v) ? in_edge[v] : -1;
  };
  std::vector<uint8_t> done(ne, 0);
  std::vector<size_t> chain;
  std::vector<Step> loop;
  auto turn_at = [](Point2 a, Point2 b, Point2 c) {
    const Point2 u = b - a;
    const Point2 w = c - b;
    return std::atan2(Cross(u, w), Dot(u, w));
  };
  auto emit = [&](const std::vector<Point2>& pts, bool closed) {
    // pts: the loop's vertices in order; closed loops join the last to the
    // first.
    loop.clear();
    const size_t n = pts.size();
    const size_t steps = closed ? n : n - 1;
    for (size_t i = 0; i < steps; ++i) {
      const Point2 a = pts[i];
      const Point2 b = pts[(i + 1) % n];
      const Point2 c = pts[(i + 2) % n];
      loop.push_back({a, b, turn_at(a, b, c)});
    }
    visit(loop);
  };
  std::vector<Point2> pts;
  for (size_t first = 0; first < ne; ++first) {
    if (done[first] != 0) continue;
    // Back to the chain's start (or once around a ring).
    size_t start = first;
    bool ring = false;
    for (int64_t p = prev(start); p >= 0; p = prev(static_cast<size_t>(p))) {
      if (static_cast<size_t>(p) == first) {
        ring = true;
        break;
      }
      start = static_cast<size_t>(p);
    }
    chain.clear();
    for (int64_t e = static_cast<int64_t>(start);
         e >= 0 && done[static_cast<size_t>(e)] == 0; e = next(static_cast<size_t>(e))) {
      done[static_cast<size_t>(e)] = 1;
      chain.push_back(static_cast<size_t>(e));
    }
    uint8_t sides = kLeftSide | kRightSide;
    if (ring && !edges.free_sides.empty()) {
      sides = 0;
      for (size_t e : chain) sides |= edges.free_sides[e];
    }
    if (ring) {
      pts.clear();
      for (size_t e : chain)
        pts.push_back({edges.x[edges.from[e]], edges.y[edges.from[e]]});
      if ((sides & kLeftSide) != 0) emit(pts, true);
      if ((sides & kRightSide) != 0) {
        std::reverse(pts.begin(), pts.end());
        emit(pts, true);
      }
      continue;
    }
    // An open chain: forwards, round its end, backwards, round its start.
    pts.clear();
    for (size_t e : chain)
      pts.push_back({edges.x[edges.from[e]], edges.y[edges.from[e]]});
    const size_t last = chain.back();
    pts.push_back({edges.x[edges.to[last]], edges.y[edges.to[last]]});
    const size_t m = pts.size();
    loop.clear();
    for (size_t i = 0; i + 1 < m; ++i) {
      const double t = i + 2 < m ? turn_at(pts[i], pts[i + 1], pts[i + 2]) : -kPi;
      loop.push_back({pts[i], pts[i + 1], t});
    }
    for (size_t i = m - 1; i > 0; --i) {
      const double t = i >= 2 ? turn_at(pts[i], pts[i - 1], pts[i - 2]) : -kPi;
      loop.push_back({pts[i], pts[i - 1], t});
    }
    visit(loop);
  }
}

// The grown pieces of one loop, in runs of shared vertices: sink.Point(p)
// continues the run, sink.Break() ends it.
// Buffers reused from loop to loop.
struct Scratch {
  std::vector<Point2> start;
  std::vector<Point2> end;
  std::vector<uint32_t>
      arc_begin;  // Step i's arc: arc[arc_begin[i] .. arc_begin[i + 1]).
  std::vector<Point2> arc;
};

template <typename Sink>
void GrowLoop(const std::vector<Step>& loop, double r, Sink& sink, Scratch& scratch) {
  const size_t m = loop.size();
  // Squares with a relative slack of 2e-9 (the distances' 1e-9).
  const double inside2 = r * r * (1.0 - 2e-9);
  // True when the piece p-q lies within r(1 - 1e-9) of a step near step i.
  auto covered = [&](size_t i, Point2 p, Point2 q) {
    const int span = std::min<int>(kNeighbourhood, static_cast<int>(m) / 2);
    // Nearest steps first: a staircase's pieces are mostly inside the next
    // step's capsule.
    for (int k = 1; k <= 2 * span + 1; ++k) {
      const int d = (k & 1) != 0 ? k / 2 : -(k / 2);
      const auto j =
          static_cast<size_t>((static_cast<int64_t>(i) + d + static_cast<int64_t>(m)) %
                              static_cast<int64_t>(m));
      const Step& s = loop[j];
      if (DistanceSquared(p, s.a, s.b) < inside2 &&
          DistanceSquared(q, s.a, s.b) < inside2) {
        return true;
      }
    }
    return false;
  };
  // The run so far; pieces go out as they are known to be kept.
  bool open = false;
  Point2 last;
  auto piece = [&](size_t i, Point2 p, Point2 q) {
    if (p == q) return;
    if (covered(i, p, q)) {
      if (open) sink.Break();
      open = false;
      return;
    }
    if (!open || !(last == p)) {
      if (open) sink.Break();
      sink.Point(p);
      open = true;
    }
    sink.Point(q);
    last = q;
  };
  // Where step i's offset starts (after the join at its start) and ends.
  std::vector<Point2>& start = scratch.start;
  std::vector<Point2>& end = scratch.end;
  start.resize(m);
  end.resize(m);
  for (size_t i = 0; i < m; ++i) {
    const Step& s = loop[i];
    const Point2 d = s.b - s.a;
    const Point2 n = (1.0 / Norm(d)) * Point2{-d.y, d.x};
    start[i] = s.a + r * n;
    end[i] = s.b + r * n;
  }
  // Convex joins (right turns: the loop is offset on its left) move the
  // offsets' ends to the arc's first and last vertices.
  std::vector<uint32_t>& arc_begin = scratch.arc_begin;
  std::vector<Point2>& arc = scratch.arc;
  arc_begin.assign(m + 1, 0);
  arc.clear();
  for (size_t i = 0; i < m; ++i) {
    const Step& s = loop[i];
    arc_begin[i] = static_cast<uint32_t>(arc.size());
    if (!(s.turn < 0.0)) continue;
    const int k = std::max(1, static_cast<int>(std::ceil(-s.turn / MaxStep())));
    const double step = s.turn / k;
    const double ch = std::cos(0.5 * step);
    const double sh = std::sin(0.5 * step);
    const double c = ch * ch - sh * sh;  // cos(step)
    const double sn = 2.0 * sh * ch;     // sin(step)
    // The first vertex's direction: the normal (end - b) / r turned by half
    // a step; then a step at a time (rotations, no trigonometry per vertex).
    const Point2 n = (1.0 / r) * (end[i] - s.b);
    Point2 u{n.x * ch - n.y * sh, n.x * sh + n.y * ch};
    const double radius = r / ch;
    for (int j = 0; j < k; ++j) {
      arc.push_back(s.b + radius * u);
      u = Point2{u.x * c - u.y * sn, u.x * sn + u.y * c};
    }
    end[i] = arc[arc_begin[i]];
    start[(i + 1) % m] = arc.back();
  }
  arc_begin[m] = static_cast<uint32_t>(arc.size());
  // Start after a concave join when there is one, so that no run wraps
  // around the loop's start.
  size_t first = 0;
  for (size_t i = 0; i < m; ++i) {
    if (!(loop[i].turn < 0.0)) {
      first = (i + 1) % m;
      break;
    }
  }
  for (size_t c = 0; c < m; ++c) {
    const size_t i = (first + c) % m;
    piece(i, start[i], end[i]);
    const uint32_t b = arc_begin[i];
    const uint32_t e = arc_begin[i + 1];
    for (uint32_t j = b; j + 1 < e; ++j) piece(i, arc[j], arc[j + 1]);
    if (b == e && open) {
      sink.Break();  // A concave join: the next offset starts elsewhere.
      open = false;
    }
  }
  if (open) sink.Break();
}

struct ArraysSink {
  EdgeArrays* out;
  bool any = false;
  void Point(Point2 p) {
    const auto v = static_cast<uint32_t>(out->x.size());
    out->x.push_back(p.x);
    out->y.push_back(p.y);
    if (any) {
      out->from.push_back(v - 1);
      out->to.push_back(v);
      out->chains.link.back() = 1;
    }
    out->chains.vertex.push_back(v);
    out->chains.link.push_back(0);
    any = true;
  }
  void Break() { any = false; }
};

bool RingIsSimple(const EdgeArrays& edges, size_t begin, size_t end) {
  const size_t n = end - begin;
  for (size_t k = begin; k < end; ++k) {
    const Segment2 e = edges.edge(k);
    const size_t next = begin + (k - begin + 1) % n;
    const size_t prev = begin + (k - begin + n - 1) % n;
    // Neighbours meet at their shared vertex only unless they fold back.
    const Segment2 f = edges.edge(next);
    if (Cross(e.b - e.a, f.b - f.a) == 0.0 && Dot(e.b - e.a, f.b - f.a) < 0.0)
      return false;
    bool simple = true;
    const Box2 box = Box2::Of(e);
    auto test = [&](uint32_t j) {
      if (!simple || j < begin || j >= end || j == k || j == next || j == prev) return;
      const Segment2 g = edges.edge(j);
      if (box.Intersects(Box2::Of(g)) && SegmentsIntersect(e, g)) simple = false;
    };
    if (edges.has_index() && n > 64) {
      edges.index.ForEachInBox(box, test);
    } else {
      // Small rings: the later edges of the ring, by their boxes.
      for (size_t j = k + 1; j < end; ++j) test(static_cast<uint32_t>(j));
    }
    if (!simple) return false;
  }
  return true;
}

}  // namespace

EdgeArrays GrowEdges(const EdgeArrays& edges, double r) {
  EdgeArrays out;
  // About 2.5 grown edges per edge on staircases, 3.5 before the covered
  // pieces go.
  out.x.reserve(3 * edges.num_edges());
  out.y.reserve(3 * edges.num_edges());
  out.from.reserve(3 * edges.num_edges());
  out.to.reserve(3 * edges.num_edges());
  out.chains.vertex.reserve(3 * edges.num_edges());
  out.chains.link.reserve(3 * edges.num_edges());
  ArraysSink sink{&out};
  Scratch scratch;
  ForEachLoop(edges,
              [&](const std::vector<Step>& loop) { GrowLoop(loop, r, sink, scratch); });
  return out;
}

std::vector<uint8_t> FreeSides(const Scene& scene) {
  const EdgeArrays& edges = scene.edges();
  std::vector<uint8_t> sides(edges.num_edges(), kLeftSide | kRightSide);
  const size_t nw = scene.workspace().num_edges();
  const uint8_t inside = SignedArea(scene.workspace()) > 0.0 ? kLeftSide : kRightSide;
  for (size_t e = 0; e < nw; ++e) sides[e] = inside;
  for (size_t i = 0; i < scene.obstacles().size(); ++i) {
    const size_t begin = scene.obstacle_edge_begin(i);
    const size_t end = scene.obstacle_edge_begin(i + 1);
    if (!RingIsSimple(edges, begin, end)) continue;
    const double area = SignedArea(scene.obstacles()[i]);
    if (area == 0.0) continue;
    const uint8_t outside = area > 0.0 ? kRightSide : kLeftSide;
    for (size_t e = begin; e < end; ++e) sides[e] = outside;
  }
  return sides;
}

}  // namespace parapath
