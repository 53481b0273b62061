// Chain planning time per query, on big synthetic scenes (tests/big_scenes.h)
// and on the OMPL worlds (../shared/scenes/ompl, skipped when absent).
// Prints one line per query and a summary per scene; optionally a CSV. It
// asserts nothing (a program that prints numbers).
//
//   chain_timing [--scenes warehouse,blobs,ompl] [--queries N] [--radius R]
//                [--csv FILE] [--threads T] [--warehouse K] [--blobs K]
//
// warehouse_KxK: big_scenes::Warehouse(K, K) (about 4 K^2 edges, default
// K = 100); blobs_KxK: big_scenes::Blobs(K) (about 40 K^2 edges, default 32).
//
// Each query runs Plan() once with allow_chain (SHORTEST on the full CPS,
// then the chain when no single parabola fits) on a pool of T threads
// (default 1). The scene's navigation mesh is built first, as a stored scene
// has it, and its build time is printed on its own. Columns: the whole Plan's wall time,
// stats.chain_seconds (the chain alone), the status, the chain's length,
// stats.route_lower_bound and the number of legs.

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <memory>
#include <string>
#include <vector>

#include "core/planner.h"
#include "core/thread_pool.h"
#include "tests/big_scenes.h"
#include "tests/ompl_world.h"

