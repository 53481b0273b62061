#include "absl/strings/match.h"
// Tests of 3D planning by phi-plane slicing (core/planner3.h) and its parts
// (plane_cut.h, path_verifier3.h, scene3.h, triangle_bvh.h) on small scenes.

#include <atomic>
#include <cmath>
#include <limits>
#include <numbers>
#include <random>

#include "core/path_verifier3.h"
#include "core/plane_cut.h"
#include "core/planner3.h"
#include "core/scene3.h"
#include "gtest/gtest.h"

namespace parapath {
namespace {

constexpr double kPi = std::numbers::pi;

Aabb3 Box(double x0, double y0, double z0, double x1, double y1, double z1) {
  return {{x0, y0, z0}, {x1, y1, z1}};
}

// A 10^3 room with a cube in the middle.
Scene3 CubeRoom() {
  return Scene3::Build(Box(0, 0, 0, 10, 10, 10), {}, {Box(4, 4, 4, 6, 6, 6)});
}

// A wall across the room with no hole: no path at all.
Scene3 WalledRoom() {
  return Scene3::Build(Box(0, 0, 0, 10, 10, 10), {}, {Box(4.9, -1, -1, 5.1, 11, 11)});
}

// Least distance of the curve to every triangle, by dense sampling.
double SampledClearance(const Scene3& scene, const Bezier3& c, int n) {
  double best = std::numeric_limits<double>::infinity();
  for (int i = 0; i <= n; ++i) {
    const Point3 p = c.Eval(static_cast<double>(i) / n);
    for (const Triangle3& t : scene.triangles())
      best = std::min(best, PointTriangleDistance(p, t));
    best = std::min(best, scene.workspace().InsideMargin(p));
  }
  return best;
}

TEST(PlaneCut, PlanesContainStartAndGoalAndAreOrthonormal) {
  const Point3 s{1, 2, 3};
  const Point3 t{4, -1, 5};
  for (uint32_t j = 0; j < 12; ++j) {
    SCOPED_TRACE(j);
    const CuttingPlane p =
        PlaneForPhi(s, t, DefaultReferenceNormal(s, t), PhiForIndex(j, 12));
    EXPECT_NEAR(p.SignedDistance(s), 0.0, 1e-12);
    EXPECT_NEAR(p.SignedDistance(t), 0.0, 1e-12);
    EXPECT_NEAR(Dot(p.u, p.v), 0.0, 1e-15);
    EXPECT_NEAR(Norm(p.normal), 1.0, 1e-15);
    const Point2 s2 = p.ToPlane(s);
    EXPECT_NEAR(s2.x, -0.5 * Norm(t - s), 1e-12);
    EXPECT_NEAR(s2.y, 0.0, 1e-12);
  }
  // phi = 0 has the reference normal (world z made perpendicular to L).
  const CuttingPlane p0 = PlaneForPhi(s, t, {0, 0, 1}, 0.0);
  EXPECT_GT(p0.normal.z, 0.9);
}

TEST(PlaneCut, TriangleCutsAreSegmentsCornersAndEdges) {
  const CuttingPlane p = PlaneForPhi({-1, 0, 0}, {1, 0, 0}, {0, 0, 1}, 0.0);  // z = 0.
  Segment2 seg[3];
  // Crossing: a segment at z = 0.
  ASSERT_EQ(CutTriangle({{Point3{0, 0, -1}, Point3{2, 0, 1}, Point3{0, 2, 1}}}, p, seg),
            1);
  // Far: nothing.
  EXPECT_EQ(CutTriangle({{Point3{0, 0, 1}, Point3{2, 0, 1}, Point3{0, 2, 3}}}, p, seg),
            0);
  // One corner on the plane: a point.
  ASSERT_EQ(CutTriangle({{Point3{0, 0, 0}, Point3{2, 0, 1}, Point3{0, 2, 1}}}, p, seg),
            1);
  EXPECT_TRUE(seg[0].a == seg[0].b);
  // Coplanar: its three edges.
  EXPECT_EQ(CutTriangle({{Point3{0, 0, 0}, Point3{2, 0, 0}, Point3{0, 2, 0}}}, p, seg),
            3);
}

TEST(PlaneCut, BoxSectionIsConvexAndInsideTheBox) {
  const OrientedBox3 box = OrientedBox3::FromAabb({0, 0, 0}, {10, 4, 3});
  for (uint32_t j = 0; j < 18; ++j) {
    const CuttingPlane p =
        PlaneForPhi({2, 1, 1}, {8, 3, 2}, {0, 0, 1}, PhiForIndex(j, 18));
    const Polygon2 sec = BoxSection(box, p);
    ASSERT_GE(sec.points.size(), 3u);
    EXPECT_GT(SignedArea(sec), 0.0);
    for (const Point2& q : sec.points) EXPECT_GT(box.InsideMargin(p.FromPlane(q)), -1e-9);
  }
}

TEST(PathVerifier3, CurveTriangleDistanceMatchesDenseSampling) {
  std::mt19937 gen(7);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  auto pt = [&] { return Point3{u(gen), u(gen), u(gen)}; };
  for (int trial = 0; trial < 300; ++trial) {
    SCOPED_TRACE(trial);
    const Bezier3 c{pt(), pt(), pt()};
    const Triangle3 t{{pt(), pt(), pt()}};
    const double exact = CurveTriangleDistance(c, t);
    double sampled = std::numeric_limits<double>::infinity();
    constexpr int kN = 20000;
    for (int i = 0; i <= kN; ++i) {
      sampled = std::min(sampled,
                         PointTriangleDistance(c.Eval(static_cast<double>(i) / kN), t));
    }
    EXPECT_LE(exact, sampled + 1e-12);
    EXPECT_GE(exact, sampled - 1e-3);  // Sampling overshoots the minimum slightly.
  }
}

TEST(Planner3, StraightLineInAnEmptyRoom) {
  const Scene3 scene = Scene3::Build(Box(0, 0, 0, 10, 10, 10), {}, {});
  const absl::StatusOr<Plan3Result> r =
      Plan3(scene, {1, 1, 1}, {9, 8, 7}, PlanOptions3{}, nullptr);
  ASSERT_TRUE(r.ok()) << r.status();
  ASSERT_EQ(r->status, PlanStatus3::kFound);
  EXPECT_NEAR(r->path->length, Norm(Point3{8, 7, 6}), 1e-6);
  EXPECT_EQ(r->cps.planes.size(), kDefaultPhiSlices);
}

TEST(Planner3, EveryObjectiveGoesAroundTheCubeAndIsVerified) {
  const Scene3 scene = CubeRoom();
  ThreadPool pool(2);
  for (Objective o : {Objective::kShortest, Objective::kSafest, Objective::kCpsCenter,
                      Objective::kWidestRange}) {
    SCOPED_TRACE(static_cast<int>(o));
    PlanOptions3 options;
    options.objective = o;
    options.path_samples = 50;
    const absl::StatusOr<Plan3Result> r =
        Plan3(scene, {1, 5, 5}, {9, 5, 5}, options, &pool);
    ASSERT_TRUE(r.ok()) << r.status();
    ASSERT_EQ(r->status, PlanStatus3::kFound);
    const PlannedPath3& p = *r->path;
    EXPECT_EQ(p.samples.size(), 50u);
    EXPECT_GT(p.length, 8.0);
    const Bezier3 c{p.start, p.control, p.goal};
    const double sampled = SampledClearance(scene, c, 4000);
    EXPECT_GT(p.clearance, 0.0);
    EXPECT_GE(sampled, p.clearance - 1e-12);
    EXPECT_LE(sampled, p.clearance + 1e-2);
  }
}

TEST(Planner3, RobotRadiusIsThe3DClearance) {
  const Scene3 scene = CubeRoom();
  for (double r : {0.3, 1.0}) {
    SCOPED_TRACE(r);
    PlanOptions3 options;
    options.robot_radius = r;
    const absl::StatusOr<Plan3Result> res =
        Plan3(scene, {1.5, 5, 5}, {8.5, 5, 5}, options, nullptr);
    ASSERT_TRUE(res.ok()) << res.status();
    ASSERT_EQ(res->status, PlanStatus3::kFound);
    EXPECT_GE(res->path->clearance, r);
    const Bezier3 c{res->path->start, res->path->control, res->path->goal};
    EXPECT_GE(SampledClearance(scene, c, 4000), r);
  }
}

TEST(Planner3, FullWallGivesNoParabolicPath) {
  const absl::StatusOr<Plan3Result> r =
      Plan3(WalledRoom(), {1, 5, 5}, {9, 5, 5}, PlanOptions3{}, nullptr);
  ASSERT_TRUE(r.ok()) << r.status();
  EXPECT_EQ(r->status, PlanStatus3::kNoParabolicPath);
  EXPECT_TRUE(r->cps.IsFull());
}

TEST(Planner3, ResultDoesNotDependOnThreadCount) {
  const Scene3 scene = CubeRoom();
  PlanOptions3 options;
  options.phi_slices = 7;
  std::vector<Plan3Result> results;
  for (int threads : {1, 2, 8}) {
    ThreadPool pool(threads);
    absl::StatusOr<Plan3Result> r = Plan3(scene, {1, 4, 5}, {9, 6, 5}, options, &pool);
    ASSERT_TRUE(r.ok());
    results.push_back(*std::move(r));
  }
  for (size_t i = 1; i < results.size(); ++i) {
    for (size_t j = 0; j < 7; ++j)
      EXPECT_TRUE(results[i].cps.planes[j].cps == results[0].cps.planes[j].cps);
    EXPECT_EQ(results[i].path->control, results[0].path->control);
  }
}

TEST(Planner3, BadInputNamesTheField) {
  const Scene3 scene = CubeRoom();
  PlanOptions3 options;
  EXPECT_TRUE(absl::StrContains(
      Plan3(scene, {5, 5, 5}, {9, 5, 5}, options, nullptr).status().message(), "start"));
  EXPECT_TRUE(absl::StrContains(
      Plan3(scene, {1, 5, 5}, {11, 5, 5}, options, nullptr).status().message(), "goal"));
  options.phi_slices = 0;
  EXPECT_TRUE(absl::StrContains(
      Plan3(scene, {1, 5, 5}, {9, 5, 5}, options, nullptr).status().message(),
      "options.phi_slices"));
  options.phi_slices = 4;
  options.reference_normal = Point3{1, 0, 0};
  EXPECT_TRUE(absl::StrContains(
      Plan3(scene, {1, 5, 5}, {9, 5, 5}, options, nullptr).status().message(),
      "options.reference_normal"));
}

TEST(Planner3, StopsWhenCancelled) {
  std::atomic<bool> cancelled{true};
  const StopToken stop(StopToken::Clock::time_point::max(), &cancelled);
  const absl::StatusOr<Plan3Result> r =
      Plan3(CubeRoom(), {1, 5, 5}, {9, 5, 5}, PlanOptions3{}, nullptr, stop);
  EXPECT_EQ(r.status().code(), absl::StatusCode::kCancelled);
}

}  // namespace
}  // namespace parapath
