#include "client/render/svg_render3.h"

#include <cmath>

#include "absl/strings/str_cat.h"

namespace parapath::render {
namespace {

struct V3 {
  double x, y, z;
};
V3 Of(const v1::Point3& p) { return {p.x(), p.y(), p.z()}; }
double Dot(V3 a, V3 b) { return a.x * b.x + a.y * b.y + a.z * b.z; }
V3 Sub(V3 a, V3 b) { return {a.x - b.x, a.y - b.y, a.z - b.z}; }

v1::Point2 P2(double x, double y) {
  v1::Point2 p;
  p.set_x(x);
  p.set_y(y);
  return p;
}

}  // namespace

std::string RenderPlane3Svg(const v1::PlanPath3Request& request,
                            const v1::PlanPath3Response& response,
                            const SvgOptions& options) {
  const v1::Cps3Grid& cps = response.cps();
  if (cps.planes_size() == 0) return "<svg xmlns=\"http://www.w3.org/2000/svg\"/>\n";
  const bool found = response.status() == v1::PLAN_STATUS_FOUND;
  const int j = found ? static_cast<int>(response.path().phi_index()) : 0;
  const v1::CpsPlane& plane = cps.planes(j < cps.planes_size() ? j : 0);
  // Plane coordinates: origin C, axes u = L / |L| and v (plane.v_axis).
  const V3 s = Of(request.start());
  const V3 t = Of(request.goal());
  const V3 c{0.5 * (s.x + t.x), 0.5 * (s.y + t.y), 0.5 * (s.z + t.z)};
  const V3 l = Sub(t, s);
  const double len = std::sqrt(Dot(l, l));
  const V3 u{l.x / len, l.y / len, l.z / len};
  const V3 v = Of(plane.v_axis());
  auto to_plane = [&](const v1::Point3& p) {
    const V3 d = Sub(Of(p), c);
    return P2(Dot(d, u), Dot(d, v));
  };

  v1::PlanPathRequest flat;
  for (const v1::Point2& q : plane.workspace_section()) {
    *flat.mutable_scene()->mutable_workspace()->add_points() = q;
  }
  for (const v1::Polyline2& e : plane.cut()) *flat.mutable_scene()->add_walls() = e;
  *flat.mutable_start() = P2(-0.5 * len, 0.0);
  *flat.mutable_goal() = P2(0.5 * len, 0.0);
  flat.mutable_options()->set_theta_slices(plane.grid().theta_slices());

  v1::PlanPathResponse answer;
  answer.set_status(response.status());
  if (found) {
    const v1::Path3& p = response.path();
    v1::Path* q = answer.mutable_path();
    *q->mutable_start() = flat.start();
    *q->mutable_goal() = flat.goal();
    *q->mutable_control() = to_plane(p.control());
    q->set_theta(p.theta());
    q->set_rho(p.rho());
    q->set_length(p.length());
    q->set_clearance(p.clearance());
    q->set_max_curvature(p.max_curvature());
    for (const v1::Point3& x : p.samples()) *q->add_samples() = to_plane(x);
  }
  *answer.mutable_cps() = plane.grid();
  SvgOptions o = options;
  o.title = absl::StrCat(options.title, " (plane phi_index ", j, ", phi = ",
                         std::round(plane.phi() * 180.0 / 3.14159265358979 * 100) / 100,
                         " deg, plane coordinates)");
  return RenderPlanSvg(flat, answer, o);
}

}  // namespace parapath::render
