// Google Benchmark program for the Geometry Mapping kernel.
//
// Scenes:
//   RandomPolygons  OMPL's planar world, 1,166 walls + the 4 workspace edges,
//                   read from ../shared/scenes/ompl (skipped when absent), with
//                   the world's own start and goal.
//   Synthetic10k    10,000 random walls of length <= 0.7 in a 2000 x 2000
//                   workspace (fixed seed), start and goal on the x axis.
//
// Benchmarks:
//   BM_Kernel/<scene>         MapSlice over N = 360 slices on one thread: the
//                             kernel alone (vertex transform, per-edge interval,
//                             union and complement).
//   BM_Mapper/<scene>/<T>     CpsMapper::Map with a pool of T threads (real time).
//   BM_MapperChunk/<scene>/threads:<T>/chunk:<C>
//                             the same with C slices per chunk (0: default).
//   BM_Plan/<scene>           the whole SHORTEST plan on two threads.
// Counters: edge_slices_per_s (edges x slices per second of real time) and
// edge_slices_per_s_per_thread.
//
// Run: build/tests/kernel_benchmark [--benchmark_filter=...]

#include <cstdio>
#include <memory>
#include <random>
#include <string>

#include "benchmark/benchmark.h"
#include "core/cps_mapper.h"
#include "core/planner.h"
#include "core/query_frame.h"
#include "core/slice_kernel.h"
#include "parapath/v1/plan.pb.h"
#include "proto/convert.h"
#include "proto/json.h"

