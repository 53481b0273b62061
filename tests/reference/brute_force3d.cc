#include "tests/reference/brute_force3d.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace parapath::reference {
namespace {

struct V {
  double x, y, z;
};
V Of(Point3 p) { return {p.x, p.y, p.z}; }
V Sub(V a, V b) { return {a.x - b.x, a.y - b.y, a.z - b.z}; }
V Add(V a, V b) { return {a.x + b.x, a.y + b.y, a.z + b.z}; }
V Mul(double k, V a) { return {k * a.x, k * a.y, k * a.z}; }
double Dt(V a, V b) { return a.x * b.x + a.y * b.y + a.z * b.z; }
V Cr(V a, V b) {
  return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x};
}
double Len(V a) { return std::sqrt(Dt(a, a)); }
V Unit(V a) { return Mul(1.0 / Len(a), a); }
Point3 P(V a) { return {a.x, a.y, a.z}; }

// Signed volume of (a, b, c, d), six times the tetrahedron's.
double Orient(V a, V b, V c, V d) { return Dt(Sub(b, a), Cr(Sub(c, a), Sub(d, a))); }

double SegDist(V p, V a, V b) {
  const V ab = Sub(b, a);
  const double l2 = Dt(ab, ab);
  double t = l2 > 0 ? Dt(Sub(p, a), ab) / l2 : 0.0;
  t = std::min(1.0, std::max(0.0, t));
  return Len(Sub(p, Add(a, Mul(t, ab))));
}

// Closed 2D-in-plane test for coplanar segment/triangle: does segment pq meet
// triangle abc, all in one plane with normal n? By edge-crossings or
// containment.
bool CoplanarSegTri(V p, V q, V a, V b, V c, V n) {
  auto side = [&](V x, V y, V z) { return Dt(n, Cr(Sub(y, x), Sub(z, x))); };
  auto inside = [&](V x) {
    const double s1 = side(a, b, x), s2 = side(b, c, x), s3 = side(c, a, x);
    return (s1 >= 0 && s2 >= 0 && s3 >= 0) || (s1 <= 0 && s2 <= 0 && s3 <= 0);
  };
  if (inside(p) || inside(q)) return true;
  auto segs = [&](V x1, V x2, V y1, V y2) {
    const double d1 = side(x1, x2, y1), d2 = side(x1, x2, y2);
    const double d3 = side(y1, y2, x1), d4 = side(y1, y2, x2);
    if (((d1 > 0 && d2 < 0) || (d1 < 0 && d2 > 0)) &&
        ((d3 > 0 && d4 < 0) || (d3 < 0 && d4 > 0)))
      return true;
    auto on = [&](V x, V y, V z, double d) {  // z on segment xy given collinear.
      return d == 0 && std::min(x.x, y.x) <= z.x && z.x <= std::max(x.x, y.x) &&
             std::min(x.y, y.y) <= z.y && z.y <= std::max(x.y, y.y) &&
             std::min(x.z, y.z) <= z.z && z.z <= std::max(x.z, y.z);
    };
    return on(x1, x2, y1, d1) || on(x1, x2, y2, d2) || on(y1, y2, x1, d3) ||
           on(y1, y2, x2, d4);
  };
  return segs(p, q, a, b) || segs(p, q, b, c) || segs(p, q, c, a);
}

// Least distance between segments pq and ab (clamped closest points).
double SegSegDist(V p, V q, V a, V b) {
  const V d1 = Sub(q, p), d2 = Sub(b, a), r = Sub(p, a);
  const double aa = Dt(d1, d1), ee = Dt(d2, d2), f = Dt(d2, r);
  double s = 0, t = 0;
  if (aa <= 0 && ee <= 0) return Len(r);
  if (aa <= 0) {
    t = std::clamp(f / ee, 0.0, 1.0);
  } else {
    const double c = Dt(d1, r);
    if (ee <= 0) {
      s = std::clamp(-c / aa, 0.0, 1.0);
    } else {
      const double bb = Dt(d1, d2), den = aa * ee - bb * bb;
      s = den > 0 ? std::clamp((bb * f - c * ee) / den, 0.0, 1.0) : 0.0;
      t = (bb * s + f) / ee;
      if (t < 0) {
        t = 0;
        s = std::clamp(-c / aa, 0.0, 1.0);
      } else if (t > 1) {
        t = 1;
        s = std::clamp((bb - c) / aa, 0.0, 1.0);
      }
    }
  }
  return Len(Sub(Add(p, Mul(s, d1)), Add(a, Mul(t, d2))));
}

