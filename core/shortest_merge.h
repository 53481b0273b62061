// Exact lazy SHORTEST: the candidates that SHORTEST would verify, in the
// order it would verify them, found while mapping only the slices, and within
// them only the edges and the rho-range, that can still hold the answer.
//
// SHORTEST (path_selection.h, planner.h) maps every theta-slice with every
// edge, then pops candidates from a heap that holds each slice's next
// candidate (ShortestCandidateRho of its clear intervals, in increasing rho)
// and the straight segment ST, best first by (arc length, theta, rho); in 3D
// (planner3.h) the planes' rankings are merged by (arc length, plane), which
// pops the same sequence as one heap of every plane's slices under the key
// (arc length, plane, theta, rho). The first popped candidate that passes the
// closed-form verification is the answer. RunShortestMerge replays that heap
// with partial knowledge of the slices and returns the same answer, bit for
// bit, having verified the same candidates. Why it may skip work:
//
// 1. Arc length grows with rho on every offered slice. In the query's
//    normalised frame (query_frame.h: S = (0, 0), T = (1, 0), lengths in
//    units of |L|) the curve of slice theta at rho is
//      R(s) = (S - 2Q + T) s^2 + 2 (Q - S) s + S                    (eq. 2),
//    Q = C + rho d(theta) (eq. 5), d = k e with e = (cos theta, sin theta)
//    and k = 2 R* / |L| (eqs. 3-4). Differentiating eq. 6,
//      R'(s) = (T - S) + 2 rho (1 - 2 s) (Q_max - C) = (1, 0) + m w e,
//    with m = 2 k rho and w = 1 - 2 s; substituting w for s,
//      len(m) = (|L| / 2) integral_{-1}^{1} |(1, 0) + m w e| dw.
//    (a) len(-m) = len(m) (w -> -w).
//    (b) len is convex in m: for each w, m -> |(1, 0) + m w e| is a norm of
//        a function affine in m.
//    (c) When sin theta != 0 it is strictly convex: (1, 0) and e are then
//        independent, so for w != 0 the triangle inequality between two
//        different values of m is strict (equality needs parallel vectors).
//    For 0 <= m1 < m2 write m1 = lambda m2 + (1 - lambda) (-m2) with
//    lambda = (1 + m1 / m2) / 2 in [1/2, 1): by (c) and (a),
//    len(m1) < lambda len(m2) + (1 - lambda) len(-m2) = len(m2). So on every
//    offered slice (theta != 0, pi) the arc length is strictly increasing in
//    rho >= 0, from len(0) = |L| (ST). Since (theta, -rho) is the curve of
//    (theta + pi, rho), that is monotonicity in |rho| on each side of ST, as
//    the paper's bundle (Fig. 4) suggests; its smallest clear rho is its
//    shortest curve (sec. 3.3, "the smallest value of rho"). On theta = 0
//    and pi, len is only nondecreasing (flat while the curve does not
//    overshoot); those slices offer no candidate. shortest_merge_test checks
//    the monotonicity numerically on seeded cases with the independent
//    ArcLength and a quadrature of its own.
//
// 2. The ellipse. A curve of length <= X from S to T lies in
//    E(X) = {P : |PS| + |PT| <= X} (ellipse_filter.h). |PS| + |PT| is
//    2-Lipschitz in P, so every point of E(X - 2 eta) is at least eta away
//    from every point outside E(X).
//
// 3. A level. Mapping a slice with only the kernel edges that meet E(X)
//    gives a clear set G that contains the full one F: each edge's blocked
//    interval is computed from that edge's own two vertices (the same doubles,
//    in the same direction, as in the full layout: slice_kernel.h), and the
//    clear set is the complement of the union of the intervals
//    (interval_set.h), so dropping intervals only grows it. An edge dropped
//    by the level keeps a distance of at least eta from every curve of
//    length <= Lambda = X - 2 eta, so its blocked interval, exactly, starts
//    beyond rho_e, the rho whose curve has length Lambda (unique by 1). We
//    rely on the kernel's rounding moving an interval's ends by far less
//    than eta: eta is 1e-8 of the scene's magnitude (about 4e7 ulps), as the
//    kernel's own triangle test relies on its 1e-9 margin. So F and G are
//    the same set on [0, rho_e], and, components being closures:
//      - a component of G with hi < rho_e is a component of F, bit for bit;
//      - a component of G with lo < rho_e <= hi starts a component of F at
//        the same lo that reaches rho_e or beyond;
//      - every other component of F lies inside a component of G and beyond
//        rho_e.
//    Whether rho < rho_e is decided on the computed arc length with a margin
//    tau (ArcLength(rho) <= Lambda - tau), tau being 1e-10 of the magnitude,
//    far above ArcLength's rounding (a few ulps of the coordinates times the
//    1e3 bound of its closed form's cancellation, quadratic_bezier.cc).
//    AnalyseSlice turns this into an exact prefix of the slice's candidate
//    list, bit for bit what CandidateRanking computes from F (the same rho,
//    the same ArcLength), and a bound: every later candidate of the slice has
//    a computed arc length > bound (+inf when the prefix is the whole list).
//    A level with every edge (X = +inf) is F itself.
//
// 4. The replay. Each list (a slice of a plane, or ST of a plane) is known up
//    to some point; past it every candidate is longer than the list's bound.
//    The best known head h is what the full heap pops next whenever
//    length(h) <= the bound of every list whose known part is used up: their
//    next candidates are strictly longer, so h beats them without a tie, and
//    every other list shows its true head. Otherwise the lists in the way are
//    mapped again at a higher level (their known prefixes only grow), until
//    h can be popped. Popped candidates are verified in the full heap's
//    order, so the first accepted one is its answer, with the same count of
//    candidates checked. Nothing depends on the thread count: mapping is per
//    slice and deterministic, and every decision is taken on the calling
//    thread from the mapped values.
//
// 5. What gets mapped. Every bound starts at |L| (no curve is shorter than
//    ST). A probe maps a few slices of FIRST_FOUND's order (first_found.h:
//    the two perpendiculars, then spread evenly) at a generous level until
//    one offers a candidate, of length l. Then every other slice is mapped
//    once at a level of about l: only the edges that meet E(l) (plus margins),
//    and only the rho-range of curves up to about l is trusted, which is all
//    that can beat a candidate of length l. A slice whose smallest admissible
//    rho already gives a curve longer than l keeps that as its bound and is
//    never mapped again. When the candidates of length about l all fail
//    verification, the slices in the way are mapped at higher levels. With
//    no candidate at all (NO_PARABOLIC_PATH, or only narrow passages), every
//    slice ends up mapped with every edge, and the caller runs SHORTEST's
//    usual selection on that full CPS (its proof and its errors).
//
// Thread-safe: RunShortestMerge may run concurrently with itself; a source
// is used by one run at a time.

