// Regression tests of the fuzzing findings (docs/reliability.md, "Findings"),
// run by the ordinary g++ build (the libFuzzer targets need clang):
//
//  F1  a scene in tiny units (two_boxes scaled by 1e-90) answered
//      NO_PARABOLIC_PATH with 29% of its CPS clear: the verifier's closed forms
//      underflowed. Now such scenes plan as their unscaled originals do, down
//      to SceneLimits::min_extent, below which they are INVALID_ARGUMENT.
//  F2  a wall ending 4.8e-322 from the start answered NO_PARABOLIC_PATH with
//      52% clear: the kernel loses an edge within rounding of S or T. Now a
//      start or goal within kEndpointEdgeTolerance of the workspace's extent
//      of an edge is INVALID_ARGUMENT ("lies on an edge"), and the planner
//      answers NO_PARABOLIC_PATH only with a full CPS.
//  F3  a passage narrower than the rounding margin made the planner refuse
//      every candidate; it now says so (FAILED_PRECONDITION), see planner.h.
//  F4  a wall vertex 1e14 outside the workspace made the verifier overestimate
//      a clearance; such geometry is refused (SceneLimits::max_reach).
//
// The reproducers are tests/fuzz/regressions/*.request.json.

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "absl/strings/match.h"
#include "core/cps.h"
#include "core/geometry.h"
#include "core/path_verifier.h"
#include "core/planner.h"
#include "core/scene.h"
#include "core/scene_validation.h"
#include "core/status_macros.h"
#include "gtest/gtest.h"
#include "parapath/v1/plan.pb.h"
#include "proto/convert.h"
#include "proto/json.h"
#include "tests/reference/random_scene.h"

