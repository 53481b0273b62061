// proto/convert3.h: 3D requests convert to core values with every bad field
// named by its path, and core results convert back.

#include "proto/convert3.h"

#include <cmath>
#include <limits>
#include <string>

#include "absl/strings/match.h"
#include "gtest/gtest.h"

namespace parapath {
namespace {

v1::Point3 P(double x, double y, double z) {
  v1::Point3 p;
  p.set_x(x);
  p.set_y(y);
  p.set_z(z);
  return p;
}

v1::PlanPath3Request Request() {
  v1::PlanPath3Request r;
  *r.mutable_scene()->mutable_workspace()->mutable_min() = P(0, 0, 0);
  *r.mutable_scene()->mutable_workspace()->mutable_max() = P(10, 10, 10);
  v1::Mesh3* m = r.mutable_scene()->add_meshes();
  for (const v1::Point3& p : {P(4, 4, 4), P(6, 4, 4), P(5, 6, 5)}) *m->add_vertices() = p;
  for (uint32_t i : {0u, 1u, 2u}) m->add_triangles(i);
  *r.mutable_start() = P(1, 5, 5);
  *r.mutable_goal() = P(9, 5, 5);
  return r;
}

// The message of converting `r`, which must fail with `code`.
std::string Error(const v1::PlanPath3Request& r,
                  absl::StatusCode code = absl::StatusCode::kInvalidArgument) {
  absl::StatusOr<PlanQuery3> q = PlanQuery3FromProto(r);
  EXPECT_FALSE(q.ok());
  EXPECT_EQ(q.status().code(), code) << q.status();
  return std::string(q.status().message());
}

TEST(Convert3, AGoodRequestConvertsWithDefaults) {
  absl::StatusOr<PlanQuery3> q = PlanQuery3FromProto(Request());
  ASSERT_TRUE(q.ok()) << q.status();
  EXPECT_EQ(q->scene->num_triangles(), 1u);
  EXPECT_EQ(q->options.plan.theta_slices, 360u);
  EXPECT_EQ(q->options.plan.phi_slices, kDefaultPhiSlices);
  EXPECT_FALSE(q->options.plan.reference_normal.has_value());
}

TEST(Convert3, BadFieldsAreNamed) {
  v1::PlanPath3Request r = Request();
  r.mutable_scene()->mutable_meshes(0)->set_triangles(2, 7);
  EXPECT_TRUE(absl::StartsWith(Error(r), "scene.meshes[0].triangles[2]: vertex index 7"));

  r = Request();
  r.mutable_scene()->mutable_meshes(0)->add_triangles(0);
  EXPECT_TRUE(absl::StartsWith(Error(r), "scene.meshes[0].triangles: 4 indices"));

  r = Request();
  r.mutable_scene()->mutable_meshes(0)->mutable_vertices(1)->set_y(
      std::numeric_limits<double>::quiet_NaN());
  EXPECT_TRUE(absl::StartsWith(Error(r), "scene.meshes[0].vertices[1]"));

  r = Request();
  r.mutable_scene()->mutable_workspace()->mutable_max()->set_z(0);
  EXPECT_TRUE(absl::StartsWith(Error(r), "scene.workspace: min"));

  r = Request();
  r.mutable_scene()->clear_workspace();
  EXPECT_TRUE(absl::StartsWith(Error(r), "scene.workspace: missing"));

  r = Request();
  v1::Box3* b = r.mutable_scene()->add_boxes();
  *b->mutable_min() = P(2, 2, 2);
  *b->mutable_max() = P(1, 3, 3);
  EXPECT_TRUE(absl::StartsWith(Error(r), "scene.boxes[0]: min must not exceed max"));

  r = Request();
  r.mutable_options()->set_phi_slices(kMaxPhiSlices + 1);
  EXPECT_TRUE(absl::StartsWith(Error(r), "options.phi_slices"));

  r = Request();
  r.mutable_options()->set_phi_slices(3600);
  r.mutable_options()->mutable_plan()->set_theta_slices(3600);
  EXPECT_TRUE(absl::StartsWith(Error(r, absl::StatusCode::kResourceExhausted),
                               "options.phi_slices"));

  r = Request();
  *r.mutable_options()->mutable_reference_normal() = P(1, 0, 0);  // Along L.
  EXPECT_TRUE(absl::StartsWith(Error(r), "options.reference_normal"));

  r = Request();
  *r.mutable_start() = P(4, 4, 4);  // A corner of the triangle.
  EXPECT_TRUE(
      absl::StartsWith(Error(r), "start: (4, 4, 4) lies on scene.meshes[0].triangles[0]"))
      << Error(r);

  r = Request();
  r.mutable_options()->mutable_plan()->set_objective(v1::OBJECTIVE_FIRST_FOUND);
  EXPECT_EQ(Error(r),
            "options.plan.objective: OBJECTIVE_FIRST_FOUND is for 2D requests only (use "
            "OBJECTIVE_SHORTEST)");

  r = Request();
  r.clear_goal();
  EXPECT_EQ(Error(r), "goal: missing");

  r = Request();
  r.clear_scene();
  EXPECT_TRUE(absl::StartsWith(Error(r), "scene: missing"));
}

TEST(Convert3, TriangleLimitIsResourceExhausted) {
  Scene3Limits limits;
  limits.max_triangles = 0;
  absl::StatusOr<PlanQuery3> q = PlanQuery3FromProto(Request(), limits);
  ASSERT_FALSE(q.ok());
  EXPECT_EQ(q.status().code(), absl::StatusCode::kResourceExhausted);
  EXPECT_TRUE(absl::StartsWith(q.status().message(), "scene: 1 triangles exceed"))
      << q.status();
}

TEST(Convert3, ResultsConvertBack) {
  absl::StatusOr<PlanQuery3> q = PlanQuery3FromProto(Request());
  ASSERT_TRUE(q.ok());
  q->options.plan.phi_slices = 4;
  q->options.include_cps = true;
  q->options.plan.full_cps = true;  // As PlanOptions3FromProto sets it for include_cps.
  absl::StatusOr<Plan3Result> r =
      Plan3(*q->scene, q->start, q->goal, q->options.plan, nullptr);
  ASSERT_TRUE(r.ok());
  const v1::PlanPath3Response out = ToProto(*r, q->options);
  EXPECT_EQ(out.status(), v1::PLAN_STATUS_FOUND);
  EXPECT_EQ(out.path().control().x(), r->path->control.x);
  EXPECT_EQ(out.cps().planes_size(), 4);
  EXPECT_EQ(out.cps().planes(0).grid().slices_size(), 360);
  EXPECT_EQ(out.stats().phi_slices(), 4u);
}

}  // namespace
}  // namespace parapath
