#include "core/ellipse_filter.h"

#include <algorithm>
#include <cmath>
#include <cstddef>

namespace parapath {
namespace {

double Hypot(Point2 v) { return std::sqrt(v.x * v.x + v.y * v.y); }

double SumAt(Point2 p, Point2 s, Point2 t) { return Hypot(p - s) + Hypot(p - t); }

// The rounding allowance of a length test with foci s and t.
double Slack(Point2 s, Point2 t, double length) {
  return 1e-9 * (std::max({std::abs(s.x), std::abs(s.y), std::abs(t.x), std::abs(t.y)}) +
                 std::abs(length));
}

}  // namespace

double DistanceSum(const Segment2& segment, Point2 s, Point2 t) {
  const Point2 a = segment.a;
  const Point2 d = segment.b - segment.a;
  const double dd = Dot(d, d);
  const double at_ends = std::min(SumAt(segment.a, s, t), SumAt(segment.b, s, t));
  if (!(dd > 0.0)) return at_ends;
  // Sides of S and T relative to the line (d x (P - A)).
  const double side_s = Cross(d, s - a);
  const double side_t = Cross(d, t - a);
  Point2 minimiser;
  if ((side_s > 0.0 && side_t < 0.0) || (side_s < 0.0 && side_t > 0.0)) {
    // The line crosses ST between S and T.
    minimiser = s + (side_s / (side_s - side_t)) * (t - s);
  } else if (side_s == 0.0 && side_t == 0.0) {
    // S and T on the line: the segment's point nearest to either of them.
    double best = at_ends;
    for (const Point2 p : {s, t}) {
      const double u = std::clamp(Dot(p - a, d) / dd, 0.0, 1.0);
      best = std::min(best, SumAt(a + u * d, s, t));
    }
    return best;
  } else {
    // Same side (or one of them on the line): T reflected in the line is T',
    // and the minimiser is where S T' crosses the line.
    const Point2 normal{-d.y, d.x};  // d x normal = |d|^2.
    const Point2 t_reflected = t - (2.0 * side_t / dd) * normal;
    minimiser = s + (side_s / (side_s + side_t)) * (t_reflected - s);
  }
  const double u = std::clamp(Dot(minimiser - a, d) / dd, 0.0, 1.0);
  return std::min(at_ends, SumAt(a + u * d, s, t));
}

void EdgesMeetingEllipse(const EdgeArrays& edges, Point2 s, Point2 t, double length,
                         std::vector<uint32_t>* out) {
  const double magnitude =
      std::max({std::abs(s.x), std::abs(s.y), std::abs(t.x), std::abs(t.y)}) +
      std::abs(length);
  const double slack = Slack(s, t, length);
  const double limit = length + slack;
  // The ellipse lies in the box |(P - C) . u| <= a, |(P - C) . n| <= b in its
  // own axes (u along ST, n across), a = limit / 2, b = sqrt(a^2 - c^2) with
  // c = |ST| / 2; an edge whose two ends lie beyond one side of that box
  // (grown by the slack and 1e-9 of a for the rounding of the projections)
  // misses it, and the others take DistanceSum.
  const Point2 center = 0.5 * (s + t);
  const Point2 l = t - s;
  const double focal = 0.5 * Hypot(l);
  const double a = 0.5 * limit;
  const double b = std::sqrt(std::max(0.0, a * a - focal * focal));
  const Point2 u = focal > 0.0 ? (0.5 / focal) * l : Point2{1.0, 0.0};
  const double grow = slack + 1e-9 * (a + magnitude);
  const double reach_u = a + grow;
  const double reach_n = b + grow;
  if (edges.has_index()) {
    // The index names a superset of the edges that meet the ellipse (its
    // test is conservative: edge_index.h); DistanceSum decides, as below.
    const size_t first = out->size();
    edges.index.ForEachInEllipse(s, t, limit, [&](uint32_t i) {
      if (DistanceSum(edges.edge(i), s, t) <= limit) out->push_back(i);
    });
    std::sort(out->begin() + static_cast<std::ptrdiff_t>(first), out->end());
    return;
  }
  const size_t n = edges.num_edges();
  for (size_t i = 0; i < n; ++i) {
    const uint32_t f = edges.from[i];
    const uint32_t g = edges.to[i];
    const double ax = edges.x[f] - center.x;
    const double ay = edges.y[f] - center.y;
    const double bx = edges.x[g] - center.x;
    const double by = edges.y[g] - center.y;
    const double au = ax * u.x + ay * u.y;
    const double bu = bx * u.x + by * u.y;
    if ((au > reach_u && bu > reach_u) || (au < -reach_u && bu < -reach_u)) continue;
    const double an = ay * u.x - ax * u.y;
    const double bn = by * u.x - bx * u.y;
    if ((an > reach_n && bn > reach_n) || (an < -reach_n && bn < -reach_n)) continue;
    if (DistanceSum(edges.edge(i), s, t) <= limit)
      out->push_back(static_cast<uint32_t>(i));
  }
}

EllipseEdgeFilter::EllipseEdgeFilter(const EdgeArrays& edges, Point2 s, Point2 t)
    : edges_(edges), s_(s), t_(t) {
  // With an index, each call asks it (work near the ellipse only); the
  // per-edge bounds below would read every edge once per query.
  if (edges.has_index()) return;
  const size_t n = edges.num_edges();
  bound_.resize(n);
  sum_.assign(n, -1.0);
  const Point2 center = 0.5 * (s + t);
  const Point2 l = t - s;
  const double focal = 0.5 * Hypot(l);
  const Point2 u = focal > 0.0 ? (0.5 / focal) * l : Point2{1.0, 0.0};
  const double focal2 = focal * focal;
  const double st_magnitude =
      std::max({std::abs(s.x), std::abs(s.y), std::abs(t.x), std::abs(t.y)});
  for (size_t i = 0; i < n; ++i) {
    const uint32_t f = edges.from[i];
    const uint32_t g = edges.to[i];
    const double ax = edges.x[f] - center.x;
    const double ay = edges.y[f] - center.y;
    const double bx = edges.x[g] - center.x;
    const double by = edges.y[g] - center.y;
    // Both ends beyond one side of the box of length X (half-axes X / 2 and
    // sqrt(X^2 / 4 - c^2)) means X < 2 min|.| along u, or X < 2 sqrt(min|.|^2
    // + c^2) across: the bound is the larger, kept squared (no root).
    const double au = ax * u.x + ay * u.y;
    const double bu = bx * u.x + by * u.y;
    const double an = ay * u.x - ax * u.y;
    const double bn = by * u.x - bx * u.y;
    const double along = au * bu > 0.0 ? std::min(std::abs(au), std::abs(bu)) : 0.0;
    const double across = an * bn > 0.0 ? std::min(std::abs(an), std::abs(bn)) : 0.0;
    const double bound_sq = std::max(
        4.0 * along * along, across > 0.0 ? 4.0 * (across * across + focal2) : 0.0);
    // Rounding: 1e-9 of the magnitudes, as EdgesMeetingEllipse's box
    // (squared: twice the relative slack).
    const double reach_sq = std::max(st_magnitude * st_magnitude, 0.25 * bound_sq);
    bound_[i] = bound_sq * (1.0 - 8e-9) - 16e-9 * reach_sq;
  }
}

size_t EllipseEdgeFilter::CountCandidates(double length) const {
  const double limit = length + Slack(s_, t_, length);
  if (edges_.has_index()) {
    size_t count = 0;
    edges_.index.ForEachInEllipse(s_, t_, limit, [&](uint32_t) { ++count; });
    return count;
  }
  const double limit_sq = limit * limit;
  size_t count = 0;
  for (const double b : bound_) count += static_cast<size_t>(b <= limit_sq);
  return count;
}

void EllipseEdgeFilter::Select(double length, std::vector<uint32_t>* out) {
  if (edges_.has_index()) {
    EdgesMeetingEllipse(edges_, s_, t_, length, out);
    return;
  }
  const double limit = length + Slack(s_, t_, length);
  const double limit_sq = limit * limit;
  const size_t n = bound_.size();
  for (size_t i = 0; i < n; ++i) {
    if (bound_[i] > limit_sq) continue;
    if (sum_[i] < 0.0) sum_[i] = DistanceSum(edges_.edge(i), s_, t_);
    if (sum_[i] <= limit) out->push_back(static_cast<uint32_t>(i));
  }
}

}  // namespace parapath
