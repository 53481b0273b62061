// libFuzzer target: bytes -> v1::PlanPathRequest (ParseFromArray) -> conversion
// and validation (PlanQueryFromProto, InlinePlanQueryFromProto; proto/
// convert.h) -> parapath::Plan (core/planner.h) -> the response (ToProto), the
// whole path of a PlanPath call without gRPC.
//
// To keep each input fast, the scene is limited to kMaxFuzzEdges edges
// (SceneLimits: larger scenes are RESOURCE_EXHAUSTED), and a converted query
// plans with at most kMaxFuzzSlices theta-slices and kMaxFuzzSamples path
// samples (larger values are folded into range after conversion, so that the
// conversion still sees the request's own values).
//
// Checks:
//  - an error is INVALID_ARGUMENT or RESOURCE_EXHAUSTED with a message that
//    starts with a PlanPathRequest field (convert.h's contract), and
//    PlanQueryFromProto and InlinePlanQueryFromProto agree on inline scenes;
//  - a converted query plans without error, or with FAILED_PRECONDITION
//    (every candidate within the rounding margin of an edge; planner.h) and
//    then a well-formed CPS that is not full;
//  - the CPS: one slice per theta_k = 2 pi k / N, each clear set finite,
//    sorted, disjoint and inside [0, 1]; ClearFraction in [0, 1];
//    NO_PARABOLIC_PATH exactly when the CPS is full (no false proofs);
//  - a FOUND path: its start and goal are the query's, its control point is
//    C + rho d(theta), CheckCurve (core/path_verifier.h) finds no collision
//    and a clearance >= RequiredClearance equal to the reported one, the
//    sampled reference (fuzz_util.h) finds no crossing and brackets that
//    clearance, and the samples are the ones asked for;
//  - without a robot radius, curves 1e-6 inside clear intervals of the CPS
//    certainly cross no edge (the sampled reference again);
//  - ToProto of the result carries the status, path and CPS as asked.

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <numbers>
#include <string>
#include <vector>

#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "absl/strings/match.h"
#include "core/cps.h"
#include "core/geometry.h"
#include "core/path_verifier.h"
#include "core/planner.h"
#include "core/quadratic_bezier.h"
#include "core/scene.h"
#include "core/scene_validation.h"
#include "google/protobuf/stubs/logging.h"
#include "parapath/v1/plan.pb.h"
#include "proto/convert.h"
#include "tests/fuzz/fuzz_util.h"

