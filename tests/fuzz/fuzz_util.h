// Helpers shared by the libFuzzer targets in tests/fuzz/: a byte reader that
// turns fuzz input into numbers (and the writer make_corpus uses to build seeds
// in the same format), and an independent, sampled reference for "does this
// quadratic Bezier curve cross this segment" and "how far apart are they".
//
// The reference shares no code with core/quadratic_bezier.h, slice_kernel.h or
// path_verifier.h: it evaluates the Bernstein form itself and uses only sign
// tests and plain distances, so it can judge their answers. It is one-sided on
// purpose: DefinitelyCrosses is true only for a transversal crossing that no
// rounding can explain away, and SampledDistance brackets the exact distance
// between two bounds that hold whatever the curve does between samples.
//
// Everything here is header-only, pure and thread-compatible.

#ifndef PARAPATH_TESTS_FUZZ_FUZZ_UTIL_H_
#define PARAPATH_TESTS_FUZZ_FUZZ_UTIL_H_

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <iterator>
#include <limits>
#include <numbers>
#include <string>

#include "core/geometry.h"
#include "core/scene_validation.h"

namespace parapath::fuzz {

// Aborts (so that libFuzzer records a crash with this message) when `ok` is
// false. Unlike assert, it is never compiled out.
#define PARAPATH_FUZZ_CHECK(ok, ...)                                                \
  do {                                                                              \
    if (!(ok)) {                                                                    \
      std::fprintf(stderr, "%s:%d: check failed: %s\n  ", __FILE__, __LINE__, #ok); \
      std::fprintf(stderr, __VA_ARGS__);                                            \
      std::fprintf(stderr, "\n");                                                   \
      std::abort();                                                                 \
    }                                                                               \
  } while (false)

// True when PARAPATH_FUZZ_VERBOSE is set: the targets then print the values
// they decoded, to read a reproducer.
[[nodiscard]] inline bool Verbose() {
  static const bool verbose = std::getenv("PARAPATH_FUZZ_VERBOSE") != nullptr;
  return verbose;
}

// Finding F1 (docs/reliability.md), fixed: coordinates that differ by tiny
// non-zero amounts (below about 1e-77) used to underflow in QuadraticBezier
// and SolveQuadratic. The targets no longer skip such inputs; the reproducers
// in regressions/*/f1_* pin the fix.
//
// Finding F2 (docs/reliability.md): an edge that passes within rounding of S
// or T can lose its tangency contact in the slice kernel, so that curves
// crossing it are mapped clear. The kernel is not changed; instead validation
// refuses a start or goal within kEndpointEdgeTolerance * the workspace's
// extent of any edge (core/scene_validation.h), so the planner never maps
// such an edge. In the frame (lengths over |L|) that guarantee is a distance
// of at least kEndpointEdgeTolerance * R* / (sqrt(2) |L|) >
// kEndpointEdgeTolerance * k / 4 (R* <= sqrt(2) * the extent, k = 2 R* / |L|):
// fuzz_slice_kernel judges only edges farther than that from S and T.
[[nodiscard]] inline double FrameEndpointGuarantee(double k) {
  return kEndpointEdgeTolerance * k / 4.0;
}

// Reads fixed-size little-endian values from the front of the input; past
// its end every read returns zeros, so any input decodes to something.
class ByteReader {
 public:
  ByteReader(const uint8_t* data, size_t size) : data_(data), size_(size) {}

  [[nodiscard]] bool empty() const { return pos_ >= size_; }

  uint8_t U8() {
    uint8_t v = 0;
    Read(&v, 1);
    return v;
  }
  uint32_t U32() {
    uint32_t v = 0;
    Read(&v, 4);
    return v;
  }
  double RawDouble() {
    double v = 0.0;
    Read(&v, 8);
    return v;
  }

  // A finite double with |v| <= bound: a tag byte picks one of a few special
  // values (exact zeros, ones, halves and the previous value, where geometry
  // degenerates) or a raw double, folded into range when it is too large.
  double Number(double bound) {
    const uint8_t tag = U8();
    double v;
    switch (tag % 16) {
      case 0:
        v = 0.0;
        break;
      case 1:
        v = 1.0;
        break;
      case 2:
        v = -1.0;
        break;
      case 3:
        v = 0.5;
        break;
      case 4:
        v = last_;
        break;
      case 5:
        v = -last_;
        break;
      case 6:  // Next to the previous value.
        v = std::nextafter(last_, (tag & 16) ? bound : -bound);
        break;
      default:
        v = RawDouble();
        break;
    }
    if (!std::isfinite(v)) v = 0.0;
    if (std::abs(v) > bound) v = std::fmod(v, bound);
    last_ = v;
    return v;
  }

  // A double in [0, 1]: special values 0, 1, 0.5 and values next to them, or
  // a uniform one.
  double Unit() {
    const uint8_t tag = U8();
    switch (tag % 8) {
      case 0:
        return 0.0;
      case 1:
        return 1.0;
      case 2:
        return 0.5;
      case 3:
        return std::nextafter(0.0, 1.0);
      case 4:
        return std::nextafter(1.0, 0.0);
      default:
        return U32() / 4294967295.0;
    }
  }

 private:
  void Read(void* out, size_t n) {
    const size_t take = pos_ < size_ ? std::min(n, size_ - pos_) : 0;
    if (take > 0) std::memcpy(out, data_ + pos_, take);
    pos_ += n;
  }

  const uint8_t* data_;
  size_t size_;
  size_t pos_ = 0;
  double last_ = 0.0;
};

// Builds inputs that ByteReader reads back as the given values (for seeds).
class ByteWriter {
 public:
  void U8(uint8_t v) { bytes_.push_back(static_cast<char>(v)); }
  void U32(uint32_t v) { Append(&v, 4); }
  // Read back exactly by Number(bound) when |v| <= bound.
  void Number(double v) {
    U8(15);  // A raw double.
    Append(&v, 8);
  }
  // Read back by Unit() as v rounded to a multiple of 1 / (2^32 - 1).
  void Unit(double v) {
    U8(7);
    U32(static_cast<uint32_t>(std::clamp(v, 0.0, 1.0) * 4294967295.0));
  }
  [[nodiscard]] const std::string& bytes() const { return bytes_; }

 private:
  void Append(const void* p, size_t n) { bytes_.append(static_cast<const char*>(p), n); }
  std::string bytes_;
};

// ---- The sampled reference --------------------------------------------------

// R(s) = (1 - s)^2 p0 + 2 s (1 - s) p1 + s^2 p2, evaluated directly.
struct RefCurve {
  Point2 p0, p1, p2;

  [[nodiscard]] Point2 At(double s) const {
    const double t = 1.0 - s;
    return {t * t * p0.x + 2.0 * s * t * p1.x + s * s * p2.x,
            t * t * p0.y + 2.0 * s * t * p1.y + s * s * p2.y};
  }
  // An upper bound of the speed |R'(s)| on [0, 1]: R' is linear in s, so its
  // norm is convex and largest at an end.
  [[nodiscard]] double MaxSpeed() const {
    return 2.0 * std::max(std::hypot(p1.x - p0.x, p1.y - p0.y),
                          std::hypot(p2.x - p1.x, p2.y - p1.y));
  }
  [[nodiscard]] double Scale() const {
    return std::max({std::abs(p0.x), std::abs(p0.y), std::abs(p1.x), std::abs(p1.y),
                     std::abs(p2.x), std::abs(p2.y)});
  }
};

// Distance from p to the closed segment a-b, written out here. In long
// double (x87: a 15-bit exponent), so that squares of tiny or subnormal
// differences cannot underflow as they would in double.
[[nodiscard]] inline double RefPointSegmentDistance(Point2 p, Point2 a, Point2 b) {
  using F = long double;
  const F ex = F{b.x} - F{a.x};
  const F ey = F{b.y} - F{a.y};
  const F px = F{p.x} - F{a.x};
  const F py = F{p.y} - F{a.y};
  const F len2 = ex * ex + ey * ey;
  F t = 0.0L;
  if (len2 > 0.0L) t = std::clamp((px * ex + py * ey) / len2, F{0.0L}, F{1.0L});
  const F dx = px - t * ex;
  const F dy = py - t * ey;
  return static_cast<double>(std::sqrt(dx * dx + dy * dy));
}

// True only when the curve certainly crosses the segment a-b transversally:
// two consecutive samples R(s_i), R(s_i+1) lie on strictly opposite sides of
// the segment's line by more than rounding could move them, so the arc
// between them meets the line; and every point of that arc (all within
// h * MaxSpeed of R(s_i)) projects well inside the segment, so it meets the
// line inside the segment. False says nothing (a tangency, a crossing near an
// end of the segment or a sample too coarse). `samples` 0 picks enough that
// each sampled arc is shorter than a sixteenth of the segment (at most 16384).
[[nodiscard]] inline bool DefinitelyCrosses(const RefCurve& c, Point2 a, Point2 b,
                                            int samples = 0) {
  const double ex = b.x - a.x;
  const double ey = b.y - a.y;
  const double len2 = ex * ex + ey * ey;
  if (!(len2 > 0.0)) return false;
  const double len = std::sqrt(len2);
  if (samples <= 0) {
    const double n = std::ceil(16.0 * c.MaxSpeed() / len);
    samples = n > 64.0 ? static_cast<int>(std::min(n, 16384.0)) : 64;
  }
  const double scale = std::max(
      {c.Scale(), std::abs(a.x), std::abs(a.y), std::abs(b.x), std::abs(b.y), len});
  // |cross| ~ len * |R - a|, each term rounded at ~1e-16 relative: 1e-12 is
  // a wide margin.
  const double side_tol = 1e-12 * len * scale;
  const double reach = c.MaxSpeed() / samples;
  const double margin = (reach + 1e-12 * scale) / len;
  if (!(margin < 0.5)) return false;
  auto side = [&](Point2 r) { return ex * (r.y - a.y) - ey * (r.x - a.x); };
  Point2 prev = c.At(0.0);
  double prev_side = side(prev);
  for (int i = 1; i <= samples; ++i) {
    const Point2 r = c.At(static_cast<double>(i) / samples);
    const double r_side = side(r);
    if ((prev_side > side_tol && r_side < -side_tol) ||
        (prev_side < -side_tol && r_side > side_tol)) {
      const double t = ((prev.x - a.x) * ex + (prev.y - a.y) * ey) / len2;
      if (t > margin && t < 1.0 - margin) return true;
    }
    prev = r;
    prev_side = r_side;
  }
  return false;
}

// Bounds of the exact least distance between the curve and the segment from
// `samples` + 1 points of the curve: the least sampled distance is an upper
// bound, and every point of the curve lies within reach / 2 of a sample
// (reach = MaxSpeed / samples), so lower = upper - reach / 2 is a lower one.
struct DistanceBounds {
  double lower = 0.0;
  double upper = 0.0;
};

[[nodiscard]] inline DistanceBounds SampledDistance(const RefCurve& c, Point2 a, Point2 b,
                                                    int samples = 1024) {
  double best = std::numeric_limits<double>::infinity();
  for (int i = 0; i <= samples; ++i) {
    best = std::min(
        best, RefPointSegmentDistance(c.At(static_cast<double>(i) / samples), a, b));
  }
  const double reach = c.MaxSpeed() / samples;
  return {std::max(0.0, best - 0.5 * reach), best};
}

}  // namespace parapath::fuzz

#endif  // PARAPATH_TESTS_FUZZ_FUZZ_UTIL_H_
