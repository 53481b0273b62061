#include "tests/reference/brute_force_heading.h"

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <vector>

namespace parapath::reference {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

double Cz(Point2 a, Point2 b) { return a.x * b.y - a.y * b.x; }

struct OnCurve {
  bool inside = false;  // 0 < s < 1.
  double s2 = 0.0;      // s^2, the coordinate along L.
  double w = 0.0;       // 2 lambda s (1 - s), the coordinate along u.
  double lambda = 0.0;
};

class Probe {
 public:
  Probe(Point2 s, Point2 t, double heading, Point2 a, Point2 b)
      : s_(s), l_(t - s), u_{std::cos(heading), std::sin(heading)}, a_(a), b_(b) {}

  Point2 At(double t) const {
    return {a_.x + t * (b_.x - a_.x), a_.y + t * (b_.y - a_.y)};
  }

  OnCurve Solve(double t) const {
    const Point2 p = At(t);
    const Point2 v{p.x - s_.x, p.y - s_.y};
    // v = s2 L + w u, by Cramer's rule.
    const double det = Cz(l_, u_);
    OnCurve c;
    c.s2 = Cz(v, u_) / det;
    c.w = Cz(l_, v) / det;
    c.inside = c.s2 > 0.0 && c.s2 < 1.0;
    if (c.inside) {
      const double s = std::sqrt(c.s2);
      c.lambda = c.w / (2.0 * s * (1.0 - s));
    }
    return c;
  }

 private:
  Point2 s_;
  Point2 l_;
  Point2 u_;
  Point2 a_;
  Point2 b_;
};

// Golden-section search for the extreme (sign = +1: max, -1: min) of f on
// [lo, hi]; returns the extreme value found (including the bracket ends).
double Golden(const std::function<double(double)>& f, double lo, double hi, double sign) {
  const double r = (std::sqrt(5.0) - 1.0) / 2.0;
  double x1 = hi - r * (hi - lo);
  double x2 = lo + r * (hi - lo);
  double f1 = sign * f(x1);
  double f2 = sign * f(x2);
  for (int i = 0; i < 200 && hi - lo > 1e-17; ++i) {
    if (f1 > f2) {
      hi = x2;
      x2 = x1;
      f2 = f1;
      x1 = hi - r * (hi - lo);
      f1 = sign * f(x1);
    } else {
      lo = x1;
      x1 = x2;
      f1 = f2;
      x2 = lo + r * (hi - lo);
      f2 = sign * f(x2);
    }
  }
  return sign * std::max({f1, f2, sign * f(lo), sign * f(hi)});
}

}  // namespace

Interval SampledHeadingBlocked(Point2 s, Point2 t, double heading, Point2 a, Point2 b) {
  const Probe probe(s, t, heading, a, b);
  static const std::vector<double> ts = [] {
    std::vector<double> v;
    constexpr int kUniform = 4096;
    for (int i = 0; i <= kUniform; ++i) v.push_back(static_cast<double>(i) / kUniform);
    for (int j = 13; j <= 52; ++j) {
      v.push_back(std::ldexp(1.0, -j));
      v.push_back(1.0 - std::ldexp(1.0, -j));
    }
    std::sort(v.begin(), v.end());
    return v;
  }();
  std::vector<OnCurve> c(ts.size());
  for (size_t i = 0; i < ts.size(); ++i) c[i] = probe.Solve(ts[i]);
  double lo = kInf;
  double hi = -kInf;
  size_t arg_lo = 0;
  size_t arg_hi = 0;
  bool any = false;
  for (size_t i = 0; i < ts.size(); ++i) {
    if (!c[i].inside) continue;
    any = true;
    if (c[i].lambda < lo) {
      lo = c[i].lambda;
      arg_lo = i;
    }
    if (c[i].lambda > hi) {
      hi = c[i].lambda;
      arg_hi = i;
    }
  }
  if (!any) return Interval::Empty();
  auto lambda_at = [&](double x) {
    const OnCurve o = probe.Solve(x);
    return o.inside ? o.lambda : std::numeric_limits<double>::quiet_NaN();
  };
  // Refine the extremes between their neighbouring samples (inside ones only).
  auto refine = [&](size_t i, double sign) {
    const size_t i0 = i > 0 && c[i - 1].inside ? i - 1 : i;
    const size_t i1 = i + 1 < ts.size() && c[i + 1].inside ? i + 1 : i;
    if (i0 == i1) return sign > 0 ? hi : lo;
    const double v = Golden(
        [&](double x) {
          const double l = lambda_at(x);
          return std::isnan(l) ? (sign > 0 ? -kInf : kInf) : l;
        },
        ts[i0], ts[i1], sign);
    return sign > 0 ? std::max(hi, v) : std::min(lo, v);
  };
  hi = refine(arg_hi, 1.0);
  lo = refine(arg_lo, -1.0);
  // Where the samples leave the strip, the curves through the edge run off.
  for (size_t i = 0; i + 1 < ts.size(); ++i) {
    if (c[i].inside == c[i + 1].inside) continue;
    double in = c[i].inside ? ts[i] : ts[i + 1];
    double out = c[i].inside ? ts[i + 1] : ts[i];
    for (int k = 0; k < 200; ++k) {
      const double mid = 0.5 * (in + out);
      if (mid == in || mid == out) break;
      (probe.Solve(mid).inside ? in : out) = mid;
    }
    const double w = probe.Solve(out).w;
    if (w > 0.0) {
      hi = kInf;
    } else if (w < 0.0) {
      lo = -kInf;
    } else {
      lo = -kInf;
      hi = kInf;
    }
  }
  return {lo, hi};
}

