#include "core/chain_planner.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <utility>
#include <vector>

#include "core/any_angle_search.h"
#include "core/edge_index.h"
#include "core/heading_kernel.h"
#include "core/heading_planner.h"
#include "core/path_verifier.h"
#include "core/quadratic_bezier.h"
#include "core/query_frame.h"
#include "core/status_macros.h"
#include "core/taut_route.h"
#include "core/visibility_graph.h"

namespace parapath {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kMinArm = 1e-6;

struct Leg {
  QuadraticBezier curve;
  double clearance;
};

class ChainBuilder {
 public:
  ChainBuilder(const Scene& scene, const CurveRequirements& req, const StopToken& stop)
      : scene_(scene), req_(req), stop_(stop) {}

  // The leg from `from` (tangent along `dir`, unit) to `to` with control point
  // `q` = from + lambda dir: Geometry Mapping on its heading ray says whether
  // q is clear, then the closed-form check decides. The curve lies in its
  // control triangle, so only the edges there can block q: the ray maps those
  // (from the scene's index), and the check, against every edge, decides.
  std::optional<Leg> TryLeg(Point2 from, Point2 dir, double lambda, Point2 q, Point2 to) {
    ++mapped_;
    const QueryFrame frame = QueryFrame::Create(from, to, scene_.workspace());
    const HeadingRay ray =
        HeadingRay::Create(from, to, std::atan2(dir.y, dir.x), frame.r_star());
    const double mu = lambda / ray.lambda_max();
    bool clear = false;
    const EdgeArrays& edges = scene_.edges();
    EdgeArrays near;
    auto take = [&](uint32_t e) {
      const Segment2 s = edges.edge(e);
      near.AppendSegment(s.a, s.b);
    };
    if (edges.has_index()) {
      edges.index.ForEachInTriangle(from, q, to, take);
    } else {
      for (size_t e = 0; e < edges.num_edges(); ++e) take(static_cast<uint32_t>(e));
    }
    const IntervalSet clear_set = ray.ClearSet(near);
    for (const Interval& iv : clear_set.intervals()) {
      if (iv.lo < mu && mu < iv.hi) clear = true;
    }
    if (!clear) return std::nullopt;
    const QuadraticBezier curve(from, q, to);
    const CurveCheck check = CheckCurve(curve, scene_.edges());
    if (!MeetsRequirements(curve, check, req_)) return std::nullopt;
    return Leg{curve, check.clearance};
  }

  std::optional<Leg> Straight(Point2 from, Point2 to) {
    const Point2 d = to - from;
    const double len = Norm(d);
    return TryLeg(from, (1.0 / len) * d, 0.5 * len, 0.5 * (from + to), to);
  }

