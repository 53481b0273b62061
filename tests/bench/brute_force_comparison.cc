// Geometry Mapping against the approach a user would try first: sample the
// CPS. One program run, the same scene, query and slices for both.
//
// The sampler, per theta-slice (docs/design.md section 1, in world coordinates):
// the curve R(s) = S + s L + 2 rho s (1 - s) d(theta) is drawn as a polyline of
// --chords chords, and a curve is blocked when a chord touches an edge of the
// scene (bounding-box rejection, then exact orientation tests; the first hit
// ends the test). rho is sampled on a grid of step 1 / --rho-grid, and every
// change between clear and blocked along the grid is refined by bisection
// until the bracket is narrower than --accuracy (1e-4 by default), so each
// end of a clear range it finds is within 1e-4 of where the sampler places it.
//
// The program then prints how well the sampler agrees with the kernel on those
// slices (the number of clear ranges per slice, and the largest end error when
// the numbers agree), both times per slice, and their ratio. A grid too coarse
// misses narrow ranges: the tuning is the coarsest grid at which the sampler
// finds the same number of clear ranges as the kernel on every slice, with
// every end within the accuracy (see docs/benchmarks.md).
//
// Run: build/tests/brute_force_comparison [--world NAME] [--query I]
//          [--slices N] [--every K] [--rho-grid G] [--chords M]
//          [--accuracy A] [--kernel-repeats R]

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <ctime>
#include <numbers>
#include <string>
#include <vector>

#include "core/cps_mapper.h"
#include "core/query_frame.h"
#include "core/slice_kernel.h"
#include "tests/ompl_world.h"

namespace parapath {
namespace {

using Clock = std::chrono::steady_clock;

double Seconds(Clock::duration d) { return std::chrono::duration<double>(d).count(); }

// CPU time of the calling thread (both sides run on it): on a shared machine
// steadier than wall time, which also counts waiting for a core.
double ThreadCpuSeconds() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

struct Flags {
  std::string world = "RandomPolygons";
  int query = 0;
  uint32_t slices = 360;
  uint32_t every = 10;  // Compare slices 0, K, 2K, ...
  int rho_grid = 256;
  int chords = 128;
  double accuracy = 1e-4;
  int kernel_repeats = 200;
};

double Orient(Point2 a, Point2 b, Point2 c) {
  return (b.x - a.x) * (c.y - a.y) - (b.y - a.y) * (c.x - a.x);
}

bool OnSegment(Point2 a, Point2 b, Point2 p) {
  return std::min(a.x, b.x) <= p.x && p.x <= std::max(a.x, b.x) &&
         std::min(a.y, b.y) <= p.y && p.y <= std::max(a.y, b.y);
}

// Closed segments p-q and a-b touch (shared points count).
bool Touch(Point2 p, Point2 q, Point2 a, Point2 b) {
  if (std::max(p.x, q.x) < std::min(a.x, b.x) ||
      std::max(a.x, b.x) < std::min(p.x, q.x) ||
      std::max(p.y, q.y) < std::min(a.y, b.y) ||
      std::max(a.y, b.y) < std::min(p.y, q.y)) {
    return false;
  }
  const double o1 = Orient(p, q, a);
  const double o2 = Orient(p, q, b);
  const double o3 = Orient(a, b, p);
  const double o4 = Orient(a, b, q);
  if (((o1 > 0 && o2 < 0) || (o1 < 0 && o2 > 0)) &&
      ((o3 > 0 && o4 < 0) || (o3 < 0 && o4 > 0))) {
    return true;
  }
  return (o1 == 0 && OnSegment(p, q, a)) || (o2 == 0 && OnSegment(p, q, b)) ||
         (o3 == 0 && OnSegment(a, b, p)) || (o4 == 0 && OnSegment(a, b, q));
}

class Sampler {
 public:
  Sampler(const Scene& scene, Point2 start, Point2 goal, const Flags& flags)
      : flags_(flags), start_(start), goal_(goal) {
    const EdgeArrays& e = scene.edges();
    for (size_t i = 0; i < e.num_edges(); ++i) edges_.push_back(e.edge(i));
    const Point2 c = 0.5 * (start + goal);
    for (const Point2& w : scene.workspace().points)
      r_star_ = std::max(r_star_, Norm(w - c));
  }