bool ChordsTouch(Point2 s, Point2 q, Point2 t, Point2 a, Point2 b, int pieces) {
  auto eval = [&](double x) {
    const double m = 1.0 - x;
    return Point2{m * m * s.x + 2.0 * x * m * q.x + x * x * t.x,
                  m * m * s.y + 2.0 * x * m * q.y + x * x * t.y};
  };
  auto orient = [](Point2 p, Point2 r, Point2 z) {
    const double v = Cz({r.x - p.x, r.y - p.y}, {z.x - p.x, z.y - p.y});
    return (v > 0.0) - (v < 0.0);
  };
  auto in_box = [](Point2 p, Point2 r, Point2 z) {
    return std::min(p.x, r.x) <= z.x && z.x <= std::max(p.x, r.x) &&
           std::min(p.y, r.y) <= z.y && z.y <= std::max(p.y, r.y);
  };
  Point2 prev = eval(0.0);
  for (int j = 1; j <= pieces; ++j) {
    const Point2 cur = eval(static_cast<double>(j) / pieces);
    const int o1 = orient(prev, cur, a);
    const int o2 = orient(prev, cur, b);
    const int o3 = orient(a, b, prev);
    const int o4 = orient(a, b, cur);
    if (o1 * o2 < 0 && o3 * o4 < 0) return true;
    if ((o1 == 0 && in_box(prev, cur, a)) || (o2 == 0 && in_box(prev, cur, b)) ||
        (o3 == 0 && in_box(a, b, prev)) || (o4 == 0 && in_box(a, b, cur))) {
      return true;
    }
    prev = cur;
  }
  return false;
}

double SampledMaxCurvature(Point2 s, Point2 q, Point2 t) {
  const Point2 dd{2.0 * (s.x - 2.0 * q.x + t.x), 2.0 * (s.y - 2.0 * q.y + t.y)};
  auto kappa = [&](double x) {
    const Point2 d{2.0 * (1.0 - x) * (q.x - s.x) + 2.0 * x * (t.x - q.x),
                   2.0 * (1.0 - x) * (q.y - s.y) + 2.0 * x * (t.y - q.y)};
    const double speed = std::hypot(d.x, d.y);
    return std::abs(Cz(d, dd)) / (speed * speed * speed);
  };
  constexpr int kSamples = 1024;
  double best = -1.0;
  int arg = 0;
  for (int i = 0; i <= kSamples; ++i) {
    const double k = kappa(static_cast<double>(i) / kSamples);
    if (k > best) {
      best = k;
      arg = i;
    }
  }
  const double lo = std::max(0, arg - 1) / static_cast<double>(kSamples);
  const double hi = std::min(kSamples, arg + 1) / static_cast<double>(kSamples);
  return std::max(best, Golden(kappa, lo, hi, 1.0));
}

Point2 SliceControlPoint(Point2 s, Point2 t, double r_star, double theta, double rho) {
  const Point2 l{t.x - s.x, t.y - s.y};
  const double k = 2.0 * r_star / std::hypot(l.x, l.y);
  const double c = std::cos(theta);
  const double n = std::sin(theta);
  const Point2 d{k * (c * l.x - n * l.y), k * (n * l.x + c * l.y)};
  return {0.5 * (s.x + t.x) + rho * d.x, 0.5 * (s.y + t.y) + rho * d.y};
}

}  // namespace parapath::reference
