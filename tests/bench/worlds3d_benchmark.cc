// ompl3d_worlds: 3D planning by phi-plane slicing on every shared 3D world
// (../shared/scenes/ompl3d): for each world, its own request and its 30
// random query pairs at the default resolution (36 phi-slices x 360
// theta-slices, SHORTEST), it prints the FOUND count, checks every FOUND path
// again with the independent brute-force reference (tests/reference/
// brute_force3d.h: a 4096-chord polyline against every triangle, and the
// sampled clearance against the reported one), and prints the mapping time
// per query (cutting + mapping, wall clock) and the BVH's culling. SHORTEST
// runs mapped lazily (the planner's default, core/lazy_shortest3.h) and on the
// full CPS (PlanOptions3::full_cps: every plane cut and mapped whole, the
// reference and the cost before the lazy mapping); the answers must agree
// (status, plane, theta, rho and length bit for bit: the program fails
// otherwise), and the whole plan's wall time of each (median over the
// queries, each the best of --repeats runs) is printed.
//
//   build/tests/ompl3d_worlds [--threads N] [--phi-slices M] [--theta-slices N]
//                             [--dir DIR] [--repeats R] [--worlds A,B]
// (--threads 0: no pool; the CPU times are then those of whole plans.)
//
// Exits 1 when a FOUND path fails the independent check; prints numbers and
// asserts no time.

#include <algorithm>
#include <bit>
#include <chrono>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <ctime>
#include <filesystem>
#include <string>
#include <vector>

#include "core/planner3.h"
#include "core/scene3.h"
#include "core/thread_pool.h"
#include "proto/convert3.h"
#include "proto/json.h"
#include "tests/reference/brute_force3d.h"

namespace {

using parapath::Point3;

Point3 P(const parapath::v1::Point3& p) { return {p.x(), p.y(), p.z()}; }

double ThreadCpuMs() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return 1e3 * static_cast<double>(ts.tv_sec) + 1e-6 * static_cast<double>(ts.tv_nsec);
}

// True when `name` is one of the comma-separated names of `list`.
bool WorldListed(const std::string& list, const char* name) {
  size_t begin = 0;
  while (begin <= list.size()) {
    const size_t end = std::min(list.find(',', begin), list.size());
    if (list.compare(begin, end - begin, name) == 0) return true;
    begin = end + 1;
  }
  return false;
}

}  // namespace