  // Legs along the polyline pts (>= 2 points), leaving pts[0] along the first
  // segment and reaching pts.back() along the last.
  bool AlongPolyline(const std::vector<Point2>& pts, std::vector<Leg>* legs) {
    const size_t n = pts.size() - 1;  // Segments.
    if (n == 1) {
      std::optional<Leg> leg = Straight(pts[0], pts[1]);
      if (!leg) return false;
      legs->push_back(*leg);
      return true;
    }
    std::vector<double> len(n);
    std::vector<Point2> dir(n);
    std::vector<Point2> mid(n);
    for (size_t j = 0; j < n; ++j) {
      const Point2 d = pts[j + 1] - pts[j];
      len[j] = Norm(d);
      dir[j] = (1.0 / len[j]) * d;
      mid[j] = 0.5 * (pts[j] + pts[j + 1]);
    }
    Point2 cursor = pts[0];
    for (size_t i = 1; i < n; ++i) {
      if (!stop_.Check().ok()) return false;
      const bool first = i == 1;
      const bool last = i == n - 1;
      const double avail_in = first ? len[0] : 0.5 * len[i - 1];
      const double avail_out = last ? len[n - 1] : 0.5 * len[i];
      std::optional<Leg> corner;
      // Both arms equally long: a lopsided leg bends hard at its short end.
      const double arm = std::min(avail_in, avail_out);
      // Arms shorter than kMinArm times the coordinates' size would leave the
      // joint's tangent direction to rounding (an error of about 1e-16 / that
      // ratio, radians).
      const double min_arm = kMinArm * (std::abs(pts[i].x) + std::abs(pts[i].y) + arm);
      for (double frac = 1.0;
           frac >= kMinCornerFraction && frac * arm >= min_arm && !corner; frac *= 0.5) {
        const double d_in = frac * arm;
        const double d_out = frac * arm;
        Point2 wa = pts[i] - d_in * dir[i - 1];
        Point2 wb = pts[i] + d_out * dir[i];
        // Joints shared with the neighbouring corner's leg, bit for bit.
        if (frac == 1.0 && arm == avail_in) wa = first ? pts[0] : mid[i - 1];
        if (frac == 1.0 && arm == avail_out) wb = last ? pts[n] : mid[i];
        // A joint very near the last leg's end (or T) is that end: a leg
        // between them would be all rounding, its direction with it.
        if (Norm(wa - cursor) <= 1e-3 * d_in) wa = cursor;
        if (last && Norm(wb - pts[n]) <= 1e-3 * d_out) wb = pts[n];
        corner = TryLeg(wa, dir[i - 1], d_in, pts[i], wb);
      }
      if (!corner) return false;
      if (!(cursor == corner->curve.p0())) {
        std::optional<Leg> gap = Straight(cursor, corner->curve.p0());
        if (!gap) return false;
        legs->push_back(*gap);
      }
      legs->push_back(*corner);
      cursor = corner->curve.p2();
    }
    if (!(cursor == pts[n])) {
      std::optional<Leg> gap = Straight(cursor, pts[n]);
      if (!gap) return false;
      legs->push_back(*gap);
    }
    return true;
  }

  int mapped() const { return mapped_; }

