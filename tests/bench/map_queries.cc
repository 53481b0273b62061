// map_queries: plans the shared maps' random queries (../shared/maps:
// NAME.yaml, its image and NAME.queries.json) as `parapath plan --map` does,
// in-process: the map is read and imported once (client/cli/map_commands.h,
// the embedded map backend), then every query is planned by the scene id
// with SHORTEST and allow_chain. Every returned path is checked against the
// raw cells by the independent checker (tests/reference/grid_path_check.h:
// its own YAML and PGM reader, transform and cell rule).
//
//   build/tests/map_queries [--dir DIR] [--map NAME]... [--max-queries N]
//                           [--threads N] [--slices N] [--simplify TOL]
//                           [--no-chain] [--require-answers]
//
// Prints, per query: status, plan time, length against the 8-connected grid
// path (grid8_length) and whether the path touches a non-free cell; per map:
// import time, cells, polygons, edges, FOUND / FOUND_CHAIN / no path counts,
// the connected queries left unanswered, p50 / p90 plan time, the median
// length ratio and the touching count.
//
// Exit code: 1 when any path touches a non-free cell (or a map cannot be
// read), 1 with --require-answers when a connected query has no path, 77
// when the maps are absent (nothing to do). Nothing here asserts a time.

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "client/cli/map_backend.h"
#include "client/cli/map_commands.h"
#include "google/protobuf/struct.pb.h"
#include "parapath/v1/plan.pb.h"
#include "proto/json.h"
#include "tests/reference/grid_path_check.h"

namespace {

using Clock = std::chrono::steady_clock;
using parapath::reference::Leg;

double Percentile(std::vector<double> v, double q) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  const size_t i = std::min(v.size() - 1, static_cast<size_t>(q * (v.size() - 1) + 0.5));
  return v[i];
}

double Field(const google::protobuf::Struct& s, const char* name) {
  auto it = s.fields().find(name);
  return it == s.fields().end() ? 0.0 : it->second.number_value();
}

parapath::v1::Point2 PointOf(const google::protobuf::Value& v) {
  parapath::v1::Point2 p;
  p.set_x(Field(v.struct_value(), "x"));
  p.set_y(Field(v.struct_value(), "y"));
  return p;
}

std::vector<Leg> LegsOf(const parapath::v1::Path& path) {
  std::vector<Leg> legs;
  if (path.segments_size() == 0) {
    legs.push_back({path.start().x(), path.start().y(), path.control().x(),
                    path.control().y(), path.goal().x(), path.goal().y()});
  }
  for (const parapath::v1::PathSegment& s : path.segments()) {
    legs.push_back({s.start().x(), s.start().y(), s.control().x(), s.control().y(),
                    s.goal().x(), s.goal().y()});
  }
  return legs;
}

struct Options {
  std::string dir = std::string(PARAPATH_SHARED_MAPS);
  std::vector<std::string> maps;
  int max_queries = 1 << 30;
  int threads = 2;
  uint32_t slices = 0;
  double simplify = 0.0;
  bool chain = true;
  bool require_answers = false;
};

