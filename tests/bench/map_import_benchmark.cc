// Google Benchmark program for the map import (core/io/map_file.h,
// core/map/grid_polygons.h).
//
// Maps:
//   Synthetic2000  a 2000 x 2000 grid (fixed seed) with 100 obstacles of
//                  various shapes: discs, rectangles, rotated bars, rooms with
//                  islands (holes), L shapes, noisy blobs, diagonal
//                  staircases, crossing one-cell diagonals (corner joins).
//   <shared map>   every ../shared/maps/*.yaml (skipped when absent).
//
// Benchmarks:
//   BM_Decode/<map>                 DecodeMapImage of the image bytes (the
//                                   file already read): GraphicsMagick and
//                                   the nav2 rule.
//   BM_Polygons/<map>/tol_x100:<T>  GridToPolygons at a simplification
//                                   tolerance of T / 100 cells.
//   BM_Import/<map>/tol_x100:<T>    LoadMapFile + GridToPolygons +
//                                   Scene::Build: the whole import.
// Counters: cells, obstacles, holes, corner_joins, edges_exact, edges,
// free_area_lost (m^2).
//
// Run: build/tests/map_import_benchmark [--benchmark_filter=...]

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <random>
#include <string>
#include <vector>

#include "benchmark/benchmark.h"
#include "core/io/map_file.h"
#include "core/map/grid_polygons.h"
#include "core/map/occupancy_grid.h"
#include "core/scene.h"

namespace parapath {
namespace {

namespace fs = std::filesystem;

OccupancyGrid SyntheticGrid() {
  constexpr int kSize = 2000;
  std::vector<int8_t> cells(static_cast<size_t>(kSize) * kSize, 0);
  auto set = [&cells](int r, int c, int8_t v) {
    if (r >= 0 && c >= 0 && r < kSize && c < kSize)
      cells[static_cast<size_t>(r) * kSize + c] = v;
  };
  std::mt19937_64 rng(20240615);
  auto integer = [&rng](int a, int b) {
    return std::uniform_int_distribution<int>(a, b)(rng);
  };
  // 100 obstacles on a 10 x 10 layout of 200-cell blocks, jittered.
  for (int k = 0; k < 100; ++k) {
    const int r0 = (k / 10) * 200 + integer(20, 40);
    const int c0 = (k % 10) * 200 + integer(20, 40);
    const int size = integer(60, 140);
    switch (k % 8) {
      case 0: {  // Disc.
        const int rad = size / 2;
        for (int r = -rad; r <= rad; ++r) {
          for (int c = -rad; c <= rad; ++c) {
            if (r * r + c * c <= rad * rad) set(r0 + rad + r, c0 + rad + c, 100);
          }
        }
        break;
      }
      case 1:  // Rectangle.
        for (int r = 0; r < size / 2; ++r) {
          for (int c = 0; c < size; ++c) set(r0 + r, c0 + c, 100);
        }
        break;
      case 2: {  // A bar rotated by a random angle (staircase edges).
        const double a = std::uniform_real_distribution<double>(0, 3.14159)(rng);
        for (int r = 0; r < size; ++r) {
          for (int c = 0; c < size; ++c) {
            const double x = c - size / 2.0;
            const double y = r - size / 2.0;
            const double along = x * std::cos(a) + y * std::sin(a);
            const double across = -x * std::sin(a) + y * std::cos(a);
            if (std::abs(along) < size / 2.0 && std::abs(across) < 6)
              set(r0 + r, c0 + c, 100);
          }
        }
        break;
      }
      case 3: {  // A room (unknown walls) with two islands: two holes.
        for (int r = 0; r < size; ++r) {
          for (int c = 0; c < size; ++c) {
            const bool wall = r < 4 || c < 4 || r >= size - 4 || c >= size - 4;
            if (wall) set(r0 + r, c0 + c, -1);
          }
        }
        for (int r = size / 3; r < size / 3 + 8; ++r) {
          for (int c = size / 3; c < size / 3 + 8; ++c) set(r0 + r, c0 + c, 100);
        }
        // An inner wall splitting the room in two.
        for (int r = 4; r < size - 4; ++r) {
          for (int c = 2 * size / 3; c < 2 * size / 3 + 3; ++c) set(r0 + r, c0 + c, 100);
        }
        break;
      }
      case 4:  // L shape.
        for (int r = 0; r < size; ++r) {
          for (int c = 0; c < size; ++c) {
            if (r < 15 || c < 15) set(r0 + r, c0 + c, 100);
          }
        }
        break;
      case 5: {  // Noisy blob: a disc with a ragged edge (SLAM-like).
        const int rad = size / 2;
        for (int r = -rad - 2; r <= rad + 2; ++r) {
          for (int c = -rad - 2; c <= rad + 2; ++c) {
            const double d =
                std::hypot(r, c) + std::uniform_real_distribution<double>(-1.5, 1.5)(rng);
            if (d <= rad) set(r0 + rad + r, c0 + rad + c, 100);
          }
        }
        break;
      }
      case 6:  // Diagonal staircase wall, 3 cells thick.
        for (int t = 0; t < size; ++t) {
          for (int w = 0; w < 3; ++w) set(r0 + t, c0 + t + w, 100);
        }
        break;
      default:  // Two crossing one-cell diagonals: every step a corner join.
        for (int t = 0; t < size; ++t) {
          set(r0 + t, c0 + t, 100);
          set(r0 + t, c0 + size - 1 - t, 100);
        }
        break;
    }
  }
  absl::StatusOr<OccupancyGrid> grid =
      OccupancyGrid::Create(kSize, kSize, 0.05, {0, 0, 0}, std::move(cells));
  if (!grid.ok()) std::abort();
  return *std::move(grid);
}

void SetCounters(benchmark::State& state, const GridScene& scene) {
  state.counters["cells"] = static_cast<double>(scene.stats.cells);
  state.counters["obstacles"] = static_cast<double>(scene.stats.components);
  state.counters["holes"] = static_cast<double>(scene.stats.holes);
  state.counters["corner_joins"] = static_cast<double>(scene.stats.corner_joins);
  state.counters["edges_exact"] = static_cast<double>(scene.stats.edges_exact);
  state.counters["edges"] = static_cast<double>(scene.stats.edges);
  state.counters["free_area_lost"] = scene.stats.free_area_lost;
}

void BM_Polygons(benchmark::State& state, const OccupancyGrid* grid) {
  GridPolygonOptions options;
  options.simplify_tolerance =
      static_cast<double>(state.range(0)) / 100 * grid->resolution();
  GridScene scene;
  for (auto _ : state) {
    absl::StatusOr<GridScene> result = GridToPolygons(*grid, options);
    if (!result.ok()) {
      state.SkipWithError(std::string(result.status().message()).c_str());
      return;
    }
    scene = *std::move(result);
    benchmark::DoNotOptimize(scene);
  }
  SetCounters(state, scene);
}

void BM_Decode(benchmark::State& state, const std::string* bytes,
               const MapMetadata* meta) {
  for (auto _ : state) {
    absl::StatusOr<OccupancyGrid> grid = DecodeMapImage(*bytes, *meta);
    if (!grid.ok()) {
      state.SkipWithError(std::string(grid.status().message()).c_str());
      return;
    }
    benchmark::DoNotOptimize(grid);
  }
}

void BM_Import(benchmark::State& state, const std::string* yaml) {
  GridScene scene;
  for (auto _ : state) {
    absl::StatusOr<OccupancyGrid> grid = LoadMapFile(*yaml);
    if (!grid.ok()) {
      state.SkipWithError(std::string(grid.status().message()).c_str());
      return;
    }
    GridPolygonOptions options;
    options.simplify_tolerance =
        static_cast<double>(state.range(0)) / 100 * grid->resolution();
    absl::StatusOr<GridScene> result = GridToPolygons(*grid, options);
    if (!result.ok()) {
      state.SkipWithError(std::string(result.status().message()).c_str());
      return;
    }
    Scene built = Scene::Build(result->workspace, result->obstacles, {});
    benchmark::DoNotOptimize(built);
    scene = *std::move(result);
  }
  SetCounters(state, scene);
}

}  // namespace
}  // namespace parapath

