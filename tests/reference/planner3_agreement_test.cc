// Evidence that 3D planning by phi-plane slicing (core/planner3.h) is exact,
// against the brute-force 3D reference of brute_force3d.h, which shares no
// code with the kernel, the plane cut or the 3D verifier.
//
// 1. MatchesBruteForceOnRandomBoxWorlds: 60 fixed-seed random rooms with 3-8
//    boxes (start and goal free by the reference's own tests). For every
//    plane (6 phi-slices), every regular theta-slice (of 24) and 48 rho
//    values, "rho is inside a clear interval" must equal "the 3D curve,
//    drawn as a 2048-chord polyline, touches no triangle and stays inside the
//    box", for points farther than 2e-3 in rho from every end of the clear
//    set. Each FOUND path touches nothing and its exact clearance is at most
//    the sampled one.
// 2. MatchesBruteForceOnOmpl3dWorlds: the same on ../shared/scenes/ompl3d
//    (two queries a world, fewer samples); skips when the folder is absent.
// 3. InvariantUnderRigidMotionAndScaling: rotating, translating and scaling a
//    whole scene (with its reference normal) leaves every plane's CPS and the
//    chosen (phi, theta, rho) unchanged and scales length and clearance.
// 4. RobotRadiusIsTheReferencesClearance: with a robot radius r, every FOUND
//    path's exact clearance and the reference's sampled 3D clearance are >= r.

#include <array>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <numbers>
#include <random>
#include <string>
#include <vector>

#include "absl/strings/match.h"
#include "core/planner3.h"
#include "core/scene3.h"
#include "gtest/gtest.h"
#include "proto/convert3.h"
#include "proto/json.h"
#include "tests/reference/brute_force3d.h"

