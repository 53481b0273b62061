#include "core/visibility_graph.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <numbers>
#include <queue>
#include <utility>

namespace parapath {
namespace {

constexpr double kTwoPi = 2.0 * std::numbers::pi;
constexpr double kInf = std::numeric_limits<double>::infinity();

double SegmentDistance(Point2 a, Point2 b, const Segment2& e) {
  if (SegmentsIntersect({a, b}, e)) return 0.0;
  return std::min({PointSegmentDistance(a, e), PointSegmentDistance(b, e),
                   PointSegmentDistance(e.a, {a, b}), PointSegmentDistance(e.b, {a, b})});
}

// Angle of `d` measured from `lo`, in [0, 2 pi).
double AngleFrom(double lo, Point2 d) {
  double a = std::atan2(d.y, d.x) - lo;
  a = std::fmod(a, kTwoPi);
  if (a < 0.0) a += kTwoPi;
  return a;
}

}  // namespace

VisibilityGraph VisibilityGraph::Build(const EdgeArrays& edges, double radius,
                                       double margin) {
  VisibilityGraph g;
  g.edges_ = edges;
  g.route_mode_ = margin > 0.0;
  g.min_clearance_ = g.route_mode_ ? RouteClearance(radius, margin) : 0.0;
  const size_t ne = edges.num_edges();

  // The grid of edge boxes grown by min_clearance.
  double x0 = kInf, y0 = kInf, x1 = -kInf, y1 = -kInf;
  for (size_t v = 0; v < edges.num_vertices(); ++v) {
    x0 = std::min(x0, edges.x[v]);
    y0 = std::min(y0, edges.y[v]);
    x1 = std::max(x1, edges.x[v]);
    y1 = std::max(y1, edges.y[v]);
  }
  const double grow = g.min_clearance_;
  x0 -= grow;
  y0 -= grow;
  x1 += grow;
  y1 += grow;
  Grid& grid = g.grid_;
  const double extent = std::max({x1 - x0, y1 - y0, 1e-300});
  const int cells_per_side =
      std::clamp(static_cast<int>(std::sqrt(static_cast<double>(ne))), 1, 256);
  grid.x0 = x0;
  grid.y0 = y0;
  grid.cell = extent / cells_per_side;
  grid.nx = std::max(1, static_cast<int>(std::ceil((x1 - x0) / grid.cell)));
  grid.ny = std::max(1, static_cast<int>(std::ceil((y1 - y0) / grid.cell)));
  auto cell_of = [&](double v, double origin, int n) {
    return std::clamp(static_cast<int>(std::floor((v - origin) / grid.cell)), 0, n - 1);
  };
  std::vector<std::vector<uint32_t>> buckets(static_cast<size_t>(grid.nx) * grid.ny);
  for (size_t i = 0; i < ne; ++i) {
    const Segment2 e = edges.edge(i);
    const int cx0 = cell_of(std::min(e.a.x, e.b.x) - grow, grid.x0, grid.nx);
    const int cx1 = cell_of(std::max(e.a.x, e.b.x) + grow, grid.x0, grid.nx);
    const int cy0 = cell_of(std::min(e.a.y, e.b.y) - grow, grid.y0, grid.ny);
    const int cy1 = cell_of(std::max(e.a.y, e.b.y) + grow, grid.y0, grid.ny);
    for (int cy = cy0; cy <= cy1; ++cy) {
      for (int cx = cx0; cx <= cx1; ++cx) {
        buckets[static_cast<size_t>(cy) * grid.nx + cx].push_back(
            static_cast<uint32_t>(i));
      }
    }
  }
  grid.start.assign(buckets.size() + 1, 0);
  for (size_t c = 0; c < buckets.size(); ++c) {
    grid.start[c + 1] = grid.start[c] + static_cast<uint32_t>(buckets[c].size());
  }
  grid.index.reserve(grid.start.back());
  for (const auto& b : buckets) grid.index.insert(grid.index.end(), b.begin(), b.end());

  // Wedges at every distinct vertex.
  std::map<std::pair<double, double>, std::vector<double>> directions;
  for (size_t i = 0; i < ne; ++i) {
    const Segment2 e = edges.edge(i);
    if (e.a == e.b) continue;
    directions[{e.a.x, e.a.y}].push_back(std::atan2(e.b.y - e.a.y, e.b.x - e.a.x));
    directions[{e.b.x, e.b.y}].push_back(std::atan2(e.a.y - e.b.y, e.a.x - e.b.x));
  }
  for (auto& [key, angles] : directions) {
    std::sort(angles.begin(), angles.end());
    const Point2 v{key.first, key.second};
    for (size_t i = 0; i < angles.size(); ++i) {
      const double lo = angles[i];
      double len = i + 1 < angles.size() ? angles[i + 1] - lo : angles[0] + kTwoPi - lo;
      if (angles.size() == 1) len = kTwoPi;
      // Route mode keeps convex corners; bound mode also keeps straight ones
      // (len = pi to rounding), where a taut path runs along a wall made of
      // collinear edges.
      if (!(len > std::numbers::pi + (g.route_mode_ ? 1e-12 : -1e-9))) continue;
      if (!g.route_mode_) {
        g.nodes_.push_back({v, v, lo, len, 0.0, 0.0});
        continue;
      }
      // Route mode: points on an arc of radius c = radius + m around the
      // corner, from the normal of its first edge to that of its last, close
      // enough that the chord between neighbours keeps the link clearance
      // (c cos(spacing / 2) >= RouteClearance), so that a route can wrap
      // around the corner. m = margin, then margin / 4, ... when the arc is
      // too near other edges. The spacing is at most pi / 4, so that a chain
      // of parabolas wrapping around the arc bends little more than 1 / c.
      const double span = len - std::numbers::pi;
      for (double m = margin; m >= margin / 64.0; m /= 4.0) {
        const double c = radius + m;
        const double max_spacing =
            std::min(0.25 * std::numbers::pi,
                     2.0 * std::acos(std::min(1.0, g.min_clearance_ / c)));
        const int count =
            span <= 1e-9 ? 1
                         : std::min(64, 1 + static_cast<int>(std::ceil(
                                                span / std::max(max_spacing, 1e-3))));
        const double spacing = count > 1 ? span / (count - 1) : 0.0;
        std::vector<Node> arc;
        for (int k = 0; k < count; ++k) {
          const double phi =
              count > 1 ? lo + 0.5 * std::numbers::pi + spacing * k : lo + 0.5 * len;
          const Point2 normal{std::cos(phi), std::sin(phi)};
          const Point2 p = v + c * normal;
          if (g.PointClear(p)) {
            arc.push_back({p, v, lo, len, phi, 0.5 * spacing});
          }
        }
        if (arc.size() == static_cast<size_t>(count)) {
          g.nodes_.insert(g.nodes_.end(), arc.begin(), arc.end());
          break;
        }
      }
    }
  }

  return g;
}

bool VisibilityGraph::PointClear(Point2 p) const {
  // Every edge nearer p than min_clearance has its grown box over p's cell.
  const Grid& g = grid_;
  const int cx =
      std::clamp(static_cast<int>(std::floor((p.x - g.x0) / g.cell)), 0, g.nx - 1);
  const int cy =
      std::clamp(static_cast<int>(std::floor((p.y - g.y0) / g.cell)), 0, g.ny - 1);
  const size_t c = static_cast<size_t>(cy) * g.nx + cx;
  for (uint32_t k = g.start[c]; k < g.start[c + 1]; ++k) {
    if (PointSegmentDistance(p, edges_.edge(g.index[k])) < min_clearance_) return false;
  }
  return true;
}

int VisibilityGraph::SideAlong(const Node& n, Point2 dir) const {
  if (route_mode_) return 0;
  // A wall's end: its one wedge is every direction, both sides of the wall.
  if (n.wedge_len >= kTwoPi) return 0;
  const double rel = AngleFrom(n.wedge_lo, dir);
  const double tol = 1e-12;
  if (rel <= tol || rel >= kTwoPi - tol) return 1;    // Wedge counter-clockwise of dir.
  if (std::abs(rel - n.wedge_len) <= tol) return -1;  // Wedge clockwise of dir.
  return 0;
}

bool VisibilityGraph::Tangent(const Node& n, Point2 dir) const {
  if (route_mode_) {
    // A taut route leaves an arc point along the arc, within half the arc's
    // spacing (plus slack) of its tangent, that is, nearly perpendicular to
    // the point's normal.
    const double along = std::abs(Dot(dir, {std::cos(n.normal), std::sin(n.normal)}));
    return along <=
           std::sin(std::min(0.5 * std::numbers::pi, n.half_spacing + 0.1)) * Norm(dir);
  }
  const double tol = 1e-12;
  return AngleFrom(n.wedge_lo, dir) <= n.wedge_len + tol &&
         AngleFrom(n.wedge_lo, -1.0 * dir) <= n.wedge_len + tol;
}

bool VisibilityGraph::EdgeBlocks(size_t i, Point2 a, Point2 b) const {
  const Segment2 e = edges_.edge(i);
  if (route_mode_) return SegmentDistance(a, b, e) < min_clearance_;
  // Bound mode: edges at the link's own ends are the nodes' wedges (the
  // tangency test covers them); any other edge that touches the link blocks
  // it. A taut path that grazes a third corner is the path through that
  // corner's node instead, of the same length, so no length is lost; what is
  // lost is passing through a point where two obstacles touch, which no path
  // with clearance > 0 can do either.
  if (e.a == a || e.a == b || e.b == a || e.b == b) return false;
  return SegmentsIntersect({a, b}, e);
}

bool VisibilityGraph::SegmentFree(Point2 a, Point2 b) const {
  const Grid& g = grid_;
  auto cell = [&](double v, double origin, int n) {
    return std::clamp(static_cast<int>(std::floor((v - origin) / g.cell)), 0, n - 1);
  };
  int cx = cell(a.x, g.x0, g.nx);
  int cy = cell(a.y, g.y0, g.ny);
  const int ex = cell(b.x, g.x0, g.nx);
  const int ey = cell(b.y, g.y0, g.ny);
  const double dx = b.x - a.x;
  const double dy = b.y - a.y;
  const int sx = dx > 0.0 ? 1 : -1;
  const int sy = dy > 0.0 ? 1 : -1;
  double t_max_x = dx != 0.0 ? (g.x0 + (cx + (dx > 0.0)) * g.cell - a.x) / dx : kInf;
  double t_max_y = dy != 0.0 ? (g.y0 + (cy + (dy > 0.0)) * g.cell - a.y) / dy : kInf;
  const double t_dx = dx != 0.0 ? g.cell / std::abs(dx) : kInf;
  const double t_dy = dy != 0.0 ? g.cell / std::abs(dy) : kInf;
  for (int steps = 0; steps <= g.nx + g.ny + 2; ++steps) {
    const size_t c = static_cast<size_t>(cy) * g.nx + cx;
    for (uint32_t k = g.start[c]; k < g.start[c + 1]; ++k) {
      if (EdgeBlocks(g.index[k], a, b)) return false;
    }
    if (cx == ex && cy == ey) break;
    if (t_max_x < t_max_y) {
      t_max_x += t_dx;
      cx += sx;
    } else {
      t_max_y += t_dy;
      cy += sy;
    }
    if (cx < 0 || cy < 0 || cx >= g.nx || cy >= g.ny) break;
  }
  return true;
}

std::optional<Route> VisibilityGraph::ShortestRoute(Point2 s, Point2 t) const {
  // A* with the straight distance to t (consistent, so a node is final when
  // it is taken off the heap), and links tested only when they would improve
  // a node: most of the N^2 candidate links are never tested.
  const size_t nn = nodes_.size();
  const uint32_t src = static_cast<uint32_t>(nn);
  const uint32_t dst = static_cast<uint32_t>(nn + 1);
  auto pos = [&](uint32_t i) { return i == src ? s : i == dst ? t : nodes_[i].p; };
  auto link = [&](uint32_t a, uint32_t b) {
    const Point2 d = pos(b) - pos(a);
    if (d == Point2{0.0, 0.0}) return false;
    if (a < nn && !Tangent(nodes_[a], d)) return false;
    if (b < nn && !Tangent(nodes_[b], d)) return false;
    // A link along an edge runs on one side of it: both wedges there (a
    // side of 0 is either: not along an edge there, or a wall's end).
    if (a < nn && b < nn) {
      const int side_a = SideAlong(nodes_[a], d);
      const int side_b = SideAlong(nodes_[b], -1.0 * d);
      if (side_a != 0 && side_b != 0 && side_a != -side_b) return false;
    }
    return SegmentFree(pos(a), pos(b));
  };
  std::vector<double> dist(nn + 2, kInf);
  std::vector<uint32_t> prev(nn + 2, UINT32_MAX);
  std::vector<char> done(nn + 2, 0);
  using Item = std::pair<double, uint32_t>;  // (dist + distance to t, node)
  std::priority_queue<Item, std::vector<Item>, std::greater<>> heap;
  dist[src] = 0.0;
  heap.push({Norm(t - s), src});
  while (!heap.empty()) {
    const uint32_t u = heap.top().second;
    heap.pop();
    if (done[u]) continue;
    done[u] = 1;
    if (u == dst) break;
    const Point2 pu = pos(u);
    for (uint32_t v = 0; v < nn + 2; ++v) {
      if (done[v] || v == src) continue;
      const double w = Norm(pos(v) - pu);
      if (!(dist[u] + w < dist[v])) continue;
      if (!link(u, v)) continue;
      dist[v] = dist[u] + w;
      prev[v] = u;
      heap.push({dist[v] + Norm(t - pos(v)), v});
    }
  }
  if (dist[dst] == kInf) return std::nullopt;
  Route route;
  route.length = dist[dst];
  for (uint32_t v = dst; v != UINT32_MAX; v = prev[v]) route.points.push_back(pos(v));
  std::reverse(route.points.begin(), route.points.end());
  return route;
}

}  // namespace parapath