  // The clear rho-ranges of slice theta, as the sampler sees them.
  std::vector<Interval> ClearSet(double theta) const {
    const Point2 l = goal_ - start_;
    const double k = 2.0 * r_star_ / Norm(l);
    const Point2 d{k * (std::cos(theta) * l.x - std::sin(theta) * l.y),
                   k * (std::sin(theta) * l.x + std::cos(theta) * l.y)};
    auto blocked = [&](double rho) { return Blocked(l, d, rho); };
    const int g = flags_.rho_grid;
    std::vector<Interval> clear;
    bool prev = blocked(0.0);
    double run_start = 0.0;  // Start of the current clear run (when !prev).
    for (int i = 1; i <= g; ++i) {
      const double rho = static_cast<double>(i) / g;
      const bool now = blocked(rho);
      if (now != prev) {
        // Bisect the change between the grid points to the accuracy.
        double clear_side = now ? rho - 1.0 / g : rho;
        double blocked_side = now ? rho : rho - 1.0 / g;
        while (std::abs(blocked_side - clear_side) > flags_.accuracy) {
          const double mid = 0.5 * (clear_side + blocked_side);
          (blocked(mid) ? blocked_side : clear_side) = mid;
        }
        const double end = 0.5 * (clear_side + blocked_side);
        if (now) {
          clear.push_back({run_start, end});
        } else {
          run_start = end;
        }
      }
      prev = now;
    }
    if (!prev) clear.push_back({run_start, 1.0});
    return clear;
  }

 private:
  bool Blocked(Point2 l, Point2 d, double rho) const {
    const int m = flags_.chords;
    Point2 p = start_;
    for (int i = 1; i <= m; ++i) {
      const double s = static_cast<double>(i) / m;
      const Point2 q = start_ + s * l + (2.0 * rho * s * (1.0 - s)) * d;
      for (const Segment2& e : edges_) {
        if (Touch(p, q, e.a, e.b)) return true;
      }
      p = q;
    }
    return false;
  }

