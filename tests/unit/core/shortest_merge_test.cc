// The exact lazy replay of SHORTEST (core/shortest_merge.h):
//  - the arc length of a slice's curve grows with rho (the proof in
//    shortest_merge.h, 1), checked on seeded cases with ArcLength and with a
//    Simpson quadrature of |R'(s)| written here;
//  - LengthBelow <= arc length <= LengthAbove, LengthBelow nondecreasing;
//  - AnalyseSlice on a clear set that agrees with the full one below rho_e
//    returns a prefix of the full set's candidates, bit for bit, and a bound
//    below every later candidate;
//  - RunShortestMerge with a source of made-up slices (each level a superset
//    of the full clear set that agrees with it below rho_e) accepts the
//    candidate that a plain heap over the full lists accepts, after the same
//    number of verifications, whichever candidates are rejected.

#include "core/shortest_merge.h"

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <numbers>
#include <queue>
#include <random>
#include <vector>

#include "core/interval_set.h"
#include "core/path_selection.h"
#include "core/quadratic_bezier.h"
#include "core/query_frame.h"
#include "gtest/gtest.h"

namespace parapath {
namespace {

constexpr double kPi = std::numbers::pi;

// Simpson's rule on |R'(s)| with 2000 panels (independent of ArcLength).
double SimpsonLength(Point2 p0, Point2 p1, Point2 p2) {
  auto speed = [&](double s) {
    const Point2 d = (2.0 * (1.0 - s)) * (p1 - p0) + (2.0 * s) * (p2 - p1);
    return std::sqrt(d.x * d.x + d.y * d.y);
  };
  constexpr int kPanels = 2000;
  double sum = speed(0.0) + speed(1.0);
  for (int i = 1; i < kPanels; ++i) {
    sum += (i % 2 == 1 ? 4.0 : 2.0) * speed(static_cast<double>(i) / kPanels);
  }
  return sum / (3.0 * kPanels);
}

QueryFrame RandomFrame(std::mt19937& rng) {
  std::uniform_real_distribution<double> c(-50.0, 50.0);
  std::uniform_real_distribution<double> r(1.0, 30.0);
  const Point2 s{c(rng), c(rng)};
  const Point2 t{s.x + r(rng) * (c(rng) > 0 ? 1 : -1), s.y + c(rng) * 0.3};
  return QueryFrame::WithRStar(s, t, r(rng) * Norm(t - s));
}

TEST(ShortestMerge, ArcLengthGrowsWithRhoOnEverySlice) {
  std::mt19937 rng(20261216);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  int pairs = 0;
  for (int trial = 0; trial < 3000; ++trial) {
    const QueryFrame f = RandomFrame(rng);
    double theta = 2.0 * kPi * unit(rng);
    if (std::abs(std::sin(theta)) < 1e-3) theta += 0.01;
    const double rho1 = std::pow(unit(rng), 3.0);
    const double rho2 = std::min(1.0, rho1 + 1e-3 + 0.2 * unit(rng));
    const QuadraticBezier a(f.start(), f.ControlPoint(theta, rho1), f.goal());
    const QuadraticBezier b(f.start(), f.ControlPoint(theta, rho2), f.goal());
    EXPECT_LT(a.ArcLength(), b.ArcLength()) << theta << " " << rho1 << " " << rho2;
    EXPECT_LT(SimpsonLength(a.p0(), a.p1(), a.p2()),
              SimpsonLength(b.p0(), b.p1(), b.p2()));
    EXPECT_NEAR(a.ArcLength(), SimpsonLength(a.p0(), a.p1(), a.p2()),
                1e-7 * a.ArcLength());
    // (theta, -rho) is the curve of (theta + pi, rho): the same length.
    const QuadraticBezier mirrored(f.start(), f.ControlPoint(theta + kPi, rho1),
                                   f.goal());
    const QuadraticBezier negative(f.start(), f.ControlPoint(theta, -rho1), f.goal());
    EXPECT_NEAR(mirrored.ArcLength(), negative.ArcLength(), 1e-9 * a.ArcLength());
    // No curve is shorter than ST.
    EXPECT_GE(a.ArcLength(), f.length() * (1.0 - 1e-15));
    ++pairs;
  }
  EXPECT_EQ(pairs, 3000);
}

TEST(ShortestMerge, CheapBoundsBracketTheArcLength) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  for (int trial = 0; trial < 3000; ++trial) {
    const QueryFrame f = RandomFrame(rng);
    const double theta = 2.0 * kPi * unit(rng);
    const double rho = std::pow(unit(rng), 2.0);
    const double length = CandidateLength(f, theta, rho);
    const double below =
        LengthBelow(std::sin(theta), std::cos(theta), f.k(), f.length(), rho);
    const double above =
        LengthAbove(std::sin(theta), std::cos(theta), f.k(), f.length(), rho);
    EXPECT_LE(below, length) << theta << " " << rho;
    EXPECT_GE(above, length) << theta << " " << rho;
    const double more = rho + 0.1 * unit(rng);
    EXPECT_LE(below,
              LengthBelow(std::sin(theta), std::cos(theta), f.k(), f.length(), more));
  }
}

// SHORTEST's candidates of a clear set, as CandidateRanking computes them.
std::vector<MergeCandidate> Candidates(const QueryFrame& f, double theta,
                                       const IntervalSet& clear, bool straight_clear) {
  std::vector<MergeCandidate> out;
  for (const Interval& iv : clear.intervals()) {
    double rho = 0.0;
    if (ShortestCandidateRho(iv, straight_clear, &rho)) {
      out.push_back({rho, CandidateLength(f, theta, rho)});
    }
  }
  return out;
}

// The rho of slice theta whose curve has length `length` (bisection).
double RhoOfLength(const QueryFrame& f, double theta, double length) {
  double lo = 0.0;
  double hi = 1.0;
  if (CandidateLength(f, theta, hi) <= length) return 2.0;
  for (int i = 0; i < 200; ++i) {
    const double mid = 0.5 * (lo + hi);
    (CandidateLength(f, theta, mid) <= length ? lo : hi) = mid;
  }
  return lo;
}

IntervalSet RandomClearSet(std::mt19937& rng, bool from_zero) {
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  std::vector<Interval> blocked;
  const int n = std::uniform_int_distribution<int>(0, 8)(rng);
  for (int i = 0; i < n; ++i) {
    const double a = std::pow(unit(rng), 3.0);
    const double w = std::pow(10.0, -6.0 * unit(rng)) * 0.2;
    blocked.push_back({a, a + w});
  }
  if (!from_zero) blocked.push_back({0.0, 1e-4 * unit(rng)});
  return IntervalSet::UnionOf(&blocked).ComplementInUnit();
}

// The full set with some of its gaps beyond `rho_e` filled: a level's view.
IntervalSet Coarsen(std::mt19937& rng, const IntervalSet& full, double rho_e) {
  std::vector<Interval> out;
  for (const Interval& iv : full.intervals()) {
    if (!out.empty() && iv.lo > rho_e && out.back().hi > rho_e &&
        std::uniform_int_distribution<int>(0, 1)(rng) == 0) {
      out.back().hi = iv.hi;  // Fill the gap between them (beyond rho_e).
    } else {
      out.push_back(iv);
    }
  }
  if (!out.empty() && out.back().hi > rho_e &&
      std::uniform_int_distribution<int>(0, 1)(rng)) {
    out.back().hi = 1.0;  // And the rest up to 1.
  }
  return IntervalSet::UnionOf(&out);
}

TEST(ShortestMerge, AnalyseSliceGivesAPrefixOfTheFullCandidatesAndABound) {
  std::mt19937 rng(99);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  int prefixes = 0;
  int nonempty = 0;
  for (int trial = 0; trial < 3000; ++trial) {
    const QueryFrame f = RandomFrame(rng);
    double theta = 2.0 * kPi * unit(rng);
    if (std::abs(std::sin(theta)) < 1e-2) theta += 0.05;
    const bool straight = unit(rng) < 0.5;
    const IntervalSet full = RandomClearSet(rng, straight);
    const double exact = f.length() * (1.0 + std::pow(unit(rng), 2.0) * 0.5);
    const double rho_e = RhoOfLength(f, theta, exact);
    const IntervalSet level = Coarsen(rng, full, rho_e);
    const double magnitude = std::max({std::abs(f.start().x), std::abs(f.start().y),
                                       std::abs(f.goal().x), std::abs(f.goal().y)}) +
                             2.0 * f.r_star();
    const SliceKnowledge k = AnalyseSlice({theta, level}, std::sin(theta),
                                          std::cos(theta), straight, exact, f, magnitude);
    const std::vector<MergeCandidate> all = Candidates(f, theta, full, straight);
    ASSERT_LE(k.known.size(), all.size());
    for (size_t i = 0; i < k.known.size(); ++i) {
      EXPECT_EQ(k.known[i].rho, all[i].rho);
      EXPECT_EQ(k.known[i].length, all[i].length);
    }
    for (size_t i = k.known.size(); i < all.size(); ++i) {
      EXPECT_GT(all[i].length, k.bound) << "candidate " << i << " of trial " << trial;
    }
    // Every candidate shorter than the exact length is known.
    for (const MergeCandidate& c : all) {
      if (c.length < exact * (1.0 - 1e-6) && c.rho + 8 * kEndInset < rho_e) {
        EXPECT_LE(c.length, k.known.empty() ? -1.0 : k.known.back().length);
      }
    }
    // With every edge, the whole list.
    const SliceKnowledge whole =
        AnalyseSlice({theta, full}, std::sin(theta), std::cos(theta), straight,
                     kUnbounded, f, magnitude);
    EXPECT_EQ(whole.known.size(), all.size());
    EXPECT_EQ(whole.bound, kUnbounded);
    ++prefixes;
    nonempty += k.known.empty() ? 0 : 1;
  }
  EXPECT_EQ(prefixes, 3000);
  EXPECT_GT(nonempty, 500);
}

// A source of made-up slices: each has a full clear set; a level of length
// L shows each slice coarsened beyond its rho_e; Accept rejects a fixed set.
class FakeSource final : public MergeSource {
 public:
  FakeSource(const QueryFrame& frame, uint32_t n, uint32_t planes, uint32_t seed)
      : frame_(frame), n_(n), rng_(seed) {
    std::uniform_real_distribution<double> unit(0.0, 1.0);
    full_.resize(static_cast<size_t>(planes) * n);
    for (IntervalSet& s : full_) s = RandomClearSet(rng_, false);
    // Every tenth source rejects everything.
    reject_probability_ = seed % 10 == 0 ? 2.0 : unit(rng_);
  }

