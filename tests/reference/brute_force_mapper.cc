#include "tests/reference/brute_force_mapper.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <utility>

namespace parapath::reference {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

double CrossZ(Point2 a, Point2 b) { return a.x * b.y - a.y * b.x; }
double DotP(Point2 a, Point2 b) { return a.x * b.x + a.y * b.y; }
double Length(Point2 a) { return std::hypot(a.x, a.y); }

int Sign(double v) { return (v > 0.0) - (v < 0.0); }

// Sign of the turn a -> b -> p.
int Orient(Point2 a, Point2 b, Point2 p) { return Sign(CrossZ(b - a, p - a)); }

bool InBox(Point2 a, Point2 b, Point2 p) {
  return std::min(a.x, b.x) <= p.x && p.x <= std::max(a.x, b.x) &&
         std::min(a.y, b.y) <= p.y && p.y <= std::max(a.y, b.y);
}

// Closed segments pq and ab share a point (exact sign tests).
bool SegmentsTouch(Point2 p, Point2 q, Point2 a, Point2 b) {
  const int o1 = Orient(p, q, a);
  const int o2 = Orient(p, q, b);
  const int o3 = Orient(a, b, p);
  const int o4 = Orient(a, b, q);
  if (o1 * o2 < 0 && o3 * o4 < 0) return true;
  if (o1 == 0 && InBox(p, q, a)) return true;
  if (o2 == 0 && InBox(p, q, b)) return true;
  if (o3 == 0 && InBox(a, b, p)) return true;
  if (o4 == 0 && InBox(a, b, q)) return true;
  return false;
}

// What the line of one sample s (the points R(s; rho) for all rho) meets on
// one edge: nothing, one rho, or (edge collinear with the line) a rho-range.
struct Hit {
  bool hit = false;
  double lo = 0.0;
  double hi = 0.0;
};

class EdgeProbe {
 public:
  EdgeProbe(Point2 start, Point2 l, Point2 d, const Segment2& edge, double tol)
      : start_(start), l_(l), d_(d), a_(edge.a), b_(edge.b), tol_(tol) {}

  // The contact at parameter s.
  [[nodiscard]] Hit At(double s) const { return Probe(s, false); }
  // The contact at a run end: there the hit point leaves the edge through one
  // of its ends, so the contact is that end (the one nearer the line).
  [[nodiscard]] Hit EndAt(double s) const { return Probe(s, true); }

 private:
  Hit Probe(double s, bool at_run_end) const {
    const Point2 p0{start_.x + s * l_.x, start_.y + s * l_.y};
    const double m = 2.0 * s * (1.0 - s);
    const Point2 w{m * d_.x, m * d_.y};
    const double ww = DotP(w, w);
    // |ha| / |d| is the distance from a to the line p0 + rho w.
    const double ha = CrossZ(d_, a_ - p0);
    const double hb = CrossZ(d_, b_ - p0);
    const int sa = std::abs(ha) <= tol_ ? 0 : Sign(ha);
    const int sb = std::abs(hb) <= tol_ ? 0 : Sign(hb);
    if (sa * sb > 0) return {};
    if (sa == 0 && sb == 0) {  // The edge lies on the line.
      const double ra = ContactRho(a_, p0, w, ww);
      const double rb = ContactRho(b_, p0, w, ww);
      return {true, std::min(ra, rb), std::max(ra, rb)};
    }
    // Where the line crosses the edge's line, from the unrounded distances.
    const double t = ha / (ha - hb);
    if (at_run_end || !(t > 0.0 && t < 1.0)) {
      // At an end of the edge: the contact is that end itself.
      const bool at_a = at_run_end ? std::abs(ha) <= std::abs(hb) : !(t > 0.5);
      const double r = ContactRho(at_a ? a_ : b_, p0, w, ww);
      return {true, r, r};
    }
    const Point2 x = a_ + t * (b_ - a_);  // On the line: project onto it.
    const double r = DotP(x - p0, w) / ww;
    return {true, r, r};
  }

  // The rho of the one curve through x: x = S + sx L + rho 2 sx (1 - sx) d
  // solved for (sx, rho) by cross products, so that the value depends on x
  // alone and not on how closely bisection approached it (two edges sharing x
  // then agree exactly). Falls back to the projection onto the line of the
  // sample when d is parallel to L (theta = 0, pi).
  double ContactRho(Point2 x, Point2 p0, Point2 w, double ww) const {
    const double det = CrossZ(l_, d_);
    if (std::abs(det) <= 1e-12 * std::hypot(l_.x, l_.y) * std::hypot(d_.x, d_.y)) {
      return DotP(x - p0, w) / ww;
    }
    const Point2 v = x - start_;
    const double sx = CrossZ(v, d_) / det;
    const double u = CrossZ(l_, v) / det;
    return u / (2.0 * sx * (1.0 - sx));
  }