namespace parapath::fuzz {
namespace {

constexpr size_t kMaxFuzzEdges = 64;
constexpr uint32_t kMaxFuzzSlices = 64;
constexpr uint32_t kMaxFuzzSamples = 256;
constexpr double kRhoMargin = 1e-6;

void CheckError(const absl::Status& status, const char* what) {
  const bool code_ok = status.code() == absl::StatusCode::kInvalidArgument ||
                       status.code() == absl::StatusCode::kResourceExhausted;
  PARAPATH_FUZZ_CHECK(code_ok, "%s: unexpected code: %s", what,
                      status.ToString().c_str());
  const absl::string_view m = status.message();
  const bool names_field = absl::StartsWith(m, "scene") || absl::StartsWith(m, "start") ||
                           absl::StartsWith(m, "goal") || absl::StartsWith(m, "options.");
  PARAPATH_FUZZ_CHECK(!m.empty() && names_field,
                      "%s: the message does not start with a field: \"%s\"", what,
                      std::string(m).c_str());
}

void CheckCps(const Cps& cps, uint32_t slices) {
  PARAPATH_FUZZ_CHECK(cps.theta_slices() == slices, "%u slices, asked for %u",
                      cps.theta_slices(), slices);
  for (uint32_t k = 0; k < slices; ++k) {
    const CpsSlice& slice = cps.slices()[k];
    const double theta = 2.0 * std::numbers::pi * k / slices;
    PARAPATH_FUZZ_CHECK(std::abs(slice.theta - theta) <= 1e-12,
                        "slice %u: theta %.17g, expected %.17g", k, slice.theta, theta);
    const std::vector<Interval>& iv = slice.clear.intervals();
    for (size_t j = 0; j < iv.size(); ++j) {
      PARAPATH_FUZZ_CHECK(std::isfinite(iv[j].lo) && std::isfinite(iv[j].hi) &&
                              iv[j].lo >= 0.0 && iv[j].lo <= iv[j].hi && iv[j].hi <= 1.0,
                          "slice %u clear[%zu] = [%.17g, %.17g]", k, j, iv[j].lo,
                          iv[j].hi);
      PARAPATH_FUZZ_CHECK(j == 0 || iv[j - 1].hi <= iv[j].lo,
                          "slice %u: clear[%zu] = [%.17g, %.17g] after [%.17g, %.17g]", k,
                          j, iv[j].lo, iv[j].hi, iv[j - 1].lo, iv[j - 1].hi);
    }
  }
  const double fraction = cps.ClearFraction();
  PARAPATH_FUZZ_CHECK(fraction >= 0.0 && fraction <= 1.0, "clear fraction %.17g",
                      fraction);
}

void CheckPath(const PlannedPath& path, const PlanQuery& query, const Cps& cps) {
  const Scene& scene = *query.scene;
  const PlanOptions& options = query.options.plan;
  PARAPATH_FUZZ_CHECK(path.start == query.start && path.goal == query.goal,
                      "the path's ends are not the query's");
  PARAPATH_FUZZ_CHECK(path.theta >= 0.0 && path.theta < 2.0 * std::numbers::pi &&
                          path.rho >= 0.0 && path.rho < 1.0,
                      "theta %.17g, rho %.17g", path.theta, path.rho);
  const Point2 control = cps.frame().ControlPoint(path.theta, path.rho);
  PARAPATH_FUZZ_CHECK(control == path.control,
                      "control (%.17g, %.17g), but C + rho d(theta) = (%.17g, %.17g)",
                      path.control.x, path.control.y, control.x, control.y);

  const QuadraticBezier curve(path.start, path.control, path.goal);
  const CurveCheck check = CheckCurve(curve, scene.edges());
  const double required = RequiredClearance(options.robot_radius, cps.frame().r_star());
  PARAPATH_FUZZ_CHECK(!check.collides, "the FOUND path meets edge %zu",
                      check.nearest_edge);
  PARAPATH_FUZZ_CHECK(check.clearance >= required,
                      "clearance %.17g < required %.17g (robot radius %.17g)",
                      check.clearance, required, options.robot_radius);
  PARAPATH_FUZZ_CHECK(check.clearance == path.clearance,
                      "reported clearance %.17g, CheckCurve %.17g", path.clearance,
                      check.clearance);
  PARAPATH_FUZZ_CHECK(std::isfinite(path.length) && path.length > 0.0 &&
                          !std::isnan(path.max_curvature) && path.max_curvature >= 0.0,
                      "length %.17g, max curvature %.17g", path.length,
                      path.max_curvature);

  // The same, by the sampled reference.
  const RefCurve ref{path.start, path.control, path.goal};
  const EdgeArrays& edges = scene.edges();
  double upper = std::numeric_limits<double>::infinity();
  double lower = upper;
  for (size_t i = 0; i < edges.num_edges(); ++i) {
    const Segment2 e = edges.edge(i);
    PARAPATH_FUZZ_CHECK(!DefinitelyCrosses(ref, e.a, e.b),
                        "the FOUND path crosses edge %zu", i);
    const DistanceBounds b = SampledDistance(ref, e.a, e.b, 256);
    upper = std::min(upper, b.upper);
    lower = std::min(lower, b.lower);
  }
  const double tol = 1e-9 * cps.frame().r_star();
  PARAPATH_FUZZ_CHECK(path.clearance <= upper + tol && path.clearance >= lower - tol,
                      "clearance %.17g outside the sampled [%.17g, %.17g]",
                      path.clearance, lower, upper);
  const size_t samples = options.path_samples >= 2 ? options.path_samples : 0;
  PARAPATH_FUZZ_CHECK(path.samples.size() == samples, "%zu samples, asked for %zu",
                      path.samples.size(), samples);
}

// Curves inside the clear intervals (away from their blocked ends) cross no
// edge. Only without a robot radius: then the CPS is of the scene's own edges.
void SpotCheckClear(const Cps& cps, const Scene& scene) {
  const QueryFrame& frame = cps.frame();
  const EdgeArrays& edges = scene.edges();
  int probes = 0;
  for (const CpsSlice& slice : cps.slices()) {
    for (const Interval& iv : slice.clear.intervals()) {
      if (!(iv.hi - iv.lo > 2.0 * kRhoMargin)) continue;
      if (++probes > 16) return;
      const double rho = iv.mid();
      const RefCurve curve{frame.start(), frame.ControlPoint(slice.theta, rho),
                           frame.goal()};
      for (size_t i = 0; i < edges.num_edges(); ++i) {
        const Segment2 e = edges.edge(i);
        PARAPATH_FUZZ_CHECK(!DefinitelyCrosses(curve, e.a, e.b),
                            "theta %.17g rho %.17g in clear [%.17g, %.17g] crosses edge "
                            "%zu (%.17g, %.17g)-(%.17g, %.17g)",
                            slice.theta, rho, iv.lo, iv.hi, i, e.a.x, e.a.y, e.b.x,
                            e.b.y);
      }
    }
  }
}

// Outcome counts, printed at exit when PARAPATH_FUZZ_STATS is set (to see
// how much of a corpus gets past parsing and validation).
struct Outcomes {
  size_t unparsed = 0, scene_id = 0, invalid = 0, found = 0, no_path = 0, too_narrow = 0;
  ~Outcomes() {
    if (std::getenv("PARAPATH_FUZZ_STATS") == nullptr) return;
    std::fprintf(stderr,
                 "outcomes: %zu unparsed, %zu scene_id, %zu invalid, %zu FOUND, %zu "
                 "NO_PARABOLIC_PATH, %zu too narrow to verify\n",
                 unparsed, scene_id, invalid, found, no_path, too_narrow);
  }
};
Outcomes outcomes;

void CheckOne(const uint8_t* data, size_t size) {
  v1::PlanPathRequest request;
  if (!request.ParseFromArray(data, static_cast<int>(size))) {
    ++outcomes.unparsed;
    return;
  }
  if (Verbose()) std::fprintf(stderr, "%s\n", request.DebugString().c_str());
  SceneLimits limits;
  limits.max_edges = kMaxFuzzEdges;

  absl::StatusOr<PlanQuery> query = PlanQueryFromProto(request, limits);
  absl::StatusOr<PlanQuery> inline_query = InlinePlanQueryFromProto(request, limits);
  if (request.scene_source_case() == v1::PlanPathRequest::kSceneId) {
    ++outcomes.scene_id;
    PARAPATH_FUZZ_CHECK(!inline_query.ok() &&
                            absl::IsInvalidArgument(inline_query.status()) &&
                            absl::StartsWith(inline_query.status().message(), "scene_id"),
                        "embedded mode accepted a scene_id: %s",
                        inline_query.status().ToString().c_str());
    if (!query.ok()) {
      CheckError(query.status(), "PlanQueryFromProto (scene_id)");
    } else {
      PARAPATH_FUZZ_CHECK(
          query->scene == nullptr && query->scene_id == request.scene_id(),
          "a scene_id request converted to an inline scene");
    }
    return;
  }
  PARAPATH_FUZZ_CHECK(query.status() == inline_query.status(),
                      "PlanQueryFromProto says %s, InlinePlanQueryFromProto %s",
                      query.status().ToString().c_str(),
                      inline_query.status().ToString().c_str());
  if (!query.ok()) {
    ++outcomes.invalid;
    CheckError(query.status(), "PlanQueryFromProto");
    return;
  }
  PARAPATH_FUZZ_CHECK(query->scene != nullptr, "an inline request without its scene");
  PARAPATH_FUZZ_CHECK(query->scene->num_edges() <= kMaxFuzzEdges,
                      "%zu edges passed a limit of %zu", query->scene->num_edges(),
                      kMaxFuzzEdges);

  PlanOptions& options = query->options.plan;
  // The checks below are those of the single-parabola planner over the CPS;
  // headings (no CPS), the curvature bound and chains (a path despite a full
  // CPS) have their own tests (tests/reference, tests/unit/core).
  options.start_heading.reset();
  options.goal_heading.reset();
  options.max_curvature.reset();
  options.allow_chain = false;
  if (options.theta_slices > kMaxFuzzSlices) {
    options.theta_slices =
        kMinThetaSlices + options.theta_slices % (kMaxFuzzSlices - kMinThetaSlices + 1);
  }
  if (options.path_samples > kMaxFuzzSamples) {
    options.path_samples = 2 + options.path_samples % (kMaxFuzzSamples - 1);
  }
  absl::StatusOr<PlanResult> result =
      Plan(*query->scene, query->start, query->goal, options, /*pool=*/nullptr);
  if (absl::IsFailedPrecondition(result.status())) {
    // Finding F3 (planner.h): every candidate lies within the rounding margin
    // of an edge. Allowed, with a CPS that is well formed and not full.
    ++outcomes.too_narrow;
    PARAPATH_FUZZ_CHECK(
        absl::StartsWith(result.status().message(), "planner: the CPS has clear area"),
        "%s", result.status().ToString().c_str());
    absl::StatusOr<Cps> cps =
        MapQuery(*query->scene, query->start, query->goal, options, /*pool=*/nullptr);
    PARAPATH_FUZZ_CHECK(cps.ok(), "MapQuery: %s", cps.status().ToString().c_str());
    CheckCps(*cps, options.theta_slices);
    PARAPATH_FUZZ_CHECK(!cps->IsFull(), "FAILED_PRECONDITION with a full CPS");
    if (options.robot_radius == 0.0) SpotCheckClear(*cps, *query->scene);
    return;
  }
  PARAPATH_FUZZ_CHECK(result.ok(), "Plan failed on a validated query: %s",
                      result.status().ToString().c_str());

  ++(result->path.has_value() ? outcomes.found : outcomes.no_path);
  // FIRST_FOUND that stopped at its first path, and SHORTEST mapped lazily
  // (both without include_cps), map only some slices and return a CPS
  // without slices (planner.h).
  const bool stopped_early = result->stats.slices_mapped < options.theta_slices;
  if (stopped_early) {
    PARAPATH_FUZZ_CHECK((options.objective == Objective::kFirstFound ||
                         options.objective == Objective::kShortest) &&
                            !options.full_cps && result->status == PlanStatus::kFound &&
                            result->cps.theta_slices() == 0,
                        "%u of %u slices mapped, objective %d, %u CPS slices",
                        result->stats.slices_mapped, options.theta_slices,
                        static_cast<int>(options.objective), result->cps.theta_slices());
  } else {
    CheckCps(result->cps, options.theta_slices);
    // NO_PARABOLIC_PATH exactly when the CPS is full (the proof; planner.h).
    PARAPATH_FUZZ_CHECK(
        result->cps.IsFull() == (result->status == PlanStatus::kNoParabolicPath),
        "CPS full: %d, but status %s (clear fraction %.17g)",
        static_cast<int>(result->cps.IsFull()),
        result->status == PlanStatus::kFound ? "FOUND" : "NO_PARABOLIC_PATH",
        result->cps.ClearFraction());
  }
  PARAPATH_FUZZ_CHECK((result->status == PlanStatus::kFound) == result->path.has_value(),
                      "status and path disagree");
  if (result->path.has_value()) CheckPath(*result->path, *query, result->cps);
  if (options.robot_radius == 0.0 && !stopped_early) {
    SpotCheckClear(result->cps, *query->scene);
  }

  const v1::PlanPathResponse response = ToProto(*result, query->options);
  PARAPATH_FUZZ_CHECK(
      response.status() == (result->path.has_value() ? v1::PLAN_STATUS_FOUND
                                                     : v1::PLAN_STATUS_NO_PARABOLIC_PATH),
      "response status %d", static_cast<int>(response.status()));
  PARAPATH_FUZZ_CHECK(response.has_path() == result->path.has_value(),
                      "response path present: %d", static_cast<int>(response.has_path()));
  PARAPATH_FUZZ_CHECK(response.has_cps() == query->options.include_cps,
                      "response cps present: %d", static_cast<int>(response.has_cps()));
  if (query->options.include_cps) {
    const v1::CpsGrid& grid = response.cps();
    PARAPATH_FUZZ_CHECK(grid.slices_size() == static_cast<int>(options.theta_slices),
                        "response cps has %d slices", grid.slices_size());
    const uint64_t cells =
        uint64_t{query->options.cps_raster_rho_cells} * options.theta_slices;
    PARAPATH_FUZZ_CHECK(grid.raster().size() == cells,
                        "raster of %zu cells, expected %llu", grid.raster().size(),
                        static_cast<unsigned long long>(cells));
  }
}

}  // namespace
}  // namespace parapath::fuzz

extern "C" int LLVMFuzzerInitialize(int* /*argc*/, char*** /*argv*/) {
  // Parsing a scene_id that is not UTF-8 logs an error each time; the
  // conversion's answer is what is checked.
  google::protobuf::SetLogHandler(nullptr);
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  parapath::fuzz::CheckOne(data, size);
  return 0;
}
