// libFuzzer target: random edges in a query's normalised frame (S = (0, 0),
// T = (1, 0); query_frame.h) against a random slice, through
// EdgeBlockedInterval and MapSlice (core/slice_kernel.h).
//
// Input (ByteReader, fuzz_util.h; make_corpus writes seeds in this format):
//   k            1 + |Number(1e6)|: 2 R* / |L|
//   slice        a mode byte, then ForIndex(index, n) with n in [4, 10^6] and
//                index 0, n / 2, n / 4, 3n / 4 or any; or ForTheta(theta) with
//                theta 0, pi, next to them, within 1e-150 of them, or any
//   shapes       a count byte (up to 24), then per shape a kind byte and its
//                points (x, y each Number(k + 1): the workspace lies within
//                k / 2 of C = (1/2, 0)): a segment, an open chain or a ring
//   probes       three Unit() values of rho
//
// Checks:
//  - no edge's interval has a NaN end;
//  - MapSlice's clear set is well formed (finite, 0 <= lo < hi <= 1, sorted,
//    disjoint; closures of two components may touch where a single rho is
//    blocked) and equals the complement of the union of the edges' intervals
//    taken one by one (but for edges on the far side of ST, which MapSlice
//    skips);
//  - the independent sampled reference (fuzz_util.h): a curve that certainly
//    crosses an edge has its rho inside that edge's interval (to 1e-6), and no
//    curve at a rho of the clear set (1e-6 inside its components) certainly
//    crosses any edge.

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <numbers>
#include <vector>

#include "core/geometry.h"
#include "core/interval_set.h"
#include "core/scene.h"
#include "core/slice_kernel.h"
#include "tests/fuzz/fuzz_util.h"