  double Theta(uint32_t k) const { return 2.0 * kPi * k / n_; }
  const IntervalSet& Full(uint32_t plane, uint32_t k) const {
    return full_[static_cast<size_t>(plane) * n_ + k];
  }

  absl::Status Map(double length, const std::vector<MergeList>& lists,
                   std::vector<Mapped>* out) override {
    out->clear();
    for (const MergeList& l : lists) {
      const double theta = Theta(l.slice);
      const IntervalSet& full = Full(l.plane, l.slice);
      Mapped m;
      m.sin = std::sin(theta);
      m.cos = std::cos(theta);
      m.exact_length = length;
      if (length == kUnbounded) {
        m.slice = {theta, full};
      } else {
        m.slice = {theta, Coarsen(rng_, full, RhoOfLength(frame_, theta, length))};
      }
      out->push_back(std::move(m));
      ++mapped_;
    }
    return absl::OkStatus();
  }
  bool LevelIsEmpty(double /*length*/) override { return false; }
  double SliceLowerBound(const MergeList& /*list*/, double /*length*/,
                         double /*enough*/) override {
    return -kUnbounded;
  }
  bool Accept(uint32_t plane, double theta, double rho) override {
    ++verified_;
    // A fixed pseudo-random verdict per candidate.
    const double h = std::sin(1e4 * theta + 1e6 * rho + 17.0 * plane);
    return std::abs(h) > reject_probability_;
  }

