// The Geometry Mapping slice kernel (docs/design.md section 1; the seed paper,
// Namgung, "A Global Collision-Free Path Planning Using Parametric Parabola
// Through Geometry Mapping of Obstacles in Robot Work Space", sec. 3.2).
//
// For one slice theta, every curve of the bundle is R(s) = S + s L + 2 rho s(1-s) d
// (eq. 6). In the query's normalised frame (query_frame.h) write a point in
// oblique coordinates P = S + s L + u d; then
//
//   s = x' - y' cot(theta),   u = y' / (k sin(theta))              (eq. 7)
//
// and a point with 0 < s < 1 lies on exactly one curve of the bundle,
//
//   rho(P) = u / (2 s (1 - s)) = g * y' / (s (1 - s)),  g = 1 / (2 k sin theta)
//                                                                   (eq. 8).
//
// Along an edge's line y' = alpha + beta s (alpha at s = 0, gamma = alpha + beta
// at s = 1) the function f(s) = y' / (s (1 - s)) is stationary where
//
//   beta s^2 + 2 alpha s - alpha = 0,
//
// the tangency contact of eqs. 10-13 in another form: it has a root in (0, 1)
// exactly when alpha * gamma > 0, at s* = |alpha| / (|alpha| + sqrt(alpha gamma)),
// where f(s*) = sign(alpha) (sqrt|alpha| + sqrt|gamma|)^2, which is eq. 12's
// larger root (B + 2C + 2 sqrt((B + C) C)) / A up to the common factor.
//
// The part of an edge inside the strip 0 < s < 1 is connected and rho is
// continuous on it, so each edge blocks exactly one closed rho-interval:
// [min rho, max rho] over the piece's ends and s*. A piece that reaches s = 0
// or s = 1 at y' > 0 makes it unbounded above (y' < 0: below).
//
// theta = 0 and theta = pi (d parallel to L) are handled exactly on their own:
// every curve lies on line ST, covering x' in [0, sigma_max] (theta = 0) or
// [sigma_min, 1] (theta = pi), with sigma_max = (m + 1)^2 / (4 m) for
// m = 2 k rho > 1 (else 1), and sigma_min = 1 - sigma_max.
//
// All functions are pure and thread-safe.

#ifndef PARAPATH_CORE_SLICE_KERNEL_H_
#define PARAPATH_CORE_SLICE_KERNEL_H_

#include <cstdint>
#include <vector>

#include "core/geometry.h"
#include "core/interval_set.h"
#include "core/query_frame.h"
#include "core/scene.h"

namespace parapath {

enum class SliceKind {
  kRegular,
  kTowardGoal,   // theta = 0: curves on line ST overshooting T.
  kTowardStart,  // theta = pi: curves on line ST overshooting S.
};

// The per-slice constants of the kernel.
struct SliceParams {
  double theta = 0.0;
  SliceKind kind = SliceKind::kRegular;
  double sin = 0.0;  // sin(theta), kRegular only.
  double cos = 0.0;  // cos(theta), kRegular only.
  double cot = 0.0;  // cot(theta), kRegular only.
  double g = 0.0;    // 1 / (2 k sin theta), kRegular only.
  double k = 1.0;    // 2 R* / |L|.

  // theta_index = 2 pi index / n. Index 0 and index n/2 (n even) are the exact
  // degenerate slices, decided by index rather than by sin(theta) == 0.
  // REQUIRES: n > 0, index < n, k > 0.
  [[nodiscard]] static SliceParams ForIndex(uint32_t index, uint32_t n, double k);
  // The same for an arbitrary theta in [0, 2 pi): exactly 0 and pi, and within
  // |sin theta| < 1e-150 of them, are the degenerate slices.
  [[nodiscard]] static SliceParams ForTheta(double theta, double k);
  // ForTheta with sin(theta) and cos(theta) given (e.g. from a table); the
  // same result, bit for bit, when they are std::sin and std::cos of theta.
  [[nodiscard]] static SliceParams FromTrig(double theta, double sin, double cos,
                                            double k);
};

// The rho-interval blocked by the edge a-b (normalised frame) in slice p,
// before clipping to [0, 1]. Ends may be +-infinity; Interval::Empty() when the
// edge blocks no curve of the slice.
[[nodiscard]] Interval EdgeBlockedInterval(Point2 a, Point2 b, const SliceParams& p);

// One query's edges in the normalised frame, laid out for MapSlice: the
// vertices of EdgeChains (scene.h) as structure-of-arrays coordinates, so a
// slice transforms each vertex once and reads an edge's two ends from two
// contiguous arrays (no gathers). Two sections:
//   chains    vertex slots [0, chain_pairs]; pair j joins slots j and j + 1
//             (chains of two or more edges: inner vertices serve two edges);
//   segments  lone edges: first ends in slots [seg_begin, seg_begin + seg_pairs),
//             second ends seg_pairs slots further on.
// link[j] is all ones when the pair starting at slot j is an edge. The
// sections are padded (link 0, vertices at s = 2, y' = 0) so that vector code
// may read whole blocks. A plain value; const use is thread-safe.
struct SliceEdges {
  // Lanes of the widest vector code; section sizes are multiples of it.
  static constexpr size_t kPad = 8;
  // Pairs per culling block: each block of a section has a bounding box, and
  // a slice skips every block wholly on the far side of ST or wholly outside
  // the strip 0 < s < 1 (exact tests: s = x' - y' cot is monotone in x' and
  // y' also after rounding, so the box's bound holds for every vertex).
  static constexpr size_t kBlock = 64;