namespace parapath::fuzz {
namespace {

constexpr double kPi = std::numbers::pi;
// How far inside a clear component, or outside an edge's interval, a rho must
// be for the reference's verdict to count: far above the kernel's rounding.
constexpr double kRhoMargin = 1e-6;

SliceParams DecodeSlice(ByteReader& in, double k) {
  const uint8_t mode = in.U8();
  if (mode % 2 == 0) {
    const uint32_t n = 4 + in.U32() % 999'997;
    uint32_t index;
    switch ((mode / 2) % 5) {
      case 0:
        index = 0;
        break;
      case 1:
        index = n / 2;
        break;
      case 2:
        index = n / 4;
        break;
      case 3:
        index = 3 * (n / 4);
        break;
      default:
        index = in.U32() % n;
        break;
    }
    return SliceParams::ForIndex(index, n, k);
  }
  double theta;
  switch ((mode / 2) % 8) {
    case 0:
      theta = 0.0;
      break;
    case 1:
      theta = kPi;
      break;
    case 2:
      theta = std::nextafter(0.0, 1.0);
      break;
    case 3:
      theta = std::nextafter(kPi, (mode & 64) ? 4.0 : 0.0);
      break;
    case 4:
      theta = 1e-150 * (1.0 + in.Unit());  // Around the degenerate threshold.
      break;
    case 5:
      theta = std::nextafter(2.0 * kPi, 0.0);
      break;
    default:
      theta = 2.0 * kPi * in.Unit();
      if (theta >= 2.0 * kPi) theta = 0.0;
      break;
  }
  return SliceParams::ForTheta(theta, k);
}

// d / k = (cos theta, sin theta) as the kernel means it.
Point2 UnitDirection(const SliceParams& p) {
  switch (p.kind) {
    case SliceKind::kTowardGoal:
      return {1.0, 0.0};
    case SliceKind::kTowardStart:
      return {-1.0, 0.0};
    case SliceKind::kRegular:
      break;
  }
  return {p.cos, p.sin};
}

// The curve of slice p with parameter rho in the frame:
// R(s) = (1 - s)^2 S + 2 s (1 - s) (C + rho d) + s^2 T.
RefCurve FrameCurve(const SliceParams& p, double rho) {
  const Point2 u = UnitDirection(p);
  return {{0.0, 0.0}, {0.5 + rho * p.k * u.x, rho * p.k * u.y}, {1.0, 0.0}};
}

// The planner's precondition (finding F2, fuzz_util.h): validation keeps
// every edge farther than FrameEndpointGuarantee(k) from S = (0, 0) and
// T = (1, 0), so edges closer than that are not judged against the reference.
// (The interval is still computed and checked for NaN and consistency.)
bool NearStartOrGoal(const Segment2& e, double k) {
  const double tol = FrameEndpointGuarantee(k);
  for (Point2 end : {Point2{0.0, 0.0}, Point2{1.0, 0.0}}) {
    if (RefPointSegmentDistance(end, e.a, e.b) <= tol) return true;
  }
  return false;
}

void CheckOne(const uint8_t* data, size_t size) {
  ByteReader in(data, size);
  const double k = 1.0 + std::abs(in.Number(1e6));
  const SliceParams p = DecodeSlice(in, k);
  const double bound = k + 1.0;

  EdgeArrays edges;
  const int shapes = in.U8() % 25;
  for (int i = 0; i < shapes && !in.empty(); ++i) {
    const uint8_t kind = in.U8();
    const int n = 2 + kind / 4 % 4;  // 2 to 5 points.
    std::vector<Point2> pts;
    for (int j = 0; j < n; ++j) pts.push_back({in.Number(bound), in.Number(bound)});
    switch (kind % 4) {
      case 0:
        edges.AppendSegment(pts[0], pts[1]);
        break;
      case 1:
        edges.AppendChain(pts);
        break;
      default:
        if (pts.size() >= 3) {
          edges.AppendRing(pts);
        } else {
          edges.AppendChain(pts);
        }
        break;
    }
  }
  const double probes[3] = {in.Unit(), in.Unit(), in.Unit()};

  if (Verbose()) {
    std::fprintf(stderr, "k %.17g theta %.17g kind %d sin %.17g cos %.17g g %.17g\n", k,
                 p.theta, static_cast<int>(p.kind), p.sin, p.cos, p.g);
  }

  // Edge by edge.
  std::vector<Interval> blocked;
  for (size_t i = 0; i < edges.num_edges(); ++i) {
    const Segment2 e = edges.edge(i);
    const Interval iv = EdgeBlockedInterval(e.a, e.b, p);
    if (Verbose()) {
      std::fprintf(stderr, "edge %zu (%.17g, %.17g)-(%.17g, %.17g): [%.17g, %.17g]\n", i,
                   e.a.x, e.a.y, e.b.x, e.b.y, iv.lo, iv.hi);
    }
    PARAPATH_FUZZ_CHECK(!std::isnan(iv.lo) && !std::isnan(iv.hi),
                        "edge %zu: interval [%.17g, %.17g] (theta %.17g)", i, iv.lo,
                        iv.hi, p.theta);
    // MapSlice skips an edge strictly on the far side of ST from the curves
    // (g > 0: y' > 0), which blocks only rho < 0. EdgeBlockedInterval may
    // still block everything for one that passes within rounding of S or T
    // (its conservative branch), so the reference skips them too.
    const bool far_side =
        p.kind == SliceKind::kRegular &&
        (p.g > 0.0 ? (e.a.y < 0.0 && e.b.y < 0.0) : (e.a.y > 0.0 && e.b.y > 0.0));
    if (!far_side) blocked.push_back(iv);
    if (NearStartOrGoal(e, k)) continue;  // The precondition (F2).
    for (double rho : probes) {
      if (!DefinitelyCrosses(FrameCurve(p, rho), e.a, e.b)) continue;
      PARAPATH_FUZZ_CHECK(
          !iv.is_empty() && rho >= iv.lo - kRhoMargin && rho <= iv.hi + kRhoMargin,
          "edge %zu (%.17g, %.17g)-(%.17g, %.17g): the curve at rho %.17g crosses it, "
          "but its interval is [%.17g, %.17g] (theta %.17g, k %.17g)",
          i, e.a.x, e.a.y, e.b.x, e.b.y, rho, iv.lo, iv.hi, p.theta, k);
    }
  }

  // The whole slice.
  SliceScratch scratch;
  const IntervalSet clear = MapSlice(edges, p, &scratch);
  const std::vector<Interval>& cv = clear.intervals();
  for (size_t j = 0; j < cv.size(); ++j) {
    PARAPATH_FUZZ_CHECK(std::isfinite(cv[j].lo) && std::isfinite(cv[j].hi) &&
                            cv[j].lo >= 0.0 && cv[j].lo < cv[j].hi && cv[j].hi <= 1.0,
                        "clear[%zu] = [%.17g, %.17g]", j, cv[j].lo, cv[j].hi);
    PARAPATH_FUZZ_CHECK(j == 0 || cv[j - 1].hi <= cv[j].lo,
                        "clear[%zu] = [%.17g, %.17g] after [%.17g, %.17g]", j, cv[j].lo,
                        cv[j].hi, cv[j - 1].lo, cv[j - 1].hi);
  }
  const IntervalSet expected = IntervalSet::UnionOf(&blocked).ComplementInUnit();
  if (Verbose()) {
    for (const Interval& iv : cv)
      std::fprintf(stderr, "clear [%.17g, %.17g]\n", iv.lo, iv.hi);
    for (const Interval& iv : expected.intervals()) {
      std::fprintf(stderr, "expected clear [%.17g, %.17g]\n", iv.lo, iv.hi);
    }
  }
  PARAPATH_FUZZ_CHECK(clear == expected,
                      "MapSlice gives %zu clear intervals, the edges one by one %zu",
                      clear.size(), expected.size());

  // Curves in the clear set cross nothing.
  for (size_t j = 0; j < cv.size() && j < 4; ++j) {
    if (!(cv[j].hi - cv[j].lo > 2.0 * kRhoMargin)) continue;
    for (double rho : {cv[j].lo + kRhoMargin, cv[j].mid(), cv[j].hi - kRhoMargin}) {
      const RefCurve curve = FrameCurve(p, rho);
      for (size_t i = 0; i < edges.num_edges(); ++i) {
        const Segment2 e = edges.edge(i);
        if (NearStartOrGoal(e, k)) continue;  // The precondition (F2).
        PARAPATH_FUZZ_CHECK(
            !DefinitelyCrosses(curve, e.a, e.b),
            "rho %.17g is in clear [%.17g, %.17g] but the curve crosses edge %zu "
            "(%.17g, %.17g)-(%.17g, %.17g) (theta %.17g, k %.17g)",
            rho, cv[j].lo, cv[j].hi, i, e.a.x, e.a.y, e.b.x, e.b.y, p.theta, k);
      }
    }
  }
}

}  // namespace
}  // namespace parapath::fuzz

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  parapath::fuzz::CheckOne(data, size);
  return 0;
}