  uint32_t verified_ = 0;
  uint32_t mapped_ = 0;

 private:
  const QueryFrame& frame_;
  uint32_t n_;
  std::mt19937 rng_;
  std::vector<IntervalSet> full_;
  double reject_probability_ = 0.0;
};

TEST(ShortestMerge, ReplayAcceptsWhatTheFullHeapAccepts) {
  std::mt19937 rng(1234);
  int accepted = 0;
  int exhausted = 0;
  int skipped_work = 0;
  for (uint32_t trial = 0; trial < 400; ++trial) {
    SCOPED_TRACE(trial);
    const QueryFrame f = RandomFrame(rng);
    const uint32_t n = std::vector<uint32_t>{16, 36, 90}[trial % 3];
    const uint32_t planes = trial % 4 == 0 ? 3 : 1;
    FakeSource source(f, n, planes, trial + 1);
    // The plain heap over every full list: (length, plane, theta, rho).
    struct Head {
      double length;
      uint32_t plane;
      double theta;
      double rho;
      uint32_t slice;
      size_t index;
    };
    auto worse = [](const Head& a, const Head& b) {
      if (a.length != b.length) return a.length > b.length;
      if (a.plane != b.plane) return a.plane > b.plane;
      if (a.theta != b.theta) return a.theta > b.theta;
      return a.rho > b.rho;
    };
    std::priority_queue<Head, std::vector<Head>, decltype(worse)> heap(worse);
    std::vector<std::vector<MergeCandidate>> lists(static_cast<size_t>(planes) * n);
    for (uint32_t p = 0; p < planes; ++p) {
      for (uint32_t k = 1; k < n; ++k) {
        if (2 * k == n) continue;
        auto& l = lists[static_cast<size_t>(p) * n + k];
        l = Candidates(f, source.Theta(k), source.Full(p, k), false);
        if (!l.empty()) heap.push({l[0].length, p, source.Theta(k), l[0].rho, k, 0});
      }
    }
    FakeSource reference(f, n, planes, trial + 1);
    uint32_t checked = 0;
    bool found = false;
    Head answer{};
    while (!heap.empty()) {
      const Head h = heap.top();
      heap.pop();
      ++checked;
      if (reference.Accept(h.plane, h.theta, h.rho)) {
        found = true;
        answer = h;
        break;
      }
      const auto& l = lists[static_cast<size_t>(h.plane) * n + h.slice];
      if (h.index + 1 < l.size()) {
        heap.push({l[h.index + 1].length, h.plane, h.theta, l[h.index + 1].rho, h.slice,
                   h.index + 1});
      }
    }
    MergeConfig config;
    config.frame = &f;
    config.planes = planes;
    config.theta_slices = n;
    config.straight_clear.assign(planes, 0);
    config.magnitude = std::max({std::abs(f.start().x), std::abs(f.start().y),
                                 std::abs(f.goal().x), std::abs(f.goal().y)}) +
                       2.0 * f.r_star();
    config.probe_order = {n / 4, 3 * n / 4, 1};
    config.probe_lengths = {f.length() * 1.05, f.length() * 1.5, kUnbounded};
    const absl::StatusOr<MergeOutcome> out =
        RunShortestMerge(config, &source, StopToken());
    ASSERT_TRUE(out.ok()) << out.status();
    ASSERT_NE(out->kind, MergeOutcome::Kind::kInconsistent);
    if (out->kind != MergeOutcome::Kind::kAccepted) {
      // The caller then runs the full selection; the replay must not have
      // skipped a candidate the full heap accepts before giving up.
      if (out->kind == MergeOutcome::Kind::kExhausted) {
        EXPECT_FALSE(found);
      }
      ++exhausted;
      continue;
    }
    ASSERT_TRUE(found);
    EXPECT_EQ(out->plane, answer.plane);
    EXPECT_EQ(out->theta, answer.theta);
    EXPECT_EQ(out->rho, answer.rho);
    EXPECT_EQ(out->length, answer.length);
    EXPECT_EQ(out->candidates_checked, checked);
    ++accepted;
    if (source.mapped_ < static_cast<uint32_t>(planes * (n - 2))) ++skipped_work;
  }
  EXPECT_GT(accepted, 200);
  EXPECT_GT(exhausted, 0);
  std::printf(
      "fake sources: %d accepted as by the full heap, %d handed to the full "
      "selection\n",
      accepted, exhausted);
}

}  // namespace
}  // namespace parapath