  Flags flags_;
  Point2 start_;
  Point2 goal_;
  double r_star_ = 0.0;
  std::vector<Segment2> edges_;
};

int Run(const Flags& flags) {
  absl::StatusOr<worlds::OmplWorld> world = worlds::LoadOmplWorld(flags.world);
  if (!world.ok()) {
    std::fprintf(stderr, "%s (the shared scenes are needed)\n",
                 std::string(world.status().message()).c_str());
    return 2;
  }
  if (flags.query >= static_cast<int>(world->queries.size())) {
    std::fprintf(stderr, "no query %d\n", flags.query);
    return 2;
  }
  // The query: one of the shared queries, or (-1) the world's own problem.
  const Endpoints query = flags.query >= 0 ? world->queries[flags.query] : world->own;
  const Scene& scene = world->scene;
  const QueryFrame frame = QueryFrame::Create(query.start, query.goal, scene.workspace());
  const SliceEdges edges =
      SliceEdges::Build(frame.ToFrame(scene.edges()), scene.edges().chains);
  std::vector<uint32_t> picked;
  for (uint32_t i = 0; i < flags.slices; i += flags.every) picked.push_back(i);

  // The kernel on the picked slices, repeated; median of the repeats.
  SliceScratch scratch;
  std::vector<IntervalSet> kernel_sets(picked.size());
  std::vector<double> kernel_times;
  for (int r = 0; r < flags.kernel_repeats; ++r) {
    const double t0 = ThreadCpuSeconds();
    for (size_t i = 0; i < picked.size(); ++i) {
      kernel_sets[i] = MapSlice(
          edges, SliceParams::ForIndex(picked[i], flags.slices, frame.k()), &scratch);
    }
    kernel_times.push_back((ThreadCpuSeconds() - t0) /
                           static_cast<double>(picked.size()));
  }
  std::nth_element(kernel_times.begin(), kernel_times.begin() + kernel_times.size() / 2,
                   kernel_times.end());
  const double kernel_per_slice = kernel_times[kernel_times.size() / 2];

  // The sampler on the same slices, once.
  const Sampler sampler(scene, query.start, query.goal, flags);
  int count_mismatches = 0;
  double max_end_error = 0.0;
  size_t kernel_ranges = 0;
  const double t0 = ThreadCpuSeconds();
  const auto w0 = Clock::now();
  std::vector<std::vector<Interval>> sampled(picked.size());
  for (size_t i = 0; i < picked.size(); ++i) {
    const double theta = 2.0 * std::numbers::pi * picked[i] / flags.slices;
    sampled[i] = sampler.ClearSet(theta);
  }
  const double sampler_per_slice =
      (ThreadCpuSeconds() - t0) / static_cast<double>(picked.size());
  const double sampler_wall_per_slice =
      Seconds(Clock::now() - w0) / static_cast<double>(picked.size());
  for (size_t i = 0; i < picked.size(); ++i) {
    // The kernel's clear sets are closures; drop its zero-length components
    // (single clear rho values), which no sampler can see.
    std::vector<Interval> k;
    for (const Interval& c : kernel_sets[i].intervals()) {
      if (c.hi - c.lo > flags.accuracy) k.push_back(c);
    }
    kernel_ranges += k.size();
    if (k.size() != sampled[i].size()) {
      ++count_mismatches;
      continue;
    }
    for (size_t j = 0; j < k.size(); ++j) {
      max_end_error = std::max({max_end_error, std::abs(k[j].lo - sampled[i][j].lo),
                                std::abs(k[j].hi - sampled[i][j].hi)});
    }
  }
  std::printf("world %s, query %d, %zu edges, slices %zu of N = %u (every %u)\n",
              flags.world.c_str(), flags.query, scene.num_edges(), picked.size(),
              flags.slices, flags.every);
  std::printf("sampler: rho grid 1/%d, bisection to %.0e, %d chords a curve\n",
              flags.rho_grid, flags.accuracy, flags.chords);
  std::printf("clear ranges (kernel, longer than the accuracy): %zu\n", kernel_ranges);
  std::printf("slices where the sampler finds another number of ranges: %d\n",
              count_mismatches);
  std::printf("largest end error where the numbers agree: %.3g\n", max_end_error);
  std::printf("kernel:  %.3f us per slice (thread CPU time, median of %d repeats)\n",
              kernel_per_slice * 1e6, flags.kernel_repeats);
  std::printf("sampler: %.3f ms per slice (thread CPU time; wall %.3f ms)\n",
              sampler_per_slice * 1e3, sampler_wall_per_slice * 1e3);
  std::printf("ratio sampler / kernel: %.0f\n", sampler_per_slice / kernel_per_slice);
  return 0;
}

}  // namespace
}  // namespace parapath

int main(int argc, char** argv) {
  parapath::Flags flags;
  for (int i = 1; i + 1 < argc; i += 2) {
    const std::string f = argv[i];
    const char* v = argv[i + 1];
    if (f == "--world") {
      flags.world = v;
    } else if (f == "--query") {
      flags.query = std::atoi(v);
    } else if (f == "--slices") {
      flags.slices = static_cast<uint32_t>(std::atoi(v));
    } else if (f == "--every") {
      flags.every = static_cast<uint32_t>(std::max(1, std::atoi(v)));
    } else if (f == "--rho-grid") {
      flags.rho_grid = std::max(1, std::atoi(v));
    } else if (f == "--chords") {
      flags.chords = std::max(1, std::atoi(v));
    } else if (f == "--accuracy") {
      flags.accuracy = std::atof(v);
    } else if (f == "--kernel-repeats") {
      flags.kernel_repeats = std::max(1, std::atoi(v));
    } else {
      std::fprintf(stderr, "unknown flag %s\n", f.c_str());
      return 2;
    }
  }
  return parapath::Run(flags);
}
