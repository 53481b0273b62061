// The curvature bound (core/curvature_bound.h) against sampled curvature
// (brute_force_heading.h, no closed form): on fixed-seed random queries and
// bounds, for every regular slice of 72,
//  - the curve at rho_cap - 1e-9 bends no more than the bound and the curve at
//    rho_cap + 1e-9 bends more (the cap is exact to 1e-9 in rho);
//  - on a grid of 61 rho in [0, 1.2], "sampled max curvature <= bound" equals
//    "rho <= rho_cap" (the removed set is exactly rho > rho_cap);
// and Plan with max_curvature returns only paths within the bound.

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>

#include "core/curvature_bound.h"
#include "core/planner.h"
#include "gtest/gtest.h"
#include "tests/reference/brute_force_heading.h"
#include "tests/reference/random_scene.h"

namespace parapath::reference {
namespace {

TEST(CurvatureBound, CapIsExactAgainstSampledCurvature) {
  int slices = 0;
  int cut = 0;  // Slices where the cap is inside [0, 1].
  for (uint32_t seed = 0; seed < 40; ++seed) {
    Rng rng(4000 + seed);
    const Point2 s{rng.Uniform(-10.0, 10.0), rng.Uniform(-10.0, 10.0)};
    const Point2 t{rng.Uniform(-10.0, 10.0), rng.Uniform(-10.0, 10.0)};
    const double len = std::hypot(t.x - s.x, t.y - s.y);
    const double r_star = 0.5 * len + rng.Uniform(0.5, 20.0);
    const double kappa = std::exp(rng.Uniform(std::log(0.01), std::log(10.0))) / len;
    const double k = 2.0 * r_star / len;
    for (int i = 1; i < 72; ++i) {
      if (i == 36) continue;  // theta = pi: straight curves.
      const double theta = 2.0 * std::numbers::pi * i / 72;
      SCOPED_TRACE(testing::Message() << "seed " << seed << " theta " << theta);
      const double cap = CurvatureRhoCap(std::sin(theta), std::cos(theta), k, len, kappa);
      ++slices;
      if (cap < 1.0) ++cut;
      auto bends = [&](double rho) {
        return SampledMaxCurvature(s, SliceControlPoint(s, t, r_star, theta, rho), t);
      };
      if (cap > 1e-9) {
        EXPECT_LE(bends(cap - 1e-9), kappa * (1.0 + 1e-12));
      }
      EXPECT_GT(bends(cap + 1e-9), kappa);
      for (int j = 0; j <= 60; ++j) {
        const double rho = 1.2 * j / 60;
        if (std::abs(rho - cap) < 1e-9) continue;
        EXPECT_EQ(bends(rho) <= kappa, rho <= cap) << "rho " << rho << " cap " << cap;
      }
    }
  }
  std::printf("curvature cap: %d slices, %d cut inside [0, 1]\n", slices, cut);
  EXPECT_GT(cut, slices / 4);
}

TEST(CurvatureBound, PlannedPathsRespectTheBound) {
  int found = 0;
  int refused = 0;
  for (uint32_t seed = 0; seed < 60; ++seed) {
    const RandomQuery q = MakeRandomQuery(seed);
    PlanOptions options;
    const double len = std::hypot(q.goal.x - q.start.x, q.goal.y - q.start.y);
    options.max_curvature = 4.0 / len;
    const absl::StatusOr<PlanResult> r = Plan(q.scene, q.start, q.goal, options, nullptr);
    ASSERT_TRUE(r.ok()) << r.status();
    for (const CpsSlice& slice : r->cps.slices()) {
      if (slice.theta == 0.0 || slice.theta == std::numbers::pi) continue;
      for (const Interval& iv : slice.clear.intervals()) {
        const Point2 c = SliceControlPoint(q.start, q.goal, r->cps.frame().r_star(),
                                           slice.theta, iv.mid());
        EXPECT_LE(SampledMaxCurvature(q.start, c, q.goal), *options.max_curvature);
      }
    }
    if (r->status != PlanStatus::kFound) {
      ++refused;
      continue;
    }
    ++found;
    EXPECT_LE(SampledMaxCurvature(r->path->start, r->path->control, r->path->goal),
              *options.max_curvature * (1.0 + 1e-12));
  }
  std::printf("max_curvature 4 / |ST|: %d found, %d without a parabola\n", found,
              refused);
  EXPECT_GT(found, 0);
}

}  // namespace
}  // namespace parapath::reference
