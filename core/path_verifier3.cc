#include "core/path_verifier3.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "core/polynomial.h"

namespace parapath {
namespace {

// R(s) - A = w0 + w1 s + w2 s^2 (vector coefficients).
struct VecQuad {
  Point3 w0, w1, w2;
};

VecQuad Offset(const Bezier3& c, Point3 a) {
  // R(s) = P0 + 2 (P1 - P0) s + (P0 - 2 P1 + P2) s^2.
  return {c.p0 - a, 2.0 * (c.p1 - c.p0), c.p0 - 2.0 * c.p1 + c.p2};
}

// Roots in [0, 1] of d/ds |w(s)|^2 = 2 w0.w1 + 2 (w1.w1 + 2 w0.w2) s
// + 6 w1.w2 s^2 + 4 w2.w2 s^3, appended to `out`.
void StationaryOfSquaredNorm(const VecQuad& w, double* out, int* n) {
  double r[3];
  const int k = SolveCubic(4.0 * Dot(w.w2, w.w2), 6.0 * Dot(w.w1, w.w2),
                           2.0 * (Dot(w.w1, w.w1) + 2.0 * Dot(w.w0, w.w2)),
                           2.0 * Dot(w.w0, w.w1), r);
  for (int i = 0; i < k; ++i) {
    if (r[i] > 0.0 && r[i] < 1.0) out[(*n)++] = r[i];
  }
}

}  // namespace

double CurveTriangleDistance(const Bezier3& curve, const Triangle3& t) {
  // Candidates: 2 ends, 2 + 1 face, 3 x 3 edges, 3 x 3 corners.
  double s[32];
  int n = 0;
  s[n++] = 0.0;
  s[n++] = 1.0;
  const Point3 normal = t.AreaNormal();
  if (Dot(normal, normal) > 0.0) {
    const VecQuad w = Offset(curve, t.v[0]);
    const double h0 = Dot(normal, w.w0);
    const double h1 = Dot(normal, w.w1);
    const double h2 = Dot(normal, w.w2);
    double r[2];
    const int k = SolveQuadratic(h2, h1, h0, r);
    for (int i = 0; i < k; ++i) {
      if (r[i] > 0.0 && r[i] < 1.0) s[n++] = r[i];
    }
    if (h2 != 0.0) {
      const double sv = -h1 / (2.0 * h2);
      if (sv > 0.0 && sv < 1.0) s[n++] = sv;
    }
  }
  for (int e = 0; e < 3; ++e) {
    const Point3 a = t.v[e];
    const Point3 edge = t.v[(e + 1) % 3] - a;
    StationaryOfSquaredNorm(Offset(curve, a), s, &n);  // Corner a.
    if (Dot(edge, edge) > 0.0) {
      const VecQuad w = Offset(curve, a);
      StationaryOfSquaredNorm({Cross(w.w0, edge), Cross(w.w1, edge), Cross(w.w2, edge)},
                              s, &n);
    }
  }
  double best = std::numeric_limits<double>::infinity();
  for (int i = 0; i < n; ++i)
    best = std::min(best, PointTriangleDistance(curve.Eval(s[i]), t));
  return best;
}

double CurveBoxMargin(const Bezier3& curve, const OrientedBox3& box) {
  const VecQuad w = Offset(curve, box.center);
  double best = std::numeric_limits<double>::infinity();
  for (int k = 0; k < 3; ++k) {
    // a(s) = axis . (R(s) - c), a quadratic; margins half - a and half + a.
    const double a0 = Dot(box.axis[k], w.w0);
    const double a1 = Dot(box.axis[k], w.w1);
    const double a2 = Dot(box.axis[k], w.w2);
    double lo = std::min(a0, a0 + a1 + a2);
    double hi = std::max(a0, a0 + a1 + a2);
    if (a2 != 0.0) {
      const double sv = -a1 / (2.0 * a2);
      if (sv > 0.0 && sv < 1.0) {
        const double av = a0 + sv * (a1 + sv * a2);
        lo = std::min(lo, av);
        hi = std::max(hi, av);
      }
    }
    best = std::min({best, box.half[k] - hi, box.half[k] + lo});
  }
  return best;
}

namespace {

// Pieces the curve is cut into for the distance bounds: piece k is the curve
// over s in [k / kPieces3, (k + 1) / kPieces3], a quadratic Bezier in the
// hull of its own control points.
constexpr int kPieces3 = 8;

}  // namespace

CurveCheck3 CheckCurve3(const Bezier3& curve, const Scene3& scene) {
  CurveCheck3 out;
  out.clearance = CurveBoxMargin(curve, scene.workspace());
  out.nearest = CurveCheck3::kWorkspace;
  if (!(out.clearance > 0.0)) {
    out.collides = true;
    out.clearance = 0.0;
    return out;
  }
  // The boxes of the pieces' control points (from the blossom
  // P(u, v) = (1-u)(1-v) P0 + ((1-u) v + u (1-v)) P1 + u v P2: a piece [a, b]
  // has ends P(a, a), P(b, b) and control point P(a, b)), grown by 1e-12 of
  // the coordinates' magnitude, far more than the rounding of these
  // products, so that a box gap never exceeds the true distance.
  const double magnitude =
      std::max({std::abs(curve.p0.x), std::abs(curve.p0.y), std::abs(curve.p0.z),
                std::abs(curve.p1.x), std::abs(curve.p1.y), std::abs(curve.p1.z),
                std::abs(curve.p2.x), std::abs(curve.p2.y), std::abs(curve.p2.z)});
  const double margin = 1e-12 * magnitude + 1e-300;
  auto blossom = [&](double u, double v) {
    const double w0 = (1.0 - u) * (1.0 - v);
    const double w1 = (1.0 - u) * v + u * (1.0 - v);
    const double w2 = u * v;
    return w0 * curve.p0 + w1 * curve.p1 + w2 * curve.p2;
  };
  Aabb3 pieces[kPieces3];
  Aabb3 hull = Aabb3::Empty();
  for (int k = 0; k < kPieces3; ++k) {
    const double a = static_cast<double>(k) / kPieces3;
    const double b = static_cast<double>(k + 1) / kPieces3;
    Aabb3 box = Aabb3::Empty();
    box.Extend(blossom(a, a));
    box.Extend(blossom(a, b));
    box.Extend(blossom(b, b));
    box.min = box.min - Point3{margin, margin, margin};
    box.max = box.max + Point3{margin, margin, margin};
    pieces[k] = box;
    hull.Extend(box);
  }
  // A lower bound of the distance from the curve to any point of `box`.
  auto gap = [&](const Aabb3& box) {
    if (AabbGap(box, hull) >= out.clearance) return out.clearance;
    double g = out.clearance;
    for (const Aabb3& p : pieces) g = std::min(g, AabbGap(box, p));
    return g;
  };
  // Best first: nodes by their gap; the walk ends when the nearest one left
  // is no nearer than the best distance so far (no triangle under it can be
  // nearer). The least distance does not depend on the order, only on which
  // triangles are measured: every one whose gap is below it is.
  const std::vector<TriangleBvh::Node>& nodes = scene.bvh().nodes();
  const std::vector<uint32_t>& order = scene.bvh().order();
  const std::vector<Triangle3>& tris = scene.triangles();
  if (nodes.empty()) return out;
  struct Entry {
    double gap;
    uint32_t node;
  };
  auto farther = [](const Entry& x, const Entry& y) {
    if (x.gap != y.gap) return x.gap > y.gap;
    return x.node > y.node;
  };
  std::vector<Entry> heap;
  heap.reserve(64);
  heap.push_back({gap(nodes[0].box), 0});
  while (!heap.empty()) {
    std::pop_heap(heap.begin(), heap.end(), farther);
    const Entry e = heap.back();
    heap.pop_back();
    if (e.gap >= out.clearance) break;
    const TriangleBvh::Node& node = nodes[e.node];
    if (node.count > 0) {
      for (uint32_t i = node.first; i < node.first + node.count; ++i) {
        const uint32_t t = order[i];
        if (gap(tris[t].Bounds()) >= out.clearance) continue;
        const double d = CurveTriangleDistance(curve, tris[t]);
        if (d < out.clearance) {
          out.clearance = d;
          out.nearest = t;
        }
        if (d == 0.0) {
          out.collides = true;
          return out;
        }
      }
      continue;
    }
    for (const uint32_t child : {node.first, node.first + 1}) {
      const double g = gap(nodes[child].box);
      if (g < out.clearance) {
        heap.push_back({g, child});
        std::push_heap(heap.begin(), heap.end(), farther);
      }
    }
  }
  return out;
}

}  // namespace parapath
