// The mapper's cost model: CpsMapper::Map time on one thread against edges x
// slices, on synthetic scenes of E random walls at the density of the
// kernel benchmark's Synthetic10k (walls of length <= 0.7 in a square whose
// side grows as sqrt(E), so a wall meets the same neighbourhood at every E).
//
// Prints CSV: edges, slices, edge_slices, seconds (median user CPU time of the
// thread over the repeats), cpu_seconds (user + system), wall_seconds, repeats.
// scripts/bench_charts.py turns it into docs/images/cost_model.svg and fits the slope.
//
// Run: build/tests/cost_model [--edges 100,1000,...] [--slices 90,360,...]
//          [--min-seconds S] > docs/bench/cost_model.csv

#include <sys/resource.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <random>
#include <string>
#include <vector>

#include "core/cps_mapper.h"
#include "core/query_frame.h"
#include "core/scene.h"

namespace parapath {
namespace {

double ThreadCpuSeconds() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

// User-mode CPU time of the calling thread. On this project's virtual machine
// every preemption costs kernel time that is charged to the preempted thread,
// so under load the thread's CPU time grows with the run's length; its user
// part does not.
double ThreadUserSeconds() {
  rusage u{};
  getrusage(RUSAGE_THREAD, &u);
  return static_cast<double>(u.ru_utime.tv_sec) +
         1e-6 * static_cast<double>(u.ru_utime.tv_usec);
}

double Median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  const size_t n = v.size();
  return n % 2 == 1 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

struct Synthetic {
  Scene scene;
  Point2 start;
  Point2 goal;
};

// `walls` random walls; the workspace ring adds 4 edges.
Synthetic MakeScene(size_t walls) {
  const double half = 1000.0 * std::sqrt(static_cast<double>(walls) / 10000.0);
  constexpr double kLen = 0.5;
  std::mt19937 rng(20261213 + static_cast<uint32_t>(walls));
  std::uniform_real_distribution<double> pos(-half, half);
  std::uniform_real_distribution<double> off(-kLen, kLen);
  const Point2 start{-0.8 * half, 0.0};
  const Point2 goal{0.8 * half, 0.0};
  std::vector<Polyline2> w;
  while (w.size() < walls) {
    const Point2 a{pos(rng), pos(rng)};
    if (Norm(a - start) < 3.0 || Norm(a - goal) < 3.0) continue;
    w.push_back(Polyline2{{a, Point2{a.x + off(rng), a.y + off(rng)}}});
  }
  return {
      Scene::Build(Polygon2{{{-half, -half}, {half, -half}, {half, half}, {-half, half}}},
                   {}, std::move(w)),
      start, goal};
}

std::vector<size_t> ParseList(const std::string& s) {
  std::vector<size_t> out;
  for (size_t p = 0; p <= s.size();) {
    const size_t c = std::min(s.find(',', p), s.size());
    out.push_back(static_cast<size_t>(std::atoll(s.substr(p, c - p).c_str())));
    p = c + 1;
  }
  return out;
}

}  // namespace
}  // namespace parapath

int main(int argc, char** argv) {
  using namespace parapath;
  std::vector<size_t> edges = {96, 316, 996, 3158, 9996, 31619, 99996};
  std::vector<size_t> slices = {90, 360, 1440, 5760, 36000};
  double min_seconds = 0.5;  // Repeat until this much CPU time (1 to 5 times).
  for (int i = 1; i + 1 < argc; i += 2) {
    const std::string f = argv[i];
    if (f == "--edges") {
      edges = ParseList(argv[i + 1]);
    } else if (f == "--slices") {
      slices = ParseList(argv[i + 1]);
    } else if (f == "--min-seconds") {
      min_seconds = std::atof(argv[i + 1]);
    } else {
      std::fprintf(stderr, "unknown flag %s\n", f.c_str());
      return 2;
    }
  }
  std::printf("edges,slices,edge_slices,seconds,cpu_seconds,wall_seconds,repeats\n");
  const CpsMapper mapper(nullptr);  // One thread: the caller's.
  for (const size_t e : edges) {
    const Synthetic s = MakeScene(e - 4);
    const QueryFrame frame = QueryFrame::Create(s.start, s.goal, s.scene.workspace());
    for (const size_t n : slices) {
      CpsMapperOptions options;
      options.theta_slices = static_cast<uint32_t>(n);
      std::vector<double> user;
      std::vector<double> cpu;
      std::vector<double> wall;
      double total = 0.0;
      while (cpu.empty() || (total < min_seconds && cpu.size() < 5)) {
        const double u0 = ThreadUserSeconds();
        const double c0 = ThreadCpuSeconds();
        const auto t0 = std::chrono::steady_clock::now();
        absl::StatusOr<Cps> cps = mapper.Map(s.scene.edges(), frame, options);
        wall.push_back(
            std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
        cpu.push_back(ThreadCpuSeconds() - c0);
        user.push_back(ThreadUserSeconds() - u0);
        total += cpu.back();
        if (!cps.ok()) {
          std::fprintf(stderr, "%s\n", std::string(cps.status().message()).c_str());
          return 1;
        }
      }
      std::printf("%zu,%zu,%zu,%.6g,%.6g,%.6g,%zu\n", s.scene.num_edges(), n,
                  s.scene.num_edges() * n, Median(user), Median(cpu), Median(wall),
                  cpu.size());
      std::fflush(stdout);
    }
  }
  return 0;
}
