#include "core/query_frame.h"

#include <algorithm>
#include <cmath>

namespace parapath {

QueryFrame QueryFrame::Create(Point2 start, Point2 goal, const Polygon2& workspace) {
  QueryFrame f;
  f.start_ = start;
  f.goal_ = goal;
  const Point2 l = goal - start;
  f.length_ = Norm(l);
  const double l2 = Dot(l, l);
  f.axis_ = {l.x / l2, l.y / l2};
  const Point2 c = f.center();
  double r = 0.0;
  for (const Point2& w : workspace.points) r = std::max(r, Norm(w - c));
  f.r_star_ = r;
  return f;
}

QueryFrame QueryFrame::WithRStar(Point2 start, Point2 goal, double r_star) {
  QueryFrame f = Create(start, goal, Polygon2{});
  f.r_star_ = r_star;
  return f;
}

Point2 QueryFrame::Direction(double theta) const {
  const Point2 l = goal_ - start_;
  const double scale = 2.0 * r_star_ / length_;
  const double c = std::cos(theta);
  const double s = std::sin(theta);
  return {scale * (c * l.x - s * l.y), scale * (s * l.x + c * l.y)};
}

Point2 QueryFrame::ControlPoint(double theta, double rho) const {
  return center() + rho * Direction(theta);
}

Point2 QueryFrame::ToFrame(Point2 p) const {
  const Point2 v = p - start_;
  return {Dot(v, axis_), Cross(axis_, v)};
}

EdgeArrays QueryFrame::ToFrame(const EdgeArrays& edges) const {
  EdgeArrays out;
  out.from = edges.from;
  out.to = edges.to;
  const size_t n = edges.num_vertices();
  out.x.resize(n);
  out.y.resize(n);
  for (size_t i = 0; i < n; ++i) {
    const Point2 p = ToFrame(Point2{edges.x[i], edges.y[i]});
    out.x[i] = p.x;
    out.y[i] = p.y;
  }
  return out;
}

}  // namespace parapath
