#include "core/interval_set.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace parapath {

bool Interval::ApproxEquals(const Interval& o, double max_error) const {
  return std::abs(lo - o.lo) <= max_error && std::abs(hi - o.hi) <= max_error;
}

IntervalSet IntervalSet::UnionOf(std::vector<Interval>* intervals) {
  std::vector<Interval>& v = *intervals;
  size_t kept = 0;
  for (const Interval& i : v) {
    const Interval c{std::max(i.lo, 0.0), std::min(i.hi, 1.0)};
    if (!c.is_empty()) v[kept++] = c;
  }
  v.resize(kept);
  std::sort(v.begin(), v.end(), [](const Interval& a, const Interval& b) {
    return a.lo < b.lo || (a.lo == b.lo && a.hi < b.hi);
  });
  std::vector<Interval> merged;
  for (const Interval& i : v) {
    if (!merged.empty() && i.lo <= merged.back().hi) {
      merged.back().hi = std::max(merged.back().hi, i.hi);
    } else {
      merged.push_back(i);
    }
  }
  return IntervalSet(std::move(merged));
}

IntervalSet IntervalSet::ComplementInUnit() const {
  std::vector<Interval> out;
  double cursor = 0.0;  // End of the last blocked interval (or 0).
  for (const Interval& i : intervals_) {
    if (i.lo > cursor) out.push_back({cursor, i.lo});
    cursor = i.hi;
  }
  if (cursor < 1.0) out.push_back({cursor, 1.0});
  return IntervalSet(std::move(out));
}

double IntervalSet::Measure() const {
  double m = 0.0;
  for (const Interval& i : intervals_) m += i.length();
  return m;
}

bool IntervalSet::Contains(double v) const {
  auto it = std::upper_bound(intervals_.begin(), intervals_.end(), v,
                             [](double x, const Interval& i) { return x < i.lo; });
  if (it == intervals_.begin()) return false;
  return std::prev(it)->Contains(v);
}

double IntervalSet::DistanceTo(double v) const {
  double best = std::numeric_limits<double>::infinity();
  for (const Interval& i : intervals_) {
    if (i.Contains(v)) return 0.0;
    best = std::min(best, v < i.lo ? i.lo - v : v - i.hi);
  }
  return best;
}

bool IntervalSet::ApproxEquals(const IntervalSet& o, double max_error) const {
  if (intervals_.size() != o.intervals_.size()) return false;
  for (size_t i = 0; i < intervals_.size(); ++i) {
    if (!intervals_[i].ApproxEquals(o.intervals_[i], max_error)) return false;
  }
  return true;
}

void ClearSetBuilder::Reset() {
  zero_cap_ = -1.0;
  one_cap_ = 2.0;
  middle_.clear();
}

void ClearSetBuilder::SortMiddle() {
  const size_t n = middle_.size();
  auto by_lo = [](const Interval& a, const Interval& b) { return a.lo < b.lo; };
  if (n < 32) {
    std::sort(middle_.begin(), middle_.end(), by_lo);
    return;
  }
  // Counting sort into n buckets of lo over [min lo, max lo]: the ends of a
  // dense slice crowd into part of (0, 1), and buckets over the range actually
  // used keep them about one per bucket.
  double min_lo = middle_[0].lo;
  double max_lo = middle_[0].lo;
  for (const Interval& i : middle_) {
    min_lo = std::min(min_lo, i.lo);
    max_lo = std::max(max_lo, i.lo);
  }
  const auto buckets = static_cast<uint32_t>(n);
  const double scale = max_lo > min_lo ? buckets / (max_lo - min_lo) : 0.0;
  auto bucket_of = [&](double lo) {
    const auto b = static_cast<uint32_t>((lo - min_lo) * scale);
    return b < buckets ? b : buckets - 1;
  };
  bucket_start_.assign(buckets + 1, 0);
  for (const Interval& i : middle_) ++bucket_start_[bucket_of(i.lo) + 1];
  for (uint32_t b = 0; b < buckets; ++b) bucket_start_[b + 1] += bucket_start_[b];
  sorted_.resize(n);
  // bucket_start_[b] ends up at the end of bucket b, i.e. the start of b + 1.
  for (const Interval& i : middle_) sorted_[bucket_start_[bucket_of(i.lo)]++] = i;
  // Elements are out of order only within a bucket: sort the buckets holding
  // more than one (insertion sort when small, std::sort when crowded).
  uint32_t begin = 0;
  for (uint32_t b = 0; b < buckets; ++b) {
    const uint32_t end = bucket_start_[b];
    if (end - begin > 16) {
      std::sort(sorted_.begin() + begin, sorted_.begin() + end, by_lo);
    } else {
      for (uint32_t i = begin + 1; i < end; ++i) {
        const Interval v = sorted_[i];
        uint32_t j = i;
        while (j > begin && sorted_[j - 1].lo > v.lo) {
          sorted_[j] = sorted_[j - 1];
          --j;
        }
        sorted_[j] = v;
      }
    }
    begin = end;
  }
  middle_.swap(sorted_);
}

IntervalSet ClearSetBuilder::ClearSet() {
  if (zero_cap_ >= 1.0 || (zero_cap_ >= 0.0 && zero_cap_ >= one_cap_))
    return IntervalSet();
  const double lo =
      zero_cap_ > 0.0 ? zero_cap_ : 0.0;  // Clear area starts at or after lo.
  const double hi = one_cap_ <= 1.0 ? one_cap_ : 1.0;  // ... and ends at or before hi.
  // Keep the middle intervals that poke out of the caps. Branch-free: in a
  // dense slice the outcome is close to random, and a mispredicted branch per
  // interval would cost more than the copy.
  size_t kept = 0;
  for (const Interval& i : middle_) {
    middle_[kept] = i;
    kept += static_cast<size_t>(i.hi > lo) & static_cast<size_t>(i.lo < hi);
  }
  middle_.resize(kept);
  SortMiddle();
  // Sweep: the gaps between the blocked intervals are the clear components.
  // Branch-free too: every step writes a candidate gap and keeps it only when
  // it is one.
  // The gaps go to a reused buffer first: the result then allocates exactly
  // its size (a mapper keeps one result per slice).
  if (gaps_.size() < kept + 1) gaps_.resize(kept + 1);
  Interval* gap = gaps_.data();
  size_t n = 0;
  double cursor = lo;
  for (const Interval& i : middle_) {
    gap[n] = {cursor, i.lo};
    n += static_cast<size_t>(i.lo > cursor);
    cursor = i.hi > cursor ? i.hi : cursor;
  }
  gap[n] = {cursor, hi};
  n += static_cast<size_t>(hi > cursor);
  return IntervalSet(std::vector<Interval>(gap, gap + n));
}

}  // namespace parapath
