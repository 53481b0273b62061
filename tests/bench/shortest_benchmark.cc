// Google Benchmark of SHORTEST: mapped lazily (the planner's default,
// core/lazy_shortest.h) against the full CPS (PlanOptions::full_cps, every
// slice mapped with every edge: the reference, and the cost before the lazy
// mapping). Both give the same answer (tests/reference/
// lazy_shortest_agreement_test); the program checks it once per benchmark
// and aborts when they differ.
//
//   BM_ShortestScaling/<edges>/<mode>
//       a fixed local query (S = (-10, 0), T = (10, 0), a wall across ST at
//       x = 0) among random walls of length <= 1 at a fixed density (0.1 a
//       square unit) in a square workspace grown with the edge count: 1k,
//       10k, 100k and 1M edges. The path needs only the walls near it, so a
//       cost that grows with the scene is the scene's, not the path's.
//   BM_ShortestOmpl/<world>/<feasible|infeasible>/<mode>
//       every shared query of one of OMPL's planar worlds
//       (../shared/scenes/ompl; skipped when absent) with that answer, per
//       iteration; time per query in the counter us_per_query.
// <mode> is lazy or full. One thread (no pool), N = 360.
//
// Run: build/tests/shortest_benchmark [--benchmark_filter=...]

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include "benchmark/benchmark.h"
#include "core/planner.h"
#include "core/scene.h"
#include "tests/ompl_world.h"