#ifndef PARAPATH_CORE_SHORTEST_MERGE_H_
#define PARAPATH_CORE_SHORTEST_MERGE_H_

#include <cstddef>
#include <cstdint>
#include <limits>
#include <vector>

#include "absl/status/statusor.h"
#include "core/cps.h"
#include "core/query_frame.h"
#include "core/stop_token.h"

namespace parapath {

// The margins of 3 above, relative to the scene's magnitude (MergeConfig).
inline constexpr double kLevelMargin = 1e-8;   // eta / magnitude
inline constexpr double kLengthSlack = 1e-10;  // tau / magnitude

inline constexpr double kUnbounded = std::numeric_limits<double>::infinity();

// tau for a length (shortest_merge.h, 3): kLengthSlack (|length| + magnitude).
[[nodiscard]] double MergeSlack(double length, double magnitude);
// The length the replay asks a level for when its best known candidate has
// length `target` (ST's case: target = |L|), `base` = |L|.
[[nodiscard]] double LevelLengthFor(double target, double base, double magnitude);

// One of SHORTEST's candidates: its rho and computed arc length.
struct MergeCandidate {
  double rho = 0.0;
  double length = 0.0;
};

// What one mapping of a slice tells about its list of candidates.
struct SliceKnowledge {
  std::vector<MergeCandidate> known;  // An exact prefix of the list.
  double bound = 0.0;  // Every later candidate is longer; kUnbounded: none.
};

// The arc length of slice theta's curve at rho: ArcLength of
// {frame.start(), frame.ControlPoint(theta, rho), frame.goal()}, exactly as
// CandidateRanking computes it.
[[nodiscard]] double CandidateLength(const QueryFrame& frame, double theta, double rho);

// Bounds of the exact arc length of the curve of slice theta at rho (world
// units; `base` = |L|, k = 2 R* / |L|), without transcendental functions:
// below, the chords through R(0), R(1/4), ..., R(1) (nondecreasing in rho:
// a sum of norms of functions affine in m, even in m); above, the control
// polygons of the curve's four quarters; each widened by 1e-12 for rounding.
[[nodiscard]] double LengthBelow(double sin_theta, double cos_theta, double k,
                                 double base, double rho);
[[nodiscard]] double LengthAbove(double sin_theta, double cos_theta, double k,
                                 double base, double rho);

// The known prefix and bound of one offered slice whose clear set (after any
// curvature cut, as CandidateRanking sees it) was computed at a level exact
// for every curve of length <= `exact_length` (kUnbounded: every edge).
// sin_theta and cos_theta are those of slice.theta; `magnitude` as in
// MergeConfig.
[[nodiscard]] SliceKnowledge AnalyseSlice(const CpsSlice& slice, double sin_theta,
                                          double cos_theta, bool straight_clear,
                                          double exact_length, const QueryFrame& frame,
                                          double magnitude);

// A list of the replay: `slice` of `plane`, or ST of `plane` (kStraight).
struct MergeList {
  static constexpr uint32_t kStraight = std::numeric_limits<uint32_t>::max();
  uint32_t plane = 0;
  uint32_t slice = 0;
};

// What RunShortestMerge needs mapped and verified.
class MergeSource {
 public:
  virtual ~MergeSource() = default;

