#include "core/plane_cut.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <vector>

#include "core/ellipse_filter.h"
#include "core/robot_offset.h"

namespace parapath {
namespace {

// Andrew's monotone chain; drops collinear and repeated points.
Polygon2 ConvexHull(std::vector<Point2> p) {
  std::sort(p.begin(), p.end(),
            [](Point2 a, Point2 b) { return a.x < b.x || (a.x == b.x && a.y < b.y); });
  p.erase(std::unique(p.begin(), p.end()), p.end());
  Polygon2 hull;
  if (p.size() < 3) return hull;
  std::vector<Point2> h(2 * p.size());
  size_t k = 0;
  for (size_t i = 0; i < p.size(); ++i) {
    while (k >= 2 && Cross(h[k - 1] - h[k - 2], p[i] - h[k - 2]) <= 0.0) --k;
    h[k++] = p[i];
  }
  for (size_t i = p.size() - 1, t = k + 1; i-- > 0;) {
    while (k >= t && Cross(h[k - 1] - h[k - 2], p[i] - h[k - 2]) <= 0.0) --k;
    h[k++] = p[i];
  }
  h.resize(k - 1);
  if (h.size() >= 3) hull.points = std::move(h);
  return hull;
}

Point3 Lerp(Point3 a, Point3 b, double t) { return a + t * (b - a); }

// Where edge a-b crosses the plane, given the ends' signed distances of
// opposite signs.
Point3 Crossing(Point3 a, Point3 b, double da, double db) {
  return Lerp(a, b, da / (da - db));
}

// Sutherland-Hodgman clip of a convex polygon to sign * h(P) <= r.
std::vector<Point3> ClipToHalfSpace(const std::vector<Point3>& poly,
                                    const CuttingPlane& plane, double sign, double r) {
  std::vector<Point3> out;
  const size_t n = poly.size();
  for (size_t i = 0; i < n; ++i) {
    const Point3 a = poly[i];
    const Point3 b = poly[(i + 1) % n];
    const double fa = sign * plane.SignedDistance(a) - r;
    const double fb = sign * plane.SignedDistance(b) - r;
    if (fa <= 0.0) out.push_back(a);
    if ((fa < 0.0 && fb > 0.0) || (fa > 0.0 && fb < 0.0))
      out.push_back(Crossing(a, b, fa, fb));
  }
  return out;
}

// A regular octagon with apothem r around c (it contains the disc of radius r).
void AppendPointOctagon(Point2 c, double r, EdgeArrays* out) {
  const double radius = r / std::cos(std::numbers::pi / 8.0);
  std::vector<Point2> ring(8);
  for (int k = 0; k < 8; ++k) {
    const double a = (k + 0.5) * std::numbers::pi / 4.0;
    ring[k] = {c.x + radius * std::cos(a), c.y + radius * std::sin(a)};
  }
  out->AppendRing(ring);
}

// dst->AppendSegment(a, b) without its temporary vector: the same arrays.
void AppendSegmentTo(Point2 a, Point2 b, EdgeArrays* dst) {
  const auto base = static_cast<uint32_t>(dst->x.size());
  dst->x.push_back(a.x);
  dst->y.push_back(a.y);
  dst->x.push_back(b.x);
  dst->y.push_back(b.y);
  dst->from.push_back(base);
  dst->to.push_back(base + 1);
}

void AppendEdges(const EdgeArrays& src, EdgeArrays* dst) {
  const auto base = static_cast<uint32_t>(dst->x.size());
  dst->x.insert(dst->x.end(), src.x.begin(), src.x.end());
  dst->y.insert(dst->y.end(), src.y.begin(), src.y.end());
  for (uint32_t f : src.from) dst->from.push_back(base + f);
  for (uint32_t t : src.to) dst->to.push_back(base + t);
}

// CutSceneNear's restriction: the ellipse |PS| + |PT| <= length of the plane.
struct Near {
  Point3 world_start;
  Point3 world_goal;
  double half;
  double length;
};

PlaneSection CutSceneImpl(const Scene3& scene, const CuttingPlane& plane,
                          double robot_radius, const Near* near);

// Distance from p to the box (0 inside).
double BoxDistance(const Aabb3& box, Point3 p) {
  const double dx = std::max({0.0, box.min.x - p.x, p.x - box.max.x});
  const double dy = std::max({0.0, box.min.y - p.y, p.y - box.max.y});
  const double dz = std::max({0.0, box.min.z - p.z, p.z - box.max.z});
  return std::sqrt(dx * dx + dy * dy + dz * dz);
}

}  // namespace

Point3 DefaultReferenceNormal(Point3 start, Point3 goal) {
  const Point3 l = goal - start;
  if (std::abs(l.z) > 0.9 * Norm(l)) return {1.0, 0.0, 0.0};
  return {0.0, 0.0, 1.0};
}

bool IsUsableReferenceNormal(Point3 start, Point3 goal, Point3 n_ref) {
  if (!IsFinite(n_ref)) return false;
  const Point3 u = Normalized(goal - start);
  const Point3 perp = n_ref - Dot(n_ref, u) * u;
  return Norm(perp) > 1e-9 * Norm(n_ref);
}

CuttingPlane PlaneForPhi(Point3 start, Point3 goal, Point3 n_ref, double phi) {
  CuttingPlane p;
  p.phi = phi;
  p.origin = 0.5 * (start + goal);
  p.u = Normalized(goal - start);
  const Point3 n0 = Normalized(n_ref - Dot(n_ref, p.u) * p.u);
  const Point3 w = Cross(p.u, n0);
  p.normal = std::cos(phi) * n0 + std::sin(phi) * w;
  p.v = Cross(p.normal, p.u);
  return p;
}

double PhiForIndex(uint32_t j, uint32_t m) {
  return std::numbers::pi * static_cast<double>(j) / static_cast<double>(m);
}

Polygon2 BoxSection(const OrientedBox3& box, const CuttingPlane& plane) {
  std::vector<Point2> pts;
  double d[8];
  Point3 c[8];
  for (int i = 0; i < 8; ++i) {
    c[i] = box.Corner(i);
    d[i] = plane.SignedDistance(c[i]);
    if (d[i] == 0.0) pts.push_back(plane.ToPlane(c[i]));
  }
  for (int i = 0; i < 8; ++i) {
    for (int k = 0; k < 3; ++k) {
      const int j = i | (1 << k);
      if (j == i) continue;
      if ((d[i] < 0.0 && d[j] > 0.0) || (d[i] > 0.0 && d[j] < 0.0)) {
        pts.push_back(plane.ToPlane(Crossing(c[i], c[j], d[i], d[j])));
      }
    }
  }
  return ConvexHull(std::move(pts));
}

int CutTriangle(const Triangle3& t, const CuttingPlane& plane, Segment2 out[3]) {
  double d[3];
  for (int i = 0; i < 3; ++i) d[i] = plane.SignedDistance(t.v[i]);
  const int zeros = (d[0] == 0.0) + (d[1] == 0.0) + (d[2] == 0.0);
  if (zeros == 3) {
    for (int i = 0; i < 3; ++i) {
      out[i] = {plane.ToPlane(t.v[i]), plane.ToPlane(t.v[(i + 1) % 3])};
    }
    return 3;
  }
  if ((d[0] > 0.0 && d[1] > 0.0 && d[2] > 0.0) ||
      (d[0] < 0.0 && d[1] < 0.0 && d[2] < 0.0)) {
    return 0;
  }
  // Points of the triangle on the plane: corners with d == 0 and crossings of
  // edges whose ends have opposite signs. They span one segment.
  Point3 p[3];
  int n = 0;
  for (int i = 0; i < 3; ++i) {
    const int j = (i + 1) % 3;
    if (d[i] == 0.0) p[n++] = t.v[i];
    if ((d[i] < 0.0 && d[j] > 0.0) || (d[i] > 0.0 && d[j] < 0.0)) {
      p[n++] = Crossing(t.v[i], t.v[j], d[i], d[j]);
    }
  }
  if (n == 0) return 0;
  // n is 1 (a corner touching the plane) or 2.
  out[0] = {plane.ToPlane(p[0]), plane.ToPlane(p[n - 1])};
  return 1;
}

PlaneSection CutScene(const Scene3& scene, const CuttingPlane& plane,
                      double robot_radius) {
  return CutSceneImpl(scene, plane, robot_radius, nullptr);
}

PlaneSection CutSceneNear(const Scene3& scene, const CuttingPlane& plane,
                          double robot_radius, Point3 world_start, Point3 world_goal,
                          double half, double length) {
  const Near near{world_start, world_goal, half, length};
  return CutSceneImpl(scene, plane, robot_radius, &near);
}

namespace {

PlaneSection CutSceneImpl(const Scene3& scene, const CuttingPlane& plane,
                          double robot_radius, const Near* near) {
  PlaneSection section;
  const OrientedBox3 ws =
      robot_radius > 0.0 ? scene.workspace().Shrunk(robot_radius) : scene.workspace();
  section.workspace = BoxSection(ws, plane);
  const Point2 focus_s{near != nullptr ? -near->half : 0.0, 0.0};
  const Point2 focus_t{near != nullptr ? near->half : 0.0, 0.0};
  // Edges of `from` appended to section.edges: all of them, or (near) those
  // that meet the ellipse.
  std::vector<uint32_t> kept;
  auto append = [&](const EdgeArrays& from) {
    if (near == nullptr) {
      AppendEdges(from, &section.edges);
      return;
    }
    kept.clear();
    EdgesMeetingEllipse(from, focus_s, focus_t, near->length, &kept);
    for (const uint32_t i : kept) {
      const Segment2 e = from.edge(i);
      AppendSegmentTo(e.a, e.b, &section.edges);
    }
  };
  if (near == nullptr) {
    section.edges.AppendRing(section.workspace.points);
  } else {
    EdgeArrays ring;
    ring.AppendRing(section.workspace.points);
    append(ring);
  }

  const Point3 n = plane.normal;
  const Point3 n_abs{std::abs(n.x), std::abs(n.y), std::abs(n.z)};
  const double c0 = Dot(plane.origin, n);
  const double r = robot_radius;
  // Boxes straddling the slab |n . P - c0| <= r, with slack for the rounding of
  // the dot products (the exact per-triangle test follows).
  auto straddles = [&](const Aabb3& box) {
    const Point3 c = box.Center();
    const Point3 h = box.HalfExtent();
    const double dist = std::abs(Dot(n, c) - c0);
    const double reach = Dot(n_abs, h);
    const double slack = 1e-9 * (std::abs(Dot(n_abs, c)) + std::abs(c0) + reach + r);
    return dist <= reach + r + slack;
  };
  // Near: boxes no point of which can be within the cut's reach (6 r) of the
  // ellipse (|PS| + |PT| >= d(S, box) + d(T, box)), with a rounding slack.
  double near_limit = 0.0;
  if (near != nullptr) {
    const Point3 s = near->world_start;
    const Point3 t = near->world_goal;
    const double magnitude = std::max({std::abs(s.x), std::abs(s.y), std::abs(s.z),
                                       std::abs(t.x), std::abs(t.y), std::abs(t.z)}) +
                             near->length;
    near_limit = near->length + 6.0 * r + 1e-9 * magnitude;
  }
  auto keep = [&](const Aabb3& box) {
    if (!straddles(box)) return false;
    if (near == nullptr) return true;
    return BoxDistance(box, near->world_start) + BoxDistance(box, near->world_goal) <=
           near_limit;
  };
  const std::vector<Triangle3>& tris = scene.triangles();
  if (r <= 0.0) {
    Segment2 seg[3];
    EdgeArrays cut;
    scene.bvh().Visit(keep, [&](uint32_t i) {
      ++section.triangles_visited;
      const int k = CutTriangle(tris[i], plane, seg);
      if (k > 0) ++section.triangles_cut;
      for (int j = 0; j < k; ++j) AppendSegmentTo(seg[j].a, seg[j].b, &cut);
    });
    append(cut);
    return section;
  }
  EdgeArrays outlines;  // Projected outlines, grown below in one call.
  EdgeArrays points;    // Octagons of outlines that collapsed to a point.
  std::vector<Point2> ring;
  scene.bvh().Visit(keep, [&](uint32_t i) {
    ++section.triangles_visited;
    const Triangle3& t = tris[i];
    std::vector<Point3> poly(t.v.begin(), t.v.end());
    poly = ClipToHalfSpace(poly, plane, 1.0, r);
    if (!poly.empty()) poly = ClipToHalfSpace(poly, plane, -1.0, r);
    if (poly.empty()) return;
    ++section.triangles_cut;
    ring.clear();
    for (const Point3& p : poly) {
      const Point2 q = plane.ToPlane(p);
      if (ring.empty() || !(ring.back() == q)) ring.push_back(q);
    }
    while (ring.size() > 1 && ring.back() == ring.front()) ring.pop_back();
    if (ring.size() == 1) {
      AppendPointOctagon(ring[0], r, &points);
    } else if (ring.size() == 2) {
      AppendSegmentTo(ring[0], ring[1], &outlines);
    } else {
      outlines.AppendRing(ring);
    }
  });
  append(GrowEdges(outlines, r));
  append(points);
  return section;
}

}  // namespace

}  // namespace parapath