bool SegTri(V p, V q, V a, V b, V c) {
  const V n0 = Cr(Sub(b, a), Sub(c, a));
  if (Dt(n0, n0) == 0) {
    // A degenerate triangle is the segment its corners span.
    return std::min({SegSegDist(p, q, a, b), SegSegDist(p, q, b, c),
                     SegSegDist(p, q, c, a)}) == 0;
  }
  const double dp = Orient(a, b, c, p);
  const double dq = Orient(a, b, c, q);
  if ((dp > 0 && dq > 0) || (dp < 0 && dq < 0)) return false;
  const V n = Cr(Sub(b, a), Sub(c, a));
  if (dp == 0 && dq == 0) return CoplanarSegTri(p, q, a, b, c, n);
  // The segment crosses the triangle's plane: inside when the three signed
  // volumes with the triangle's edges agree (zero counts as touching).
  const double v1 = Orient(p, q, a, b);
  const double v2 = Orient(p, q, b, c);
  const double v3 = Orient(p, q, c, a);
  return (v1 >= 0 && v2 >= 0 && v3 >= 0) || (v1 <= 0 && v2 <= 0 && v3 <= 0);
}

V Eval(const RefCurve& c, double s) {
  const double a = (1 - s) * (1 - s), b = 2 * s * (1 - s), d = s * s;
  return Add(Add(Mul(a, Of(c.p0)), Mul(b, Of(c.p1))), Mul(d, Of(c.p2)));
}

double BoxMargin(const World3& w, V p) {
  double m = std::numeric_limits<double>::infinity();
  for (int k = 0; k < 3; ++k) {
    m = std::min(
        m, w.box_half[k] - std::abs(Dt(Sub(p, Of(w.box_center)), Of(w.box_axis[k]))));
  }
  return m;
}

}  // namespace

Point3 RefControlPoint(const World3& w, Point3 start, Point3 goal,
                       Point3 reference_normal, double phi, double theta, double rho) {
  const V s = Of(start), t = Of(goal);
  const V c = Mul(0.5, Add(s, t));
  const V u = Unit(Sub(t, s));
  const V nr = Of(reference_normal);
  const V n0 = Unit(Sub(nr, Mul(Dt(nr, u), u)));
  const V n = Add(Mul(std::cos(phi), n0), Mul(std::sin(phi), Cr(u, n0)));
  const V v = Cr(n, u);
  double r_star = 0.0;
  for (int i = 0; i < 8; ++i) {
    V corner = Of(w.box_center);
    for (int k = 0; k < 3; ++k) {
      corner = Add(corner, Mul(((i >> k) & 1) ? w.box_half[k] : -w.box_half[k],
                               Of(w.box_axis[k])));
    }
    r_star = std::max(r_star, Len(Sub(corner, c)));
  }
  const V d = Mul(2.0 * r_star, Add(Mul(std::cos(theta), u), Mul(std::sin(theta), v)));
  return P(Add(c, Mul(rho, d)));
}

