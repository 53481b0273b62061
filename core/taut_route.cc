#include "core/taut_route.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <vector>

#include "core/edge_index.h"

namespace parapath {
namespace {

constexpr double kPi = std::numbers::pi;
constexpr int kMaxCuts = 3;  // Margin cuts by 4 per corner before giving up.

Point2 Unit(Point2 d) { return (1.0 / Norm(d)) * d; }

struct Bend {
  Point2 corner;
  double base = 0.0;  // Angle of the first point's direction from the corner.
  double turn = 0.0;  // Signed sweep of the arc (the string's turn).
  double margin = 0.0;
  int cuts = 0;
  std::vector<Point2> points;

  double Need(double radius) const {
    return VisibilityGraph::RouteClearance(radius, margin);
  }

  void Place(double radius) {
    const double c = radius + margin;
    const double need = Need(radius);
    // Neighbouring points close enough that the chord keeps the clearance
    // (c cos(spacing / 2) >= need), and at most pi / 4 apart, so that a chain
    // wrapping around the arc bends little more than 1 / c.
    const double spacing = std::min(0.25 * kPi, 2.0 * std::acos(std::min(1.0, need / c)));
    const double sweep = std::abs(turn);
    const int count =
        sweep <= 1e-9
            ? 1
            : std::min(64,
                       1 + static_cast<int>(std::ceil(sweep / std::max(spacing, 1e-3))));
    points.clear();
    for (int k = 0; k < count; ++k) {
      const double a = count == 1 ? base + 0.5 * turn : base + turn * k / (count - 1);
      points.push_back(corner + c * Point2{std::cos(a), std::sin(a)});
    }
  }
};

// The side of the string's line that the obstacle at a corner the string
// passes straight through lies on: +1 left of `dir`, -1 right, 0 unknown
// (from the other ends of the edges that touch the corner).
int ObstacleSide(const EdgeArrays& edges, Point2 corner, Point2 dir) {
  int sum = 0;
  auto visit = [&](uint32_t e) {
    const Segment2 s = edges.edge(e);
    if (PointSegmentDistance(corner, s) != 0.0) return;
    for (Point2 q : {s.a, s.b}) {
      if (q == corner) continue;
      const double c = Cross(dir, q - corner);
      sum += (c > 0.0) - (c < 0.0);
    }
  };
  if (edges.has_index()) {
    edges.index.ForEachInBox(Box2::Of(corner), visit);
  } else {
    for (size_t e = 0; e < edges.num_edges(); ++e) visit(static_cast<uint32_t>(e));
  }
  return (sum > 0) - (sum < 0);
}

}  // namespace

std::optional<Route> RouteAroundTautPath(const EdgeArrays& edges,
                                         const std::vector<Point2>& taut,
                                         const TautRouteOptions& options) {
  std::vector<Point2> pts;
  for (Point2 p : taut) {
    if (pts.empty() || !(pts.back() == p)) pts.push_back(p);
  }
  if (pts.size() < 2) return std::nullopt;
  const double r = options.radius;
  const Point2 s = pts.front();
  const Point2 t = pts.back();
  std::vector<Bend> bends;
  for (size_t i = 1; i + 1 < pts.size(); ++i) {
    const Point2 a_in = Unit(pts[i] - pts[i - 1]);
    const Point2 a_out = Unit(pts[i + 1] - pts[i]);
    Bend b;
    b.corner = pts[i];
    b.turn = std::atan2(Cross(a_in, a_out), Dot(a_in, a_out));
    int route_side = 0;  // +1: the route passes right of the string (a left turn).
    if (b.turn > 1e-12) {
      route_side = 1;
    } else if (b.turn < -1e-12) {
      route_side = -1;
    } else {
      route_side = ObstacleSide(edges, pts[i], a_in);
      b.turn = 0.0;
      if (route_side == 0) continue;  // Nothing to go around.
    }
    b.base = std::atan2(a_in.y, a_in.x) - route_side * 0.5 * kPi;
    const double free_space = DistanceToEdges(edges, pts[i], /*skip_touching=*/true);
    const double side = std::min(Norm(pts[i] - pts[i - 1]), Norm(pts[i + 1] - pts[i]));
    b.margin = options.margin_scale * std::min(0.5 * (free_space - r), 0.25 * side);
    b.margin = std::max(b.margin, options.min_margin);
    if (!(b.margin > 0.0) || !std::isfinite(b.margin)) return std::nullopt;
    b.Place(r);
    bends.push_back(std::move(b));
  }
  // The links from S and T keep half of the endpoint's spare clearance.
  const double s_need = r + 0.5 * (DistanceToEdges(edges, s) - r);
  const double t_need = r + 0.5 * (DistanceToEdges(edges, t) - r);
  for (;;) {
    // Points in order, with the bend that owns each (-1: S or T).
    std::vector<Point2> route{s};
    std::vector<int> owner{-1};
    for (size_t i = 0; i < bends.size(); ++i) {
      for (Point2 p : bends[i].points) {
        route.push_back(p);
        owner.push_back(static_cast<int>(i));
      }
    }
    route.push_back(t);
    owner.push_back(-1);
    std::vector<char> failed(bends.size(), 0);
    bool any = false;
    auto fail = [&](int i) {
      if (i >= 0) failed[static_cast<size_t>(i)] = 1;
      any = true;
    };
    for (size_t k = 1; k + 1 < route.size(); ++k) {
      const Bend& b = bends[static_cast<size_t>(owner[k])];
      if (DistanceToEdges(edges, route[k]) < b.Need(r)) fail(owner[k]);
    }
    for (size_t k = 0; k + 1 < route.size(); ++k) {
      double need = std::numeric_limits<double>::infinity();
      for (size_t j : {k, k + 1}) {
        const int o = owner[j];
        const double n = o >= 0   ? bends[static_cast<size_t>(o)].Need(r)
                         : j == 0 ? s_need
                                  : t_need;
        need = std::min(need, n);
      }
      if (!SegmentClearOfEdges(edges, route[k], route[k + 1], need)) {
        fail(owner[k]);
        fail(owner[k + 1]);
        // A link between S and T alone, or with both ends fixed, cannot be
        // mended by cutting margins.
        if (owner[k] < 0 && owner[k + 1] < 0) return std::nullopt;
      }
    }
    if (!any) {
      Route out;
      out.points = std::move(route);
      for (size_t k = 0; k + 1 < out.points.size(); ++k) {
        out.length += Norm(out.points[k + 1] - out.points[k]);
      }
      return out;
    }
    for (size_t i = 0; i < bends.size(); ++i) {
      if (failed[i] == 0) continue;
      Bend& b = bends[i];
      if (b.cuts == kMaxCuts || b.margin <= options.min_margin) return std::nullopt;
      ++b.cuts;
      b.margin = std::max(0.25 * b.margin, options.min_margin);
      b.Place(r);
    }
  }
}

}  // namespace parapath