namespace parapath {
namespace {

struct Query {
  Point2 start;
  Point2 goal;
};

struct BenchCase {
  std::string name;
  std::unique_ptr<Scene> scene;
  std::vector<Query> queries;
};

// Random walls at 0.1 a square unit in a square of side 100 sqrt(edges /
// 1000), none within 1 of S or T, and a wall across ST.
std::unique_ptr<BenchCase> MakeScaling(size_t edges) {
  const double half = 50.0 * std::sqrt(static_cast<double>(edges) / 1000.0);
  const Point2 start{-10.0, 0.0};
  const Point2 goal{10.0, 0.0};
  std::mt19937 rng(20261216);
  std::uniform_real_distribution<double> pos(-half + 1.0, half - 1.0);
  std::uniform_real_distribution<double> off(-0.5, 0.5);
  std::vector<Polyline2> walls;
  walls.push_back(Polyline2{{{0.0, -2.0}, {0.0, 2.0}}});
  while (walls.size() + 4 < edges) {
    const Point2 a{pos(rng), pos(rng)};
    const Point2 b{a.x + off(rng), a.y + off(rng)};
    if (PointSegmentDistance(start, {a, b}) < 1.0 ||
        PointSegmentDistance(goal, {a, b}) < 1.0) {
      continue;
    }
    walls.push_back(Polyline2{{a, b}});
  }
  auto c = std::make_unique<BenchCase>();
  c->name = std::to_string(edges);
  c->scene = std::make_unique<Scene>(
      Scene::Build(Polygon2{{{-half, -half}, {half, -half}, {half, half}, {-half, half}}},
                   {}, std::move(walls)));
  c->queries.push_back({start, goal});
  return c;
}

PlanOptions Options(bool lazy) {
  PlanOptions options;
  options.theta_slices = 360;
  options.full_cps = !lazy;
  return options;
}

// The lazy and the full answers of every query must agree.
void CheckSameAnswers(const BenchCase& c) {
  for (const Query& q : c.queries) {
    const absl::StatusOr<PlanResult> lazy =
        Plan(*c.scene, q.start, q.goal, Options(true), nullptr);
    const absl::StatusOr<PlanResult> full =
        Plan(*c.scene, q.start, q.goal, Options(false), nullptr);
    const bool same =
        lazy.ok() == full.ok() &&
        (!lazy.ok() ||
         (lazy->status == full->status &&
          lazy->path.has_value() == full->path.has_value() &&
          (!lazy->path.has_value() || (lazy->path->theta == full->path->theta &&
                                       lazy->path->rho == full->path->rho))));
    if (!same) {
      std::fprintf(stderr, "%s: lazy and full SHORTEST disagree\n", c.name.c_str());
      std::abort();
    }
  }
}

void BM_Shortest(benchmark::State& state, const BenchCase* c, bool lazy) {
  const PlanOptions options = Options(lazy);
  double slices = 0.0;
  double work = 0.0;
  std::string status;
  for (auto _ : state) {
    for (const Query& q : c->queries) {
      absl::StatusOr<PlanResult> r = Plan(*c->scene, q.start, q.goal, options, nullptr);
      if (!r.ok()) {
        state.SkipWithError(std::string(r.status().message()).c_str());
        return;
      }
      slices = r->stats.slices_mapped;
      work = static_cast<double>(r->stats.edge_slices_mapped) /
             (360.0 * static_cast<double>(r->stats.kernel_edges));
      status = r->status == PlanStatus::kFound ? "FOUND" : "NO_PARABOLIC_PATH";
      benchmark::DoNotOptimize(r);
    }
  }
  state.counters["edges"] = static_cast<double>(c->scene->num_edges());
  state.counters["us_per_query"] = benchmark::Counter(
      1e-6 * static_cast<double>(c->queries.size()),
      benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
  if (c->queries.size() == 1) {
    state.counters["slices_mapped"] = slices;
    state.counters["kernel_work"] = work;  // Edge-slices / the full CPS's.
    state.SetLabel(status);
  }
}

}  // namespace
}  // namespace parapath

int main(int argc, char** argv) {
  using parapath::BenchCase;
  std::vector<std::unique_ptr<BenchCase>> cases;
  for (const size_t edges : {1000u, 10000u, 100000u, 1000000u}) {
    cases.push_back(parapath::MakeScaling(edges));
    const BenchCase* c = cases.back().get();
    parapath::CheckSameAnswers(*c);
    for (const bool lazy : {true, false}) {
      benchmark::RegisterBenchmark(
          ("BM_ShortestScaling/" + c->name + (lazy ? "/lazy" : "/full")).c_str(),
          parapath::BM_Shortest, c, lazy)
          ->Unit(benchmark::kMicrosecond);
    }
  }
  if (std::filesystem::exists(parapath::worlds::OmplDir())) {
    for (const char* name : parapath::worlds::kOmplWorlds) {
      absl::StatusOr<parapath::worlds::OmplWorld> world =
          parapath::worlds::LoadOmplWorld(name);
      if (!world.ok()) {
        std::fprintf(stderr, "%s: %s\n", name,
                     std::string(world.status().message()).c_str());
        return 1;
      }
      std::vector<parapath::Endpoints> all = world->queries;
      all.push_back(world->own);
      for (const bool feasible : {true, false}) {
        auto c = std::make_unique<BenchCase>();
        c->name = std::string(name) + (feasible ? "/feasible" : "/infeasible");
        c->scene = std::make_unique<parapath::Scene>(world->scene);
        for (const parapath::Endpoints& e : all) {
          const absl::StatusOr<parapath::PlanResult> r = parapath::Plan(
              *c->scene, e.start, e.goal, parapath::Options(false), nullptr);
          if (r.ok() && (r->status == parapath::PlanStatus::kFound) == feasible) {
            c->queries.push_back({e.start, e.goal});
          }
        }
        if (c->queries.empty()) continue;
        parapath::CheckSameAnswers(*c);
        cases.push_back(std::move(c));
        const BenchCase* b = cases.back().get();
        for (const bool lazy : {true, false}) {
          benchmark::RegisterBenchmark(
              ("BM_ShortestOmpl/" + b->name + (lazy ? "/lazy" : "/full")).c_str(),
              parapath::BM_Shortest, b, lazy)
              ->Unit(benchmark::kMillisecond);
        }
      }
    }
  } else {
    std::fprintf(stderr, "%s is absent: the OMPL benchmarks are skipped\n",
                 parapath::worlds::OmplDir().c_str());
  }
  benchmark::Initialize(&argc, argv);
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