  Point2 start_;
  Point2 l_;
  Point2 d_;
  Point2 a_;
  Point2 b_;
  double tol_;
};

// The s nearest `hit_s` on the hit side of the boundary between a sample that
// misses and one that hits.
double Bisect(const EdgeProbe& probe, double miss_s, double hit_s) {
  for (int i = 0; i < 200; ++i) {
    const double mid = 0.5 * (miss_s + hit_s);
    if (mid == miss_s || mid == hit_s) break;
    if (probe.At(mid).hit) {
      hit_s = mid;
    } else {
      miss_s = mid;
    }
  }
  return hit_s;
}

// The largest value of f seen by golden-section search on [a, b].
template <typename F>
double GoldenMax(const F& f, double a, double b) {
  const double r = (std::sqrt(5.0) - 1.0) / 2.0;
  double x1 = b - r * (b - a);
  double x2 = a + r * (b - a);
  double f1 = f(x1);
  double f2 = f(x2);
  double best = std::max({f(a), f(b), f1, f2});
  for (int i = 0; i < 200 && b - a > 4.0 * std::numeric_limits<double>::epsilon() * b;
       ++i) {
    if (f1 >= f2) {
      b = x2;
      x2 = x1;
      f2 = f1;
      x1 = b - r * (b - a);
      f1 = f(x1);
      best = std::max(best, f1);
    } else {
      a = x1;
      x1 = x2;
      f1 = f2;
      x2 = a + r * (b - a);
      f2 = f(x2);
      best = std::max(best, f2);
    }
  }
  return best;
}

}  // namespace

struct BruteForceMapper::Scratch {
  // One point of a run: the rho-range met at parameter s.
  struct Sample {
    double s;
    double lo;
    double hi;
  };
  std::vector<double> seeds;
  std::vector<double> s;
  std::vector<Hit> hits;
  std::vector<Sample> pts;
  std::vector<std::pair<double, size_t>> peaks;
};

BruteForceMapper::BruteForceMapper(Point2 start, Point2 goal, const Scene& scene,
                                   const BruteForceOptions& options)
    : BruteForceMapper(start, goal, scene.workspace(), SceneSegments(scene), options) {}

BruteForceMapper::BruteForceMapper(Point2 start, Point2 goal, const Polygon2& workspace,
                                   std::vector<Segment2> edges,
                                   const BruteForceOptions& options)
    : start_(start),
      goal_(goal),
      l_(goal - start),
      edges_(std::move(edges)),
      options_(options) {
  const Point2 c{0.5 * (start.x + goal.x), 0.5 * (start.y + goal.y)};
  for (const Point2& w : workspace.points) r_star_ = std::max(r_star_, Length(w - c));
  Init();
}

void BruteForceMapper::Init() {
  const int n = options_.uniform_samples;
  for (int i = 1; i < n; ++i) samples_.push_back(static_cast<double>(i) / n);
  for (int j = options_.geometric_first; j <= options_.geometric_last; ++j) {
    const double e = std::ldexp(1.0, -j);
    samples_.push_back(e);
    samples_.push_back(1.0 - e);
  }
  std::sort(samples_.begin(), samples_.end());
  samples_.erase(std::unique(samples_.begin(), samples_.end()), samples_.end());
}

Point2 BruteForceMapper::Direction(uint32_t index, uint32_t n) const {
  if (index == 0) return DirectionFromCosSin(1.0, 0.0);
  if (2 * static_cast<uint64_t>(index) == n) return DirectionFromCosSin(-1.0, 0.0);
  const double theta = 2.0 * std::numbers::pi * index / n;
  return DirectionFromCosSin(std::cos(theta), std::sin(theta));
}

Point2 BruteForceMapper::DirectionFromCosSin(double cos_theta, double sin_theta) const {
  const double k = 2.0 * r_star_ / Length(l_);
  return {k * (cos_theta * l_.x - sin_theta * l_.y),
          k * (sin_theta * l_.x + cos_theta * l_.y)};
}

std::vector<Interval> BruteForceMapper::EdgeBlocked(const Segment2& edge,
                                                    Point2 d) const {
  Scratch scratch;
  std::vector<Interval> out;
  EdgeBlockedInto(edge, d, &scratch, &out);
  return out;
}

