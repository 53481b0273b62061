#include "core/quadratic_bezier.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <initializer_list>
#include <limits>

#include "core/polynomial.h"

namespace parapath {
namespace {

// In power form R(s) = P0 + B s + M s^2 with B = 2 (P1 - P0), M = P0 - 2 P1 + P2.
struct PowerForm {
  Point2 b;
  Point2 m;
};

PowerForm ToPowerForm(Point2 p0, Point2 p1, Point2 p2) {
  return {2.0 * (p1 - p0), p0 - 2.0 * p1 + p2};
}

// Antiderivative (up to the factor 1/2) of sqrt(u^2 + k), k >= 0.
double SqrtAntiderivative(double u, double k) {
  if (k == 0.0) return u * std::abs(u);
  return u * std::sqrt(u * u + k) + k * std::asinh(u / std::sqrt(k));
}

// 16-point Gauss-Legendre nodes and weights on [-1, 1] (positive half).
constexpr std::array<double, 8> kGlNodes = {
    0.0950125098376374, 0.2816035507792589, 0.4580167776572274, 0.6178762444026438,
    0.7554044083550030, 0.8656312023878318, 0.9445750230732326, 0.9894009349916499};
constexpr std::array<double, 8> kGlWeights = {
    0.1894506104550685, 0.1826034150449236, 0.1691565193950025, 0.1495959888165767,
    0.1246289712555339, 0.0951585116824928, 0.0622535239386479, 0.0271524594117541};

// Finding F1 (docs/reliability.md): the closed forms below multiply up to four
// coordinate differences (b^2 - 4ac of a quadratic whose coefficients are
// cross products), so a curve and segment whose whole extent is below about
// 1e-77 (a scene in tiny units, subnormal coordinates) underflow: a far
// segment "intersects", an arc length is 0 / 0. Such inputs are moved to a
// local origin and scaled by a power of two (exact) into [1, 2) first, and
// lengths are scaled back. Inputs whose extent lies between 2^-200 and 2^200
// never take this path, so their results are exactly those of the plain
// formulas.
constexpr int kMinPlainExponent = -200;
constexpr int kMaxPlainExponent = 200;

// 0 when the largest |coordinate - origin| of `points` lies within the plain
// range (or is 0 or not finite), else its binary exponent.
int RescaleExponent(std::initializer_list<Point2> points, Point2 origin) {
  double largest = 0.0;
  for (const Point2& p : points) {
    largest = std::max({largest, std::abs(p.x - origin.x), std::abs(p.y - origin.y)});
  }
  if (!(largest > 0.0) || !std::isfinite(largest)) return 0;
  const int e = std::ilogb(largest);
  return e < kMinPlainExponent || e > kMaxPlainExponent ? e : 0;
}

// (p - origin) * 2^-e.
Point2 Rescaled(Point2 p, Point2 origin, int e) {
  return {std::scalbn(p.x - origin.x, -e), std::scalbn(p.y - origin.y, -e)};
}

}  // namespace

Point2 QuadraticBezier::Eval(double s) const {
  const double t = 1.0 - s;
  return (t * t) * p0_ + (2.0 * s * t) * p1_ + (s * s) * p2_;
}

Point2 QuadraticBezier::Derivative(double s) const {
  return (2.0 * (1.0 - s)) * (p1_ - p0_) + (2.0 * s) * (p2_ - p1_);
}

Point2 QuadraticBezier::SecondDerivative() const { return 2.0 * (p0_ - 2.0 * p1_ + p2_); }

double QuadraticBezier::ArcLength() const {
  if (const int e = RescaleExponent({p1_, p2_}, p0_); e != 0) {
    const QuadraticBezier local(Rescaled(p0_, p0_, e), Rescaled(p1_, p0_, e),
                                Rescaled(p2_, p0_, e));
    return std::scalbn(local.ArcLength(), e);
  }
  const PowerForm f = ToPowerForm(p0_, p1_, p2_);
  const double m_norm = Norm(f.m);
  const double b_norm = Norm(f.b);
  // |R'(s)|^2 = |B|^2 + 4 (B.M) s + 4 |M|^2 s^2.
  if (m_norm <= 1e-3 * b_norm) {
    // Nearly straight: the closed form below subtracts two large, nearly equal
    // terms. The integrand is analytic with its nearest complex singularity
    // more than 500 parameter lengths away, so Gauss-Legendre is exact to
    // rounding.
    double sum = 0.0;
    for (size_t i = 0; i < kGlNodes.size(); ++i) {
      for (double sign : {-1.0, 1.0}) {
        const double s = 0.5 * (1.0 + sign * kGlNodes[i]);
        sum += kGlWeights[i] * Norm(f.b + (2.0 * s) * f.m);
      }
    }
    return 0.5 * sum;
  }
  // With u = s + (B.M) / (2|M|^2) and k = (B x M)^2 / (4 |M|^4):
  //   |R'| = 2 |M| sqrt(u^2 + k), so L = |M| [F(u1) - F(u0)].
  const double mm = m_norm * m_norm;
  const double u0 = Dot(f.b, f.m) / (2.0 * mm);
  const double cross = Cross(f.b, f.m);
  const double k = cross * cross / (4.0 * mm * mm);
  return m_norm * (SqrtAntiderivative(1.0 + u0, k) - SqrtAntiderivative(u0, k));
}

double QuadraticBezier::Curvature(double s) const {
  if (const int e = RescaleExponent({p1_, p2_}, p0_); e != 0) {
    const QuadraticBezier local(Rescaled(p0_, p0_, e), Rescaled(p1_, p0_, e),
                                Rescaled(p2_, p0_, e));
    return std::scalbn(local.Curvature(s), -e);
  }
  const Point2 d1 = Derivative(s);
  const double speed = Norm(d1);
  const double cross = std::abs(Cross(d1, SecondDerivative()));
  if (cross == 0.0) return 0.0;
  if (speed == 0.0) return std::numeric_limits<double>::infinity();
  return cross / (speed * speed * speed);
}

double QuadraticBezier::MaxCurvature() const {
  if (const int e = RescaleExponent({p1_, p2_}, p0_); e != 0) {
    const QuadraticBezier local(Rescaled(p0_, p0_, e), Rescaled(p1_, p0_, e),
                                Rescaled(p2_, p0_, e));
    return std::scalbn(local.MaxCurvature(), -e);
  }
  const PowerForm f = ToPowerForm(p0_, p1_, p2_);
  const double mm = Dot(f.m, f.m);
  // Speed^2 is least at s* = -(B.M) / (2 |M|^2), clipped to [0, 1].
  double s_star = 0.0;
  if (mm > 0.0) {
    s_star = std::clamp(-Dot(f.b, f.m) / (2.0 * mm), 0.0, 1.0);
  }
  const double cross = 2.0 * std::abs(Cross(f.b, f.m));  // |R' x R''|, constant.
  if (cross <= 1e-14 * Norm(f.b) * Norm(f.m)) {
    // Collinear control points: a straight curve (curvature 0), unless the
    // control point lies beyond an end, so that the curve stops and reverses
    // inside (0, 1): a cusp.
    return s_star > 0.0 && s_star < 1.0 ? std::numeric_limits<double>::infinity() : 0.0;
  }
  const double speed = Norm(Derivative(s_star));
  return cross / (speed * speed * speed);
}

bool QuadraticBezier::Intersects(const Segment2& seg) const {
  if (const int e = RescaleExponent({p1_, p2_, seg.a, seg.b}, p0_); e != 0) {
    const QuadraticBezier local(Rescaled(p0_, p0_, e), Rescaled(p1_, p0_, e),
                                Rescaled(p2_, p0_, e));
    return local.Intersects({Rescaled(seg.a, p0_, e), Rescaled(seg.b, p0_, e)});
  }
  const PowerForm f = ToPowerForm(p0_, p1_, p2_);
  const Point2 d = seg.b - seg.a;
  const double dd = Dot(d, d);
  const Point2 w = p0_ - seg.a;
  // (R(s) - A) x D = 0 is a quadratic in s.
  const double qa = Cross(f.m, d);
  const double qb = Cross(f.b, d);
  const double qc = Cross(w, d);
  auto t_of = [&](double s) { return Dot(Eval(s) - seg.a, d) / dd; };
  if (qa == 0.0 && qb == 0.0) {
    if (qc != 0.0) return false;
    // The whole curve lies on the segment's line: compare the extents along D.
    double t_min = std::min(t_of(0.0), t_of(1.0));
    double t_max = std::max(t_of(0.0), t_of(1.0));
    const double mm = Dot(f.m, d);
    if (mm != 0.0) {
      const double s_turn = -Dot(f.b, d) / (2.0 * mm);
      if (s_turn > 0.0 && s_turn < 1.0) {
        t_min = std::min(t_min, t_of(s_turn));
        t_max = std::max(t_max, t_of(s_turn));
      }
    }
    return t_max >= 0.0 && t_min <= 1.0;
  }
  double roots[2];
  const int n = SolveQuadratic(qa, qb, qc, roots);
  for (int i = 0; i < n; ++i) {
    const double s = roots[i];
    if (s < 0.0 || s > 1.0) continue;
    const double t = t_of(s);
    if (t >= 0.0 && t <= 1.0) return true;
  }
  return false;
}

double QuadraticBezier::DistanceToPoint(Point2 p, double* s_at) const {
  if (const int e = RescaleExponent({p1_, p2_, p}, p0_); e != 0) {
    const QuadraticBezier local(Rescaled(p0_, p0_, e), Rescaled(p1_, p0_, e),
                                Rescaled(p2_, p0_, e));
    return std::scalbn(local.DistanceToPoint(Rescaled(p, p0_, e), s_at), e);
  }
  const PowerForm f = ToPowerForm(p0_, p1_, p2_);
  const Point2 w = p0_ - p;
  // d/ds |R(s) - p|^2 / 2 = (W + B s + M s^2) . (B + 2 M s), a cubic.
  double roots[3];
  const int n = SolveCubic(2.0 * Dot(f.m, f.m), 3.0 * Dot(f.b, f.m),
                           Dot(f.b, f.b) + 2.0 * Dot(w, f.m), Dot(w, f.b), roots);
  double best = std::numeric_limits<double>::infinity();
  double best_s = 0.0;
  auto consider = [&](double s) {
    const double dist = Norm(Eval(s) - p);
    if (dist < best) {
      best = dist;
      best_s = s;
    }
  };
  consider(0.0);
  consider(1.0);
  for (int i = 0; i < n; ++i) {
    if (roots[i] > 0.0 && roots[i] < 1.0) consider(roots[i]);
  }
  if (s_at != nullptr) *s_at = best_s;
  return best;
}

double QuadraticBezier::DistanceToSegment(const Segment2& seg) const {
  if (const int e = RescaleExponent({p1_, p2_, seg.a, seg.b}, p0_); e != 0) {
    const QuadraticBezier local(Rescaled(p0_, p0_, e), Rescaled(p1_, p0_, e),
                                Rescaled(p2_, p0_, e));
    return std::scalbn(
        local.DistanceToSegment({Rescaled(seg.a, p0_, e), Rescaled(seg.b, p0_, e)}), e);
  }
  if (Intersects(seg)) return 0.0;
  // The least distance sits at a segment end against the curve, a curve end
  // against the segment, or where the curve's tangent is parallel to the
  // segment: (B + 2 M s) x D = 0, linear in s.
  double best =
      std::min({DistanceToPoint(seg.a), DistanceToPoint(seg.b),
                PointSegmentDistance(p0_, seg), PointSegmentDistance(p2_, seg)});
  const PowerForm f = ToPowerForm(p0_, p1_, p2_);
  const Point2 d = seg.b - seg.a;
  const double den = 2.0 * Cross(f.m, d);
  if (den != 0.0) {
    const double s = -Cross(f.b, d) / den;
    if (s > 0.0 && s < 1.0) best = std::min(best, PointSegmentDistance(Eval(s), seg));
  }
  return best;
}

std::vector<Point2> QuadraticBezier::Sample(int n) const {
  std::vector<Point2> out;
  out.reserve(n);
  for (int i = 0; i < n; ++i) out.push_back(Eval(static_cast<double>(i) / (n - 1)));
  return out;
}

}  // namespace parapath