namespace parapath::reference {
namespace {

using Tri = std::array<Point3, 3>;

// The 12 triangles of an axis-aligned box, written here (not core's).
void BoxTriangles(Point3 lo, Point3 hi, std::vector<Tri>* out) {
  auto c = [&](int x, int y, int z) {
    return Point3{x ? hi.x : lo.x, y ? hi.y : lo.y, z ? hi.z : lo.z};
  };
  const int quads[6][4][3] = {{{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}},
                              {{0, 0, 1}, {1, 0, 1}, {1, 1, 1}, {0, 1, 1}},
                              {{0, 0, 0}, {1, 0, 0}, {1, 0, 1}, {0, 0, 1}},
                              {{0, 1, 0}, {1, 1, 0}, {1, 1, 1}, {0, 1, 1}},
                              {{0, 0, 0}, {0, 1, 0}, {0, 1, 1}, {0, 0, 1}},
                              {{1, 0, 0}, {1, 1, 0}, {1, 1, 1}, {1, 0, 1}}};
  for (const auto& q : quads) {
    const Point3 a = c(q[0][0], q[0][1], q[0][2]), b = c(q[1][0], q[1][1], q[1][2]);
    const Point3 d = c(q[2][0], q[2][1], q[2][2]), e = c(q[3][0], q[3][1], q[3][2]);
    out->push_back({a, b, d});
    out->push_back({a, d, e});
  }
}

struct BoxWorld {
  Aabb3 room;
  std::vector<Aabb3> boxes;
  Point3 start, goal;
};

bool InsideBox(Point3 p, const Aabb3& b, double m) {
  return p.x > b.min.x - m && p.x < b.max.x + m && p.y > b.min.y - m &&
         p.y < b.max.y + m && p.z > b.min.z - m && p.z < b.max.z + m;
}

BoxWorld MakeBoxWorld(uint32_t seed) {
  std::mt19937 gen(seed);
  auto uni = [&](double lo, double hi) {
    return lo + (hi - lo) * (static_cast<double>(gen()) / 4294967296.0);
  };
  BoxWorld w;
  w.room = {{0, 0, 0}, {uni(6, 12), uni(6, 12), uni(4, 8)}};
  const int n = 3 + static_cast<int>(gen() % 6);
  for (int i = 0; i < n; ++i) {
    const Point3 c{uni(0, w.room.max.x), uni(0, w.room.max.y), uni(0, w.room.max.z)};
    const Point3 h{uni(0.3, 2), uni(0.3, 2), uni(0.3, 2.5)};
    w.boxes.push_back({c - h, c + h});
  }
  auto free_point = [&] {
    for (;;) {
      const Point3 p{uni(0.2, w.room.max.x - 0.2), uni(0.2, w.room.max.y - 0.2),
                     uni(0.2, w.room.max.z - 0.2)};
      bool ok = true;
      for (const Aabb3& b : w.boxes) ok = ok && !InsideBox(p, b, 0.1);
      if (ok) return p;
    }
  };
  w.start = free_point();
  do {
    w.goal = free_point();
  } while (Norm(w.goal - w.start) < 2.0);
  return w;
}

World3 RefWorld(const OrientedBox3& ws, std::vector<Tri> triangles) {
  World3 w;
  w.box_center = ws.center;
  w.box_axis = ws.axis;
  w.box_half = ws.half;
  w.triangles = std::move(triangles);
  return w;
}

struct Agreement {
  size_t compared = 0;
  size_t mismatches = 0;
  size_t clear_points = 0;
};

// Compares the kernel's CPS of every plane against the reference at
// `thetas` regular slices (of the CPS's) and `rhos` rho values.
void CompareCps(const World3& ref, Point3 s, Point3 t, const Cps3& cps, int thetas,
                int rhos, int pieces, Agreement* a, const std::string& what) {
  const uint32_t n = cps.planes[0].cps.theta_slices();
  for (const PlaneCps& plane : cps.planes) {
    for (int kk = 0; kk < thetas; ++kk) {
      const uint32_t k = 1 + static_cast<uint32_t>(kk * (n - 1) / thetas);
      if (k == n / 2) continue;  // Degenerate slice (theta = pi).
      const CpsSlice& slice = plane.cps.slices()[k];
      for (int i = 0; i < rhos; ++i) {
        const double rho = (i + 0.5) / rhos;
        bool clear = false;
        double end_gap = 1.0;
        for (const Interval& c : slice.clear.intervals()) {
          if (rho >= c.lo && rho <= c.hi) clear = true;
          if (c.lo > 0.0) end_gap = std::min(end_gap, std::abs(rho - c.lo));
          if (c.hi < 1.0) end_gap = std::min(end_gap, std::abs(rho - c.hi));
        }
        if (end_gap < 2e-3) continue;
        const Point3 q = RefControlPoint(ref, s, t, cps.reference_normal, plane.plane.phi,
                                         slice.theta, rho);
        const bool touches = RefTouches(ref, {s, q, t}, pieces);
        ++a->compared;
        a->clear_points += clear;
        if (clear == touches) {
          ++a->mismatches;
          ADD_FAILURE() << what << " phi " << plane.plane.phi << " theta " << slice.theta
                        << " rho " << rho << ": kernel " << (clear ? "clear" : "blocked")
                        << ", reference " << (touches ? "touches" : "free");
        }
      }
    }
  }
}

TEST(Planner3Agreement, MatchesBruteForceOnRandomBoxWorlds) {
  Agreement a;
  int found = 0;
  for (uint32_t seed = 0; seed < 60; ++seed) {
    const BoxWorld bw = MakeBoxWorld(seed);
    const Scene3 scene = Scene3::Build(bw.room, {}, bw.boxes);
    std::vector<Tri> tris;
    for (const Aabb3& b : bw.boxes) BoxTriangles(b.min, b.max, &tris);
    const World3 ref = RefWorld(OrientedBox3::FromAabb(bw.room.min, bw.room.max), tris);
    PlanOptions3 options;
    options.phi_slices = 6;
    options.theta_slices = 24;
    options.full_cps = true;  // The CPS, compared below.
    const absl::StatusOr<Plan3Result> r =
        Plan3(scene, bw.start, bw.goal, options, nullptr);
    ASSERT_TRUE(r.ok()) << seed << ": " << r.status();
    CompareCps(ref, bw.start, bw.goal, r->cps, 24, 48, 2048, &a,
               "seed " + std::to_string(seed));
    if (r->status == PlanStatus3::kFound) {
      ++found;
      const PlannedPath3& p = *r->path;
      EXPECT_FALSE(RefTouches(ref, {p.start, p.control, p.goal}, 4096)) << seed;
      EXPECT_LE(p.clearance,
                RefSampledClearance(ref, {p.start, p.control, p.goal}, 2000) + 1e-12)
          << seed;
    }
  }
  std::printf(
      "[planner3 vs brute force, box worlds] %zu points compared (%zu clear), "
      "%zu mismatches, %d of 60 FOUND\n",
      a.compared, a.clear_points, a.mismatches, found);
  EXPECT_EQ(a.mismatches, 0u);
  EXPECT_GT(a.clear_points, a.compared / 10);  // Both answers are exercised.
  EXPECT_GT(found, 10);
}

TEST(Planner3Agreement, MatchesBruteForceOnOmpl3dWorlds) {
  const std::string dir = std::string(PARAPATH_SHARED_SCENES) + "/ompl3d";
  if (!std::filesystem::is_directory(dir)) GTEST_SKIP() << dir << " is absent";
  Agreement a;
  for (const char* world :
       {"Easy", "cubicles", "Home", "Abstract", "alpha_1.0", "bugtrap", "Apartment"}) {
    v1::Scene3 scene_proto;
    ASSERT_TRUE(ReadJsonFile(dir + "/" + world + ".scene.json", &scene_proto).ok());
    v1::QuerySet3 queries;
    ASSERT_TRUE(ReadJsonFile(dir + "/" + world + ".queries.json", &queries).ok());
    absl::StatusOr<Scene3> scene = Scene3FromProto(scene_proto);
    ASSERT_TRUE(scene.ok()) << scene.status();
    std::vector<Tri> tris;
    for (const v1::Mesh3& m : scene_proto.meshes()) {
      for (int i = 0; i + 2 < m.triangles_size(); i += 3) {
        Tri t;
        for (int k = 0; k < 3; ++k) {
          const v1::Point3& p = m.vertices(static_cast<int>(m.triangles(i + k)));
          t[k] = {p.x(), p.y(), p.z()};
        }
        tris.push_back(t);
      }
    }
    const World3 ref = RefWorld(scene->workspace(), std::move(tris));
    for (int q = 0; q < 2; ++q) {
      const Point3 s{queries.queries(q).start().x(), queries.queries(q).start().y(),
                     queries.queries(q).start().z()};
      const Point3 t{queries.queries(q).goal().x(), queries.queries(q).goal().y(),
                     queries.queries(q).goal().z()};
      PlanOptions3 options;
      options.phi_slices = 3;
      options.theta_slices = 36;
      const absl::StatusOr<Cps3> cps = MapQuery3(*scene, s, t, options, nullptr);
      ASSERT_TRUE(cps.ok()) << world << ": " << cps.status();
      CompareCps(ref, s, t, *cps, 12, 24, 1024, &a,
                 std::string(world) + " query " + std::to_string(q));
    }
  }
  std::printf(
      "[planner3 vs brute force, ompl3d] %zu points compared (%zu clear), %zu "
      "mismatches\n",
      a.compared, a.clear_points, a.mismatches);
  EXPECT_EQ(a.mismatches, 0u);
  EXPECT_GT(a.clear_points, 0u);
}

TEST(Planner3Agreement, RobotRadiusIsTheReferencesClearance) {
  int found = 0;
  for (uint32_t seed = 0; seed < 20; ++seed) {
    SCOPED_TRACE(seed);
    const BoxWorld bw = MakeBoxWorld(200 + seed);
    const Scene3 scene = Scene3::Build(bw.room, {}, bw.boxes);
    std::vector<Tri> tris;
    for (const Aabb3& b : bw.boxes) BoxTriangles(b.min, b.max, &tris);
    const World3 ref = RefWorld(OrientedBox3::FromAabb(bw.room.min, bw.room.max), tris);
    PlanOptions3 options;
    options.phi_slices = 8;
    options.theta_slices = 72;
    options.robot_radius = 0.08;  // Endpoints are >= 0.1 from every box.
    const absl::StatusOr<Plan3Result> r =
        Plan3(scene, bw.start, bw.goal, options, nullptr);
    if (!r.ok()) {
      // An endpoint within the radius of the room's walls: a named error.
      EXPECT_TRUE(absl::StrContains(r.status().message(), "robot_radius")) << r.status();
      continue;
    }
    if (r->status != PlanStatus3::kFound) continue;
    ++found;
    const PlannedPath3& p = *r->path;
    EXPECT_GE(p.clearance, options.robot_radius);
    EXPECT_GE(RefSampledClearance(ref, {p.start, p.control, p.goal}, 4000),
              options.robot_radius);
  }
  std::printf("[planner3 robot radius] %d of 20 FOUND with clearance >= r\n", found);
  EXPECT_GT(found, 5);
}

// p -> k R p + t.
struct Motion {
  std::array<Point3, 3> rows;
  Point3 shift;
  double scale;
  [[nodiscard]] Point3 Rotate(Point3 p) const {
    return {Dot(rows[0], p), Dot(rows[1], p), Dot(rows[2], p)};
  }
  [[nodiscard]] Point3 Apply(Point3 p) const { return scale * Rotate(p) + shift; }
};

Motion RandomMotion(uint32_t seed) {
  std::mt19937 gen(seed);
  std::normal_distribution<double> g(0.0, 1.0);
  double q[4] = {g(gen), g(gen), g(gen), g(gen)};
  const double n = std::sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3]);
  for (double& x : q) x /= n;
  const double w = q[0], x = q[1], y = q[2], z = q[3];
  Motion m;
  m.rows = {Point3{1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)},
            Point3{2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)},
            Point3{2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)}};
  std::uniform_real_distribution<double> u(-100, 100);
  m.shift = {u(gen), u(gen), u(gen)};
  m.scale = std::exp(std::uniform_real_distribution<double>(-3, 3)(gen));
  return m;
}