  struct Mapped {
    CpsSlice slice;    // The clear set after any curvature cut.
    double sin = 0.0;  // sin and cos of slice.theta.
    double cos = 0.0;
    double exact_length = 0.0;  // >= the length asked for; kUnbounded: every edge.
  };
  // Maps every slice of `lists` (none is ST) at one level exact for every
  // curve of length <= `length` (or more), out[i] for lists[i]. May use the
  // pool; must be deterministic.
  virtual absl::Status Map(double length, const std::vector<MergeList>& lists,
                           std::vector<Mapped>* out) = 0;
  // True when the level Map would use for `length` has no edge at all (every
  // slice is then clear on [0, 1]), so that the replay may skip mapping.
  virtual bool LevelIsEmpty(double length) = 0;
  // The planner's verdict on the candidate (theta, rho) of `plane`
  // (theta = rho = 0: ST): true when accepted.
  virtual bool Accept(uint32_t plane, double theta, double rho) = 0;
  // A lower bound of the computed arc length of every candidate of `list`
  // found without mapping it (kUnbounded: it has none); -kUnbounded when
  // the source knows none. `length` is that of the level the replay would
  // map it at; a bound of `enough` or more is all the replay needs. The
  // replay skips mapping a list whose bound already clears the candidate it
  // wants to pop.
  virtual double SliceLowerBound(const MergeList& list, double length, double enough) = 0;
};

struct MergeConfig {
  const QueryFrame* frame = nullptr;  // Of every plane: candidates' lengths.
  uint32_t planes = 1;
  uint32_t theta_slices = 0;
  // Per plane: rho = 0 (ST) is clear in it (Cps::straight_clear).
  std::vector<uint8_t> straight_clear = {0};
  // The largest coordinate magnitude of S, T and the control points that
  // matter: max |S|, |T| coordinates + 2 R*, in the frame's units.
  double magnitude = 1.0;
  // Slices to probe, in order (FirstFoundSliceOrder), mapped in batches of
  // 1, 2, 4, ... until one offers a candidate or kMaxProbeSlices are done;
  // batch i at a level exact for curves of length <= probe_lengths[i] (the
  // last entry for the later batches). Without a candidate after the probe,
  // the replay stops (MergeOutcome::kNoCandidate).
  std::vector<uint32_t> probe_order;
  std::vector<double> probe_lengths = {kUnbounded};
  // The planes the probe maps those slices in; empty: every plane.
  std::vector<uint32_t> probe_planes;
};

inline constexpr uint32_t kMaxProbeSlices = 15;

struct MergeOutcome {
  // kAccepted: the planner's answer. kExhausted: no candidate was accepted
  // (every slice was then mapped with every edge, or bounded with no
  // candidate). kNoCandidate: the probe found no candidate at all (a
  // NO_PARABOLIC_PATH, or only narrow passages), so the lazy replay is
  // unlikely to pay. kInconsistent: a slice mapped at two levels gave
  // prefixes that disagree, which 3 rules out. In all three the caller maps
  // the full CPS and runs SHORTEST's usual selection on it, which is exact.
  enum class Kind { kAccepted, kExhausted, kNoCandidate, kInconsistent };
  Kind kind = Kind::kExhausted;
  uint32_t plane = 0;
  double theta = 0.0;  // 0, 0 for ST.
  double rho = 0.0;
  double length = 0.0;
  uint32_t candidates_checked = 0;
  uint32_t mappings = 0;  // Slice mappings, over all levels.
};

// REQUIRES: config.frame set; every offered slice index (not 0, not
// theta_slices / 2 for even theta_slices) of every plane is a list; the
// source maps them.
[[nodiscard]] absl::StatusOr<MergeOutcome> RunShortestMerge(const MergeConfig& config,
                                                            MergeSource* source,
                                                            const StopToken& stop);

}  // namespace parapath

#endif  // PARAPATH_CORE_SHORTEST_MERGE_H_
