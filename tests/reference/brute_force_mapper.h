// A brute-force reference for the Geometry Mapping slice kernel.
//
// It answers the question the kernel answers -- which rho in [0, 1] of one
// theta-slice give a curve that touches an edge -- by sampling, straight from
// docs/design.md section 1 in world coordinates, and shares no code with the kernel
// (it does not include slice_kernel.h, query_frame.h, cps_mapper.h or
// quadratic_bezier.h; it uses only the plain value types Point2, Segment2,
// Interval, Polygon2, Polyline2 and Scene from core/).
//
//   C = (S + T) / 2,  L = T - S,  R* = max_i |W_i - C|,
//   d(theta) = (2 R* / |L|) Rot(theta) L   (counter-clockwise rotation),
//   R(s; rho) = S + s L + 2 rho s (1 - s) d,   s in [0, 1].
//
// Method. For a fixed s in (0, 1) the point R(s; rho) moves on a straight line
// (direction d) as rho varies, so for each edge and each sample s a ray/segment
// intersection gives the rho (or, for an edge collinear with that line, the
// rho-range) whose curve passes through the edge at parameter s. For each edge:
//   1. sample s densely: 2047 uniform samples, geometric samples 2^-j and
//      1 - 2^-j (j = 12..50) towards the ends, plus a few seeds inside the
//      edge's own projection onto line ST (so that very short edges and edges
//      parallel to d are not stepped over);
//   2. group consecutive hit samples into runs;
//   3. refine each run: its ends by bisection in s on the hit predicate (an end
//      inside (0, 1) is where the hit point leaves the edge through one of its
//      ends, so the run's limit there is the rho of the one curve through that
//      end of the edge; a run that reaches the first or last sample runs off to
//      +-infinity because the curves all converge on S and T), and its interior
//      extremes by golden-section search in s around the best sampled ones;
//   4. each run blocks [min rho, max rho].
// All edges' blocked ranges are clipped to [0, 1], unioned and complemented.
//
// Resolution: points within touch_tolerance * R* of a sample's line count as
// on it (so a vertex on line ST, or an edge along d, is seen despite rounding),
// blocked ranges closer than merge_gap in rho are merged, and clear components
// no longer than merge_gap are dropped. The clear sets are closures, like the
// kernel's (interval_set.h). Differences from the kernel below these
// resolutions are not evidence either way.
//
// A BruteForceMapper is an immutable value; const methods are thread-safe.

#ifndef PARAPATH_TESTS_REFERENCE_BRUTE_FORCE_MAPPER_H_
#define PARAPATH_TESTS_REFERENCE_BRUTE_FORCE_MAPPER_H_

#include <cstdint>
#include <vector>

#include "core/geometry.h"
#include "core/interval_set.h"
#include "core/scene.h"

namespace parapath::reference {

struct BruteForceOptions {
  int uniform_samples = 2048;      // s = i / uniform_samples, 0 < i < uniform_samples.
  int geometric_first = 12;        // s = 2^-j and 1 - 2^-j for j in
  int geometric_last = 50;         //   [geometric_first, geometric_last].
  int seeds_per_edge = 9;          // Extra samples across an edge's own s-range.
  double touch_tolerance = 1e-12;  // Relative to R*.
  double merge_gap = 1e-12;        // In rho.
};

class BruteForceMapper {
 public:
  // The edges are the workspace ring, every obstacle ring and every wall chain
  // of `scene`, enumerated here from the polygons (not from scene.edges()).
  // REQUIRES: start != goal, the workspace has at least one vertex.
  BruteForceMapper(Point2 start, Point2 goal, const Scene& scene,
                   const BruteForceOptions& options = BruteForceOptions());
  // Explicit edges; `workspace` only sets R*.
  BruteForceMapper(Point2 start, Point2 goal, const Polygon2& workspace,
                   std::vector<Segment2> edges,
                   const BruteForceOptions& options = BruteForceOptions());

  [[nodiscard]] double r_star() const { return r_star_; }
  [[nodiscard]] const std::vector<Segment2>& edges() const { return edges_; }

  // d(theta_index) for theta_index = 2 pi index / n. Index 0 and index n / 2
  // use cos = +-1, sin = 0 exactly, so d is parallel to L there.
  // REQUIRES: n > 0, index < n.
  [[nodiscard]] Point2 Direction(uint32_t index, uint32_t n) const;
  // d for a rotation given by its cosine and sine.
  [[nodiscard]] Point2 DirectionFromCosSin(double cos_theta, double sin_theta) const;

  // The clear rho-intervals (closures, sorted, inside [0, 1]) of a slice.
  [[nodiscard]] std::vector<Interval> ClearIntervals(uint32_t index, uint32_t n) const;
  [[nodiscard]] std::vector<Interval> ClearIntervalsFor(Point2 d) const;
  // The blocked rho-ranges of every edge for direction d, clipped to [0, 1],
  // unioned and sorted.
  [[nodiscard]] std::vector<Interval> BlockedIntervalsFor(Point2 d) const;
  // The rho-ranges one edge blocks for direction d, one per run of hit samples,
  // not clipped (ends may be +-infinity). Empty when the edge blocks nothing.
  [[nodiscard]] std::vector<Interval> EdgeBlocked(const Segment2& edge, Point2 d) const;

  // The cruder check: the curve (d, rho) drawn as a polyline of `pieces`
  // chords (denser towards S and T: s_j = (1 - cos(pi j / pieces)) / 2), tested
  // against every edge by exact orientation tests. True when a chord touches
  // or crosses an edge.
  [[nodiscard]] bool PolylineTouchesEdges(Point2 d, double rho, int pieces) const;

 private:
  struct Scratch;  // Buffers reused across edges (defined in the .cc).

  void Init();
  void EdgeBlockedInto(const Segment2& edge, Point2 d, Scratch* scratch,
                       std::vector<Interval>* out) const;

  Point2 start_;
  Point2 goal_;
  Point2 l_;  // T - S.
  double r_star_ = 0.0;
  std::vector<Segment2> edges_;
  BruteForceOptions options_;
  std::vector<double> samples_;  // Sorted, inside (0, 1).
};

// Helpers for tests that build their own scenes: even-odd point-in-ring and
// the distance from a point to a closed segment. Independent of core/geometry.
[[nodiscard]] bool PointInRing(const std::vector<Point2>& ring, Point2 p);
[[nodiscard]] double DistanceToSegment(Point2 p, Point2 a, Point2 b);
// Every edge of `scene` (workspace ring, obstacle rings, wall chains).
[[nodiscard]] std::vector<Segment2> SceneSegments(const Scene& scene);

}  // namespace parapath::reference

#endif  // PARAPATH_TESTS_REFERENCE_BRUTE_FORCE_MAPPER_H_
