// Closed intervals and sets of them on the unit range [0, 1] of rho.
//
// The slice kernel produces one closed blocked interval per edge; the mapper
// unions them and takes the complement, which is the slice's clear set. A
// clear component is relatively open in [0, 1] (its ends touch an obstacle,
// except an end at rho = 0 when the straight segment ST is free); it is stored
// by its closure [lo, hi].
//
// Plain copyable values; const methods are safe to share between threads.

#ifndef PARAPATH_CORE_INTERVAL_SET_H_
#define PARAPATH_CORE_INTERVAL_SET_H_

#include <cstddef>
#include <cstdint>
#include <utility>
#include <vector>

namespace parapath {

struct Interval {
  double lo = 0.0;
  double hi = 0.0;

  [[nodiscard]] static Interval Empty() { return {1.0, 0.0}; }
  [[nodiscard]] bool is_empty() const { return !(lo <= hi); }
  [[nodiscard]] double length() const { return is_empty() ? 0.0 : hi - lo; }
  [[nodiscard]] double mid() const { return 0.5 * (lo + hi); }
  [[nodiscard]] bool Contains(double v) const { return lo <= v && v <= hi; }
  [[nodiscard]] bool ApproxEquals(const Interval& o, double max_error) const;
  friend bool operator==(const Interval& a, const Interval& b) {
    return a.lo == b.lo && a.hi == b.hi;
  }
};

// A sorted list of disjoint, non-touching closed intervals inside [0, 1].
class IntervalSet {
 public:
  friend class ClearSetBuilder;

  IntervalSet() = default;

  [[nodiscard]] static IntervalSet Empty() { return {}; }
  [[nodiscard]] static IntervalSet Unit() { return IntervalSet({{0.0, 1.0}}); }

  // Clips each interval to [0, 1], drops empty ones, sorts and merges
  // overlapping or touching intervals. Uses `intervals` as scratch: it is left
  // clipped, filtered and sorted.
  [[nodiscard]] static IntervalSet UnionOf(std::vector<Interval>* intervals);

  // The closure of [0, 1] minus this set: the components left between the
  // intervals. A component is dropped only when it has zero length.
  [[nodiscard]] IntervalSet ComplementInUnit() const;

  [[nodiscard]] const std::vector<Interval>& intervals() const { return intervals_; }
  [[nodiscard]] bool empty() const { return intervals_.empty(); }
  [[nodiscard]] size_t size() const { return intervals_.size(); }
  [[nodiscard]] double Measure() const;
  // True when v lies in some interval (ends included).
  [[nodiscard]] bool Contains(double v) const;
  // Distance from v to the nearest interval (0 inside); +inf for an empty set.
  [[nodiscard]] double DistanceTo(double v) const;

  [[nodiscard]] bool ApproxEquals(const IntervalSet& o, double max_error) const;
  friend bool operator==(const IntervalSet& a, const IntervalSet& b) {
    return a.intervals_ == b.intervals_;
  }

 private:
  // REQUIRES: sorted, disjoint, inside [0, 1].
  explicit IntervalSet(std::vector<Interval> sorted) : intervals_(std::move(sorted)) {}

  std::vector<Interval> intervals_;
};

// Collects closed intervals (any range, +-infinity allowed) and builds the
// union's complement in [0, 1]. Intervals that reach 0 or 1 are folded into two
// caps as they arrive, and intervals hidden under a cap are dropped before the
// sort, so a dense slice sorts only the few intervals between the caps.
// Reusable: Reset() keeps the buffer's capacity. Not thread-safe.
class ClearSetBuilder {
 public:
  void Reset();
  void Add(Interval blocked) {
    if (!(blocked.lo <= blocked.hi) || blocked.hi < 0.0 || blocked.lo > 1.0) return;
    if (blocked.lo <= 0.0) {
      if (blocked.hi > zero_cap_) zero_cap_ = blocked.hi;
    } else if (blocked.hi >= 1.0) {
      if (blocked.lo < one_cap_) one_cap_ = blocked.lo;
    } else {
      middle_.push_back(blocked);
    }
  }
  // The three branches of Add, for a caller that has classified a non-empty
  // interval itself (the vectorised kernel): lo <= 0 <= hi, 0 < lo <= 1 <= hi,
  // and 0 < lo <= hi < 1. Each has exactly the effect of Add on such an interval.
  void AddToZeroCap(double hi) {
    if (hi > zero_cap_) zero_cap_ = hi;
  }
  void AddToOneCap(double lo) {
    if (lo < one_cap_) one_cap_ = lo;
  }
  void AddMiddle(Interval blocked) { middle_.push_back(blocked); }
  void AddMiddle(const Interval* blocked, size_t n) {
    middle_.insert(middle_.end(), blocked, blocked + n);
  }
  // [0, 1] minus the union of everything added since Reset().
  [[nodiscard]] IntervalSet ClearSet();

 private:
  // Sorts middle_ by lo: a bucket pass by lo, then insertion sort, which
  // only has to fix order inside buckets. O(n) for spread-out ends.
  void SortMiddle();

  double zero_cap_ = -1.0;  // Max hi over intervals with lo <= 0; -1: none.
  double one_cap_ = 2.0;    // Min lo over intervals with hi >= 1; 2: none.
  std::vector<Interval> middle_;
  std::vector<Interval> sorted_;        // Scratch for SortMiddle.
  std::vector<uint32_t> bucket_start_;  // Scratch for SortMiddle.
  std::vector<Interval> gaps_;          // Scratch for ClearSet.
};

}  // namespace parapath

#endif  // PARAPATH_CORE_INTERVAL_SET_H_