 private:
  const Scene& scene_;
  CurveRequirements req_;
  const StopToken& stop_;
  int mapped_ = 0;
};

// Where the ray p + lambda u (lambda > 0) meets the ray w - mu a (mu > 0).
std::optional<Point2> MeetBehind(Point2 p, Point2 u, Point2 w, Point2 a, double* lambda) {
  const double det = Cross(u, a);
  if (std::abs(det) <= 1e-12) return std::nullopt;
  const Point2 v = w - p;
  const double l = Cross(v, a) / det;
  const double m = Cross(u, v) / det;
  if (!(l > 0.0 && m > 0.0)) return std::nullopt;
  *lambda = l;
  return p + l * u;
}

constexpr double kJointFractions[] = {0.5, 0.25, 0.75, 0.125, 0.875};
constexpr double kArmFractions[] = {0.3, 0.6, 1.0};
constexpr size_t kHeadingSegments = 4;

Point2 Unit(Point2 d) { return (1.0 / Norm(d)) * d; }

// Legs from pts[0] leaving along u (unit) that join the route at a point W
// of one of its first segments, arriving along the route: one leg whose
// control point is where the ray pts[0] + lambda u meets the route's line
// behind W, or else two legs (pts[0], Q1, J), (J, Q2, W) with Q1 = pts[0] +
// l1 u, Q2 = W - l2 a and J the middle of Q1 Q2 (so Q1, J, Q2 are collinear
// with J between). `rest` is the route from W on.
bool ConnectHeading(ChainBuilder* b, const std::vector<Point2>& pts, Point2 u,
                    std::vector<Leg>* legs, std::vector<Point2>* rest) {
  const Point2 s = pts[0];
  const Point2 a0 = Unit(pts[1] - pts[0]);
  if (std::abs(Cross(u, a0)) <= 1e-15 && Dot(u, a0) > 0.0) {
    *rest = pts;  // Already along the route.
    return true;
  }
  auto take = [&](size_t j, Point2 w) {
    rest->assign({w});
    rest->insert(rest->end(), pts.begin() + static_cast<long>(j) + 1, pts.end());
  };
  const size_t segments = std::min(pts.size() - 1, kHeadingSegments);
  // Segment 0's line runs through pts[0] itself: no meeting point there.
  for (size_t j = 1; j < segments; ++j) {
    const Point2 a = Unit(pts[j + 1] - pts[j]);
    for (double f : kJointFractions) {
      const Point2 w = pts[j] + f * (pts[j + 1] - pts[j]);
      double lambda = 0.0;
      const std::optional<Point2> q = MeetBehind(s, u, w, a, &lambda);
      if (!q) continue;
      if (std::optional<Leg> leg = b->TryLeg(s, u, lambda, *q, w)) {
        legs->push_back(*leg);
        take(j, w);
        return true;
      }
    }
  }
  for (size_t j = 0; j < segments; ++j) {
    const Point2 a = Unit(pts[j + 1] - pts[j]);
    for (double f : kJointFractions) {
      const Point2 w = pts[j] + f * (pts[j + 1] - pts[j]);
      const double reach = Norm(w - s);
      for (double f1 : kArmFractions) {
        for (double f2 : kArmFractions) {
          const Point2 q1 = s + (f1 * reach) * u;
          const Point2 q2 = w - (f2 * reach) * a;
          if (q1 == q2) continue;
          const Point2 joint = 0.5 * (q1 + q2);
          std::optional<Leg> first = b->TryLeg(s, u, f1 * reach, q1, joint);
          if (!first) continue;
          std::optional<Leg> second =
              b->TryLeg(joint, Unit(q2 - q1), Norm(q2 - joint), q2, w);
          if (!second) continue;
          legs->push_back(*first);
          legs->push_back(*second);
          take(j, w);
          return true;
        }
      }
    }
  }
  return false;
}

Leg Reversed(const Leg& leg) {
  return {QuadraticBezier(leg.curve.p2(), leg.curve.p1(), leg.curve.p0()), leg.clearance};
}

// Legs for the route, with the heading connectors.
bool LegsForRoute(ChainBuilder* b, const std::vector<Point2>& route,
                  const PlanOptions& options, std::vector<Leg>* legs) {
  std::vector<Point2> pts = route;
  std::vector<Leg> head;
  std::vector<Leg> tail;
  if (options.start_heading.has_value()) {
    const Point2 u{std::cos(*options.start_heading), std::sin(*options.start_heading)};
    std::vector<Point2> rest;
    if (!ConnectHeading(b, pts, u, &head, &rest)) return false;
    pts = std::move(rest);
  }
  if (options.goal_heading.has_value()) {
    // The same from T backwards, then reversed.
    const Point2 g{std::cos(*options.goal_heading), std::sin(*options.goal_heading)};
    std::vector<Point2> back(pts.rbegin(), pts.rend());
    std::vector<Point2> rest;
    if (!ConnectHeading(b, back, -1.0 * g, &tail, &rest)) return false;
    std::reverse(tail.begin(), tail.end());
    for (Leg& leg : tail) leg = Reversed(leg);
    pts.assign(rest.rbegin(), rest.rend());
  }
  std::vector<Leg> middle;
  if (!b->AlongPolyline(pts, &middle)) return false;
  legs->insert(legs->end(), head.begin(), head.end());
  legs->insert(legs->end(), middle.begin(), middle.end());
  legs->insert(legs->end(), tail.begin(), tail.end());
  return true;
}

}  // namespace