// Returns the number of problems (touching paths, unanswered connected
// queries when required, unreadable files).
int RunMap(const Options& options, const std::string& name) {
  namespace v1 = parapath::v1;
  const std::string yaml = options.dir + "/" + name + ".yaml";
  parapath::reference::RawGrid raw;
  std::string error;
  if (!parapath::reference::ReadRawMap(yaml, &raw, &error)) {
    std::printf("%s: the independent reader failed: %s\n", name.c_str(), error.c_str());
    return 1;
  }
  google::protobuf::Struct queries;
  if (absl::Status s =
          parapath::ReadJsonFile(options.dir + "/" + name + ".queries.json", &queries);
      !s.ok()) {
    std::printf("%s: %s\n", name.c_str(), std::string(s.message()).c_str());
    return 1;
  }
  v1::MapImportOptions map_options;
  map_options.set_simplify_tolerance(options.simplify);
  const Clock::time_point read_start = Clock::now();
  absl::StatusOr<v1::ImportMapRequest> request =
      parapath::cli::ReadMapRequest(yaml, map_options);
  if (!request.ok()) {
    std::printf("%s: %s\n", name.c_str(),
                std::string(request.status().message()).c_str());
    return 1;
  }
  const double read_seconds =
      std::chrono::duration<double>(Clock::now() - read_start).count();
  std::unique_ptr<parapath::cli::MapBackend> backend =
      parapath::cli::MakeEmbeddedMapBackend(options.threads);
  absl::StatusOr<v1::ImportMapResponse> imported = backend->ImportMap(*request);
  if (!imported.ok()) {
    std::printf("%s: %s\n", name.c_str(),
                std::string(imported.status().message()).c_str());
    return 1;
  }
  const v1::ImportMapStats& st = imported->stats();
  std::printf(
      "\n%s: %u x %u cells (%llu), %llu blocked; %u polygons, %u holes, %u corner joins; "
      "edges %llu (exact %llu), free area lost %.4g; read %.3f s, import (decode + "
      "polygons) %.3f s\n",
      name.c_str(), st.width(), st.height(), static_cast<unsigned long long>(st.cells()),
      static_cast<unsigned long long>(st.blocked_cells()), st.obstacles(), st.holes(),
      st.corner_joins(), static_cast<unsigned long long>(st.edges()),
      static_cast<unsigned long long>(st.edges_exact()), st.free_area_lost(),
      read_seconds, st.seconds());
  std::printf("%5s %9s %-17s %10s %9s %9s %7s %8s %9s\n", "query", "connected", "status",
              "seconds", "length", "grid8", "ratio", "touches", "gap_cells");

  const google::protobuf::ListValue& list = queries.fields().at("queries").list_value();
  int found = 0, chain = 0, none = 0, refused = 0, touching = 0, unanswered = 0;
  std::vector<int> unanswered_ids;
  std::vector<double> seconds;
  std::vector<double> ratios;
  const int n = std::min(list.values_size(), options.max_queries);
  for (int i = 0; i < n; ++i) {
    const google::protobuf::Struct& q = list.values(i).struct_value();
    const bool connected = q.fields().at("connected").bool_value();
    v1::PlanPathRequest plan;
    plan.set_scene_id(imported->scene_id());
    *plan.mutable_start() = PointOf(q.fields().at("start"));
    *plan.mutable_goal() = PointOf(q.fields().at("goal"));
    plan.mutable_options()->set_allow_chain(options.chain);
    plan.mutable_options()->set_theta_slices(options.slices);
    const Clock::time_point start = Clock::now();
    absl::StatusOr<v1::PlanPathResponse> response = backend->Plan(plan);
    const double s = std::chrono::duration<double>(Clock::now() - start).count();
    seconds.push_back(s);
    const double grid8 = Field(q, "grid8_length");
    if (!response.ok()) {
      ++refused;
      if (connected) {
        ++unanswered;
        unanswered_ids.push_back(i);
      }
      std::printf("%5d %9s %-17s %10.4f  %s\n", i, connected ? "yes" : "no", "refused", s,
                  std::string(response.status().message()).c_str());
      continue;
    }
    const std::string status = v1::PlanStatus_Name(response->status());
    if (response->status() != v1::PLAN_STATUS_FOUND &&
        response->status() != v1::PLAN_STATUS_FOUND_CHAIN) {
      ++none;
      if (connected) {
        ++unanswered;
        unanswered_ids.push_back(i);
      }
      std::printf("%5d %9s %-17s %10.4f\n", i, connected ? "yes" : "no", status.c_str(),
                  s);
      continue;
    }
    ++(response->status() == v1::PLAN_STATUS_FOUND ? found : chain);
    const parapath::reference::GridPathReport report =
        parapath::reference::CheckGridPath(raw, LegsOf(response->path()));
    if (report.touches) ++touching;
    const double length = response->path().length();
    const double ratio = grid8 > 0 ? length / grid8 : 0.0;
    if (grid8 > 0) ratios.push_back(ratio);
    // The gap to the nearest non-free cell, looked for within 2 cells.
    const double gap = report.min_distance / raw.resolution;
    const std::string gap_text = std::isfinite(gap) ? std::to_string(gap) : ">2";
    std::printf("%5d %9s %-17s %10.4f %9.3f %9.3f %7.3f %8s %9.9s\n", i,
                connected ? "yes" : "no", status.c_str(), s, length, grid8, ratio,
                report.touches ? "YES" : "no", gap_text.c_str());
    if (report.touches) {
      std::printf("      touches cell (row %lld, col %lld) at (%.9g, %.9g)\n",
                  static_cast<long long>(report.touch_row),
                  static_cast<long long>(report.touch_col), report.touch_x,
                  report.touch_y);
    }
  }
  std::string ids;
  for (int id : unanswered_ids) ids += " " + std::to_string(id);
  std::printf(
      "%s summary: %d queries: FOUND %d, FOUND_CHAIN %d, no path %d, refused %d; "
      "connected but unanswered %d%s%s; plan seconds p50 %.4f p90 %.4f max %.4f; "
      "length / grid8 median %.3f; touching a non-free cell %d\n",
      name.c_str(), n, found, chain, none, refused, unanswered,
      unanswered_ids.empty() ? "" : " (queries",
      unanswered_ids.empty() ? "" : (ids + ")").c_str(), Percentile(seconds, 0.5),
      Percentile(seconds, 0.9), Percentile(seconds, 1.0), Percentile(ratios, 0.5),
      touching);
  return touching + (options.require_answers ? unanswered : 0);
}

}  // namespace

int main(int argc, char** argv) {
  Options options;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    const bool has_value = i + 1 < argc;
    if (a == "--dir" && has_value) {
      options.dir = argv[++i];
    } else if (a == "--map" && has_value) {
      options.maps.push_back(argv[++i]);
    } else if (a == "--max-queries" && has_value) {
      options.max_queries = std::atoi(argv[++i]);
    } else if (a == "--threads" && has_value) {
      options.threads = std::atoi(argv[++i]);
    } else if (a == "--slices" && has_value) {
      options.slices = static_cast<uint32_t>(std::atoi(argv[++i]));
    } else if (a == "--simplify" && has_value) {
      options.simplify = std::atof(argv[++i]);
    } else if (a == "--no-chain") {
      options.chain = false;
    } else if (a == "--require-answers") {
      options.require_answers = true;
    } else {
      std::fprintf(stderr, "map_queries: unknown argument %s\n", a.c_str());
      return 2;
    }
  }
  if (options.maps.empty()) options.maps = {"map_circular", "100by100_10"};
  if (!std::filesystem::is_directory(options.dir)) {
    std::printf("map_queries: %s is absent; skipped (the shared maps are not here)\n",
                options.dir.c_str());
    return 77;
  }
  std::printf(
      "threads %d, theta_slices %u, objective SHORTEST, allow_chain %s, simplify %g\n",
      options.threads, options.slices == 0 ? 360 : options.slices,
      options.chain ? "yes" : "no", options.simplify);
  int problems = 0;
  for (const std::string& name : options.maps) problems += RunMap(options, name);
  return problems == 0 ? 0 : 1;
}