bool RefTouches(const World3& w, const RefCurve& c, int pieces) {
  std::vector<V> pts(pieces + 1);
  const double pi = std::acos(-1.0);
  for (int j = 0; j <= pieces; ++j) {
    pts[j] = Eval(c, j == pieces ? 1.0 : (1.0 - std::cos(pi * j / pieces)) / 2.0);
    if (!(BoxMargin(w, pts[j]) > 0.0)) return true;
  }
  // Bounding box of the whole curve (hull of the control points).
  V lo = Of(c.p0), hi = Of(c.p0);
  for (Point3 q : {c.p1, c.p2}) {
    lo = {std::min(lo.x, q.x), std::min(lo.y, q.y), std::min(lo.z, q.z)};
    hi = {std::max(hi.x, q.x), std::max(hi.y, q.y), std::max(hi.z, q.z)};
  }
  // Chords in blocks of kBlock with their own boxes, so that a triangle is
  // tested against the chords of the blocks it overlaps only.
  constexpr int kBlock = 32;
  const int blocks = (pieces + kBlock - 1) / kBlock;
  std::vector<V> blo(blocks), bhi(blocks);
  for (int b = 0; b < blocks; ++b) {
    blo[b] = bhi[b] = pts[b * kBlock];
    for (int j = b * kBlock; j <= std::min(pieces, (b + 1) * kBlock); ++j) {
      blo[b] = {std::min(blo[b].x, pts[j].x), std::min(blo[b].y, pts[j].y),
                std::min(blo[b].z, pts[j].z)};
      bhi[b] = {std::max(bhi[b].x, pts[j].x), std::max(bhi[b].y, pts[j].y),
                std::max(bhi[b].z, pts[j].z)};
    }
  }
  auto apart = [](V alo, V ahi, V clo, V chi) {
    return alo.x > chi.x || alo.y > chi.y || alo.z > chi.z || ahi.x < clo.x ||
           ahi.y < clo.y || ahi.z < clo.z;
  };
  for (const auto& tri : w.triangles) {
    V tlo = Of(tri[0]), thi = Of(tri[0]);
    for (int k = 1; k < 3; ++k) {
      tlo = {std::min(tlo.x, tri[k].x), std::min(tlo.y, tri[k].y),
             std::min(tlo.z, tri[k].z)};
      thi = {std::max(thi.x, tri[k].x), std::max(thi.y, tri[k].y),
             std::max(thi.z, tri[k].z)};
    }
    if (apart(tlo, thi, lo, hi)) continue;
    for (int b = 0; b < blocks; ++b) {
      if (apart(tlo, thi, blo[b], bhi[b])) continue;
      for (int j = b * kBlock; j < std::min(pieces, (b + 1) * kBlock); ++j) {
        const V a = pts[j], e = pts[j + 1];
        if (SegTri(a, e, Of(tri[0]), Of(tri[1]), Of(tri[2]))) return true;
      }
    }
  }
  return false;
}

double RefPointTriangleDistance(Point3 p3, const std::array<Point3, 3>& t) {
  const V p = Of(p3), a = Of(t[0]), b = Of(t[1]), c = Of(t[2]);
  double best = std::min({SegDist(p, a, b), SegDist(p, b, c), SegDist(p, c, a)});
  const V n = Cr(Sub(b, a), Sub(c, a));
  const double n2 = Dt(n, n);
  if (n2 > 0) {
    // Projection onto the plane, inside by same-side tests.
    const V q = Sub(p, Mul(Dt(Sub(p, a), n) / n2, n));
    const double s1 = Dt(n, Cr(Sub(b, a), Sub(q, a)));
    const double s2 = Dt(n, Cr(Sub(c, b), Sub(q, b)));
    const double s3 = Dt(n, Cr(Sub(a, c), Sub(q, c)));
    if (s1 >= 0 && s2 >= 0 && s3 >= 0) best = std::min(best, Len(Sub(p, q)));
  }
  return best;
}

double RefSampledClearance(const World3& w, const RefCurve& c, int samples) {
  double best = std::numeric_limits<double>::infinity();
  for (int j = 0; j <= samples; ++j) {
    const V p = Eval(c, static_cast<double>(j) / samples);
    best = std::min(best, BoxMargin(w, p));
    for (const auto& tri : w.triangles)
      best = std::min(best, RefPointTriangleDistance(P(p), tri));
  }
  return best;
}

}  // namespace parapath::reference
