// The heading kernel (core/heading_kernel.h) against the brute-force sampler
// of brute_force_heading.h, which shares no code with it, on fixed-seed random
// concave scenes (random_scene.h) and random headings:
//
// 1. EdgeIntervalsMatchBruteForce: every edge's blocked lambda-interval,
//    clipped to the ray [0, lambda_max], has the same ends to 1e-9 lambda_max.
// 2. ClearSetAgreesWithChordSampling: the middle of every clear mu-interval is
//    a curve whose 4096-chord polyline touches no edge, and the middle of every
//    blocked gap wider than 1e-3 is one whose polyline touches one.
// 3. BothHeadingsAreOneExactCheck: with both headings, Plan's answer is the
//    check of the one control point where the two rays meet.

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <vector>

#include "core/heading_kernel.h"
#include "core/planner.h"
#include "gtest/gtest.h"
#include "tests/reference/brute_force_heading.h"
#include "tests/reference/brute_force_mapper.h"
#include "tests/reference/random_scene.h"

namespace parapath::reference {
namespace {

constexpr uint32_t kScenes = 120;
constexpr int kHeadingsPerScene = 3;

double RStar(const Scene& scene, Point2 s, Point2 t) {
  const Point2 c{0.5 * (s.x + t.x), 0.5 * (s.y + t.y)};
  double r = 0.0;
  for (const Point2& w : scene.workspace().points) {
    r = std::max(r, std::hypot(w.x - c.x, w.y - c.y));
  }
  return r;
}

Interval Clip(Interval iv, double hi) {
  if (iv.is_empty()) return iv;
  const Interval c{std::max(iv.lo, 0.0), std::min(iv.hi, hi)};
  return c.lo <= c.hi ? c : Interval::Empty();
}

TEST(HeadingKernel, EdgeIntervalsMatchBruteForce) {
  double max_error = 0.0;
  size_t compared = 0;
  size_t nonempty = 0;
  for (uint32_t seed = 0; seed < kScenes; ++seed) {
    const RandomQuery q = MakeRandomQuery(seed);
    Rng rng(1000 + seed);
    const double r_star = RStar(q.scene, q.start, q.goal);
    for (int h = 0; h < kHeadingsPerScene; ++h) {
      const double heading = rng.Uniform(0.0, 2.0 * std::numbers::pi);
      const HeadingRay ray = HeadingRay::Create(q.start, q.goal, heading, r_star);
      ASSERT_FALSE(ray.degenerate());
      const double lmax = ray.lambda_max();
      for (const Segment2& e : SceneSegments(q.scene)) {
        SCOPED_TRACE(testing::Message() << "seed " << seed << " heading " << heading);
        const Interval k = Clip(ray.EdgeBlockedLambda(e.a, e.b), lmax);
        const Interval r =
            Clip(SampledHeadingBlocked(q.start, q.goal, heading, e.a, e.b), lmax);
        ++compared;
        const double tol = 1e-9 * lmax;
        if (k.is_empty() || r.is_empty()) {
          // Both empty, or the other one only a sliver at the clip.
          EXPECT_LE(k.is_empty() ? r.length() : k.length(), tol);
          continue;
        }
        ++nonempty;
        const double err = std::max(std::abs(k.lo - r.lo), std::abs(k.hi - r.hi));
        max_error = std::max(max_error, err / lmax);
        EXPECT_LE(err, tol) << "kernel [" << k.lo << ", " << k.hi << "] reference ["
                            << r.lo << ", " << r.hi << "]";
      }
    }
  }
  std::printf(
      "heading kernel vs brute force: %zu edge-rays (%zu blocking), largest end "
      "error %.3g lambda_max\n",
      compared, nonempty, max_error);
}

TEST(HeadingKernel, ClearSetAgreesWithChordSampling) {
  size_t clear_checked = 0;
  size_t blocked_checked = 0;
  for (uint32_t seed = 0; seed < kScenes / 4; ++seed) {
    const RandomQuery q = MakeRandomQuery(seed);
    Rng rng(2000 + seed);
    const double r_star = RStar(q.scene, q.start, q.goal);
    const std::vector<Segment2> edges = SceneSegments(q.scene);
    auto touches = [&](const HeadingRay& ray, double mu) {
      const Point2 c = ray.ControlPoint(mu * ray.lambda_max());
      for (const Segment2& e : edges) {
        if (ChordsTouch(q.start, c, q.goal, e.a, e.b, 4096)) return true;
      }
      return false;
    };
    for (int h = 0; h < kHeadingsPerScene; ++h) {
      const double heading = rng.Uniform(0.0, 2.0 * std::numbers::pi);
      SCOPED_TRACE(testing::Message() << "seed " << seed << " heading " << heading);
      const HeadingRay ray = HeadingRay::Create(q.start, q.goal, heading, r_star);
      const IntervalSet clear = ray.ClearSet(q.scene.edges());
      double prev_hi = 0.0;
      for (const Interval& iv : clear.intervals()) {
        if (iv.lo - prev_hi > 1e-3) {
          ++blocked_checked;
          EXPECT_TRUE(touches(ray, 0.5 * (prev_hi + iv.lo)));
        }
        ++clear_checked;
        EXPECT_FALSE(touches(ray, iv.mid()));
        prev_hi = iv.hi;
      }
      if (1.0 - prev_hi > 1e-3) {
        ++blocked_checked;
        EXPECT_TRUE(touches(ray, 0.5 * (prev_hi + 1.0)));
      }
    }
  }
  std::printf("chord sampling: %zu clear and %zu blocked midpoints agree\n",
              clear_checked, blocked_checked);
  EXPECT_GT(clear_checked, 10u);
  EXPECT_GT(blocked_checked, 10u);
}

TEST(HeadingKernel, BothHeadingsAreOneExactCheck) {
  int found = 0;
  int none = 0;
  for (uint32_t seed = 0; seed < kScenes; ++seed) {
    const RandomQuery q = MakeRandomQuery(seed);
    Rng rng(3000 + seed);
    const std::vector<Segment2> edges = SceneSegments(q.scene);
    PlanOptions options;
    options.start_heading = rng.Uniform(0.0, 2.0 * std::numbers::pi);
    options.goal_heading = rng.Uniform(0.0, 2.0 * std::numbers::pi);
    // Where S + lambda u meets T - nu g, by this test's own arithmetic.
    const Point2 u{std::cos(*options.start_heading), std::sin(*options.start_heading)};
    const Point2 g{std::cos(*options.goal_heading), std::sin(*options.goal_heading)};
    const Point2 l{q.goal.x - q.start.x, q.goal.y - q.start.y};
    const double det = u.x * g.y - u.y * g.x;
    const double lambda = (l.x * g.y - l.y * g.x) / det;
    const double nu = (u.x * l.y - u.y * l.x) / det;
    const absl::StatusOr<PlanResult> r = Plan(q.scene, q.start, q.goal, options, nullptr);
    ASSERT_TRUE(r.ok()) << r.status();
    if (!(lambda > 0.0 && nu > 0.0)) {
      EXPECT_EQ(r->status, PlanStatus::kNoParabolicPath) << seed;
      ++none;
      continue;
    }
    const Point2 c{q.start.x + lambda * u.x, q.start.y + lambda * u.y};
    bool touch = false;
    for (const Segment2& e : edges)
      touch = touch || ChordsTouch(q.start, c, q.goal, e.a, e.b, 4096);
    EXPECT_EQ(r->status == PlanStatus::kFound, !touch) << seed;
    if (r->status == PlanStatus::kFound) {
      ++found;
      EXPECT_NEAR(r->path->control.x, c.x, 1e-9 * (1.0 + std::abs(c.x)));
      EXPECT_NEAR(r->path->control.y, c.y, 1e-9 * (1.0 + std::abs(c.y)));
      EXPECT_EQ(r->stats.candidates_checked, 1u);
    }
  }
  std::printf("both headings: %d found, %d with no meeting point, of %u\n", found, none,
              kScenes);
}

}  // namespace
}  // namespace parapath::reference
