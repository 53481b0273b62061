#include "core/path_selection.h"

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <numbers>

#include "core/path_verifier.h"
#include "core/quadratic_bezier.h"

namespace parapath {
namespace {

constexpr double kPi = std::numbers::pi;

constexpr int kGoldenIterations = 40;

QuadraticBezier CurveAt(const QueryFrame& f, double theta, double rho) {
  return {f.start(), f.ControlPoint(theta, rho), f.goal()};
}

double Inset(const Interval& iv) { return std::min(kEndInset, 0.25 * iv.length()); }

bool Offered(const CpsSlice& s) { return IsOfferedSlice(s); }

// Maximises f on [a, b] by golden-section search; returns the best argument
// seen and writes its value.
double GoldenMax(const std::function<double(double)>& f, double a, double b,
                 double* best_value) {
  const double r = (std::sqrt(5.0) - 1.0) / 2.0;
  double x1 = b - r * (b - a);
  double x2 = a + r * (b - a);
  double f1 = f(x1);
  double f2 = f(x2);
  for (int i = 0; i < kGoldenIterations; ++i) {
    if (f1 < f2) {
      a = x1;
      x1 = x2;
      f1 = f2;
      x2 = a + r * (b - a);
      f2 = f(x2);
    } else {
      b = x2;
      x2 = x1;
      f2 = f1;
      x1 = b - r * (b - a);
      f1 = f(x1);
    }
  }
  if (f1 >= f2) {
    *best_value = f1;
    return x1;
  }
  *best_value = f2;
  return x2;
}

struct IntervalRef {
  double theta;
  Interval iv;
};

std::vector<IntervalRef> OfferedIntervals(const Cps& cps) {
  std::vector<IntervalRef> out;
  for (const CpsSlice& s : cps.slices()) {
    if (!Offered(s)) continue;
    for (const Interval& iv : s.clear.intervals()) {
      if (iv.length() > 0.0) out.push_back({s.theta, iv});
    }
  }
  return out;
}

// Scores each interval at its middle, keeps the best kRefinedIntervals, refines them by
// golden-section search of `score` over the interval's inner part.
std::vector<CpsPoint> ScoreAndRefine(const std::vector<IntervalRef>& intervals,
                                     const std::function<double(double, double)>& score) {
  std::vector<CpsPoint> mids;
  mids.reserve(intervals.size());
  std::vector<size_t> order(intervals.size());
  for (size_t i = 0; i < intervals.size(); ++i) {
    const IntervalRef& r = intervals[i];
    mids.push_back({r.theta, r.iv.mid(), score(r.theta, r.iv.mid())});
    order[i] = i;
  }
  std::stable_sort(order.begin(), order.end(),
                   [&](size_t a, size_t b) { return mids[a].score > mids[b].score; });
  for (size_t n = 0; n < std::min(kRefinedIntervals, order.size()); ++n) {
    const IntervalRef& r = intervals[order[n]];
    const double inset = Inset(r.iv);
    double value = 0.0;
    const double rho = GoldenMax([&](double x) { return score(r.theta, x); },
                                 r.iv.lo + inset, r.iv.hi - inset, &value);
    if (value > mids[order[n]].score) mids[order[n]] = {r.theta, rho, value};
  }
  return mids;
}

// Distance in the control-point plane (units of |Q_max - C|) from the point
// (theta_k, rho) of slice k to the nearest blocked point of any slice or to the
// outer circle rho = 1.
class BlockedDistance {
 public:
  explicit BlockedDistance(const Cps& cps)
      : n_(cps.theta_slices()), origin_blocked_(!cps.straight_clear()) {
    blocked_.resize(n_);
    dir_.resize(n_);
    for (uint32_t j = 0; j < n_; ++j) {
      const CpsSlice& s = cps.slices()[j];
      dir_[j] = {std::cos(s.theta), std::sin(s.theta)};
      double cursor = 0.0;  // The blocked set is the complement of the clear one.
      for (const Interval& iv : s.clear.intervals()) {
        if (iv.lo > cursor) blocked_[j].push_back({cursor, iv.lo});
        cursor = iv.hi;
      }
      blocked_[j].push_back({cursor, 1.0});
    }
  }

  double operator()(uint32_t k, double rho) const {
    const Point2 p = rho * dir_[k];
    double best = 1.0 - rho;
    if (origin_blocked_) best = std::min(best, rho);  // ST itself touches an obstacle.
    for (uint32_t step = 0; step <= n_ / 2; ++step) {
      const double delta = 2.0 * kPi * step / n_;
      const double bound = rho * std::sin(std::min(delta, kPi / 2));
      if (bound >= best) break;
      for (uint32_t j : {(k + step) % n_, (k + n_ - step) % n_}) {
        for (const Interval& b : blocked_[j]) {
          best =
              std::min(best, PointSegmentDistance(p, {b.lo * dir_[j], b.hi * dir_[j]}));
        }
        if (step == 0 || 2 * step == n_) break;  // One slice at this step.
      }
    }
    return best;
  }