TEST(Planner3Agreement, InvariantUnderRigidMotionAndScaling) {
  double max_end_error = 0.0;
  int compared_paths = 0;
  for (uint32_t seed = 0; seed < 20; ++seed) {
    SCOPED_TRACE(seed);
    const BoxWorld bw = MakeBoxWorld(100 + seed);
    const Scene3 scene = Scene3::Build(bw.room, {}, bw.boxes);
    const Motion m = RandomMotion(seed);
    OrientedBox3 ws = scene.workspace();
    ws.center = m.Apply(ws.center);
    for (Point3& axis : ws.axis) axis = m.Rotate(axis);
    for (double& h : ws.half) h *= m.scale;
    std::vector<Triangle3> tris = scene.triangles();
    for (Triangle3& t : tris) {
      for (Point3& p : t.v) p = m.Apply(p);
    }
    const Scene3 moved = Scene3::FromTriangles(ws, std::move(tris));
    PlanOptions3 options;
    options.phi_slices = 5;
    options.theta_slices = 48;
    options.reference_normal = DefaultReferenceNormal(bw.start, bw.goal);
    options.full_cps = true;  // The CPS, compared below.
    PlanOptions3 moved_options = options;
    moved_options.reference_normal = m.Rotate(*options.reference_normal);
    const absl::StatusOr<Plan3Result> a =
        Plan3(scene, bw.start, bw.goal, options, nullptr);
    const absl::StatusOr<Plan3Result> b =
        Plan3(moved, m.Apply(bw.start), m.Apply(bw.goal), moved_options, nullptr);
    ASSERT_TRUE(a.ok() && b.ok());
    for (size_t j = 0; j < a->cps.planes.size(); ++j) {
      const auto& sa = a->cps.planes[j].cps.slices();
      const auto& sb = b->cps.planes[j].cps.slices();
      for (size_t k = 0; k < sa.size(); ++k) {
        const auto& ia = sa[k].clear.intervals();
        const auto& ib = sb[k].clear.intervals();
        ASSERT_EQ(ia.size(), ib.size()) << "plane " << j << " slice " << k;
        for (size_t i = 0; i < ia.size(); ++i) {
          max_end_error = std::max({max_end_error, std::abs(ia[i].lo - ib[i].lo),
                                    std::abs(ia[i].hi - ib[i].hi)});
        }
      }
    }
    ASSERT_EQ(a->status, b->status);
    if (a->status == PlanStatus3::kFound) {
      ++compared_paths;
      EXPECT_EQ(a->path->phi_index, b->path->phi_index);
      EXPECT_NEAR(a->path->theta, b->path->theta, 1e-12);
      EXPECT_NEAR(a->path->rho, b->path->rho, 1e-7);
      EXPECT_NEAR(b->path->length / a->path->length, m.scale, 1e-7 * m.scale);
      EXPECT_NEAR(b->path->clearance / a->path->clearance, m.scale, 1e-5 * m.scale);
      EXPECT_LT(Norm(b->path->control - m.Apply(a->path->control)), 1e-6 * m.scale * 10);
    }
  }
  std::printf(
      "[planner3 invariance] largest interval-end change %.3g, %d paths compared\n",
      max_end_error, compared_paths);
  EXPECT_LT(max_end_error, 1e-7);
  EXPECT_GT(compared_paths, 5);
}

}  // namespace
}  // namespace parapath::reference