void BruteForceMapper::EdgeBlockedInto(const Segment2& edge, Point2 d, Scratch* scratch,
                                       std::vector<Interval>* out) const {
  const double tol = options_.touch_tolerance * r_star_ * Length(d);
  const EdgeProbe probe(start_, l_, d, edge, tol);

  // Seeds inside the edge's projection (along d) onto line ST, so that a run
  // narrower than the sample spacing is still found.
  std::vector<double>& seeds = scratch->seeds;
  seeds.clear();
  const double det = CrossZ(l_, d);
  if (std::abs(det) > 1e-12 * Length(l_) * Length(d) && options_.seeds_per_edge > 1) {
    const double sa = CrossZ(edge.a - start_, d) / det;
    const double sb = CrossZ(edge.b - start_, d) / det;
    const double lo = std::min(sa, sb);
    const double hi = std::max(sa, sb);
    const int m = options_.seeds_per_edge;
    for (int j = 0; j < m; ++j) {
      const double s = lo + (hi - lo) * j / (m - 1);
      if (s > 0.0 && s < 1.0) seeds.push_back(s);
    }
    std::sort(seeds.begin(), seeds.end());
  }
  std::vector<double>& s = scratch->s;
  s.clear();
  std::merge(samples_.begin(), samples_.end(), seeds.begin(), seeds.end(),
             std::back_inserter(s));

  const size_t n = s.size();
  std::vector<Hit>& hits = scratch->hits;
  hits.resize(n);
  for (size_t i = 0; i < n; ++i) hits[i] = probe.At(s[i]);

  auto hi_at = [&](double x) {
    const Hit h = probe.At(x);
    return h.hit ? h.hi : -kInf;
  };
  auto neg_lo_at = [&](double x) {
    const Hit h = probe.At(x);
    return h.hit ? -h.lo : -kInf;
  };

  size_t i = 0;
  while (i < n) {
    if (!hits[i].hit) {
      ++i;
      continue;
    }
    const size_t i0 = i;
    while (i + 1 < n && hits[i + 1].hit) ++i;
    const size_t i1 = i;
    ++i;

    bool lo_inf = false;
    bool hi_inf = false;
    // A run reaching the first or last sample: the curves converge on S (or
    // T) there while the edge stays away from it, so rho runs off.
    auto run_off = [&](const Hit& h) {
      if (0.5 * (h.lo + h.hi) > 0.0) {
        hi_inf = true;
      } else {
        lo_inf = true;
      }
    };
    std::vector<Scratch::Sample>& pts = scratch->pts;
    pts.clear();
    if (i0 == 0) {
      run_off(hits[0]);
    } else {
      const double se = Bisect(probe, s[i0 - 1], s[i0]);
      const Hit h = probe.EndAt(se);
      pts.push_back({se, h.lo, h.hi});
    }
    for (size_t j = i0; j <= i1; ++j) pts.push_back({s[j], hits[j].lo, hits[j].hi});
    if (i1 + 1 == n) {
      run_off(hits[n - 1]);
    } else {
      const double se = Bisect(probe, s[i1 + 1], s[i1]);
      const Hit h = probe.EndAt(se);
      pts.push_back({se, h.lo, h.hi});
    }

    double lo = kInf;
    double hi = -kInf;
    for (const Scratch::Sample& p : pts) {
      lo = std::min(lo, p.lo);
      hi = std::max(hi, p.hi);
    }
    // Golden-section search around the best few local extremes of the samples.
    auto refine = [&](auto value, auto f) {
      std::vector<std::pair<double, size_t>>& peaks = scratch->peaks;
      peaks.clear();
      const size_t m = pts.size();
      for (size_t j = 0; j < m; ++j) {
        const double v = value(pts[j]);
        if ((j == 0 || v >= value(pts[j - 1])) &&
            (j + 1 == m || v >= value(pts[j + 1]))) {
          peaks.push_back({v, j});
        }
      }
      std::sort(peaks.begin(), peaks.end(),
                [](const auto& x, const auto& y) { return x.first > y.first; });
      double best = -kInf;
      for (size_t q = 0; q < std::min<size_t>(3, peaks.size()); ++q) {
        const size_t j = peaks[q].second;
        const double a = pts[j == 0 ? 0 : j - 1].s;
        const double b = pts[j + 1 == m ? j : j + 1].s;
        best = std::max(best, peaks[q].first);
        if (a < b) best = std::max(best, GoldenMax(f, a, b));
      }
      return best;
    };
    if (!hi_inf)
      hi = std::max(hi, refine([](const Scratch::Sample& p) { return p.hi; }, hi_at));
    if (!lo_inf)
      lo = std::min(lo,
                    -refine([](const Scratch::Sample& p) { return -p.lo; }, neg_lo_at));
    if (lo_inf) lo = -kInf;
    if (hi_inf) hi = kInf;
    out->push_back({lo, hi});
  }
}