absl::StatusOr<ChainResult> PlanChain(const Scene& scene, Point2 start, Point2 goal,
                                      const PlanOptions& options, const StopToken& stop) {
  ChainResult result;
  const EdgeArrays& edges = scene.edges();
  const QueryFrame frame = QueryFrame::Create(start, goal, scene.workspace());
  const NavMesh& mesh = scene.nav_mesh();
  ASSIGN_OR_RETURN(std::optional<AnyAnglePath> bound,
                   ShortestOrBoundedPath(mesh, edges, start, goal, AnyAngleOptions(),
                                         kExactRouteNodes, kRouteWeight, stop));
  if (!bound.has_value()) return result;
  result.connected = true;
  result.lower_bound = bound->lower_bound;
  result.exact_bound = bound->exact;
  result.nodes_expanded = bound->nodes_expanded;

  const double r = options.robot_radius;
  // The string for the robot: passages narrower than its diameter are closed
  // (a triangle side shorter than 2 r has both ends on edges, and a disc
  // crossing it would come within r of one of them).
  std::optional<AnyAnglePath> taut = *bound;
  if (r > 0.0) {
    AnyAngleOptions robot;
    robot.min_side = 2.0 * r;
    ASSIGN_OR_RETURN(taut, ShortestOrBoundedPath(mesh, edges, start, goal, robot,
                                                 kExactRouteNodes, kRouteWeight, stop));
    if (!taut.has_value()) return result;
    result.nodes_expanded += taut->nodes_expanded;
  }
  const CurveRequirements req{RequiredClearance(r, frame.r_star()),
                              options.max_curvature};
  ChainBuilder builder(scene, req, stop);
  TautRouteOptions route_options;
  route_options.radius = r;
  // A chain that wraps around an arc of radius c bends about 1 / c (pi / 4
  // arc spacing: 1 / (c cos^2(pi / 8))): make c = 1.25 / max_curvature.
  if (options.max_curvature.has_value()) {
    route_options.min_margin = std::max(0.0, 1.25 / *options.max_curvature - r);
  }
  // The chain along a free route, when every leg fits.
  auto chain_along = [&](const Route& route) -> bool {
    std::vector<Leg> legs;
    if (!LegsForRoute(&builder, route.points, options, &legs)) return false;
    PlannedPath path;
    path.start = start;
    path.goal = goal;
    path.control = legs.front().curve.p1();
    path.clearance = kInf;
    for (const Leg& leg : legs) {
      path.segments.push_back({leg.curve.p0(), leg.curve.p1(), leg.curve.p2()});
      path.length += leg.curve.ArcLength();
      path.clearance = std::min(path.clearance, leg.clearance);
      path.max_curvature = std::max(path.max_curvature, LegMaxCurvature(leg.curve));
    }
    if (options.path_samples >= 2) {
      const double n_legs = static_cast<double>(legs.size());
      for (uint32_t i = 0; i < options.path_samples; ++i) {
        const double u = n_legs * i / (options.path_samples - 1);
        const size_t k = std::min(static_cast<size_t>(u), legs.size() - 1);
        path.samples.push_back(legs[k].curve.Eval(u - static_cast<double>(k)));
      }
    }
    result.path = std::move(path);
    return true;
  };
  for (int attempt = 0; attempt < 3; ++attempt, route_options.margin_scale /= 16.0) {
    RETURN_IF_ERROR(stop.Check());
    const std::optional<Route> route =
        RouteAroundTautPath(edges, taut->points, route_options);
    if (route && chain_along(*route)) return result;
  }
  // The fallback: the route of a visibility graph over every corner pushed
  // out by a margin (visibility_graph.h), which finds a free route wherever
  // one with that margin exists, but costs O(corners^2) link tests: only on
  // scenes of up to kVisibilityFallbackEdges edges. On grids of pixel noise
  // (corners a fraction of a cell apart) the taut string's corners can leave
  // no margin that RouteAroundTautPath accepts.
  if (edges.num_edges() > kVisibilityFallbackEdges) return result;
  result.visibility_fallback = true;
  const double spare =
      std::min(DistanceToEdges(edges, start), DistanceToEdges(edges, goal)) - r;
  double margin = std::min(0.01 * frame.r_star(), 64.0 * spare);
  if (options.max_curvature.has_value()) {
    margin = std::max(margin, 1.25 / *options.max_curvature - r);
  }
  for (int attempt = 0; attempt < 3; ++attempt, margin /= 16.0) {
    RETURN_IF_ERROR(stop.Check());
    const VisibilityGraph graph = VisibilityGraph::Build(edges, r, margin);
    const std::optional<Route> route = graph.ShortestRoute(start, goal);
    if (route && chain_along(*route)) return result;
  }
  return result;
}

double MaxTangentJump(const std::vector<PathSegment>& segments) {
  double worst = 0.0;
  for (size_t i = 0; i + 1 < segments.size(); ++i) {
    const Point2 a = segments[i].goal - segments[i].control;
    const Point2 b = segments[i + 1].control - segments[i + 1].start;
    worst = std::max(worst, std::atan2(std::abs(Cross(a, b)), Dot(a, b)));
  }
  return worst;
}

}  // namespace parapath
