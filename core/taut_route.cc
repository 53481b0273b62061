#include "core/taut_route.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <vector>

#include "core/edge_index.h"

namespace parapath {
namespace {

constexpr double kPi = std::numbers::pi;
constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr int kMaxCuts = 3;  // Margin cuts by 4 per corner before giving up.
// A corner's margin is at most this fraction of the string's segments beside
// it: wrapping an arc of radius c around a corner that turns by phi adds
// about c phi to the length, so this keeps the route within a few per cent
// of the string in open space.
constexpr double kSideFraction = 0.1;

Point2 Unit(Point2 d) { return (1.0 / Norm(d)) * d; }
Point2 Dir(double a) { return {std::cos(a), std::sin(a)}; }

// The least distance from v to the part of an edge inside the cone of
// directions within `half` (<= pi / 2) of `axis` (unit), leaving out
// distances within rounding of 0 (edges through v itself).
double FreeSpaceInCone(const EdgeArrays& edges, Point2 v, Point2 axis, double half) {
  const Point2 e1 = Point2{axis.x * std::cos(half) + axis.y * std::sin(half),
                           -axis.x * std::sin(half) + axis.y * std::cos(half)};
  const Point2 e2 = Point2{axis.x * std::cos(half) - axis.y * std::sin(half),
                           axis.x * std::sin(half) + axis.y * std::cos(half)};
  const double touching = 1e-12 * (std::abs(v.x) + std::abs(v.y) + 1e-300);
  double best = kInf;
  auto visit = [&](uint32_t e) {
    const Segment2 s = edges.edge(e);
    // Clip a + t (b - a) to Cross(e1, p - v) >= 0 and Cross(p - v, e2) >= 0.
    double t0 = 0.0;
    double t1 = 1.0;
    const Point2 d = s.b - s.a;
    auto clip = [&](double at0, double slope) {  // at0 + t slope >= 0
      if (slope == 0.0) {
        if (at0 < 0.0) t1 = -1.0;
        return;
      }
      const double t = -at0 / slope;
      if (slope > 0.0) {
        t0 = std::max(t0, t);
      } else {
        t1 = std::min(t1, t);
      }
    };
    clip(Cross(e1, s.a - v), Cross(e1, d));
    clip(Cross(s.a - v, e2), Cross(d, e2));
    if (!(t0 <= t1)) return;
    const double dist = PointSegmentDistance(v, {s.a + t0 * d, s.a + t1 * d});
    if (dist > touching) best = std::min(best, dist);
  };
  if (!edges.has_index()) {
    for (size_t e = 0; e < edges.num_edges(); ++e) visit(static_cast<uint32_t>(e));
    return best;
  }
  edges.index.tree().NearestFirst([&](const Box2& b) { return PointBoxDistance(v, b); },
                                  [&](uint32_t e, double) {
                                    visit(e);
                                    return best * (1.0 + 1e-9);
                                  });
  return best;
}

// The side of the string's line that the obstacle at a corner the string
// passes straight through lies on: +1 left of `dir`, -1 right, 0 unknown
// (from the other ends of the edges that touch the corner).
int ObstacleSide(const EdgeArrays& edges, Point2 corner, Point2 dir) {
  int sum = 0;
  auto visit = [&](uint32_t e) {
    const Segment2 s = edges.edge(e);
    if (PointSegmentDistance(corner, s) >
        1e-12 * (std::abs(corner.x) + std::abs(corner.y)))
      return;
    for (Point2 q : {s.a, s.b}) {
      if (q == corner) continue;
      const double c = Cross(dir, q - corner);
      sum += (c > 0.0) - (c < 0.0);
    }
  };
  if (edges.has_index()) {
    edges.index.ForEachInBox(
        Box2::Of(corner).Grown(1e-12 *
                               (std::abs(corner.x) + std::abs(corner.y) + 1e-300)),
        visit);
  } else {
    for (size_t e = 0; e < edges.num_edges(); ++e) visit(static_cast<uint32_t>(e));
  }
  return (sum > 0) - (sum < 0);
}

struct Bend {
  Point2 corner;
  double base = 0.0;  // Angle of the first point's direction from the corner.
  double turn = 0.0;  // Signed sweep of the arc (the string's turn).
  double margin = 0.0;
  int cuts = 0;
  std::vector<Point2> points;

  [[nodiscard]] double Need(double radius) const {
    return RouteClearance(radius, margin);
  }

