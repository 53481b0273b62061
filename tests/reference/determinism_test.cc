// Proves that the CPS does not depend on the thread count (docs/design.md section
// 2; cps_mapper.h): CpsMapper on a ThreadPool of 1, 2 and 8 threads, and with
// no pool at all, gives bit-identical Cps values (Cps::operator==, which
// compares every slice's theta and every interval end with ==) for several
// fixed-seed random queries at N = 36, 360 and 1000 slices. Each pool maps
// every query twice, so a result that depended on scheduling would also have
// a chance to show up as a run-to-run difference.

#include <cstdint>
#include <cstdio>
#include <vector>

#include "core/cps.h"
#include "core/cps_mapper.h"
#include "core/planner.h"
#include "core/query_frame.h"
#include "core/thread_pool.h"
#include "gtest/gtest.h"
#include "tests/reference/random_scene.h"

namespace parapath::reference {
namespace {

Cps Map(const CpsMapper& mapper, const RandomQuery& q, uint32_t n, uint32_t chunk) {
  CpsMapperOptions options;
  options.theta_slices = n;
  options.slices_per_chunk = chunk;
  absl::StatusOr<Cps> cps = mapper.Map(
      q.scene.edges(), QueryFrame::Create(q.start, q.goal, q.scene.workspace()), options);
  EXPECT_TRUE(cps.ok()) << cps.status();
  return *std::move(cps);
}

TEST(Determinism, CpsIsBitIdenticalAtOneTwoAndEightThreads) {
  ThreadPool pool1(1);
  ThreadPool pool2(2);
  ThreadPool pool8(8);
  const CpsMapper serial(nullptr);
  struct Pooled {
    int threads;
    CpsMapper mapper;
  };
  const std::vector<Pooled> mappers = {
      {1, CpsMapper(&pool1)}, {2, CpsMapper(&pool2)}, {8, CpsMapper(&pool8)}};
  ASSERT_EQ(pool8.num_threads(), 8);
  for (uint32_t seed : {5u, 17u, 42u, 99u, 123u, 2024u}) {
    const RandomQuery q = MakeRandomQuery(seed);
    for (uint32_t n : {36u, 360u, 1000u}) {
      for (uint32_t chunk : {1u, 8u, 64u}) {
        SCOPED_TRACE(testing::Message()
                     << "seed " << seed << " N " << n << " chunk " << chunk);
        const Cps expected = Map(serial, q, n, chunk);
        ASSERT_EQ(expected.theta_slices(), n);
        for (const Pooled& m : mappers) {
          for (int repeat = 0; repeat < 2; ++repeat) {
            EXPECT_TRUE(Map(m.mapper, q, n, chunk) == expected)
                << "pool of " << m.threads << " threads, run " << repeat;
          }
        }
      }
    }
  }
}

// The chunk size only changes how slices are handed out, never a value.
TEST(Determinism, CpsDoesNotDependOnChunkSize) {
  ThreadPool pool(8);
  const CpsMapper mapper(&pool);
  const RandomQuery q = MakeRandomQuery(7);
  const Cps expected = Map(mapper, q, 1000, 8);
  for (uint32_t chunk : {1u, 3u, 7u, 100u, 1000u, 5000u}) {
    EXPECT_TRUE(Map(mapper, q, 1000, chunk) == expected) << "chunk " << chunk;
  }
}

// SHORTEST mapped lazily (core/lazy_shortest.h): the answer and the work
// (slices mapped, edge-slices, candidates checked, how the replay ended) are
// the same at 1, 2 and 8 threads and with no pool, on random queries with and
// without a robot radius and on a cluttered scene of 2,000 walls (whose
// levels are wide enough to be mapped in parallel chunks).
TEST(Determinism, LazyShortestIsTheSameAtOneTwoAndEightThreads) {
  ThreadPool pool1(1);
  ThreadPool pool2(2);
  ThreadPool pool8(8);
  struct Query {
    Scene scene;
    Point2 start;
    Point2 goal;
  };
  std::vector<Query> queries;
  for (uint32_t seed : {5u, 17u, 42u, 99u, 123u, 2024u, 31u, 64u}) {
    RandomQuery q = MakeRandomQuery(seed);
    queries.push_back({std::move(q.scene), q.start, q.goal});
  }
  {
    Rng rng(77);
    std::vector<Polyline2> walls;
    for (int i = 0; i < 2000; ++i) {
      const Point2 a{rng.Uniform(-50, 50), rng.Uniform(-50, 50)};
      walls.push_back(
          Polyline2{{a, {a.x + rng.Uniform(-1, 1), a.y + rng.Uniform(-1, 1)}}});
    }
    walls.push_back(Polyline2{{{0, -3}, {0.5, 3}}});
    Scene scene = Scene::Build(Polygon2{{{-51, -51}, {51, -51}, {51, 51}, {-51, 51}}}, {},
                               std::move(walls));
    for (int i = 0; i < 6; ++i) {
      const Point2 s{rng.Uniform(-30, -5), rng.Uniform(-20, 20)};
      const Point2 t{rng.Uniform(5, 30), rng.Uniform(-20, 20)};
      if (IsFreeEndpoint(scene, s, 0.01) && IsFreeEndpoint(scene, t, 0.01)) {
        queries.push_back({scene, s, t});
      }
    }
  }
  ASSERT_GT(queries.size(), 10u);
  int compared = 0;
  for (size_t i = 0; i < queries.size(); ++i) {
    for (const double radius : {0.0, 0.05}) {
      for (const uint32_t n : {64u, 360u, 1000u}) {
        SCOPED_TRACE(testing::Message()
                     << "query " << i << " radius " << radius << " N " << n);
        const Query& q = queries[i];
        PlanOptions options;
        options.theta_slices = n;
        options.robot_radius = radius;
        const absl::StatusOr<PlanResult> expected =
            Plan(q.scene, q.start, q.goal, options, nullptr);
        for (ThreadPool* pool : {&pool1, &pool2, &pool8}) {
          for (int repeat = 0; repeat < 2; ++repeat) {
            const absl::StatusOr<PlanResult> r =
                Plan(q.scene, q.start, q.goal, options, pool);
            ASSERT_EQ(r.status(), expected.status());
            if (!r.ok()) continue;
            ++compared;
            EXPECT_EQ(r->status, expected->status);
            EXPECT_EQ(r->path.has_value(), expected->path.has_value());
            if (r->path.has_value() && expected->path.has_value()) {
              EXPECT_EQ(r->path->theta, expected->path->theta);
              EXPECT_EQ(r->path->rho, expected->path->rho);
              EXPECT_EQ(r->path->length, expected->path->length);
              EXPECT_EQ(r->path->clearance, expected->path->clearance);
            }
            EXPECT_TRUE(r->cps == expected->cps);
            EXPECT_EQ(r->stats.slices_mapped, expected->stats.slices_mapped);
            EXPECT_EQ(r->stats.edge_slices_mapped, expected->stats.edge_slices_mapped);
            EXPECT_EQ(r->stats.candidates_checked, expected->stats.candidates_checked);
            EXPECT_EQ(r->stats.lazy_end, expected->stats.lazy_end);
          }
        }
      }
    }
  }
  std::printf("lazy SHORTEST: %d plans compared at 1, 2 and 8 threads against no pool\n",
              compared);
}

}  // namespace
}  // namespace parapath::reference