std::vector<Interval> BruteForceMapper::BlockedIntervalsFor(Point2 d) const {
  // Kept per thread so that repeated calls do not return the buffers to the
  // system and fault them in again.
  thread_local Scratch scratch;
  std::vector<Interval> runs;
  std::vector<Interval> blocked;
  for (const Segment2& e : edges_) {
    runs.clear();
    EdgeBlockedInto(e, d, &scratch, &runs);
    for (const Interval& r : runs) {
      const Interval c{std::max(r.lo, 0.0), std::min(r.hi, 1.0)};
      if (c.lo <= c.hi) blocked.push_back(c);
    }
  }
  std::sort(blocked.begin(), blocked.end(),
            [](const Interval& a, const Interval& b) { return a.lo < b.lo; });
  std::vector<Interval> merged;
  for (const Interval& b : blocked) {
    if (!merged.empty() && b.lo <= merged.back().hi + options_.merge_gap) {
      merged.back().hi = std::max(merged.back().hi, b.hi);
    } else {
      merged.push_back(b);
    }
  }
  return merged;
}

std::vector<Interval> BruteForceMapper::ClearIntervalsFor(Point2 d) const {
  std::vector<Interval> clear;
  double cursor = 0.0;
  for (const Interval& b : BlockedIntervalsFor(d)) {
    if (b.lo - cursor > options_.merge_gap) clear.push_back({cursor, b.lo});
    cursor = std::max(cursor, b.hi);
  }
  if (1.0 - cursor > options_.merge_gap) clear.push_back({cursor, 1.0});
  return clear;
}

std::vector<Interval> BruteForceMapper::ClearIntervals(uint32_t index, uint32_t n) const {
  return ClearIntervalsFor(Direction(index, n));
}

bool BruteForceMapper::PolylineTouchesEdges(Point2 d, double rho, int pieces) const {
  std::vector<Point2> pts(pieces + 1);
  Point2 box_lo{kInf, kInf};
  Point2 box_hi{-kInf, -kInf};
  for (int j = 0; j <= pieces; ++j) {
    const double s =
        j == pieces ? 1.0 : 0.5 * (1.0 - std::cos(std::numbers::pi * j / pieces));
    const double m = 2.0 * rho * s * (1.0 - s);
    pts[j] = {start_.x + s * l_.x + m * d.x, start_.y + s * l_.y + m * d.y};
    box_lo = {std::min(box_lo.x, pts[j].x), std::min(box_lo.y, pts[j].y)};
    box_hi = {std::max(box_hi.x, pts[j].x), std::max(box_hi.y, pts[j].y)};
  }
  for (const Segment2& e : edges_) {
    if (std::max(e.a.x, e.b.x) < box_lo.x || std::min(e.a.x, e.b.x) > box_hi.x ||
        std::max(e.a.y, e.b.y) < box_lo.y || std::min(e.a.y, e.b.y) > box_hi.y) {
      continue;
    }
    int o0 = Orient(e.a, e.b, pts[0]);
    for (int j = 0; j < pieces; ++j) {
      const int o1 = Orient(e.a, e.b, pts[j + 1]);
      if ((o0 == 0 || o1 == 0 || o0 != o1) &&
          SegmentsTouch(pts[j], pts[j + 1], e.a, e.b)) {
        return true;
      }
      o0 = o1;
    }
  }
  return false;
}

bool PointInRing(const std::vector<Point2>& ring, Point2 p) {
  bool inside = false;
  const size_t n = ring.size();
  for (size_t i = 0, j = n - 1; i < n; j = i++) {
    const Point2 a = ring[j];
    const Point2 b = ring[i];
    if ((a.y > p.y) != (b.y > p.y)) {
      const double x = a.x + (p.y - a.y) * (b.x - a.x) / (b.y - a.y);
      if (p.x < x) inside = !inside;
    }
  }
  return inside;
}

double DistanceToSegment(Point2 p, Point2 a, Point2 b) {
  const Point2 e = b - a;
  const double len2 = DotP(e, e);
  const double t = len2 > 0.0 ? std::clamp(DotP(p - a, e) / len2, 0.0, 1.0) : 0.0;
  return Length(p - (a + t * e));
}

std::vector<Segment2> SceneSegments(const Scene& scene) {
  std::vector<Segment2> out;
  auto ring = [&](const std::vector<Point2>& pts) {
    for (size_t i = 0; i < pts.size(); ++i)
      out.push_back({pts[i], pts[(i + 1) % pts.size()]});
  };
  ring(scene.workspace().points);
  for (const Polygon2& o : scene.obstacles()) ring(o.points);
  for (const Polyline2& w : scene.walls()) {
    for (size_t i = 0; i + 1 < w.points.size(); ++i) {
      out.push_back({w.points[i], w.points[i + 1]});
    }
  }
  return out;
}

}  // namespace parapath::reference
