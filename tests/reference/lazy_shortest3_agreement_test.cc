// 3D SHORTEST mapped lazily (core/lazy_shortest3.h) against the full
// (phi, theta, rho) CPS (PlanOptions3::full_cps: every plane cut and mapped
// whole, then Plan3's merge of the planes' rankings and verification). Both
// must give the same answer: the same status code (and message), the same
// PlanStatus3; for FOUND the same plane, theta, rho, control point, length,
// clearance and curvature, bit for bit, and the same count of candidates
// checked; for NO_PARABOLIC_PATH the same CPS of every plane.
// Queries: fixed-seed random rooms with boxes and triangle soups (meshes of
// random triangles), several phi and theta resolutions, with and without a
// robot radius; and every shared query of OMPL's 3D worlds
// (../shared/scenes/ompl3d, Apartment's 37,114 triangles among them; skipped
// when absent) at the default 36 x 360. The counts are printed.

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <random>
#include <string>
#include <vector>

#include "core/planner3.h"
#include "core/scene3.h"
#include "core/thread_pool.h"
#include "gtest/gtest.h"
#include "parapath/v1/plan3.pb.h"
#include "parapath/v1/queries.pb.h"
#include "proto/convert3.h"
#include "proto/json.h"

namespace parapath {
namespace {

struct Tally {
  int found = 0;
  int straight = 0;
  int none = 0;
  int errors = 0;
  int lazy = 0;  // FOUND without the full CPS.
  [[nodiscard]] int queries() const { return found + none + errors; }
};

void ExpectSameAnswer(const Scene3& scene, Point3 start, Point3 goal,
                      PlanOptions3 options, ThreadPool* pool, Tally* tally) {
  options.full_cps = true;
  const absl::StatusOr<Plan3Result> full = Plan3(scene, start, goal, options, pool);
  options.full_cps = false;
  const absl::StatusOr<Plan3Result> lazy = Plan3(scene, start, goal, options, pool);
  ASSERT_EQ(full.status().code(), lazy.status().code())
      << full.status() << " / " << lazy.status();
  if (!full.ok()) {
    EXPECT_EQ(full.status().message(), lazy.status().message());
    ++tally->errors;
    return;
  }
  ASSERT_EQ(full->status, lazy->status);
  EXPECT_EQ(full->stats.candidates_checked, lazy->stats.candidates_checked);
  if (full->status == PlanStatus3::kNoParabolicPath) {
    ASSERT_EQ(full->cps.planes.size(), lazy->cps.planes.size());
    for (size_t j = 0; j < full->cps.planes.size(); ++j) {
      EXPECT_TRUE(full->cps.planes[j].cps == lazy->cps.planes[j].cps) << "plane " << j;
    }
    ++tally->none;
    return;
  }
  ASSERT_TRUE(full->path.has_value() && lazy->path.has_value());
  const PlannedPath3& a = *full->path;
  const PlannedPath3& b = *lazy->path;
  EXPECT_EQ(a.phi_index, b.phi_index);
  EXPECT_EQ(a.theta, b.theta);
  EXPECT_EQ(a.rho, b.rho);
  EXPECT_EQ(a.control.x, b.control.x);
  EXPECT_EQ(a.control.y, b.control.y);
  EXPECT_EQ(a.control.z, b.control.z);
  EXPECT_EQ(a.length, b.length);
  EXPECT_EQ(a.clearance, b.clearance);
  EXPECT_EQ(a.max_curvature, b.max_curvature);
  EXPECT_EQ(a.plane_residual, b.plane_residual);
  ++tally->found;
  if (a.rho == 0.0) ++tally->straight;
  if (lazy->cps.planes.empty() || lazy->cps.planes[0].cps.theta_slices() == 0)
    ++tally->lazy;
}

void Print(const char* what, const Tally& t) {
  std::printf(
      "%-40s %4d queries: %4d FOUND (%3d straight, %4d by the replay itself), %3d "
      "NO_PARABOLIC_PATH, %2d errors; lazy = full on all\n",
      what, t.queries(), t.found, t.straight, t.lazy, t.none, t.errors);
  std::fflush(stdout);
}

// A room of side 10 with 2-6 boxes and 0-2 soups of 20-200 random triangles
// (size up to 1.5), start and goal drawn until ValidateQuery3 accepts them.
TEST(LazyShortest3Agreement, RandomRoomsWithBoxesAndSoups) {
  ThreadPool pool(2);
  Tally tally;
  for (uint32_t seed = 1; seed <= 120; ++seed) {
    SCOPED_TRACE(seed);
    std::mt19937 gen(seed * 97u + 1u);
    std::uniform_real_distribution<double> c(0.5, 9.5);
    std::uniform_real_distribution<double> size(0.3, 3.0);
    std::vector<Aabb3> boxes;
    const int n_boxes = 2 + static_cast<int>(gen() % 5);
    for (int i = 0; i < n_boxes; ++i) {
      const Point3 lo{c(gen), c(gen), c(gen) * 0.6};
      boxes.push_back({lo, {lo.x + size(gen), lo.y + size(gen), lo.z + size(gen)}});
    }
    if (seed % 3 == 0) {
      // A wall across the room at x = 5 with a window: many queries have no
      // parabola, others go through the window.
      const double wy = 2.0 + 6.0 * (static_cast<double>(gen() % 1000) / 1000.0);
      const double wz = 1.0 + 4.0 * (static_cast<double>(gen() % 1000) / 1000.0);
      const double w = std::min(0.2 + 1.5 * (static_cast<double>(gen() % 1000) / 1000.0),
                                std::min({wz, 6.0 - wz, wy}) - 0.05);
      boxes.push_back({{4.9, 0, 0}, {5.1, wy - w, 6}});
      boxes.push_back({{4.9, wy + w, 0}, {5.1, 10, 6}});
      boxes.push_back({{4.9, wy - w, 0}, {5.1, wy + w, wz - w}});
      boxes.push_back({{4.9, wy - w, wz + w}, {5.1, wy + w, 6}});
    }
    std::vector<Mesh3> meshes;
    const int n_meshes = static_cast<int>(gen() % 3);
    for (int m = 0; m < n_meshes; ++m) {
      Mesh3 mesh;
      const int n = 20 + static_cast<int>(gen() % 180);
      std::uniform_real_distribution<double> off(-0.75, 0.75);
      for (int t = 0; t < n; ++t) {
        const Point3 a{c(gen), c(gen), c(gen) * 0.6};
        for (int k = 0; k < 3; ++k) {
          mesh.vertices.push_back({a.x + off(gen), a.y + off(gen), a.z + off(gen)});
          mesh.triangles.push_back(static_cast<uint32_t>(mesh.vertices.size() - 1));
        }
      }
      meshes.push_back(std::move(mesh));
    }
    const Aabb3 room{{0, 0, 0}, {10, 10, 6}};
    ASSERT_TRUE(ValidateScene3(room, meshes, boxes).ok());
    const Scene3 scene = Scene3::Build(room, meshes, boxes);
    for (int q = 0; q < 3; ++q) {
      PlanOptions3 options;
      options.phi_slices = std::vector<uint32_t>{1, 4, 12, 36}[(seed + q) % 4];
      options.theta_slices = std::vector<uint32_t>{24, 90, 360}[(seed + 2 * q) % 3];
      if ((seed + q) % 3 == 1) options.robot_radius = 0.05;
      Point3 s;
      Point3 t;
      bool ok = false;
      for (int attempt = 0; attempt < 200 && !ok; ++attempt) {
        s = {c(gen), c(gen), c(gen) * 0.6};
        t = {c(gen), c(gen), c(gen) * 0.6};
        ok = Norm(t - s) > 2.0 && ValidateQuery3(scene, s, t, options).ok();
      }
      if (!ok) continue;
      ExpectSameAnswer(scene, s, t, options, &pool, &tally);
    }
  }
  Print("random rooms with boxes and soups", tally);
  EXPECT_GT(tally.queries(), 250);
  EXPECT_GT(tally.found - tally.straight, 30);
  EXPECT_GT(tally.none, 5);
}

TEST(LazyShortest3Agreement, Ompl3dWorldsSharedQueries) {
  const std::string dir = std::string(PARAPATH_SHARED_SCENES) + "/ompl3d";
  if (!std::filesystem::is_directory(dir)) {
    GTEST_SKIP() << dir << " is absent; the OMPL 3D worlds are not bundled";
  }
  ThreadPool pool(2);
  Tally all;
  for (const char* world :
       {"Easy", "cubicles", "Home", "Abstract", "alpha_1.0", "bugtrap", "Apartment"}) {
    SCOPED_TRACE(world);
    v1::Scene3 scene_proto;
    v1::QuerySet3 queries;
    v1::PlanPath3Request own;
    ASSERT_TRUE(ReadJsonFile(dir + "/" + world + ".scene.json", &scene_proto).ok());
    ASSERT_TRUE(ReadJsonFile(dir + "/" + world + ".queries.json", &queries).ok());
    ASSERT_TRUE(ReadJsonFile(dir + "/" + world + ".request.json", &own).ok());
    absl::StatusOr<Scene3> scene = Scene3FromProto(scene_proto);
    ASSERT_TRUE(scene.ok()) << scene.status();
    auto point = [](const v1::Point3& p) { return Point3{p.x(), p.y(), p.z()}; };
    std::vector<std::pair<Point3, Point3>> pairs = {
        {point(own.start()), point(own.goal())}};
    for (const auto& q : queries.queries())
      pairs.push_back({point(q.start()), point(q.goal())});
    Tally tally;
    for (size_t i = 0; i < pairs.size(); ++i) {
      SCOPED_TRACE(i);
      ExpectSameAnswer(*scene, pairs[i].first, pairs[i].second, PlanOptions3(), &pool,
                       &tally);
    }
    Print(world, tally);
    all.found += tally.found;
    all.straight += tally.straight;
    all.none += tally.none;
    all.errors += tally.errors;
    all.lazy += tally.lazy;
  }
  Print("OMPL 3D worlds (36 x 360)", all);
  EXPECT_EQ(all.queries(), 7 * 31);
}

}  // namespace
}  // namespace parapath
