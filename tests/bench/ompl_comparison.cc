// Parapath against OMPL's RRT-Connect (libompl 1.5.2), the planner a user
// would pick instead, on OMPL's own planar worlds. One program run: for every
// query both planners get the same scene and endpoints.
//
// OMPL's side: a point robot in R^2 (RealVectorStateSpace over the workspace's
// bounding box); a state is valid when it lies strictly inside the workspace
// and on no wall; a motion is valid when the straight segment touches no edge
// of the scene (workspace boundary included), tested exactly with the same
// closed-segment predicate Parapath's own checks use (core/geometry.h). RRT-
// Connect with its default range, a 1 s limit per query (a time condition
// checked in the planner's loop, no polling thread), a fixed seed; its
// first path is measured as found, then again after
// og::PathSimplifier::simplifyMax (whose time is reported apart).
//
// Parapath's side: Plan (SHORTEST, N = 360) on one thread, each query timed
// --repeats times (median): SHORTEST as the planner runs it (mapped lazily,
// core/lazy_shortest.h), the time to compare with RRT-Connect's time to a
// first path; beside it, in the same repeats, SHORTEST on the full CPS
// (PlanOptions::full_cps: every slice mapped with every edge, the reference
// and the time before the lazy mapping) and FIRST_FOUND (core/first_found.h).
// The lazy and the full SHORTEST must give the same answer (status, theta,
// rho and length bit for bit): the program counts and prints mismatches and
// fails when there is one. FIRST_FOUND must be FOUND exactly when SHORTEST is
// (the program fails otherwise).
//
// Queries: the shared 40 random queries of each world plus the world's own
// problem, split by Parapath's answer into feasible (FOUND) and infeasible
// (NO_PARABOLIC_PATH). Per group: median time to the first path, success
// within 1 s, median path length (OMPL's over the queries it solved, and
// Parapath's over the same queries), and smoothness as the largest turning
// angle at a vertex of the path (a parabola has no vertex: 0).
//
// Run: build/tests/ompl_comparison [--worlds A,B] [--repeats R] [--time-limit S]
//                                  [--csv FILE] [--queries I,J] [--no-ompl]
// (--queries: only these query indices of each world, -1 for its own problem;
// --no-ompl: Parapath alone, e.g. under a profiler).

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <memory>
#include <numbers>
#include <string>
#include <vector>

#include "core/geometry.h"
#include "core/planner.h"
#include "core/thread_pool.h"
#include "ompl/base/MotionValidator.h"
#include "ompl/base/PlannerTerminationCondition.h"
#include "ompl/base/SpaceInformation.h"
#include "ompl/base/spaces/RealVectorStateSpace.h"
#include "ompl/geometric/PathSimplifier.h"
#include "ompl/geometric/SimpleSetup.h"
#include "ompl/geometric/planners/rrt/RRTConnect.h"
#include "ompl/util/Console.h"
#include "ompl/util/RandomNumbers.h"
#include "tests/ompl_world.h"