namespace parapath {
namespace {

constexpr uint32_t kSlices = 360;

struct BenchScene {
  std::string name;
  std::unique_ptr<Scene> scene;
  Point2 start;
  Point2 goal;
};

std::unique_ptr<BenchScene> LoadRandomPolygons() {
  const std::string path =
      std::string(PARAPATH_SHARED_SCENES) + "/ompl/RandomPolygons.request.json";
  v1::PlanPathRequest request;
  if (absl::Status s = ReadJsonFile(path, &request); !s.ok()) {
    std::fprintf(stderr, "skipping RandomPolygons: %s\n",
                 std::string(s.message()).c_str());
    return nullptr;
  }
  absl::StatusOr<PlanQuery> q = InlinePlanQueryFromProto(request);
  if (!q.ok()) {
    std::fprintf(stderr, "skipping RandomPolygons: %s\n",
                 std::string(q.status().message()).c_str());
    return nullptr;
  }
  auto b = std::make_unique<BenchScene>();
  b->name = "RandomPolygons";
  b->scene = std::make_unique<Scene>(*q->scene);
  b->start = q->start;
  b->goal = q->goal;
  return b;
}

std::unique_ptr<BenchScene> MakeSynthetic10k() {
  constexpr double kHalf = 1000.0;
  constexpr double kLen = 0.5;
  std::mt19937 rng(20261213);
  std::uniform_real_distribution<double> pos(-kHalf, kHalf);
  std::uniform_real_distribution<double> off(-kLen, kLen);
  const Point2 start{-0.8 * kHalf, 0.0};
  const Point2 goal{0.8 * kHalf, 0.0};
  std::vector<Polyline2> walls;
  while (walls.size() < 10000) {
    const Point2 a{pos(rng), pos(rng)};
    // Keep the walls away from the start and the goal.
    if (Norm(a - start) < 3.0 || Norm(a - goal) < 3.0) continue;
    walls.push_back(Polyline2{{a, Point2{a.x + off(rng), a.y + off(rng)}}});
  }
  auto b = std::make_unique<BenchScene>();
  b->name = "Synthetic10k";
  b->scene = std::make_unique<Scene>(Scene::Build(
      Polygon2{{{-kHalf, -kHalf}, {kHalf, -kHalf}, {kHalf, kHalf}, {-kHalf, kHalf}}}, {},
      std::move(walls)));
  b->start = start;
  b->goal = goal;
  return b;
}

void SetRates(benchmark::State& state, size_t edges, int threads) {
  const double per_iteration = static_cast<double>(edges) * kSlices;
  state.counters["edge_slices_per_s"] =
      benchmark::Counter(per_iteration, benchmark::Counter::kIsIterationInvariantRate);
  state.counters["edge_slices_per_s_per_thread"] = benchmark::Counter(
      per_iteration / threads, benchmark::Counter::kIsIterationInvariantRate);
  state.counters["edges"] = static_cast<double>(edges);
}

void BM_Kernel(benchmark::State& state, const BenchScene* b) {
  const QueryFrame frame = QueryFrame::Create(b->start, b->goal, b->scene->workspace());
  const EdgeArrays local = frame.ToFrame(b->scene->edges());
  const SliceEdges edges = SliceEdges::Build(local, b->scene->edges().chains);
  SliceScratch scratch;
  size_t intervals = 0;
  for (auto _ : state) {
    for (uint32_t i = 0; i < kSlices; ++i) {
      const IntervalSet clear =
          MapSlice(edges, SliceParams::ForIndex(i, kSlices, frame.k()), &scratch);
      intervals += clear.size();
    }
    benchmark::DoNotOptimize(intervals);
  }
  SetRates(state, local.num_edges(), 1);
}

void BM_Mapper(benchmark::State& state, const BenchScene* b) {
  const int threads = static_cast<int>(state.range(0));
  ThreadPool pool(threads);
  const QueryFrame frame = QueryFrame::Create(b->start, b->goal, b->scene->workspace());
  CpsMapperOptions options;
  options.theta_slices = kSlices;
  for (auto _ : state) {
    absl::StatusOr<Cps> cps = CpsMapper(&pool).Map(b->scene->edges(), frame, options);
    benchmark::DoNotOptimize(cps);
  }
  SetRates(state, b->scene->num_edges(), threads);
}

// CpsMapper::Map on `threads` threads with a given number of slices per chunk
// (0: the default, about kEdgeSlicesPerChunk edge-slices a chunk).
void BM_MapperChunk(benchmark::State& state, const BenchScene* b) {
  const int threads = static_cast<int>(state.range(0));
  ThreadPool pool(threads);
  const QueryFrame frame = QueryFrame::Create(b->start, b->goal, b->scene->workspace());
  CpsMapperOptions options;
  options.theta_slices = kSlices;
  options.slices_per_chunk = static_cast<uint32_t>(state.range(1));
  for (auto _ : state) {
    absl::StatusOr<Cps> cps = CpsMapper(&pool).Map(b->scene->edges(), frame, options);
    benchmark::DoNotOptimize(cps);
  }
  SetRates(state, b->scene->num_edges(), threads);
}

void BM_Plan(benchmark::State& state, const BenchScene* b) {
  ThreadPool pool(2);
  PlanOptions options;
  options.theta_slices = kSlices;
  PlanStatus status = PlanStatus::kNoParabolicPath;
  for (auto _ : state) {
    absl::StatusOr<PlanResult> r = Plan(*b->scene, b->start, b->goal, options, &pool);
    if (r.ok()) status = r->status;
    benchmark::DoNotOptimize(r);
  }
  state.SetLabel(status == PlanStatus::kFound ? "FOUND" : "NO_PARABOLIC_PATH");
}

}  // namespace
}  // namespace parapath

int main(int argc, char** argv) {
  using parapath::BenchScene;
  std::vector<std::unique_ptr<BenchScene>> scenes;
  if (auto rp = parapath::LoadRandomPolygons()) scenes.push_back(std::move(rp));
  scenes.push_back(parapath::MakeSynthetic10k());
  for (const auto& s : scenes) {
    const BenchScene* b = s.get();
    benchmark::RegisterBenchmark(("BM_Kernel/" + b->name).c_str(), parapath::BM_Kernel, b)
        ->Unit(benchmark::kMillisecond);
    benchmark::RegisterBenchmark(("BM_Mapper/" + b->name).c_str(), parapath::BM_Mapper, b)
        ->Arg(1)
        ->Arg(2)
        ->UseRealTime()
        ->Unit(benchmark::kMillisecond);
    benchmark::RegisterBenchmark(("BM_MapperChunk/" + b->name).c_str(),
                                 parapath::BM_MapperChunk, b)
        ->ArgsProduct({{1, 2}, {0, 1, 2, 4, 8, 16}})
        ->ArgNames({"threads", "chunk"})
        ->UseRealTime()
        ->Unit(benchmark::kMillisecond);
    benchmark::RegisterBenchmark(("BM_Plan/" + b->name).c_str(), parapath::BM_Plan, b)
        ->UseRealTime()
        ->Unit(benchmark::kMillisecond);
  }
  benchmark::Initialize(&argc, argv);
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
