// Picking points of the CPS's clear area by objective (docs/design.md section 1,
// "Picking a path from the clear area"; the seed paper, sec. 3.3).
//
//   kShortest    least exact arc length. Length grows with rho on every slice
//                (it is convex in rho with its minimum at rho = 0), so each clear
//                interval's candidate sits just inside its lower end.
//   kSafest      largest exact clearance: clear intervals are scored at their
//                middles, and the best are refined by golden-section search in
//                rho.
//   kCpsCenter   the paper's largest inscribed circle of the clear area, in
//                the control-point plane (units of |Q_max - C|): the distance
//                from a candidate to the nearest blocked rho of any slice, or to
//                the outer circle rho = 1.
//   kWidestRange the paper's approximation: the middle of the widest clear
//                rho-range.
//   kFirstFound  any verified path, found fast (first_found.h): the planner maps
//                slices lazily in a fixed order and returns the first of
//                kShortest's candidates that passes verification. Its
//                candidates are kShortest's, so CandidateRanking ranks them as
//                kShortest does (the planner's fallback on a full CPS).
//
// The degenerate slices theta = 0 and theta = pi are mapped exactly but not
// offered as paths (their curves run along ST past the goal or the start and
// back); the straight segment ST (rho = 0) is offered whenever it is clear.
//
// Candidates come ranked best first; the planner returns the first one that
// passes verification. Pure functions; thread-safe.

#ifndef PARAPATH_CORE_PATH_SELECTION_H_
#define PARAPATH_CORE_PATH_SELECTION_H_

#include <cstdint>
#include <vector>

#include "core/cps.h"
#include "core/scene.h"

namespace parapath {

enum class Objective { kShortest, kSafest, kCpsCenter, kWidestRange, kFirstFound };

struct CpsPoint {
  double theta = 0.0;
  double rho = 0.0;
  double score = 0.0;  // Objective value; larger is better.
};

// How far inside a clear interval's blocked end a candidate sits, as a
// fraction of the rho range, and never more than a quarter of the interval.
inline constexpr double kEndInset = 1e-5;

// False for the degenerate slices theta = 0 and theta = pi, which are mapped
// but offer no candidates (see above).
[[nodiscard]] bool IsOfferedSlice(const CpsSlice& slice);

// kShortest's candidate of one clear interval of an offered slice: just
// inside its lower end, rho = lo + min(kEndInset, length / 4). False (no
// candidate) for an empty interval, and for an interval starting at rho = 0
// when the straight segment is clear (ST itself is shorter). Along a slice
// the candidates' lengths grow with rho.
[[nodiscard]] bool ShortestCandidateRho(const Interval& clear, bool straight_clear,
                                        double* rho);

// Scored points of the clear area, best first (higher score; ties go to the
// lower theta, then the lower rho), produced on demand:
//  - kShortest merges the slices lazily (length grows with rho along a slice),
//    so the first candidate costs one arc length per slice, and each further
//    one a single arc length;
//  - kWidestRange orders every clear interval by width;
//  - kSafest and kCpsCenter score the midpoints of the kScoredIntervals
//    widest intervals (all of them in most scenes) and refine the best
//    kRefinedIntervals by golden-section search.
// `edges` (the world edges kSafest measures clearance against) and `cps` must
// outlive the ranking. Not thread-safe; cheap to make one per plan.
class CandidateRanking {
 public:
  CandidateRanking(const Cps& cps, Objective objective, const EdgeArrays& edges);

  // The next best candidate; false when there is none left.
  [[nodiscard]] bool Next(CpsPoint* out);

 private:
  struct Entry {
    CpsPoint point;
    uint32_t slice = 0;  // kShortest: the slice and interval it came from.
    uint32_t interval = 0;
  };
  static bool Worse(const Entry& a, const Entry& b);
  void PushShortest(uint32_t slice, uint32_t interval);

  const Cps& cps_;
  Objective objective_;
  std::vector<Entry> heap_;  // Max-heap under Worse.
};

inline constexpr size_t kScoredIntervals = 1024;
inline constexpr size_t kRefinedIntervals = 8;

}  // namespace parapath

#endif  // PARAPATH_CORE_PATH_SELECTION_H_
