// Proves that the CPS depends only on the shape of the query, not on where it
// sits, how it is turned or how large it is -- as docs/design.md section 1 implies
// (every quantity is measured relative to S, T and R*): translating, rotating
// or uniformly scaling the whole query (start, goal, workspace, obstacles and
// walls) leaves every slice's clear intervals unchanged to 1e-9 (the same
// number of intervals, every end within 1e-9). A reflection maps the curve
// (theta, rho) to (2 pi - theta, rho), so slice k of the mirrored query equals
// slice (N - k) mod N of the original (theta = 0 and pi map to themselves).
//
// How: 300 fixed-seed random queries (random_scene.h) are mapped by
// CpsMapper before and after each transform, with N = 36, 72 and 360 slices.

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <functional>
#include <string>
#include <vector>

#include "core/cps.h"
#include "core/cps_mapper.h"
#include "core/query_frame.h"
#include "gtest/gtest.h"
#include "tests/reference/kernel_slices.h"
#include "tests/reference/random_scene.h"

namespace parapath::reference {
namespace {

constexpr uint32_t kScenes = 300;
constexpr double kMaxError = 1e-9;

Cps MapQuery(const RandomQuery& q, uint32_t n) {
  const CpsMapper mapper(nullptr);
  CpsMapperOptions options;
  options.theta_slices = n;
  absl::StatusOr<Cps> cps = mapper.Map(
      q.scene.edges(), QueryFrame::Create(q.start, q.goal, q.scene.workspace()), options);
  EXPECT_TRUE(cps.ok()) << cps.status();
  return *std::move(cps);
}

struct Transform {
  std::string name;
  std::function<Point2(Point2)> f;
  bool mirror = false;  // Slice k maps to slice (N - k) mod N.
};

Transform Rotation(double angle, Point2 about) {
  const double c = std::cos(angle);
  const double s = std::sin(angle);
  return {"rotate " + std::to_string(angle), [=](Point2 p) {
            const double x = p.x - about.x;
            const double y = p.y - about.y;
            return Point2{about.x + c * x - s * y, about.y + s * x + c * y};
          }};
}

Transform Scaling(double k) {
  return {"scale " + std::to_string(k), [=](Point2 p) {
            return Point2{k * p.x, k * p.y};
          }};
}

Transform Translation(double dx, double dy) {
  return {"translate " + std::to_string(dx) + ", " + std::to_string(dy), [=](Point2 p) {
            return Point2{p.x + dx, p.y + dy};
          }};
}

// Runs every transform over every scene and compares slices.
void ExpectInvariant(const std::vector<Transform>& transforms) {
  double max_error = 0.0;
  size_t compared = 0;
  for (uint32_t n : {36u, 72u, 360u}) {
    for (uint32_t seed = 0; seed < kScenes; ++seed) {
      const RandomQuery q = MakeRandomQuery(3000 + seed);
      const Cps original = MapQuery(q, n);
      for (const Transform& t : transforms) {
        SCOPED_TRACE(testing::Message()
                     << t.name << ", seed " << 3000 + seed << ", N " << n);
        const Cps moved = MapQuery(TransformQuery(q, t.f), n);
        ASSERT_EQ(moved.theta_slices(), n);
        for (uint32_t i = 0; i < n; ++i) {
          const uint32_t j = t.mirror ? (n - i) % n : i;
          const std::vector<Interval>& a = original.slices()[i].clear.intervals();
          const std::vector<Interval>& b = moved.slices()[j].clear.intervals();
          EXPECT_TRUE(IntervalsAgree(b, a, kMaxError)) << "slice " << i << " -> " << j;
          const double e = MaxEndError(a, b);
          if (std::isfinite(e)) max_error = std::max(max_error, e);
          ++compared;
        }
      }
    }
  }
  std::printf("[metamorphic] %zu slice pairs; max end difference %.3g\n", compared,
              max_error);
}

TEST(Metamorphic, TranslationLeavesEverySliceUnchanged) {
  ExpectInvariant({Translation(123.5, -77.25), Translation(-1500.0, 900.0),
                   Translation(0.001, 0.002)});
}

TEST(Metamorphic, RotationLeavesEverySliceUnchanged) {
  ExpectInvariant({Rotation(0.3, {0, 0}), Rotation(1.0, {0, 0}), Rotation(2.5, {5, -3}),
                   Rotation(-2.2, {-40, 10}), Rotation(std::acos(-1.0) / 2, {0, 0})});
}

TEST(Metamorphic, UniformScalingLeavesEverySliceUnchanged) {
  ExpectInvariant({Scaling(1e-4), Scaling(1e5), Scaling(3.7)});
}

TEST(Metamorphic, RigidMotionWithScalingLeavesEverySliceUnchanged) {
  const Transform r = Rotation(0.7, {1, 2});
  const Transform s = Scaling(1e-4);
  const Transform t = Translation(-3e-3, 5e-3);
  ExpectInvariant(
      {{"rotate, scale 1e-4, translate", [=](Point2 p) { return t.f(s.f(r.f(p))); }}});
}

TEST(Metamorphic, ReflectionMapsSliceThetaToTwoPiMinusTheta) {
  Transform flip_x{"mirror x -> -x", [](Point2 p) { return Point2{-p.x, p.y}; }, true};
  Transform swap{"mirror about y = x", [](Point2 p) { return Point2{p.y, p.x}; }, true};
  const Transform r = Rotation(1.3, {2, 2});
  Transform rotated_mirror{"rotate then mirror",
                           [=](Point2 p) { return flip_x.f(r.f(p)); }, true};
  ExpectInvariant({flip_x, swap, rotated_mirror});
}

}  // namespace
}  // namespace parapath::reference
