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

CurveCheck3 CheckCurve3(const Bezier3& curve, const Scene3& scene) {
  CurveCheck3 out;
  out.clearance = CurveBoxMargin(curve, scene.workspace());
  out.nearest = CurveCheck3::kWorkspace;
  if (!(out.clearance > 0.0)) {
    out.collides = true;
    out.clearance = 0.0;
    return out;
  }
  Aabb3 hull = Aabb3::Empty();
  hull.Extend(curve.p0);
  hull.Extend(curve.p1);
  hull.Extend(curve.p2);
  const std::vector<Triangle3>& tris = scene.triangles();
  scene.bvh().Visit(
      [&](const Aabb3& box) {
        return !out.collides && AabbGap(box, hull) < out.clearance;
      },
      [&](uint32_t i) {
        if (out.collides || AabbGap(tris[i].Bounds(), hull) >= out.clearance) return;
        const double d = CurveTriangleDistance(curve, tris[i]);
        if (d < out.clearance) {
          out.clearance = d;
          out.nearest = i;
        }
        if (d == 0.0) out.collides = true;
      });
  return out;
}

}  // namespace parapath
