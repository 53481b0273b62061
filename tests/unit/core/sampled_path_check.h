// A check of a planned path by dense sampling, independent of the closed-form
// verifier (core/path_verifier.h): for the planner's tests.

#ifndef PARAPATH_TESTS_UNIT_CORE_SAMPLED_PATH_CHECK_H_
#define PARAPATH_TESTS_UNIT_CORE_SAMPLED_PATH_CHECK_H_

#include <algorithm>
#include <limits>
#include <optional>

#include "core/geometry.h"
#include "core/planner.h"
#include "core/quadratic_bezier.h"
#include "core/scene.h"
#include "gtest/gtest.h"

namespace parapath::test {

// Every one of 20,001 samples strictly inside the workspace and outside every
// obstacle, and the sampled least distance to the edges at least the reported
// clearance (minus rounding); with `max_overshoot`, also at most that much
// above it (sampling at 1/20000 overshoots the true minimum only slightly).
inline void ExpectFreeBySampling(const Scene& scene, const PlannedPath& path,
                                 std::optional<double> max_overshoot = std::nullopt) {
  const QuadraticBezier curve(path.start, path.control, path.goal);
  constexpr int kSamples = 20000;
  double min_dist = std::numeric_limits<double>::infinity();
  for (int i = 0; i <= kSamples; ++i) {
    const Point2 p = curve.Eval(static_cast<double>(i) / kSamples);
    ASSERT_EQ(ClassifyPoint(scene.workspace(), p), RingSide::kInside) << "sample " << i;
    for (const Polygon2& o : scene.obstacles()) {
      ASSERT_EQ(ClassifyPoint(o, p), RingSide::kOutside) << "sample " << i;
    }
    for (size_t e = 0; e < scene.edges().num_edges(); ++e) {
      min_dist = std::min(min_dist, PointSegmentDistance(p, scene.edges().edge(e)));
    }
  }
  EXPECT_GT(path.clearance, 0.0);
  EXPECT_GE(min_dist, path.clearance - 1e-12);
  if (max_overshoot.has_value()) {
    EXPECT_LE(min_dist, path.clearance + *max_overshoot);
  }
}

}  // namespace parapath::test

#endif  // PARAPATH_TESTS_UNIT_CORE_SAMPLED_PATH_CHECK_H_