int main(int argc, char** argv) {
  int threads = 2;
  int repeats = 3;
  std::string only;
  uint32_t phi = parapath::kDefaultPhiSlices;
  uint32_t theta = 360;
  std::string dir = std::string(PARAPATH_SHARED_SCENES) + "/ompl3d";
  for (int i = 1; i + 1 < argc; i += 2) {
    if (std::strcmp(argv[i], "--threads") == 0) threads = std::atoi(argv[i + 1]);
    if (std::strcmp(argv[i], "--phi-slices") == 0) phi = std::atoi(argv[i + 1]);
    if (std::strcmp(argv[i], "--theta-slices") == 0) theta = std::atoi(argv[i + 1]);
    if (std::strcmp(argv[i], "--dir") == 0) dir = argv[i + 1];
    if (std::strcmp(argv[i], "--repeats") == 0)
      repeats = std::max(1, std::atoi(argv[i + 1]));
    if (std::strcmp(argv[i], "--worlds") == 0) only = argv[i + 1];
  }
  if (!std::filesystem::is_directory(dir)) {
    std::printf("ompl3d_worlds: %s is absent; nothing to do\n", dir.c_str());
    return 0;
  }
  // --threads 0: no pool, everything on the calling thread (its CPU time is
  // then the whole plan's).
  parapath::ThreadPool pool_storage(std::max(1, threads));
  parapath::ThreadPool* const pool = threads > 0 ? &pool_storage : nullptr;
  std::printf("threads %d, phi_slices %u, theta_slices %u, objective SHORTEST\n", threads,
              phi, theta);
  std::printf("%-10s %9s %8s %7s %8s %9s %9s %9s %9s %9s %11s %10s\n", "world",
              "triangles", "prep_ms", "queries", "found", "verified", "map_ms", "map_ms",
              "map_ms", "cpu_ms", "visited/pl", "cut/plane");
  std::printf("%-10s %9s %8s %7s %8s %9s %9s %9s %9s %9s %11s %10s\n", "", "", "", "", "",
              "", "mean", "median", "max", "mean", "", "");
  bool all_verified = true;
  std::vector<double> all_lazy_ms;
  std::vector<double> all_full_ms;
  int mismatches = 0;
  for (const char* world :
       {"Easy", "cubicles", "Home", "Abstract", "alpha_1.0", "bugtrap", "Apartment"}) {
    if (!only.empty() && !WorldListed(only, world)) continue;
    parapath::v1::Scene3 scene_proto;
    parapath::v1::QuerySet3 queries;
    parapath::v1::PlanPath3Request own;
    if (!parapath::ReadJsonFile(dir + "/" + world + ".scene.json", &scene_proto).ok() ||
        !parapath::ReadJsonFile(dir + "/" + world + ".queries.json", &queries).ok() ||
        !parapath::ReadJsonFile(dir + "/" + world + ".request.json", &own).ok()) {
      std::printf("%-10s cannot read its files\n", world);
      all_verified = false;
      continue;
    }
    const auto t0 = std::chrono::steady_clock::now();
    absl::StatusOr<parapath::Scene3> scene = parapath::Scene3FromProto(scene_proto);
    const double prep_ms =
        1e3 *
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    if (!scene.ok()) {
      std::printf("%-10s %s\n", world, std::string(scene.status().message()).c_str());
      all_verified = false;
      continue;
    }
    parapath::reference::World3 ref;
    ref.box_center = scene->workspace().center;
    ref.box_axis = scene->workspace().axis;
    ref.box_half = scene->workspace().half;
    for (const parapath::v1::Mesh3& m : scene_proto.meshes()) {
      for (int i = 0; i + 2 < m.triangles_size(); i += 3) {
        ref.triangles.push_back({P(m.vertices(static_cast<int>(m.triangles(i)))),
                                 P(m.vertices(static_cast<int>(m.triangles(i + 1)))),
                                 P(m.vertices(static_cast<int>(m.triangles(i + 2))))});
      }
    }
    std::vector<std::pair<Point3, Point3>> pairs;
    for (const auto& q : queries.queries()) pairs.push_back({P(q.start()), P(q.goal())});
    int found = 0;
    int verified = 0;
    bool own_found = false;
    std::vector<double> map_ms;
    std::vector<double> cpu_ms;  // Process CPU time of the whole plan, all threads.
    double visited = 0.0;
    double cut = 0.0;
    parapath::PlanOptions3 options;
    options.phi_slices = phi;
    options.theta_slices = theta;
    // The world's own request first (reported separately), then the queries.
    pairs.insert(pairs.begin(), {P(own.start()), P(own.goal())});
    uint64_t answers = 0xcbf29ce484222325ull;  // FNV-1a over the FOUND answers.
    std::vector<double> lazy_ms;
    std::vector<double> full_ms;
    std::vector<double> lazy_cpu_ms;  // The calling thread's CPU time.
    std::vector<double> full_cpu_ms;
    for (size_t i = 0; i < pairs.size(); ++i) {
      // The whole plan, lazily and on the full CPS, alternating; the best of
      // the repeats.
      parapath::PlanOptions3 full_options = options;
      full_options.full_cps = true;
      double best_lazy = 1e300;
      double best_full = 1e300;
      double best_lazy_cpu = 1e300;
      double best_full_cpu = 1e300;
      absl::StatusOr<parapath::Plan3Result> full = absl::UnknownError("not run");
      for (int k = 0; k < repeats; ++k) {
        auto t1 = std::chrono::steady_clock::now();
        double c1 = ThreadCpuMs();
        absl::StatusOr<parapath::Plan3Result> lazy =
            parapath::Plan3(*scene, pairs[i].first, pairs[i].second, options, pool);
        best_lazy = std::min(best_lazy, 1e3 * std::chrono::duration<double>(
                                                  std::chrono::steady_clock::now() - t1)
                                                  .count());
        best_lazy_cpu = std::min(best_lazy_cpu, ThreadCpuMs() - c1);
        t1 = std::chrono::steady_clock::now();
        c1 = ThreadCpuMs();
        full =
            parapath::Plan3(*scene, pairs[i].first, pairs[i].second, full_options, pool);
        best_full = std::min(best_full, 1e3 * std::chrono::duration<double>(
                                                  std::chrono::steady_clock::now() - t1)
                                                  .count());
        best_full_cpu = std::min(best_full_cpu, ThreadCpuMs() - c1);
        const bool same =
            lazy.ok() == full.ok() &&
            (!lazy.ok() || (lazy->status == full->status &&
                            lazy->path.has_value() == full->path.has_value() &&
                            (!lazy->path.has_value() ||
                             (lazy->path->phi_index == full->path->phi_index &&
                              lazy->path->theta == full->path->theta &&
                              lazy->path->rho == full->path->rho &&
                              lazy->path->length == full->path->length &&
                              lazy->path->clearance == full->path->clearance))));
        if (!same && k == 0) {
          std::printf("%-10s query %zu: lazy and full SHORTEST DISAGREE\n", world, i);
          ++mismatches;
        }
      }
      if (i > 0) {
        lazy_ms.push_back(best_lazy);
        full_ms.push_back(best_full);
        lazy_cpu_ms.push_back(best_lazy_cpu);
        full_cpu_ms.push_back(best_full_cpu);
      }
      const std::clock_t c0 = std::clock();
      absl::StatusOr<parapath::Plan3Result> r =
          parapath::Plan3(*scene, pairs[i].first, pairs[i].second, options, pool);
      const double cpu = 1e3 * static_cast<double>(std::clock() - c0) / CLOCKS_PER_SEC;
      if (!r.ok()) {
        std::printf("%-10s query %zu: %s\n", world, i,
                    std::string(r.status().message()).c_str());
        continue;
      }
      if (i > 0) map_ms.push_back(1e3 * r->stats.map_seconds);
      if (i > 0) cpu_ms.push_back(cpu);
      visited += static_cast<double>(r->stats.triangles_visited) / phi;
      cut += static_cast<double>(r->stats.triangles_cut) / phi;
      if (r->status != parapath::PlanStatus3::kFound) continue;
      // The answer's bits, folded into one number to compare builds with.
      for (const double v :
           {r->path->theta, r->path->rho, r->path->length, r->path->clearance,
            r->path->control.x, r->path->control.y, r->path->control.z}) {
        answers = (answers ^ std::bit_cast<uint64_t>(v)) * 0x100000001b3ull;
      }
      answers = (answers ^ r->path->phi_index) * 0x100000001b3ull;
      const parapath::PlannedPath3& p = *r->path;
      const bool free =
          !parapath::reference::RefTouches(ref, {p.start, p.control, p.goal}, 4096);
      const double sampled = parapath::reference::RefSampledClearance(
          ref, {p.start, p.control, p.goal}, 400);
      const bool ok = free && p.clearance > 0.0 && p.clearance <= sampled + 1e-9;
      if (!ok) {
        std::printf(
            "%-10s query %zu: FOUND path FAILS the reference (touches %d, clearance "
            "%.6g, sampled %.6g)\n",
            world, i, !free, p.clearance, sampled);
        all_verified = false;
      }
      if (i == 0) {
        own_found = ok;
      } else {
        ++found;
        verified += ok;
      }
    }
    std::sort(map_ms.begin(), map_ms.end());
    double cpu_mean = 0.0;
    for (double m : cpu_ms) cpu_mean += m;
    cpu_mean /= std::max<size_t>(1, cpu_ms.size());
    double mean = 0.0;
    for (double m : map_ms) mean += m;
    mean /= std::max<size_t>(1, map_ms.size());
    std::printf(
        "%-10s %9zu %8.1f %7zu %8d %9d %9.1f %9.1f %9.1f %9.1f %11.0f %10.0f   own "
        "request: %s\n",
        world, scene->num_triangles(), prep_ms, map_ms.size(), found, verified, mean,
        map_ms.empty() ? 0.0 : map_ms[map_ms.size() / 2],
        map_ms.empty() ? 0.0 : map_ms.back(), cpu_mean, visited / pairs.size(),
        cut / pairs.size(), own_found ? "FOUND" : "NO_PARABOLIC_PATH");
    std::printf(
        "%-10s answers (FNV-1a of every FOUND path's phi, theta, rho, length, "
        "clearance and control point bits): %016llx\n",
        world, static_cast<unsigned long long>(answers));
    if (!lazy_ms.empty()) {
      auto median = [](std::vector<double> v) {
        std::sort(v.begin(), v.end());
        const size_t n = v.size();
        return n % 2 == 1 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
      };
      std::printf(
          "%-10s whole plan, median over %zu queries (best of %d): lazy SHORTEST %.2f ms "
          "wall, %.2f ms CPU of the calling thread; full CPS %.2f ms wall, %.2f ms CPU "
          "(full / lazy: wall %.1f, CPU %.1f)\n",
          world, lazy_ms.size(), repeats, median(lazy_ms), median(lazy_cpu_ms),
          median(full_ms), median(full_cpu_ms), median(full_ms) / median(lazy_ms),
          median(full_cpu_ms) / median(lazy_cpu_ms));
    }
    all_lazy_ms.insert(all_lazy_ms.end(), lazy_ms.begin(), lazy_ms.end());
    all_full_ms.insert(all_full_ms.end(), full_ms.begin(), full_ms.end());
    std::fflush(stdout);
  }
  std::printf("lazy SHORTEST = SHORTEST on the full CPS: %d mismatches\n", mismatches);
  return all_verified && mismatches == 0 ? 0 : 1;
}
