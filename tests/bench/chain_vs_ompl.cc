// Parapath's G1 chains of parabolas against OMPL's RRT-Connect, with and
// without OMPL's path simplifier, on OMPL.app's planar worlds' own problems
// (../shared/scenes/ompl/*.request.json: no single parabola exists), in one
// run on one machine. Prints, per world and planner: success, wall time,
// length (and its ratio to the visibility-graph lower bound), and smoothness.
//
//   chain_vs_ompl [--runs N] [--time-limit SECONDS] [--scenes DIR]
//
// Fairness: both planners see the same edges. OMPL plans in R^2 over the
// workspace's bounding box; a state is valid when it lies inside the
// workspace polygon and off every edge, and a motion is valid when the
// segment touches no edge (an exact segment test against every edge, not
// OMPL's discrete sampling, which steps over walls of zero thickness).
// RRT-Connect stops at its first solution or at the time limit; "simplified"
// adds PathSimplifier::simplifyMax (vertex reduction, shortcutting, B-spline
// smoothing), and its time includes the simplification. Parapath runs
// Plan() with allow_chain (its full CPS, then the chain). OMPL's runs use
// seeds 1..N (ompl::RNG::setSeed once, then N runs in order); Parapath is
// deterministic and timed over N runs.
//
// Smoothness: Parapath's chain is G1, so its tangent jump is the largest angle
// between the tangents at a joint (rounding only), and its curvature is
// bounded (max curvature printed). A polyline's tangent jumps at every
// vertex (the largest turn printed); its curvature is unbounded there.
//
// Medians over the runs; a program that prints numbers, asserting nothing.

#include <ompl/base/MotionValidator.h>
#include <ompl/base/SpaceInformation.h>
#include <ompl/base/spaces/RealVectorStateSpace.h>
#include <ompl/geometric/PathSimplifier.h>
#include <ompl/geometric/SimpleSetup.h>
#include <ompl/geometric/planners/rrt/RRTConnect.h>
#include <ompl/util/Console.h>
#include <ompl/util/RandomNumbers.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <memory>
#include <string>
#include <vector>

#include "core/chain_planner.h"
#include "core/geometry.h"
#include "core/planner.h"
#include "core/thread_pool.h"
#include "parapath/v1/plan.pb.h"
#include "proto/convert.h"
#include "proto/json.h"

