// Test helpers: the kernel under test, called exactly as core/cps_mapper.cc
// calls it, and comparisons of clear sets. Header-only and used by the tests
// alone; the reference library (brute_force_mapper) never includes it.

#ifndef PARAPATH_TESTS_REFERENCE_KERNEL_SLICES_H_
#define PARAPATH_TESTS_REFERENCE_KERNEL_SLICES_H_

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <limits>
#include <string>
#include <vector>

#include "core/geometry.h"
#include "core/interval_set.h"
#include "core/query_frame.h"
#include "core/scene.h"
#include "core/slice_kernel.h"
#include "gtest/gtest.h"

namespace parapath::reference {

// The kernel's clear set of every slice of an n-slice CPS.
[[nodiscard]] inline std::vector<IntervalSet> KernelClearSets(const Scene& scene,
                                                              Point2 start, Point2 goal,
                                                              uint32_t n) {
  const QueryFrame frame = QueryFrame::Create(start, goal, scene.workspace());
  const EdgeArrays local = frame.ToFrame(scene.edges());
  SliceScratch scratch;
  std::vector<IntervalSet> out;
  out.reserve(n);
  for (uint32_t i = 0; i < n; ++i) {
    out.push_back(MapSlice(local, SliceParams::ForIndex(i, n, frame.k()), &scratch));
  }
  return out;
}

// The largest difference between corresponding ends; +infinity when the
// numbers of intervals differ.
[[nodiscard]] inline double MaxEndError(const std::vector<Interval>& a,
                                        const std::vector<Interval>& b) {
  if (a.size() != b.size()) return std::numeric_limits<double>::infinity();
  double e = 0.0;
  for (size_t i = 0; i < a.size(); ++i) {
    e = std::max({e, std::abs(a[i].lo - b[i].lo), std::abs(a[i].hi - b[i].hi)});
  }
  return e;
}

[[nodiscard]] inline std::string FormatIntervals(const std::vector<Interval>& v) {
  std::string out = "{";
  char buf[96];
  for (const Interval& i : v) {
    std::snprintf(buf, sizeof(buf), " [%.17g, %.17g]", i.lo, i.hi);
    out += buf;
  }
  return out + " }";
}

// Same number of intervals and every end within max_error.
[[nodiscard]] inline ::testing::AssertionResult IntervalsAgree(
    const std::vector<Interval>& kernel, const std::vector<Interval>& reference,
    double max_error) {
  const double e = MaxEndError(kernel, reference);
  if (e <= max_error) return ::testing::AssertionSuccess();
  return ::testing::AssertionFailure()
         << "kernel " << FormatIntervals(kernel) << " vs reference "
         << FormatIntervals(reference) << ": max end error " << e << " > " << max_error;
}

// Every end finite and inside [0, 1], each interval non-empty, sorted and
// disjoint.
[[nodiscard]] inline ::testing::AssertionResult WellFormedClearSet(
    const std::vector<Interval>& v) {
  for (size_t i = 0; i < v.size(); ++i) {
    const Interval& c = v[i];
    const bool ok = std::isfinite(c.lo) && std::isfinite(c.hi) && c.lo >= 0.0 &&
                    c.hi <= 1.0 && c.lo <= c.hi && (i == 0 || v[i - 1].hi <= c.lo);
    if (!ok) {
      return ::testing::AssertionFailure()
             << "ill-formed clear set " << FormatIntervals(v) << " at interval " << i;
    }
  }
  return ::testing::AssertionSuccess();
}

}  // namespace parapath::reference

#endif  // PARAPATH_TESTS_REFERENCE_KERNEL_SLICES_H_