int main(int argc, char** argv) {
  using parapath::OccupancyGrid;
  static const OccupancyGrid synthetic = parapath::SyntheticGrid();
  benchmark::RegisterBenchmark("BM_Polygons/Synthetic2000", parapath::BM_Polygons,
                               &synthetic)
      ->ArgName("tol_x100")
      ->Arg(0)
      ->Arg(50)
      ->Arg(100)
      ->Unit(benchmark::kMillisecond);

  // The shared maps, when present.
  static std::vector<std::string> yamls;
  static std::vector<std::string> images;
  static std::vector<parapath::MapMetadata> metas;
  static std::vector<OccupancyGrid> grids;
  const std::filesystem::path dir(PARAPATH_SHARED_MAPS);
  if (std::filesystem::is_directory(dir)) {
    for (const auto& entry : std::filesystem::directory_iterator(dir)) {
      if (entry.path().extension() == ".yaml") yamls.push_back(entry.path().string());
    }
  } else {
    std::fprintf(stderr, "no shared maps in %s: only the synthetic map\n",
                 PARAPATH_SHARED_MAPS);
  }
  std::sort(yamls.begin(), yamls.end());
  images.reserve(yamls.size());
  metas.reserve(yamls.size());
  grids.reserve(yamls.size());
  for (const std::string& yaml : yamls) {
    std::ifstream in(yaml);
    const std::string text((std::istreambuf_iterator<char>(in)),
                           std::istreambuf_iterator<char>());
    absl::StatusOr<parapath::MapMetadata> meta = parapath::ParseMapYaml(text, yaml);
    absl::StatusOr<OccupancyGrid> grid = parapath::LoadMapFile(yaml);
    if (!meta.ok() || !grid.ok()) {
      std::fprintf(
          stderr, "%s: skipped (%s)\n", yaml.c_str(),
          std::string((meta.ok() ? grid.status() : meta.status()).message()).c_str());
      continue;
    }
    std::ifstream image(std::filesystem::path(yaml).parent_path() / meta->image,
                        std::ios::binary);
    images.emplace_back((std::istreambuf_iterator<char>(image)),
                        std::istreambuf_iterator<char>());
    metas.push_back(*meta);
    grids.push_back(*std::move(grid));
    const std::string name = std::filesystem::path(yaml).stem().string();
    const size_t i = grids.size() - 1;
    benchmark::RegisterBenchmark(("BM_Decode/" + name).c_str(), parapath::BM_Decode,
                                 &images[i], &metas[i])
        ->Unit(benchmark::kMillisecond);
    benchmark::RegisterBenchmark(("BM_Polygons/" + name).c_str(), parapath::BM_Polygons,
                                 &grids[i])
        ->ArgName("tol_x100")
        ->Arg(0)
        ->Arg(50)
        ->Arg(100)
        ->Unit(benchmark::kMillisecond);
    benchmark::RegisterBenchmark(("BM_Import/" + name).c_str(), parapath::BM_Import,
                                 &yaml)
        ->ArgName("tol_x100")
        ->Arg(0)
        ->Arg(100)
        ->Unit(benchmark::kMillisecond);
  }
  benchmark::Initialize(&argc, argv);
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