namespace parapath {
namespace {

namespace ob = ompl::base;
namespace og = ompl::geometric;

const char* const kWorlds[] = {"BugTrap", "Maze", "RandomPolygons", "UniqueSolutionMaze"};

double Seconds(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

double Median(std::vector<double> v) {
  if (v.empty()) return std::nan("");
  std::sort(v.begin(), v.end());
  const size_t n = v.size();
  return n % 2 == 1 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

Point2 At(const ob::State* s) {
  const auto* r = s->as<ob::RealVectorStateSpace::StateType>();
  return {r->values[0], r->values[1]};
}

// The segment a-b touches no edge of the scene.
bool SegmentClear(const EdgeArrays& edges, Point2 a, Point2 b) {
  const double x0 = std::min(a.x, b.x), x1 = std::max(a.x, b.x);
  const double y0 = std::min(a.y, b.y), y1 = std::max(a.y, b.y);
  for (size_t i = 0; i < edges.num_edges(); ++i) {
    const Segment2 e = edges.edge(i);
    if (std::max(e.a.x, e.b.x) < x0 || std::min(e.a.x, e.b.x) > x1 ||
        std::max(e.a.y, e.b.y) < y0 || std::min(e.a.y, e.b.y) > y1) {
      continue;
    }
    if (SegmentsIntersect({a, b}, e)) return false;
  }
  return true;
}

class ExactMotionValidator : public ob::MotionValidator {
 public:
  ExactMotionValidator(const ob::SpaceInformationPtr& si, const Scene* scene)
      : ob::MotionValidator(si), scene_(scene) {}
  bool checkMotion(const ob::State* s1, const ob::State* s2) const override {
    const bool ok = si_->isValid(s2) && SegmentClear(scene_->edges(), At(s1), At(s2));
    (ok ? valid_ : invalid_)++;
    return ok;
  }
  bool checkMotion(const ob::State* s1, const ob::State* s2,
                   std::pair<ob::State*, double>& last_valid) const override {
    if (checkMotion(s1, s2)) return true;
    if (last_valid.first != nullptr) si_->copyState(last_valid.first, s1);
    last_valid.second = 0.0;
    return false;
  }

 private:
  const Scene* scene_;
};

struct Polyline {
  double length = 0.0;
  double max_turn = 0.0;  // Radians.
  size_t vertices = 0;
};

Polyline Measure(const og::PathGeometric& path) {
  Polyline out;
  out.vertices = path.getStateCount();
  for (size_t i = 0; i + 1 < out.vertices; ++i) {
    const Point2 a = At(path.getState(i));
    const Point2 b = At(path.getState(i + 1));
    out.length += Norm(b - a);
    if (i + 2 < out.vertices) {
      const Point2 c = At(path.getState(i + 2));
      const Point2 u = b - a;
      const Point2 v = c - b;
      out.max_turn = std::max(out.max_turn, std::atan2(std::abs(Cross(u, v)), Dot(u, v)));
    }
  }
  return out;
}

struct Row {
  std::vector<double> seconds, lengths, turns, vertices;
  int solved = 0;
};

void PrintRow(const char* world, const char* planner, const Row& r, int runs,
              double bound, const char* smooth_note) {
  std::printf("%-19s %-26s %3d/%-3d %10.2f %9.2f %7.3f %10.3g %6.0f  %s\n", world,
              planner, r.solved, runs, 1e3 * Median(r.seconds), Median(r.lengths),
              Median(r.lengths) / bound, Median(r.turns), Median(r.vertices),
              smooth_note);
}

int Main(int argc, char** argv) {
  int runs = 10;
  double time_limit = 10.0;
  std::string scenes = std::string(PARAPATH_SHARED_SCENES) + "/ompl";
  for (int i = 1; i < argc; ++i) {
    if (!std::strcmp(argv[i], "--runs") && i + 1 < argc) {
      runs = std::atoi(argv[++i]);
    } else if (!std::strcmp(argv[i], "--time-limit") && i + 1 < argc) {
      time_limit = std::atof(argv[++i]);
    } else if (!std::strcmp(argv[i], "--scenes") && i + 1 < argc) {
      scenes = argv[++i];
    } else {
      std::fprintf(stderr,
                   "usage: chain_vs_ompl [--runs N] [--time-limit S] [--scenes DIR]\n");
      return 2;
    }
  }
  ompl::msg::setLogLevel(ompl::msg::LOG_NONE);
  ompl::RNG::setSeed(1);
  ThreadPool pool(1);
  std::printf("runs %d, RRT-Connect time limit %.1f s, one mapping thread\n", runs,
              time_limit);
  std::printf("%-19s %-26s %7s %10s %9s %7s %10s %6s  %s\n", "world", "planner", "solved",
              "median ms", "length", "/bound", "max jump", "pieces", "curvature");
  for (const char* world : kWorlds) {
    v1::PlanPathRequest request;
    if (absl::Status s = ReadJsonFile(scenes + "/" + world + ".request.json", &request);
        !s.ok()) {
      std::fprintf(stderr, "chain_vs_ompl: %s\n", std::string(s.message()).c_str());
      return 1;
    }
    request.mutable_options()->set_allow_chain(true);
    absl::StatusOr<PlanQuery> q = InlinePlanQueryFromProto(request);
    if (!q.ok()) return 1;
    const Scene& scene = *q->scene;

    // Parapath.
    Row chain;
    double bound = 0.0;
    double curvature = 0.0;
    for (int r = 0; r < runs; ++r) {
      const auto t0 = std::chrono::steady_clock::now();
      absl::StatusOr<PlanResult> res =
          Plan(scene, q->start, q->goal, q->options.plan, &pool);
      const double t = Seconds(t0);
      if (!res.ok() || res->status != PlanStatus::kFoundChain) continue;
      ++chain.solved;
      chain.seconds.push_back(t);
      chain.lengths.push_back(res->path->length);
      chain.turns.push_back(MaxTangentJump(res->path->segments));
      chain.vertices.push_back(static_cast<double>(res->path->segments.size()));
      bound = res->stats.route_lower_bound;
      curvature = res->path->max_curvature;
    }
    char note[64];
    std::snprintf(note, sizeof(note), "max %.3g (G1)", curvature);
    PrintRow(world, "parapath chain", chain, runs, bound, note);

    // OMPL RRT-Connect.
    double x0 = 1e300, y0 = 1e300, x1 = -1e300, y1 = -1e300;
    for (const Point2& p : scene.workspace().points) {
      x0 = std::min(x0, p.x);
      y0 = std::min(y0, p.y);
      x1 = std::max(x1, p.x);
      y1 = std::max(y1, p.y);
    }
    auto space = std::make_shared<ob::RealVectorStateSpace>(2);
    ob::RealVectorBounds bounds(2);
    bounds.setLow(0, x0);
    bounds.setHigh(0, x1);
    bounds.setLow(1, y0);
    bounds.setHigh(1, y1);
    space->setBounds(bounds);
    Row raw;
    Row simplified;
    for (int r = 0; r < runs; ++r) {
      og::SimpleSetup ss(space);
      const ob::SpaceInformationPtr si = ss.getSpaceInformation();
      ss.setStateValidityChecker([&scene](const ob::State* s) {
        const Point2 p = At(s);
        if (ClassifyPoint(scene.workspace(), p) != RingSide::kInside) return false;
        for (size_t i = 0; i < scene.edges().num_edges(); ++i) {
          if (PointOnSegment(p, scene.edges().edge(i))) return false;
        }
        return true;
      });
      si->setMotionValidator(std::make_shared<ExactMotionValidator>(si, &scene));
      ob::ScopedState<> start(space), goal(space);
      start[0] = q->start.x;
      start[1] = q->start.y;
      goal[0] = q->goal.x;
      goal[1] = q->goal.y;
      ss.setStartAndGoalStates(start, goal);
      ss.setPlanner(std::make_shared<og::RRTConnect>(si));
      ss.setup();
      const auto t0 = std::chrono::steady_clock::now();
      const ob::PlannerStatus status = ss.solve(time_limit);
      const double t_raw = Seconds(t0);
      if (status != ob::PlannerStatus::EXACT_SOLUTION) continue;
      og::PathGeometric path = ss.getSolutionPath();
      const Polyline m = Measure(path);
      ++raw.solved;
      raw.seconds.push_back(t_raw);
      raw.lengths.push_back(m.length);
      raw.turns.push_back(m.max_turn);
      raw.vertices.push_back(static_cast<double>(m.vertices - 1));
      const auto t1 = std::chrono::steady_clock::now();
      og::PathSimplifier simplifier(si);
      simplifier.simplifyMax(path);
      const double t_simplify = Seconds(t1);
      if (!path.check()) continue;
      const Polyline s = Measure(path);
      ++simplified.solved;
      simplified.seconds.push_back(t_raw + t_simplify);
      simplified.lengths.push_back(s.length);
      simplified.turns.push_back(s.max_turn);
      simplified.vertices.push_back(static_cast<double>(s.vertices - 1));
    }
    PrintRow(world, "RRT-Connect", raw, runs, bound, "unbounded (corners)");
    PrintRow(world, "RRT-Connect + simplifyMax", simplified, runs, bound,
             "unbounded (corners)");
  }
  std::printf("pieces: legs of the chain, segments of the polyline; max jump: radians\n");
  return 0;
}

}  // namespace
}  // namespace parapath

int main(int argc, char** argv) { return parapath::Main(argc, argv); }