  void Place(double radius) {
    const double c = radius + margin;
    const double need = Need(radius);
    // Neighbouring points close enough that the chord keeps the clearance
    // (c cos(spacing / 2) >= need), and at most pi / 4 apart, so that a chain
    // wrapping around the arc bends little more than 1 / c. One point on the
    // bisector when the whole turn fits in one spacing (two would make a
    // link as short as the turn is small).
    const double spacing = std::min(0.25 * kPi, 2.0 * std::acos(std::min(1.0, need / c)));
    const double sweep = std::abs(turn);
    const int count =
        sweep <= spacing
            ? 1
            : std::min(64,
                       1 + static_cast<int>(std::ceil(sweep / std::max(spacing, 1e-3))));
    points.clear();
    for (int k = 0; k < count; ++k) {
      const double a = count == 1 ? base + 0.5 * turn : base + turn * k / (count - 1);
      points.push_back(corner + c * Dir(a));
    }
  }
};

// Sets the bend's margin from the free space around its corner, on the
// route's side, and places its points. False when no margin fits.
bool Prepare(const EdgeArrays& edges, double side, const TautRouteOptions& options,
             Bend* b) {
  const Point2 axis = Dir(b->base + 0.5 * b->turn);
  const double half = std::min(0.5 * kPi, 0.5 * std::abs(b->turn) + 0.25 * kPi);
  const double free_space = FreeSpaceInCone(edges, b->corner, axis, half);
  const double r = options.radius;
  b->margin =
      options.margin_scale * std::min(0.5 * (free_space - r), kSideFraction * side);
  b->margin = std::max(b->margin, options.min_margin);
  if (!(b->margin > 0.0) || !std::isfinite(b->margin)) return false;
  b->Place(r);
  return true;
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
    const double side = std::min(Norm(pts[i] - pts[i - 1]), Norm(pts[i + 1] - pts[i]));
    if (!Prepare(edges, side, options, &b)) return std::nullopt;
    bends.push_back(std::move(b));
  }
  // The links from S and T keep half of the endpoint's spare clearance.
  const double s_need = r + 0.5 * (DistanceToEdges(edges, s) - r);
  const double t_need = r + 0.5 * (DistanceToEdges(edges, t) - r);
  // A link that passes too near a corner that is not one of its bends gets
  // that corner as a bend of its own (the string grazed it), at most this
  // many times.
  int insertions_left = 16 + 2 * static_cast<int>(bends.size());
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
    for (size_t k = 1; k + 1 < route.size(); ++k) {
      const Bend& b = bends[static_cast<size_t>(owner[k])];
      if (DistanceToEdges(edges, route[k]) < b.Need(r)) {
        failed[static_cast<size_t>(owner[k])] = 1;
        any = true;
      }
    }
    std::optional<Bend> inserted;
    size_t insert_at = 0;
    for (size_t k = 0; k + 1 < route.size() && !inserted; ++k) {
      double need = kInf;
      for (size_t j : {k, k + 1}) {
        const int o = owner[j];
        need = std::min(need, o >= 0   ? bends[static_cast<size_t>(o)].Need(r)
                              : j == 0 ? s_need
                                       : t_need);
      }
      const Point2 u = route[k];
      const Point2 w = route[k + 1];
      if (SegmentClearOfEdges(edges, u, w, need)) continue;
      any = true;
      // The corner of the nearest offending edge that lies nearest the link.
      double nearest = kInf;
      Point2 corner;
      auto visit = [&](uint32_t e) {
        const Segment2 seg = edges.edge(e);
        if (SegmentDistance({u, w}, seg) >= need) return;
        for (Point2 q : {seg.a, seg.b}) {
          const double d = PointSegmentDistance(q, {u, w});
          if (d < nearest) {
            nearest = d;
            corner = q;
          }
        }
      };
      if (edges.has_index()) {
        edges.index.ForEachNearSegment(u, w, need, visit);
      } else {
        for (size_t e = 0; e < edges.num_edges(); ++e) visit(static_cast<uint32_t>(e));
      }
      const bool own =
          (owner[k] >= 0 && bends[static_cast<size_t>(owner[k])].corner == corner) ||
          (owner[k + 1] >= 0 &&
           bends[static_cast<size_t>(owner[k + 1])].corner == corner);
      if (!own && nearest < need && insertions_left > 0) {
        // Go around it on the side the link passes it.
        const Point2 dir = Unit(w - u);
        const double along = std::clamp(Dot(corner - u, dir), 0.0, Norm(w - u));
        Point2 n = u + along * dir - corner;
        if (!(Norm(n) > 0.0)) {
          const int obstacle = ObstacleSide(edges, corner, dir);
          if (obstacle == 0) return std::nullopt;
          n = Point2{dir.y, -dir.x};
          if (obstacle < 0) n = -1.0 * n;
        }
        Bend b;
        b.corner = corner;
        b.base = std::atan2(n.y, n.x);
        b.turn = 0.0;
        const double side = std::min(Norm(corner - u), Norm(w - corner));
        if (!Prepare(edges, side, options, &b)) return std::nullopt;
        inserted = std::move(b);
        insert_at = owner[k] >= 0 ? static_cast<size_t>(owner[k]) + 1
                    : k == 0      ? 0
                                  : bends.size();
        --insertions_left;
        break;
      }
      if (owner[k] >= 0) failed[static_cast<size_t>(owner[k])] = 1;
      if (owner[k + 1] >= 0) failed[static_cast<size_t>(owner[k + 1])] = 1;
      // Between S and T alone nothing can be mended.
      if (owner[k] < 0 && owner[k + 1] < 0) return std::nullopt;
    }
    if (inserted) {
      bends.insert(bends.begin() + static_cast<long>(insert_at), *std::move(inserted));
      continue;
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