namespace parapath {
namespace {

const std::string kRegressions = PARAPATH_SOURCE_DIR "/tests/fuzz/regressions/";
const std::string kTwoBoxes = PARAPATH_SOURCE_DIR "/examples/two_boxes.request.json";

v1::PlanPathRequest ReadRequest(const std::string& path) {
  v1::PlanPathRequest request;
  const absl::Status s = ReadJsonFile(path, &request);
  EXPECT_TRUE(s.ok()) << s;
  return request;
}

absl::StatusOr<PlanResult> PlanRequestProto(const v1::PlanPathRequest& request) {
  ASSIGN_OR_RETURN(PlanQuery q, InlinePlanQueryFromProto(request));
  return Plan(*q.scene, q.start, q.goal, q.options.plan, /*pool=*/nullptr);
}

void ScalePoint(double k, v1::Point2* p) {
  p->set_x(p->x() * k);
  p->set_y(p->y() * k);
}

// The request with every coordinate multiplied by k.
v1::PlanPathRequest Scaled(v1::PlanPathRequest r, double k) {
  for (v1::Point2& p : *r.mutable_scene()->mutable_workspace()->mutable_points()) {
    ScalePoint(k, &p);
  }
  for (v1::Polygon2& o : *r.mutable_scene()->mutable_obstacles()) {
    for (v1::Point2& p : *o.mutable_points()) ScalePoint(k, &p);
  }
  for (v1::Polyline2& w : *r.mutable_scene()->mutable_walls()) {
    for (v1::Point2& p : *w.mutable_points()) ScalePoint(k, &p);
  }
  ScalePoint(k, r.mutable_start());
  ScalePoint(k, r.mutable_goal());
  return r;
}

// F1 as found: FOUND, and the same answer as the unscaled example.
TEST(FuzzFindingF1, TwoBoxesScaledBy1e90IsFoundLikeTheOriginal) {
  const absl::StatusOr<PlanResult> original = PlanRequestProto(ReadRequest(kTwoBoxes));
  ASSERT_TRUE(original.ok()) << original.status();
  ASSERT_EQ(original->status, PlanStatus::kFound);

  const absl::StatusOr<PlanResult> tiny = PlanRequestProto(
      ReadRequest(kRegressions + "f1_two_boxes_scaled_1e-90.request.json"));
  ASSERT_TRUE(tiny.ok()) << tiny.status();
  EXPECT_NEAR(tiny->stats.clear_fraction, original->stats.clear_fraction, 1e-9);
  ASSERT_EQ(tiny->status, PlanStatus::kFound)
      << "clear fraction " << tiny->stats.clear_fraction;
  const PlannedPath& a = *original->path;
  const PlannedPath& b = *tiny->path;
  EXPECT_EQ(b.theta, a.theta);
  EXPECT_NEAR(b.rho, a.rho, 1e-9);
  EXPECT_NEAR(b.control.x / 1e-90, a.control.x, 1e-8);
  EXPECT_NEAR(b.control.y / 1e-90, a.control.y, 1e-8);
  EXPECT_NEAR(b.length / 1e-90, a.length, 1e-8 * a.length);
  EXPECT_NEAR(b.clearance / 1e-90, a.clearance, 1e-6 * a.clearance);
  EXPECT_NEAR(b.max_curvature * 1e-90, a.max_curvature, 1e-6 * a.max_curvature);
  // And the path verifies on its own.
  const absl::StatusOr<PlanQuery> q = InlinePlanQueryFromProto(
      ReadRequest(kRegressions + "f1_two_boxes_scaled_1e-90.request.json"));
  ASSERT_TRUE(q.ok());
  const CurveCheck check =
      CheckCurve(QuadraticBezier(b.start, b.control, b.goal), q->scene->edges());
  EXPECT_FALSE(check.collides);
  EXPECT_EQ(check.clearance, b.clearance);
}

// Every scale down to min_extent plans like the original; exact powers of two
// give a bit-identical CPS (the frame is scale-free and the scaling exact).
TEST(FuzzFindingF1, EveryScaleDownToTheMinimumExtentPlansLikeTheOriginal) {
  const v1::PlanPathRequest base = ReadRequest(kTwoBoxes);
  const absl::StatusOr<PlanResult> original = PlanRequestProto(base);
  ASSERT_TRUE(original.ok()) << original.status();
  for (const double k : {1e-10, 1e-30, 1e-60, 1e-77, 1e-90, 1e-95, 1e-99,
                         std::ldexp(1.0, -300), std::ldexp(1.0, -320), 1e3, 1e12}) {
    SCOPED_TRACE(k);
    const absl::StatusOr<PlanResult> r = PlanRequestProto(Scaled(base, k));
    ASSERT_TRUE(r.ok()) << r.status();
    ASSERT_EQ(r->status, PlanStatus::kFound);
    EXPECT_NEAR(r->stats.clear_fraction, original->stats.clear_fraction, 1e-9);
    // two_boxes has two detours of nearly equal length (above and below the
    // middle box): decimal scaling may round the tie either way, so only the
    // length is compared there.
    EXPECT_NEAR(r->path->length / k, original->path->length,
                1e-8 * original->path->length);
    int exponent = 0;
    if (std::frexp(k, &exponent) == 0.5) {  // A power of two.
      EXPECT_EQ(r->path->theta, original->path->theta);
      EXPECT_EQ(r->path->rho, original->path->rho);
      ASSERT_EQ(r->cps.slices().size(), original->cps.slices().size());
      for (size_t i = 0; i < r->cps.slices().size(); ++i) {
        ASSERT_TRUE(r->cps.slices()[i].clear == original->cps.slices()[i].clear)
            << "slice " << i;
      }
    }
  }
}

TEST(FuzzFindingF1, AWorkspaceBelowTheMinimumExtentIsInvalidArgument) {
  const absl::StatusOr<PlanResult> r =
      PlanRequestProto(Scaled(ReadRequest(kTwoBoxes), 1e-102));
  ASSERT_EQ(r.status().code(), absl::StatusCode::kInvalidArgument) << r.status();
  EXPECT_TRUE(absl::StartsWith(r.status().message(), "scene.workspace.points: "))
      << r.status();
  EXPECT_TRUE(absl::StrContains(r.status().message(), "extent")) << r.status();
}

// F2 as found: the start is (within rounding) on the wall's end.
TEST(FuzzFindingF2, WallEndingAtTheStartIsInvalidArgumentNamingTheWall) {
  const absl::StatusOr<PlanResult> r = PlanRequestProto(
      ReadRequest(kRegressions + "f2_wall_ending_at_start.request.json"));
  ASSERT_EQ(r.status().code(), absl::StatusCode::kInvalidArgument) << r.status();
  EXPECT_TRUE(absl::StartsWith(r.status().message(),
                               "start: lies on an edge of "
                               "scene.walls[0]"))
      << r.status();
}

// The tolerance is relative to the workspace's extent: a wall end just inside
// it is refused, one just outside it plans, and consistently.
TEST(FuzzFindingF2, EndpointToleranceIsRelativeToTheWorkspaceExtent) {
  for (const double scale : {1e-6, 1.0, 1e6}) {
    SCOPED_TRACE(scale);
    const double extent = 10.0 * scale;
    const Polygon2 ws{{{0, 0}, {extent, 0}, {extent, extent}, {0, extent}}};
    const Point2 start{2.0 * scale, 5.0 * scale};
    const Point2 goal{8.0 * scale, 5.0 * scale};
    for (const double gap : {0.5, 2.0}) {
      SCOPED_TRACE(gap);
      const double d = gap * kEndpointEdgeTolerance * extent;
      // A wall from below ending d under the start.
      const Polyline2 wall{{{start.x, 1.0 * scale}, {start.x, start.y - d}}};
      ASSERT_TRUE(ValidateScene(ws, {}, {wall}).ok());
      const Scene scene = Scene::Build(ws, {}, {wall});
      PlanOptions options;
      options.theta_slices = 90;
      const absl::StatusOr<PlanResult> r = Plan(scene, start, goal, options, nullptr);
      if (gap < 1.0) {
        ASSERT_EQ(r.status().code(), absl::StatusCode::kInvalidArgument) << r.status();
        EXPECT_TRUE(absl::StartsWith(r.status().message(),
                                     "start: lies on an edge of "
                                     "scene.walls[0]"))
            << r.status();
      } else {
        ASSERT_TRUE(r.ok()) << r.status();
        EXPECT_EQ(r->status, PlanStatus::kFound);
        // SHORTEST mapped lazily returns no slices with its path; a CPS it
        // returns is never full.
        EXPECT_TRUE(r->cps.theta_slices() == 0 || !r->cps.IsFull());
      }
    }
  }
}

// No false proofs: over random scenes (and the same scenes in tiny and huge
// units), NO_PARABOLIC_PATH comes only with a full CPS, and every FOUND path
// verifies.
TEST(FuzzFindingF2, NoParabolicPathOnlyWithAFullCps) {
  int found = 0;
  int none = 0;
  for (uint32_t seed = 1; seed <= 60; ++seed) {
    for (const double k : {1.0, 1e-80, 1e12}) {
      SCOPED_TRACE(testing::Message() << "seed " << seed << " scale " << k);
      const reference::RandomQuery q = reference::TransformQuery(
          reference::MakeRandomQuery(seed), [k](Point2 p) { return k * p; });
      PlanOptions options;
      options.theta_slices = 64;
      const absl::StatusOr<PlanResult> r =
          Plan(q.scene, q.start, q.goal, options, nullptr);
      ASSERT_TRUE(r.ok()) << r.status();
      // NO_PARABOLIC_PATH only with every slice mapped and full; a FOUND path
      // with no slices (SHORTEST mapped lazily) or a CPS that is not full.
      if (r->status == PlanStatus::kNoParabolicPath) {
        EXPECT_TRUE(r->cps.IsFull());
        EXPECT_EQ(r->cps.theta_slices(), options.theta_slices);
      } else {
        EXPECT_TRUE(r->cps.theta_slices() == 0 || !r->cps.IsFull())
            << "clear fraction " << r->stats.clear_fraction;
      }
      if (r->status == PlanStatus::kFound) {
        ++found;
        const CurveCheck check =
            CheckCurve(QuadraticBezier(r->path->start, r->path->control, r->path->goal),
                       q.scene.edges());
        EXPECT_FALSE(check.collides);
        EXPECT_GT(check.clearance, 0.0);
      } else {
        ++none;
      }
    }
  }
  EXPECT_GT(found, 0);
  EXPECT_GT(none + found, 0);
}

// F3 (fuzz_plan_request, regressions/fuzz_plan_request/f3_*): a wall that
// closes a 10 x 10 workspace but for a gap of 7e-12 at its top edge. The CPS
// is clear there (correctly), but every curve through the gap passes closer to
// an edge than the rounding margin (1e-12 of R*), so none can be certified:
// FAILED_PRECONDITION saying so, not NO_PARABOLIC_PATH (a false proof) and not
// INTERNAL (no bug). A gap of 1e-6 plans.
TEST(FuzzFindingF3, APassageNarrowerThanTheRoundingMarginIsFailedPrecondition) {
  for (const double gap : {1.4552e-11, 1e-6}) {
    SCOPED_TRACE(gap);
    // The workspace's top edge rises from y = 10 at x = 0 to 10 + gap at x = 10:
    // gap / 2 above the wall's end at x = 5.
    const Polygon2 ws{{{0, 0}, {10, 0}, {10, 10 + gap}, {0, 10}}};
    const Polyline2 wall{{{5, 0}, {5, 10}}};
    ASSERT_TRUE(ValidateScene(ws, {}, {wall}).ok());
    const Scene scene = Scene::Build(ws, {}, {wall});
    for (const Objective objective : {Objective::kShortest, Objective::kSafest,
                                      Objective::kCpsCenter, Objective::kWidestRange}) {
      SCOPED_TRACE(static_cast<int>(objective));
      PlanOptions options;
      options.theta_slices = 16;
      options.objective = objective;
      const absl::StatusOr<PlanResult> r = Plan(scene, {2, 5}, {8, 5}, options, nullptr);
      if (gap < 1e-10) {
        ASSERT_EQ(r.status().code(), absl::StatusCode::kFailedPrecondition) << r.status();
        EXPECT_TRUE(absl::StrContains(r.status().message(), "too narrow to verify"))
            << r.status();
        EXPECT_TRUE(absl::StrContains(r.status().message(), "not a proof")) << r.status();
        const absl::StatusOr<Cps> cps = MapQuery(scene, {2, 5}, {8, 5}, options, nullptr);
        ASSERT_TRUE(cps.ok());
        EXPECT_FALSE(cps->IsFull());
      } else {
        ASSERT_TRUE(r.ok()) << r.status();
        ASSERT_EQ(r->status, PlanStatus::kFound);
        EXPECT_GE(r->path->clearance, RequiredClearance(0.0, r->cps.frame().r_star()));
      }
    }
  }
}

// F3, second form (regressions/fuzz_plan_request/f3_wall_closing_*): a wall
// from the workspace's bottom edge to its top edge closes the passage, but the
// kernel computes the rho of each end once per edge, and the two values may
// differ by ulps: a clear sliver of about 1e-17 remains, and its candidate
// meets the workspace. Not NO_PARABOLIC_PATH (the CPS is not full), not
// INTERNAL (no bug): FAILED_PRECONDITION naming the resolution.
TEST(FuzzFindingF3, ASubResolutionClearSliverIsFailedPrecondition) {
  const Polygon2 ws{{{0, 0}, {10, 0}, {10, 10}, {0, 10}}};
  const Polyline2 wall{{{5, 0}, {5, 10}}};
  ASSERT_TRUE(ValidateScene(ws, {}, {wall}).ok());
  const Scene scene = Scene::Build(ws, {}, {wall});
  for (const double goal_y : {5.0, 5.0000000001164153, 6.0}) {
    for (const Objective objective : {Objective::kShortest, Objective::kSafest,
                                      Objective::kCpsCenter, Objective::kWidestRange}) {
      SCOPED_TRACE(testing::Message() << "goal y " << goal_y << " objective "
                                      << static_cast<int>(objective));
      PlanOptions options;
      options.theta_slices = 16;
      options.objective = objective;
      const absl::StatusOr<PlanResult> r =
          Plan(scene, {2, 5}, {8, goal_y}, options, nullptr);
      if (r.ok()) {
        EXPECT_EQ(r->status, PlanStatus::kNoParabolicPath);
        EXPECT_TRUE(r->cps.IsFull());
      } else {
        ASSERT_EQ(r.status().code(), absl::StatusCode::kFailedPrecondition) << r.status();
        EXPECT_TRUE(absl::StrContains(r.status().message(), "too narrow to verify"))
            << r.status();
      }
    }
  }
}

// F4 (regressions/fuzz_plan_request/f4_*): a wall vertex 1.3e14 below a
// 10 x 10 workspace. The verifier's point-segment distance lost about 1e-16 *
// 1.3e14 of precision and overestimated a FOUND path's clearance (7.13e-4
// reported, at most 7.10e-4 attained). Such geometry is now refused, naming the
// point; the same wall within the reach plans, and its clearance is attained.
TEST(FuzzFindingF4, GeometryBeyondTheReachIsInvalidArgument) {
  const Polygon2 ws{{{0, 0}, {10, 0}, {10, 10}, {0, 10.000000029802322}}};
  const Point2 start{8.0007095336914062, 3.0000686645507812};
  const Point2 goal{9, 3};
  for (const double far_y : {-131941395333120.0, -900.0}) {
    SCOPED_TRACE(far_y);
    v1::PlanPathRequest request;
    auto add_point = [](v1::Point2* p, Point2 q) {
      p->set_x(q.x);
      p->set_y(q.y);
    };
    for (const Point2& p : ws.points) {
      add_point(request.mutable_scene()->mutable_workspace()->add_points(), p);
    }
    v1::Polyline2* w0 = request.mutable_scene()->add_walls();
    add_point(w0->add_points(), {5, 1});
    add_point(w0->add_points(), {5, 6});
    v1::Polyline2* w1 = request.mutable_scene()->add_walls();
    add_point(w1->add_points(), {2, 8});
    add_point(w1->add_points(), {4, far_y});
    add_point(w1->add_points(), {8, 9});
    add_point(request.mutable_start(), start);
    add_point(request.mutable_goal(), goal);
    request.mutable_options()->set_objective(v1::OBJECTIVE_SAFEST);
    const absl::StatusOr<PlanResult> r = PlanRequestProto(request);
    if (far_y < -1e6) {
      ASSERT_EQ(r.status().code(), absl::StatusCode::kInvalidArgument) << r.status();
      EXPECT_TRUE(absl::StartsWith(r.status().message(), "scene.walls[1].points[1]: "))
          << r.status();
      continue;
    }
    ASSERT_TRUE(r.ok()) << r.status();
    ASSERT_EQ(r->status, PlanStatus::kFound);
    // The clearance is attained: no sampled point of the curve is nearer to an
    // edge than it claims, by more than rounding (long double distances).
    const QuadraticBezier curve(r->path->start, r->path->control, r->path->goal);
    const absl::StatusOr<PlanQuery> q = InlinePlanQueryFromProto(request);
    ASSERT_TRUE(q.ok());
    long double nearest = 1e300L;
    for (int i = 0; i <= 4096; ++i) {
      const Point2 p = curve.Eval(i / 4096.0);
      for (size_t e = 0; e < q->scene->edges().num_edges(); ++e) {
        const Segment2 seg = q->scene->edges().edge(e);
        const long double dx = seg.b.x - static_cast<long double>(seg.a.x);
        const long double dy = seg.b.y - static_cast<long double>(seg.a.y);
        const long double px = p.x - static_cast<long double>(seg.a.x);
        const long double py = p.y - static_cast<long double>(seg.a.y);
        long double t = (px * dx + py * dy) / (dx * dx + dy * dy);
        t = t < 0 ? 0 : (t > 1 ? 1 : t);
        const long double ex = px - t * dx;
        const long double ey = py - t * dy;
        nearest = std::min(nearest, std::sqrt(ex * ex + ey * ey));
      }
    }
    EXPECT_LE(r->path->clearance, static_cast<double>(nearest) + 1e-12);
  }
}

}  // namespace
}  // namespace parapath
