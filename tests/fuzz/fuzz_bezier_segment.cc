// libFuzzer target: a random quadratic Bezier curve against a random segment,
// through QuadraticBezier::Intersects, DistanceToSegment, DistanceToPoint and
// ArcLength (core/quadratic_bezier.h), judged by the sampled reference of
// fuzz_util.h.
//
// Input: a scale byte, a mode byte and five points (P0, P1, P2, A, B), each
// coordinate a ByteReader::Number. The mode makes degenerate shapes that random
// doubles would almost never hit: collinear control points (straight curves
// and cusps), a segment starting on the curve, a segment parallel to the
// chord, a zero-length segment, and everything shifted far from the origin.
//
// Checks (tol = 1e-9 * the largest coordinate magnitude):
//  - every distance is finite and >= 0, the arc length finite;
//  - Intersects => DistanceToSegment == 0 (the header's contract);
//  - a crossing the reference is sure of => Intersects;
//  - DistanceToSegment within [sampled lower - tol, sampled upper + tol], and
//    DistanceToSegment <= DistanceToPoint(A) + tol (A is on the segment);
//  - DistanceToPoint's s_at in [0, 1], attaining the distance it returns;
//  - chord <= ArcLength <= control polygon (within tol), and ArcLength >= the
//    length of the inscribed sampled polyline.

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdio>

#include "core/geometry.h"
#include "core/quadratic_bezier.h"
#include "tests/fuzz/fuzz_util.h"

namespace parapath::fuzz {
namespace {

double Dist(Point2 a, Point2 b) { return std::hypot(a.x - b.x, a.y - b.y); }

void CheckOne(const uint8_t* data, size_t size) {
  ByteReader in(data, size);
  // Coordinates up to 2^-12 ... 2^50 (about 1e15, SceneLimits' default).
  const double bound = std::ldexp(1.0, static_cast<int>(in.U8() % 63) - 12);
  const uint8_t mode = in.U8();
  auto point = [&] { return Point2{in.Number(bound), in.Number(bound)}; };
  Point2 p0 = point();
  Point2 p1 = point();
  Point2 p2 = point();
  Point2 a = point();
  Point2 b = point();
  if (mode & 1) {  // Collinear control points: u in [-1, 2].
    const double u = 3.0 * in.Unit() - 1.0;
    p1 = p0 + u * (p2 - p0);
  }
  if (mode & 2) a = RefCurve{p0, p1, p2}.At(in.Unit());       // A on the curve.
  if (mode & 4) b = a + (2.0 * in.Unit() - 1.0) * (p2 - p0);  // Parallel to the chord.
  if (mode & 8) b = a;                                        // A point.
  if (mode & 16) {                                            // Far from the origin.
    const Point2 shift{in.Number(1e15), in.Number(1e15)};
    p0 = p0 + shift;
    p1 = p1 + shift;
    p2 = p2 + shift;
    a = a + shift;
    b = b + shift;
  }

  if (Verbose()) {
    std::fprintf(stderr,
                 "P0 (%.17g, %.17g) P1 (%.17g, %.17g) P2 (%.17g, %.17g)\n"
                 "A (%.17g, %.17g) B (%.17g, %.17g)\n",
                 p0.x, p0.y, p1.x, p1.y, p2.x, p2.y, a.x, a.y, b.x, b.y);
  }

  const QuadraticBezier curve(p0, p1, p2);
  const RefCurve ref{p0, p1, p2};
  const Segment2 seg{a, b};
  const double scale = std::max(
      {ref.Scale(), std::abs(a.x), std::abs(a.y), std::abs(b.x), std::abs(b.y), 1e-300});
  const double tol = 1e-9 * scale;

  const bool hit = curve.Intersects(seg);
  const double dist = curve.DistanceToSegment(seg);
  PARAPATH_FUZZ_CHECK(std::isfinite(dist) && dist >= 0.0, "distance %.17g", dist);
  PARAPATH_FUZZ_CHECK(!hit || dist == 0.0, "Intersects but distance %.17g", dist);
  PARAPATH_FUZZ_CHECK(hit || !DefinitelyCrosses(ref, a, b),
                      "the curve crosses the segment but Intersects is false "
                      "(distance %.17g)",
                      dist);
  const DistanceBounds bounds = SampledDistance(ref, a, b);
  PARAPATH_FUZZ_CHECK(dist <= bounds.upper + tol, "distance %.17g > sampled %.17g", dist,
                      bounds.upper);
  PARAPATH_FUZZ_CHECK(dist >= bounds.lower - tol,
                      "distance %.17g < sampled lower bound %.17g", dist, bounds.lower);

  double s_at = -1.0;
  const double to_a = curve.DistanceToPoint(a, &s_at);
  PARAPATH_FUZZ_CHECK(std::isfinite(to_a) && to_a >= 0.0, "point distance %.17g", to_a);
  PARAPATH_FUZZ_CHECK(s_at >= 0.0 && s_at <= 1.0, "s_at %.17g", s_at);
  PARAPATH_FUZZ_CHECK(std::abs(Dist(ref.At(s_at), a) - to_a) <= tol,
                      "|R(s_at) - A| = %.17g but the distance is %.17g",
                      Dist(ref.At(s_at), a), to_a);
  PARAPATH_FUZZ_CHECK(dist <= to_a + tol, "segment distance %.17g > distance to A %.17g",
                      dist, to_a);
  const DistanceBounds a_bounds = SampledDistance(ref, a, a);
  PARAPATH_FUZZ_CHECK(to_a <= a_bounds.upper + tol && to_a >= a_bounds.lower - tol,
                      "point distance %.17g outside sampled [%.17g, %.17g]", to_a,
                      a_bounds.lower, a_bounds.upper);

  const double length = curve.ArcLength();
  const double polygon = Dist(p0, p1) + Dist(p1, p2);
  double polyline = 0.0;
  constexpr int kLengthSamples = 256;
  for (int i = 0; i < kLengthSamples; ++i) {
    polyline += Dist(ref.At(static_cast<double>(i) / kLengthSamples),
                     ref.At(static_cast<double>(i + 1) / kLengthSamples));
  }
  PARAPATH_FUZZ_CHECK(std::isfinite(length), "arc length %.17g", length);
  PARAPATH_FUZZ_CHECK(length >= Dist(p0, p2) - tol && length <= polygon + tol,
                      "arc length %.17g outside [chord %.17g, polygon %.17g]", length,
                      Dist(p0, p2), polygon);
  PARAPATH_FUZZ_CHECK(length >= polyline * (1.0 - 1e-9) - tol,
                      "arc length %.17g < inscribed polyline %.17g", length, polyline);
  const double kappa = curve.MaxCurvature();
  PARAPATH_FUZZ_CHECK(kappa >= 0.0, "max curvature %.17g", kappa);
}

}  // namespace
}  // namespace parapath::fuzz

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  parapath::fuzz::CheckOne(data, size);
  return 0;
}
