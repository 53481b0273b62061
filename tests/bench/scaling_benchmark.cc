// Google Benchmark program: the cost of one fixed local query as the scene
// grows, and the cost of a robot radius on a map-like scene.
//
// Scenes (tests/big_scenes.h): LocalAndFar(n), a fixed room around the
// queries plus n edges of small squares far away, for n = 1k, 10k, 100k, 1M
// (the room adds 16 edges).
//
//   BM_Validate/<n>   ValidateEndpoint of the chain query's start (the index
//                     query of start/goal validation).
//   BM_Verify/<n>     CheckCurve of one fixed curve through the room (the
//                     closed-form verification and its clearance).
//   BM_Shortest/<n>   Plan, SHORTEST, a query that one parabola answers, on
//                     one thread (N = 360).
//   BM_Chain/<n>      Plan with allow_chain of the S-bend query (no single
//                     parabola: the full CPS, then the chain), one thread;
//                     counter chain_ms is stats.chain_seconds.
//   BM_Radius/<r_mm>  Plan, SHORTEST, on Blobs(17) (about 7k staircase edges,
//                     cells of 0.05): 8 fixed queries 0.5-1.5 apart in turn,
//                     robot_radius r_mm / 1000; counter kernel_edges.
//
// Counters: edges, scene_bytes_per_edge (Scene::ByteSize / edges, the index
// and the navigation mesh included), index_bytes_per_edge and
// mesh_bytes_per_edge.
//
// Run: build/tests/scaling_benchmark [--benchmark_filter=...]
//      [--benchmark_out=FILE --benchmark_out_format=csv]

#include <cstdio>
#include <map>
#include <memory>
#include <vector>

#include "benchmark/benchmark.h"
#include "core/path_verifier.h"
#include "core/planner.h"
#include "core/quadratic_bezier.h"
#include "core/scene_validation.h"
#include "tests/big_scenes.h"