namespace parapath {
namespace {

namespace ob = ompl::base;
namespace og = ompl::geometric;
using Clock = std::chrono::steady_clock;

double Seconds(Clock::duration d) { return std::chrono::duration<double>(d).count(); }

// CPU time of the calling thread: both planners run on it, and on a shared
// machine it is steadier than wall time (which also counts waiting for a core).
double ThreadCpuSeconds() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

double Median(std::vector<double> v) {
  if (v.empty()) return std::nan("");
  std::sort(v.begin(), v.end());
  const size_t n = v.size();
  return n % 2 == 1 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

Point2 ToPoint(const ob::State* s) {
  const auto* r = s->as<ob::RealVectorStateSpace::StateType>();
  return {r->values[0], r->values[1]};
}

// Exact straight-motion check against every edge of the scene.
class WallMotionValidator : public ob::MotionValidator {
 public:
  WallMotionValidator(const ob::SpaceInformationPtr& si,
                      const std::vector<Segment2>* edges)
      : ob::MotionValidator(si), edges_(edges) {}

  bool checkMotion(const ob::State* s1, const ob::State* s2) const override {
    const Segment2 m{ToPoint(s1), ToPoint(s2)};
    for (const Segment2& e : *edges_) {
      if (SegmentsIntersect(m, e)) {
        ++invalid_;
        return false;
      }
    }
    ++valid_;
    return true;
  }

  bool checkMotion(const ob::State* s1, const ob::State* s2,
                   std::pair<ob::State*, double>& last_valid) const override {
    if (checkMotion(s1, s2)) return true;
    // Only RRT-Connect's callers of the two-argument form run here; for the
    // others report the start as the last valid state (conservative).
    if (last_valid.first != nullptr) si_->copyState(last_valid.first, s1);
    last_valid.second = 0.0;
    return false;
  }

 private:
  const std::vector<Segment2>* edges_;
};

struct PolylineStats {
  double length = 0.0;
  double max_turn_deg = 0.0;
};

PolylineStats Measure(const og::PathGeometric& path) {
  PolylineStats st;
  std::vector<Point2> p;
  for (size_t i = 0; i < path.getStateCount(); ++i)
    p.push_back(ToPoint(path.getState(i)));
  for (size_t i = 0; i + 1 < p.size(); ++i) st.length += Norm(p[i + 1] - p[i]);
  for (size_t i = 1; i + 1 < p.size(); ++i) {
    const Point2 a = p[i] - p[i - 1];
    const Point2 b = p[i + 1] - p[i];
    const double na = Norm(a);
    const double nb = Norm(b);
    if (na == 0.0 || nb == 0.0) continue;
    const double c = std::clamp(Dot(a, b) / (na * nb), -1.0, 1.0);
    st.max_turn_deg = std::max(st.max_turn_deg, std::acos(c) * 180.0 / std::numbers::pi);
  }
  return st;
}

struct QueryResult {
  std::string world;
  int index = 0;  // -1: the world's own problem.
  bool feasible = false;
  double parapath_s = 0.0;
  double parapath_cpu_s = 0.0;
  double parapath_length = 0.0;
  uint32_t parapath_slices_mapped = 0;  // Lazy SHORTEST: distinct slices mapped.
  double parapath_work = 0.0;           // Lazy SHORTEST's edge-slices / the full CPS's.
  // SHORTEST on the full CPS (the reference), timed in the same repeats.
  double full_s = 0.0;
  double full_cpu_s = 0.0;
  bool full_same = true;  // The lazy and the full answers agree.
  // FIRST_FOUND, timed in the same repeats.
  double first_s = 0.0;
  double first_cpu_s = 0.0;
  double first_length = 0.0;
  uint32_t first_slices_mapped = 0;
  uint32_t first_candidates = 0;  // Candidates verified in closed form.
  // Whether the straight segment S-T is free, and the thread CPU time of that
  // one O(edges) check (a what-if: see Summarise).
  bool straight_free = false;
  double straight_cpu_s = 0.0;
  bool ompl_solved = false;
  double ompl_s = 0.0;
  double ompl_cpu_s = 0.0;
  PolylineStats ompl_raw;
  double simplify_s = 0.0;
  PolylineStats ompl_simplified;
};

struct Flags {
  std::vector<std::string> worlds = {"BugTrap", "Maze", "RandomPolygons",
                                     "UniqueSolutionMaze"};
  int repeats = 5;
  double time_limit = 1.0;
  std::string csv;
  std::vector<int> queries;  // Empty: all.
  bool ompl = true;
};

void Summarise(const std::vector<QueryResult>& all, bool feasible) {
  std::vector<double> pp_cpu, om_cpu;
  std::vector<double> pp_t, om_t, om_len, pp_len_same, om_turn, simp_len, simp_turn,
      simp_t, ratio;
  std::vector<double> ff_t, ff_cpu, ff_ratio, ff_len_same, ff_len_all, pp_len_all,
      ff_slices, ff_candidates;
  std::vector<double> full_t, full_cpu, pp_slices, pp_work;
  int mismatches = 0;
  int n = 0;
  int solved = 0;
  for (const QueryResult& r : all) {
    if (r.feasible != feasible) continue;
    ++n;
    pp_t.push_back(r.parapath_s);
    // Time to the first path, or the limit when there was none.
    om_t.push_back(r.ompl_s);
    ratio.push_back(r.ompl_s / r.parapath_s);
    pp_cpu.push_back(r.parapath_cpu_s);
    om_cpu.push_back(r.ompl_cpu_s);
    ff_t.push_back(r.first_s);
    ff_cpu.push_back(r.first_cpu_s);
    ff_ratio.push_back(r.ompl_s / r.first_s);
    ff_slices.push_back(r.first_slices_mapped);
    ff_candidates.push_back(r.first_candidates);
    full_t.push_back(r.full_s);
    full_cpu.push_back(r.full_cpu_s);
    pp_slices.push_back(r.parapath_slices_mapped);
    pp_work.push_back(r.parapath_work);
    mismatches += r.full_same ? 0 : 1;
    if (feasible) {
      ff_len_all.push_back(r.first_length);
      pp_len_all.push_back(r.parapath_length);
    }
    if (!r.ompl_solved) continue;
    ++solved;
    om_len.push_back(r.ompl_raw.length);
    om_turn.push_back(r.ompl_raw.max_turn_deg);
    simp_len.push_back(r.ompl_simplified.length);
    simp_turn.push_back(r.ompl_simplified.max_turn_deg);
    simp_t.push_back(r.ompl_s + r.simplify_s);
    if (feasible) {
      pp_len_same.push_back(r.parapath_length);
      ff_len_same.push_back(r.first_length);
    }
  }
  std::printf("\n%s queries (%s): %d\n", feasible ? "feasible" : "infeasible",
              feasible ? "Parapath FOUND" : "Parapath NO_PARABOLIC_PATH", n);
  if (n == 0) return;
  std::printf(
      "  Parapath SHORTEST  median time %.1f us, answered %d / %d (lazy: median %.0f of "
      "360 slices mapped, median kernel work %.4f of the full CPS's)\n",
      Median(pp_t) * 1e6, n, n, Median(pp_slices), Median(pp_work));
  std::printf(
      "  Parapath SHORTEST on the full CPS (the reference; before the lazy mapping) "
      "median time %.1f us, thread CPU %.1f us: full / lazy %.1f; answers that differ "
      "from the lazy ones: %d of %d\n",
      Median(full_t) * 1e6, Median(full_cpu) * 1e6, Median(full_t) / Median(pp_t),
      mismatches, n);
  std::printf(
      "  OMPL RRT-Connect  median time to first path %.1f us (unsolved count as "
      "the limit), solved within the limit %d / %d\n",
      Median(om_t) * 1e6, solved, n);
  std::printf(
      "  ratio of medians OMPL / Parapath: %.1f; median of per-query ratios: %.1f\n",
      Median(om_t) / Median(pp_t), Median(ratio));
  std::printf("  thread CPU time, medians: Parapath %.1f us, OMPL %.1f us, ratio %.1f\n",
              Median(pp_cpu) * 1e6, Median(om_cpu) * 1e6,
              Median(om_cpu) / Median(pp_cpu));
  std::printf(
      "  Parapath FIRST_FOUND  median time %.1f us (medians: %.0f of 360 slices mapped, "
      "%.0f candidates verified); OMPL / FIRST_FOUND: ratio of medians %.2f, median "
      "of per-query ratios %.2f; thread CPU medians %.1f us, OMPL / FIRST_FOUND %.2f\n",
      Median(ff_t) * 1e6, Median(ff_slices), Median(ff_candidates),
      Median(om_t) / Median(ff_t), Median(ff_ratio), Median(ff_cpu) * 1e6,
      Median(om_cpu) / Median(ff_cpu));
  if (feasible) {
    std::printf("  median length over all %d: Parapath SHORTEST %.3f, FIRST_FOUND %.3f\n",
                n, Median(pp_len_all), Median(ff_len_all));
  }
  // What-if: a planner that first tests the straight segment (SHORTEST's
  // exact optimum when it is free) and maps the CPS only otherwise.
  int straight = 0;
  std::vector<double> what_if;
  for (const QueryResult& r : all) {
    if (r.feasible != feasible) continue;
    straight += r.straight_free ? 1 : 0;
    what_if.push_back(r.straight_free ? r.straight_cpu_s
                                      : r.straight_cpu_s + r.parapath_cpu_s);
  }
  std::printf(
      "  straight segment free: %d / %d; what-if (straight check first, then "
      "Plan) CPU median %.1f us, OMPL / what-if %.1f\n",
      straight, n, Median(what_if) * 1e6, Median(om_cpu) / Median(what_if));
  if (solved == 0) return;
  if (feasible) {
    std::printf(
        "  median length: Parapath %.3f, FIRST_FOUND %.3f, OMPL first path %.3f, OMPL "
        "simplified %.3f (the %d queries OMPL solved)\n",
        Median(pp_len_same), Median(ff_len_same), Median(om_len), Median(simp_len),
        solved);
  } else {
    std::printf("  median length: OMPL first path %.3f, OMPL simplified %.3f\n",
                Median(om_len), Median(simp_len));
  }
  std::printf(
      "  median of the largest turning angle: Parapath 0 (a parabola has no "
      "vertex), OMPL first path %.1f deg, simplified %.1f deg\n",
      Median(om_turn), Median(simp_turn));
  std::printf("  OMPL median time with simplification: %.1f us\n", Median(simp_t) * 1e6);
}

int Run(const Flags& flags) {
  ompl::msg::setLogLevel(ompl::msg::LOG_WARN);
  ompl::RNG::setSeed(20261213);
  ThreadPool pool(1);
  std::vector<QueryResult> all;
  for (const std::string& name : flags.worlds) {
    absl::StatusOr<worlds::OmplWorld> world = worlds::LoadOmplWorld(name);
    if (!world.ok()) {
      std::fprintf(stderr, "%s (the shared scenes are needed)\n",
                   std::string(world.status().message()).c_str());
      return 2;
    }
    const Scene& scene = world->scene;
    std::vector<Segment2> edges;
    for (size_t i = 0; i < scene.edges().num_edges(); ++i) {
      edges.push_back(scene.edges().edge(i));
    }
    double x0 = 1e300, x1 = -1e300, y0 = 1e300, y1 = -1e300;
    for (const Point2& p : scene.workspace().points) {
      x0 = std::min(x0, p.x), x1 = std::max(x1, p.x);
      y0 = std::min(y0, p.y), y1 = std::max(y1, p.y);
    }
    auto space = std::make_shared<ob::RealVectorStateSpace>(2);
    ob::RealVectorBounds bounds(2);
    bounds.setLow(0, x0), bounds.setHigh(0, x1);
    bounds.setLow(1, y0), bounds.setHigh(1, y1);
    space->setBounds(bounds);
    og::SimpleSetup ss(space);
    const ob::SpaceInformationPtr& si = ss.getSpaceInformation();
    const Polygon2& workspace = scene.workspace();
    ss.setStateValidityChecker([&](const ob::State* s) {
      const Point2 p = ToPoint(s);
      if (ClassifyPoint(workspace, p) != RingSide::kInside) return false;
      for (const Segment2& e : edges) {
        if (PointOnSegment(p, e)) return false;
      }
      return true;
    });
    si->setMotionValidator(std::make_shared<WallMotionValidator>(si, &edges));
    ss.setPlanner(std::make_shared<og::RRTConnect>(si));
    ss.setup();

    std::vector<Endpoints> queries = world->queries;
    queries.push_back(world->own);
    for (size_t qi = 0; qi < queries.size(); ++qi) {
      const Endpoints& q = queries[qi];
      QueryResult r;
      r.world = name;
      r.index = qi + 1 == queries.size() ? -1 : static_cast<int>(qi);
      if (!flags.queries.empty() && std::find(flags.queries.begin(), flags.queries.end(),
                                              r.index) == flags.queries.end()) {
        continue;
      }
      // Parapath.
      PlanOptions options;
      options.theta_slices = 360;
      PlanOptions first_options = options;
      first_options.objective = Objective::kFirstFound;
      PlanOptions full_options = options;
      full_options.full_cps = true;
      std::vector<double> times;
      std::vector<double> cpu_times;
      std::vector<double> first_times;
      std::vector<double> first_cpu_times;
      std::vector<double> full_times;
      std::vector<double> full_cpu_times;
      for (int k = 0; k < flags.repeats; ++k) {
        // SHORTEST and FIRST_FOUND alternate within each repeat, so that a
        // slow spell of the machine falls on both.
        double c0 = ThreadCpuSeconds();
        auto t0 = Clock::now();
        absl::StatusOr<PlanResult> plan = Plan(scene, q.start, q.goal, options, &pool);
        times.push_back(Seconds(Clock::now() - t0));
        cpu_times.push_back(ThreadCpuSeconds() - c0);
        c0 = ThreadCpuSeconds();
        t0 = Clock::now();
        absl::StatusOr<PlanResult> first =
            Plan(scene, q.start, q.goal, first_options, &pool);
        first_times.push_back(Seconds(Clock::now() - t0));
        first_cpu_times.push_back(ThreadCpuSeconds() - c0);
        c0 = ThreadCpuSeconds();
        t0 = Clock::now();
        absl::StatusOr<PlanResult> full =
            Plan(scene, q.start, q.goal, full_options, &pool);
        full_times.push_back(Seconds(Clock::now() - t0));
        full_cpu_times.push_back(ThreadCpuSeconds() - c0);
        for (const absl::StatusOr<PlanResult>* p : {&plan, &first, &full}) {
          if (!p->ok()) {
            std::fprintf(stderr, "%s query %d: %s\n", name.c_str(), r.index,
                         std::string(p->status().message()).c_str());
            return 1;
          }
        }
        r.feasible = plan->status == PlanStatus::kFound;
        if (r.feasible) r.parapath_length = plan->path->length;
        r.parapath_slices_mapped = plan->stats.slices_mapped;
        r.parapath_work = static_cast<double>(plan->stats.edge_slices_mapped) /
                          (360.0 * static_cast<double>(plan->stats.kernel_edges));
        const bool same =
            full->status == plan->status &&
            full->path.has_value() == plan->path.has_value() &&
            (!full->path.has_value() || (full->path->theta == plan->path->theta &&
                                         full->path->rho == plan->path->rho &&
                                         full->path->length == plan->path->length));
        if (!same) {
          std::fprintf(stderr, "%s query %d: lazy and full SHORTEST disagree\n",
                       name.c_str(), r.index);
          r.full_same = false;
        }
        if (first->status != plan->status) {
          std::fprintf(stderr, "%s query %d: FIRST_FOUND and SHORTEST disagree\n",
                       name.c_str(), r.index);
          return 1;
        }
        if (r.feasible) r.first_length = first->path->length;
        r.first_slices_mapped = first->stats.slices_mapped;
        r.first_candidates = first->stats.candidates_checked;
      }
      r.parapath_s = Median(times);
      r.parapath_cpu_s = Median(cpu_times);
      r.first_s = Median(first_times);
      r.first_cpu_s = Median(first_cpu_times);
      r.full_s = Median(full_times);
      r.full_cpu_s = Median(full_cpu_times);
      {
        std::vector<double> check;
        for (int k = 0; k < flags.repeats; ++k) {
          const double c0 = ThreadCpuSeconds();
          bool free = true;
          for (const Segment2& e : edges) {
            if (SegmentsIntersect({q.start, q.goal}, e)) {
              free = false;
              break;
            }
          }
          check.push_back(ThreadCpuSeconds() - c0);
          r.straight_free = free;
        }
        r.straight_cpu_s = Median(check);
      }
      // OMPL.
      if (!flags.ompl) {
        r.ompl_s = flags.time_limit;
        all.push_back(r);
        continue;
      }
      ss.clear();
      ob::ScopedState<> start(space), goal(space);
      start[0] = q.start.x, start[1] = q.start.y;
      goal[0] = q.goal.x, goal[1] = q.goal.y;
      ss.setStartAndGoalStates(start, goal);
      const double c0 = ThreadCpuSeconds();
      const auto t0 = Clock::now();
      // A time condition checked in the planner's own loop: ss.solve(1.0) would
      // start a thread that polls every 10 ms and is joined at the end, which
      // adds up to 10 ms of wall time to every query.
      const ob::PlannerStatus status =
          ss.solve(ob::timedPlannerTerminationCondition(flags.time_limit));
      r.ompl_s = Seconds(Clock::now() - t0);
      r.ompl_cpu_s = ThreadCpuSeconds() - c0;
      r.ompl_solved = status == ob::PlannerStatus::EXACT_SOLUTION;
      if (r.ompl_solved) {
        og::PathGeometric path = ss.getSolutionPath();
        r.ompl_raw = Measure(path);
        og::PathSimplifier simplifier(si);
        const auto t1 = Clock::now();
        simplifier.simplifyMax(path);
        r.simplify_s = Seconds(Clock::now() - t1);
        r.ompl_simplified = Measure(path);
      } else {
        r.ompl_s = std::max(r.ompl_s, flags.time_limit);
      }
      all.push_back(r);
    }
    int feasible = 0;
    for (const QueryResult& r : all) feasible += r.world == name && r.feasible ? 1 : 0;
    std::printf("%s: %zu edges, %zu queries (40 shared + its own), %d with a parabola\n",
                name.c_str(), scene.num_edges(), queries.size(), feasible);
  }
  Summarise(all, true);
  Summarise(all, false);
  int mismatches = 0;
  for (const QueryResult& r : all) mismatches += r.full_same ? 0 : 1;
  std::printf("\nlazy SHORTEST = SHORTEST on the full CPS on %d of %zu queries\n",
              static_cast<int>(all.size()) - mismatches, all.size());
  if (!flags.csv.empty()) {
    FILE* f = std::fopen(flags.csv.c_str(), "w");
    if (f == nullptr) {
      std::fprintf(stderr, "cannot write %s\n", flags.csv.c_str());
      return 1;
    }
    std::fprintf(f,
                 "world,query,feasible,parapath_s,parapath_cpu_s,parapath_length,"
                 "parapath_slices_mapped,parapath_work,full_s,full_cpu_s,full_same,"
                 "first_found_s,first_found_cpu_s,first_found_length,"
                 "first_found_slices_mapped,first_found_candidates,straight_free,"
                 "straight_cpu_s,"
                 "ompl_solved,ompl_s,ompl_cpu_s,"
                 "ompl_length,ompl_max_turn_deg,simplify_s,simplified_length,"
                 "simplified_max_turn_deg\n");
    for (const QueryResult& r : all) {
      std::fprintf(
          f,
          "%s,%d,%d,%.9g,%.9g,%.9g,%u,%.9g,%.9g,%.9g,%d,%.9g,%.9g,%.9g,%u,%u,%d,%.9g,%d,"
          "%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g\n",
          r.world.c_str(), r.index, r.feasible ? 1 : 0, r.parapath_s, r.parapath_cpu_s,
          r.parapath_length, r.parapath_slices_mapped, r.parapath_work, r.full_s,
          r.full_cpu_s, r.full_same ? 1 : 0, r.first_s, r.first_cpu_s, r.first_length,
          r.first_slices_mapped, r.first_candidates, r.straight_free ? 1 : 0,
          r.straight_cpu_s, r.ompl_solved ? 1 : 0, r.ompl_s, r.ompl_cpu_s,
          r.ompl_raw.length, r.ompl_raw.max_turn_deg, r.simplify_s,
          r.ompl_simplified.length, r.ompl_simplified.max_turn_deg);
    }
    std::fclose(f);
  }
  return mismatches == 0 ? 0 : 1;
}

}  // namespace
}  // namespace parapath

int main(int argc, char** argv) {
  parapath::Flags flags;
  for (int i = 1; i < argc; ++i) {
    const std::string f = argv[i];
    if (f == "--help" || f == "-h") {
      std::printf(
          "Usage: ompl_comparison [--worlds A,B,...] [--repeats R] [--time-limit S] "
          "[--csv FILE]\n"
          "  --worlds      OMPL worlds of ../shared/scenes/ompl (default: BugTrap, Maze, "
          "RandomPolygons, UniqueSolutionMaze)\n"
          "  --repeats     Parapath runs a query, median taken (default 5)\n"
          "  --time-limit  RRT-Connect's limit a query, seconds (default 1)\n"
          "  --csv         also write one row a query to FILE\n"
          "  --queries     only these query indices (-1: the world's own problem)\n"
          "  --no-ompl     time Parapath alone\n");
      return 0;
    }
  }
  for (int i = 1; i < argc; i += 2) {
    const std::string f = argv[i];
    if (f == "--no-ompl") {
      flags.ompl = false;
      --i;
      continue;
    }
    if (i + 1 >= argc) {
      std::fprintf(stderr, "flag %s needs a value (see --help)\n", f.c_str());
      return 2;
    }
    const std::string v = argv[i + 1];
    if (f == "--worlds") {
      flags.worlds.clear();
      for (size_t p = 0; p <= v.size();) {
        const size_t c = std::min(v.find(',', p), v.size());
        flags.worlds.push_back(v.substr(p, c - p));
        p = c + 1;
      }
    } else if (f == "--repeats") {
      flags.repeats = std::max(1, std::atoi(v.c_str()));
    } else if (f == "--time-limit") {
      flags.time_limit = std::atof(v.c_str());
    } else if (f == "--csv") {
      flags.csv = v;
    } else if (f == "--queries") {
      for (size_t p = 0; p <= v.size();) {
        const size_t c = std::min(v.find(',', p), v.size());
        flags.queries.push_back(std::atoi(v.substr(p, c - p).c_str()));
        p = c + 1;
      }
    } else {
      std::fprintf(stderr, "unknown flag %s\n", f.c_str());
      return 2;
    }
  }
  return parapath::Run(flags);
}