 private:
  uint32_t n_;
  bool origin_blocked_;
  std::vector<std::vector<Interval>> blocked_;
  std::vector<Point2> dir_;
};

}  // namespace

bool IsOfferedSlice(const CpsSlice& slice) {
  return slice.theta != 0.0 && slice.theta != kPi;
}

bool ShortestCandidateRho(const Interval& clear, bool straight_clear, double* rho) {
  if (clear.length() <= 0.0) return false;
  if (straight_clear && clear.lo == 0.0) return false;  // ST itself is shorter.
  *rho = clear.lo + Inset(clear);
  return true;
}

bool CandidateRanking::Worse(const Entry& a, const Entry& b) {
  if (a.point.score != b.point.score) return a.point.score < b.point.score;
  if (a.point.theta != b.point.theta) return a.point.theta > b.point.theta;
  return a.point.rho > b.point.rho;
}

void CandidateRanking::PushShortest(uint32_t slice, uint32_t interval) {
  const CpsSlice& s = cps_.slices()[slice];
  const std::vector<Interval>& ivs = s.clear.intervals();
  for (; interval < ivs.size(); ++interval) {
    double rho = 0.0;
    if (!ShortestCandidateRho(ivs[interval], cps_.straight_clear(), &rho)) continue;
    const double length = CurveAt(cps_.frame(), s.theta, rho).ArcLength();
    heap_.push_back({{s.theta, rho, -length}, slice, interval});
    std::push_heap(heap_.begin(), heap_.end(), Worse);
    return;
  }
}

CandidateRanking::CandidateRanking(const Cps& cps, Objective objective,
                                   const EdgeArrays& edges)
    : cps_(cps),
      objective_(objective == Objective::kFirstFound ? Objective::kShortest : objective) {
  const QueryFrame& frame = cps.frame();
  const bool straight = cps.straight_clear();
  if (objective_ == Objective::kShortest) {
    if (straight) heap_.push_back({{0.0, 0.0, -frame.length()}, 0, 0});
    for (uint32_t k = 0; k < cps.theta_slices(); ++k) {
      if (Offered(cps.slices()[k])) PushShortest(k, 0);
    }
    std::make_heap(heap_.begin(), heap_.end(), Worse);
    return;
  }
  std::vector<IntervalRef> intervals = OfferedIntervals(cps);
  std::vector<CpsPoint> points;
  if (objective_ == Objective::kWidestRange) {
    for (const IntervalRef& r : intervals) {
      points.push_back({r.theta, r.iv.mid(), r.iv.length()});
    }
  } else {
    // Only the widest intervals are scored exactly: scoring costs O(edges) or
    // O(slices) a point.
    if (intervals.size() > kScoredIntervals) {
      std::stable_sort(intervals.begin(), intervals.end(),
                       [](const IntervalRef& a, const IntervalRef& b) {
                         return a.iv.length() > b.iv.length();
                       });
      intervals.resize(kScoredIntervals);
    }
    if (objective_ == Objective::kSafest) {
      auto clearance = [&](double theta, double rho) {
        const CurveCheck c = CheckCurve(CurveAt(frame, theta, rho), edges);
        return c.collides ? 0.0 : c.clearance;
      };
      points = ScoreAndRefine(intervals, clearance);
      if (straight) points.push_back({0.0, 0.0, clearance(0.0, 0.0)});
    } else {
      const BlockedDistance distance(cps);
      // Slice index of each theta, for the distance functor.
      auto index_of = [&](double theta) {
        return static_cast<uint32_t>(
                   std::lround(theta / (2.0 * kPi) * cps.theta_slices())) %
               cps.theta_slices();
      };
      points = ScoreAndRefine(intervals, [&](double theta, double rho) {
        return distance(index_of(theta), rho);
      });
      if (straight) points.push_back({0.0, 0.0, distance(0, 0.0)});
    }
  }
  heap_.reserve(points.size());
  for (const CpsPoint& p : points) heap_.push_back({p, 0, 0});
  std::make_heap(heap_.begin(), heap_.end(), Worse);
}

bool CandidateRanking::Next(CpsPoint* out) {
  if (heap_.empty()) return false;
  std::pop_heap(heap_.begin(), heap_.end(), Worse);
  const Entry best = heap_.back();
  heap_.pop_back();
  *out = best.point;
  // The popped slice's next interval is its next candidate (not for ST itself,
  // which has rho = 0 and no successor).
  if (objective_ == Objective::kShortest &&
      !(best.point.rho == 0.0 && best.point.theta == 0.0)) {
    PushShortest(best.slice, best.interval + 1);
  }
  return true;
}

}  // namespace parapath