namespace parapath {
namespace {

const Scene& ScalingScene(size_t far_edges) {
  static std::map<size_t, std::unique_ptr<Scene>> cache;
  auto& s = cache[far_edges];
  if (!s) {
    s = std::make_unique<Scene>(big_scenes::LocalAndFar(far_edges));
#if __has_include("core/nav_mesh.h")
    // A stored scene keeps its navigation mesh (PutScene builds it): build it
    // here, outside the timed loops. (The program also builds against trees
    // from before the mesh, for the before/after figures.)
    static_cast<void>(s->nav_mesh());
#endif
  }
  return *s;
}

void SetEdges(benchmark::State& state, const Scene& scene) {
  // Google Benchmark's CSV output needs every counter in every row: the
  // ones another benchmark sets are 0 here.
  for (const char* name :
       {"clearance", "length", "chain_ms", "bound", "kernel_edges", "found_fraction"}) {
    if (state.counters.find(name) == state.counters.end()) state.counters[name] = 0.0;
  }
  state.counters["edges"] = static_cast<double>(scene.num_edges());
  state.counters["scene_bytes_per_edge"] =
      static_cast<double>(scene.ByteSize()) / static_cast<double>(scene.num_edges());
#if __has_include("core/edge_index.h")
  state.counters["index_bytes_per_edge"] =
      static_cast<double>(scene.edges().index.ByteSize()) /
      static_cast<double>(scene.num_edges());
#endif
#if __has_include("core/nav_mesh.h")
  state.counters["mesh_bytes_per_edge"] =
      static_cast<double>(scene.nav_mesh().ByteSize()) /
      static_cast<double>(scene.num_edges());
#endif
}

void BM_Validate(benchmark::State& state) {
  const Scene& scene = ScalingScene(static_cast<size_t>(state.range(0)));
  for (auto _ : state) {
    absl::Status s = ValidateEndpoint(scene, big_scenes::kLocalChain.start, "start", 0.0);
    benchmark::DoNotOptimize(s);
  }
  SetEdges(state, scene);
}

void BM_Verify(benchmark::State& state) {
  const Scene& scene = ScalingScene(static_cast<size_t>(state.range(0)));
  // Over the box of the room, from S to T of the parabola query.
  const QuadraticBezier curve(big_scenes::kLocalParabola.start, {-4.5, -1.0},
                              big_scenes::kLocalParabola.goal);
  CurveCheck check;
  for (auto _ : state) {
    check = CheckCurve(curve, scene.edges());
    benchmark::DoNotOptimize(check);
  }
  state.counters["clearance"] = check.clearance;
  SetEdges(state, scene);
}

void BM_Shortest(benchmark::State& state) {
  const Scene& scene = ScalingScene(static_cast<size_t>(state.range(0)));
  PlanOptions options;
  double length = 0.0;
  for (auto _ : state) {
    absl::StatusOr<PlanResult> r =
        Plan(scene, big_scenes::kLocalParabola.start, big_scenes::kLocalParabola.goal,
             options, nullptr);
    if (r.ok() && r->path.has_value()) length = r->path->length;
    benchmark::DoNotOptimize(r);
  }
  state.counters["length"] = length;
  SetEdges(state, scene);
}

void BM_Chain(benchmark::State& state) {
  const Scene& scene = ScalingScene(static_cast<size_t>(state.range(0)));
  PlanOptions options;
  options.allow_chain = true;
  double chain_seconds = 0.0;
  double length = 0.0;
  double bound = 0.0;
  for (auto _ : state) {
    absl::StatusOr<PlanResult> r = Plan(scene, big_scenes::kLocalChain.start,
                                        big_scenes::kLocalChain.goal, options, nullptr);
    if (r.ok()) {
      chain_seconds += r->stats.chain_seconds;
      bound = r->stats.route_lower_bound;
      if (r->path.has_value()) length = r->path->length;
    }
    benchmark::DoNotOptimize(r);
  }
  state.counters["chain_ms"] =
      1e3 * chain_seconds / static_cast<double>(std::max<int64_t>(1, state.iterations()));
  state.counters["length"] = length;
  state.counters["bound"] = bound;
  SetEdges(state, scene);
}

void BM_Radius(benchmark::State& state) {
  static const Scene* scene = new Scene(big_scenes::Blobs(17, 3));
  static const std::vector<big_scenes::Query>* queries =
      new std::vector<big_scenes::Query>(
          big_scenes::RandomQueries(*scene, 8, 17, 0.5, 0.3, 1.5));
  PlanOptions options;
  options.robot_radius = static_cast<double>(state.range(0)) / 1000.0;
  size_t i = 0;
  size_t kernel_edges = 0;
  int found = 0;
  for (auto _ : state) {
    const big_scenes::Query& q = (*queries)[i++ % queries->size()];
    absl::StatusOr<PlanResult> r = Plan(*scene, q.start, q.goal, options, nullptr);
    if (r.ok()) {
      kernel_edges = r->stats.kernel_edges;
      found += r->status == PlanStatus::kFound;
    }
    benchmark::DoNotOptimize(r);
  }
  state.counters["kernel_edges"] = static_cast<double>(kernel_edges);
  state.counters["found_fraction"] =
      static_cast<double>(found) /
      static_cast<double>(std::max<int64_t>(1, state.iterations()));
  SetEdges(state, *scene);
}

}  // namespace
}  // namespace parapath

BENCHMARK(parapath::BM_Validate)
    ->RangeMultiplier(10)
    ->Range(1000, 1000000)
    ->Unit(benchmark::kMicrosecond);
BENCHMARK(parapath::BM_Verify)
    ->RangeMultiplier(10)
    ->Range(1000, 1000000)
    ->Unit(benchmark::kMicrosecond);
BENCHMARK(parapath::BM_Shortest)
    ->RangeMultiplier(10)
    ->Range(1000, 1000000)
    ->Unit(benchmark::kMillisecond);
BENCHMARK(parapath::BM_Chain)
    ->RangeMultiplier(10)
    ->Range(1000, 1000000)
    ->Unit(benchmark::kMillisecond);
BENCHMARK(parapath::BM_Radius)->Arg(0)->Arg(100)->Unit(benchmark::kMillisecond);

BENCHMARK_MAIN();