namespace parapath {
namespace {

struct Row {
  std::string scene;
  int query;
  size_t edges;
  std::string status;
  double plan_ms;
  double chain_ms;
  double length;
  double bound;
  size_t legs;
};

double Median(std::vector<double> v) {
  if (v.empty()) return std::nan("");
  std::sort(v.begin(), v.end());
  const size_t n = v.size();
  return n % 2 == 1 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

double Quantile(std::vector<double> v, double q) {
  if (v.empty()) return std::nan("");
  std::sort(v.begin(), v.end());
  const size_t k = std::min(v.size() - 1, static_cast<size_t>(q * (v.size() - 1) + 0.5));
  return v[k];
}

const char* StatusName(PlanStatus s) {
  switch (s) {
    case PlanStatus::kFound:
      return "FOUND";
    case PlanStatus::kFoundChain:
      return "FOUND_CHAIN";
    case PlanStatus::kNoParabolicPath:
      return "NO_PARABOLIC_PATH";
  }
  return "?";
}

void RunScene(const std::string& name, const Scene& scene,
              const std::vector<big_scenes::Query>& queries, double radius,
              ThreadPool* pool, std::vector<Row>* rows) {
#if __has_include("core/nav_mesh.h")
  // A stored scene keeps its navigation mesh (the server builds it when the
  // scene is stored); build it before timing the queries. (The same program
  // builds against older trees without one, for before/after figures.)
  const auto m0 = std::chrono::steady_clock::now();
  const NavMesh& mesh = scene.nav_mesh();
  std::printf(
      "%-20s %zu edges: navigation mesh %zu triangles, built in %.1f ms; scene %zu "
      "bytes (%.1f per edge)\n",
      name.c_str(), scene.num_edges(), mesh.num_triangles(),
      1e3 * std::chrono::duration<double>(std::chrono::steady_clock::now() - m0).count(),
      scene.ByteSize(),
      static_cast<double>(scene.ByteSize()) / static_cast<double>(scene.num_edges()));
#endif
  PlanOptions options;
  options.allow_chain = true;
  options.robot_radius = radius;
  std::vector<double> plan_ms;
  std::vector<double> chain_ms;
  int chains = 0;
  int failed = 0;
  for (size_t i = 0; i < queries.size(); ++i) {
    const auto t0 = std::chrono::steady_clock::now();
    absl::StatusOr<PlanResult> r =
        Plan(scene, queries[i].start, queries[i].goal, options, pool);
    const double ms =
        1e3 *
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    Row row{name, static_cast<int>(i), scene.num_edges(), "", ms, 0.0, 0.0, 0.0, 0};
    if (!r.ok()) {
      row.status = std::string(absl::StatusCodeToString(r.status().code()));
      ++failed;
    } else {
      row.status = StatusName(r->status);
      row.chain_ms = 1e3 * r->stats.chain_seconds;
      row.bound = r->stats.route_lower_bound;
      if (r->path.has_value()) {
        row.length = r->path->length;
        row.legs = r->path->segments.size();
      }
      if (r->status == PlanStatus::kFoundChain) {
        ++chains;
        chain_ms.push_back(row.chain_ms);
      }
    }
    plan_ms.push_back(ms);
    std::printf(
        "%-20s %3d %8zu %-18s plan %10.3f ms  chain %10.3f ms  length %9.3f  "
        "bound %9.3f  legs %3zu\n",
        name.c_str(), row.query, row.edges, row.status.c_str(), row.plan_ms, row.chain_ms,
        row.length, row.bound, row.legs);
    std::fflush(stdout);
    rows->push_back(row);
  }
  std::printf(
      "%-20s summary: %zu queries, %d chains, %d errors; plan p50 %.3f ms p90 "
      "%.3f ms max %.3f ms; chain p50 %.3f ms p90 %.3f ms max %.3f ms\n\n",
      name.c_str(), queries.size(), chains, failed, Median(plan_ms),
      Quantile(plan_ms, 0.9), Quantile(plan_ms, 1.0), Median(chain_ms),
      Quantile(chain_ms, 0.9), Quantile(chain_ms, 1.0));
}

int Main(int argc, char** argv) {
  std::string scenes = "warehouse,blobs,ompl";
  int num_queries = 10;
  double radius = 0.0;
  std::string csv;
  int threads = 1;
  int warehouse = 100;
  int blobs = 32;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto next = [&]() -> std::string {
      if (i + 1 >= argc) {
        std::fprintf(stderr, "%s needs a value\n", a.c_str());
        std::exit(2);
      }
      return argv[++i];
    };
    if (a == "--scenes") {
      scenes = next();
    } else if (a == "--queries") {
      num_queries = std::atoi(next().c_str());
    } else if (a == "--radius") {
      radius = std::atof(next().c_str());
    } else if (a == "--csv") {
      csv = next();
    } else if (a == "--threads") {
      threads = std::atoi(next().c_str());
    } else if (a == "--warehouse") {
      warehouse = std::atoi(next().c_str());
    } else if (a == "--blobs") {
      blobs = std::atoi(next().c_str());
    } else {
      std::fprintf(stderr,
                   "usage: chain_timing [--scenes warehouse,blobs,ompl] [--queries N] "
                   "[--radius R] [--csv FILE] [--threads T] [--warehouse K] "
                   "[--blobs K]\n");
      return 2;
    }
  }
  ThreadPool pool(std::max(1, threads));
  std::vector<Row> rows;
  auto wanted = [&](const char* s) { return scenes.find(s) != std::string::npos; };
  if (wanted("warehouse")) {
    const Scene scene = big_scenes::Warehouse(warehouse, warehouse, 7);
    RunScene("warehouse_" + std::to_string(warehouse) + "x" + std::to_string(warehouse),
             scene, big_scenes::RandomQueries(scene, num_queries, 11, warehouse, radius),
             radius, &pool, &rows);
  }
  if (wanted("blobs")) {
    const Scene scene = big_scenes::Blobs(blobs, 5);
    RunScene("blobs_" + std::to_string(blobs) + "x" + std::to_string(blobs), scene,
             big_scenes::RandomQueries(scene, num_queries, 13, 0.3 * blobs, radius),
             radius, &pool, &rows);
  }
  if (wanted("ompl")) {
    for (const char* world : worlds::kOmplWorlds) {
      absl::StatusOr<worlds::OmplWorld> w = worlds::LoadOmplWorld(world);
      if (!w.ok()) {
        std::printf("skipping %s: %s\n", world,
                    std::string(w.status().message()).c_str());
        continue;
      }
      std::vector<big_scenes::Query> q{{w->own.start, w->own.goal}};
      for (const Endpoints& e : w->queries) q.push_back({e.start, e.goal});
      RunScene(world, w->scene, q, radius, &pool, &rows);
    }
  }
  if (!csv.empty()) {
    FILE* f = std::fopen(csv.c_str(), "w");
    if (f == nullptr) {
      std::perror(csv.c_str());
      return 1;
    }
    std::fprintf(f, "scene,query,edges,status,plan_ms,chain_ms,length,bound,legs\n");
    for (const Row& r : rows) {
      std::fprintf(f, "%s,%d,%zu,%s,%.6f,%.6f,%.9g,%.9g,%zu\n", r.scene.c_str(), r.query,
                   r.edges, r.status.c_str(), r.plan_ms, r.chain_ms, r.length, r.bound,
                   r.legs);
    }
    std::fclose(f);
  }
  return 0;
}

}  // namespace
}  // namespace parapath

int main(int argc, char** argv) { return parapath::Main(argc, argv); }