  std::vector<double> x;
  std::vector<double> y;
  std::vector<uint64_t> link;  // one per vertex slot
  size_t chain_pairs = 0;
  size_t seg_begin = 0;
  size_t seg_pairs = 0;
  size_t num_edges = 0;
  // Per block (chains' blocks first, then the segments'): x' min, x' max,
  // y' min, y' max over the ends of its edges (+-inf when it has none).
  std::vector<double> boxes;

  // The slot of the far end of the pair starting at slot j.
  [[nodiscard]] size_t far_end(size_t j) const {
    return j < seg_begin ? j + 1 : j + seg_pairs;
  }

  // `frame_edges` in the frame, walked by `chains` (EdgeChains::Build of the
  // same edges, or of the world edges it was transformed from: same indices).
  [[nodiscard]] static SliceEdges Build(const EdgeArrays& frame_edges,
                                        const EdgeChains& chains);
  // The same with frame_edges.chains, or chains built here when it has none.
  [[nodiscard]] static SliceEdges Build(const EdgeArrays& frame_edges);
  // The same from edges in world coordinates, each vertex taken to the frame
  // as it is laid out (QueryFrame::ToFrame, so bit for bit the layout of
  // Build(frame.ToFrame(world_edges), chains)), without the intermediate
  // arrays.
  [[nodiscard]] static SliceEdges Build(const EdgeArrays& world_edges,
                                        const EdgeChains& chains,
                                        const QueryFrame& frame);

  // True when no edge meets the segment ST, (0, 0)-(1, 0) in the frame: rho = 0
  // in every slice (Cps::straight_clear). Exact (SegmentsIntersect).
  [[nodiscard]] bool StraightClear() const;
};

// Reusable buffers for MapSlice; one per thread.
struct SliceScratch {
  std::vector<double> s;         // Per-vertex oblique coordinate s.
  std::vector<double> f;         // Per-vertex y' / (s (1 - s)), used when 0 < s < 1.
  std::vector<uint32_t> hard;    // Pairs left to the exact scalar path.
  std::vector<Interval> middle;  // Blocked intervals inside (0, 1).
  ClearSetBuilder blocked;
  SliceEdges edges;  // For the EdgeArrays overload of MapSlice only.
};

// The clear rho-set of slice p for edges in the normalised frame. Each edge
// goes through, in order: the side of ST (an edge wholly on the side away from
// the slice's curves blocks only rho < 0), the strip 0 < s < 1, and the
// triangle S, Q_max, T (docs/design.md section 1: the curves with rho in [0, 1]
// lie inside it, so an edge wholly outside one of its sides blocks only
// rho > 1; the test keeps a relative margin of 1e-9 so that it never drops an
// edge whose computed interval would reach 1). An edge with both ends inside
// the strip and no stationary point of rho between them (the common case,
// decided without division) blocks [min, max] of its ends' rho; that part is
// vectorised (AVX-512 or AVX2 when the CPU has it, chosen at run time;
// otherwise the same operations one edge at a time, with the same results bit
// for bit: no FMA, and every operation is IEEE-rounded alike).
// Every other edge takes EdgeBlockedInterval's exact path.
[[nodiscard]] IntervalSet MapSlice(const SliceEdges& edges, const SliceParams& p,
                                   SliceScratch* scratch);
// The same for EdgeArrays in the frame (builds SliceEdges per call: for tests
// and one-off slices; the mapper builds them once per query).
[[nodiscard]] IntervalSet MapSlice(const EdgeArrays& frame_edges, const SliceParams& p,
                                   SliceScratch* scratch);

namespace internal {
enum class KernelIsa { kScalar, kAvx2, kAvx512 };
[[nodiscard]] bool KernelIsaSupported(KernelIsa isa);
// The instruction set MapSlice uses on this CPU: the widest supported, capped
// by the environment variable PARAPATH_KERNEL_ISA (scalar, avx2) when set.
[[nodiscard]] KernelIsa DefaultKernelIsa();
// MapSlice with the given instruction set, for tests that compare them.
// REQUIRES: the CPU supports `isa`.
[[nodiscard]] IntervalSet MapSliceWith(KernelIsa isa, const SliceEdges& edges,
                                       const SliceParams& p, SliceScratch* scratch);
}  // namespace internal

}  // namespace parapath

#endif  // PARAPATH_CORE_SLICE_KERNEL_H_
