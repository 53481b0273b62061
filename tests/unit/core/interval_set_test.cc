// Tests of core/interval_set.h: closed intervals on [0, 1], their union and
// complement, and the queries on a set. The random test checks UnionOf and
// ComplementInUnit against a membership reference evaluated point by point.

#include "core/interval_set.h"

#include <cmath>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include "absl/strings/str_cat.h"
#include "gtest/gtest.h"

namespace parapath {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

IntervalSet Union(std::vector<Interval> v) { return IntervalSet::UnionOf(&v); }

std::string Str(const IntervalSet& s) {
  std::string out = "{";
  for (const Interval& i : s.intervals()) {
    absl::StrAppend(&out, " [", i.lo, ", ", i.hi, "]");
  }
  return out + " }";
}

void ExpectIntervals(const IntervalSet& s, const std::vector<Interval>& expected) {
  ASSERT_EQ(s.size(), expected.size()) << Str(s);
  for (size_t i = 0; i < expected.size(); ++i) {
    EXPECT_EQ(s.intervals()[i].lo, expected[i].lo) << Str(s) << " at " << i;
    EXPECT_EQ(s.intervals()[i].hi, expected[i].hi) << Str(s) << " at " << i;
  }
}

// ---------------------------------------------------------------------------
// Interval

TEST(Interval, EmptyAndLength) {
  EXPECT_TRUE(Interval::Empty().is_empty());
  EXPECT_EQ(Interval::Empty().length(), 0.0);
  EXPECT_FALSE((Interval{0.5, 0.5}).is_empty());
  EXPECT_EQ((Interval{0.5, 0.5}).length(), 0.0);
  EXPECT_EQ((Interval{0.25, 0.75}).length(), 0.5);
  EXPECT_EQ((Interval{0.25, 0.75}).mid(), 0.5);
  EXPECT_TRUE((Interval{std::nan(""), 1.0}).is_empty());
}

TEST(Interval, ContainsIncludesEnds) {
  const Interval i{0.2, 0.4};
  EXPECT_TRUE(i.Contains(0.2));
  EXPECT_TRUE(i.Contains(0.4));
  EXPECT_TRUE(i.Contains(0.3));
  EXPECT_FALSE(i.Contains(0.1999999));
  EXPECT_FALSE(i.Contains(0.4000001));
  EXPECT_FALSE(Interval::Empty().Contains(0.5));
}

TEST(Interval, ApproxEqualsUsesBothEnds) {
  const Interval i{0.2, 0.4};
  EXPECT_TRUE(i.ApproxEquals({0.2 + 1e-10, 0.4 - 1e-10}, 1e-9));
  EXPECT_FALSE(i.ApproxEquals({0.2 + 1e-8, 0.4}, 1e-9));
  EXPECT_FALSE(i.ApproxEquals({0.2, 0.4 + 1e-8}, 1e-9));
  EXPECT_TRUE(i.ApproxEquals(i, 0.0));
}

// ---------------------------------------------------------------------------
// UnionOf

TEST(IntervalSet, UnionOfTable) {
  struct Case {
    const char* name;
    std::vector<Interval> in;
    std::vector<Interval> out;
  };
  const Case cases[] = {
      {"nothing", {}, {}},
      {"one inside", {{0.2, 0.3}}, {{0.2, 0.3}}},
      {"clips below and above", {{-0.5, 0.25}, {0.75, 3.0}}, {{0.0, 0.25}, {0.75, 1.0}}},
      {"clips unbounded ends", {{-kInf, 0.1}, {0.9, kInf}}, {{0.0, 0.1}, {0.9, 1.0}}},
      {"covers everything", {{-kInf, kInf}}, {{0.0, 1.0}}},
      {"drops empties", {{0.5, 0.4}, Interval::Empty(), {0.1, 0.2}}, {{0.1, 0.2}}},
      {"drops intervals outside [0, 1]", {{-2, -1}, {1.5, 2}, {0.4, 0.6}}, {{0.4, 0.6}}},
      {"keeps a touching point at 0", {{-1, 0}}, {{0.0, 0.0}}},
      {"keeps a touching point at 1", {{1, 2}}, {{1.0, 1.0}}},
      {"keeps a single point", {{0.5, 0.5}}, {{0.5, 0.5}}},
      {"sorts",
       {{0.7, 0.8}, {0.1, 0.2}, {0.4, 0.5}},
       {{0.1, 0.2}, {0.4, 0.5}, {0.7, 0.8}}},
      {"merges overlapping", {{0.1, 0.4}, {0.3, 0.6}}, {{0.1, 0.6}}},
      {"merges touching", {{0.1, 0.3}, {0.3, 0.6}}, {{0.1, 0.6}}},
      {"merges touching, unsorted", {{0.3, 0.6}, {0.1, 0.3}}, {{0.1, 0.6}}},
      {"merges a point touching an end", {{0.1, 0.3}, {0.3, 0.3}}, {{0.1, 0.3}}},
      {"merges nested", {{0.1, 0.9}, {0.2, 0.3}, {0.4, 0.5}}, {{0.1, 0.9}}},
      {"merges a chain",
       {{0.5, 0.6}, {0.1, 0.2}, {0.15, 0.35}, {0.3, 0.5}},
       {{0.1, 0.6}}},
      {"keeps nearly touching apart",
       {{0.1, 0.3}, {0.30000000001, 0.6}},
       {{0.1, 0.3}, {0.30000000001, 0.6}}},
      {"drops NaN", {{std::nan(""), 0.5}, {0.2, std::nan("")}, {0.6, 0.7}}, {{0.6, 0.7}}},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.name);
    ExpectIntervals(Union(c.in), c.out);
  }
}

// ---------------------------------------------------------------------------
// ComplementInUnit

TEST(IntervalSet, ComplementInUnitTable) {
  struct Case {
    const char* name;
    std::vector<Interval> blocked;
    std::vector<Interval> clear;
  };
  const Case cases[] = {
      {"empty -> [0, 1]", {}, {{0.0, 1.0}}},
      {"full -> empty", {{0.0, 1.0}}, {}},
      {"full by clipping -> empty", {{-1.0, 2.0}}, {}},
      {"single blocked point splits", {{0.5, 0.5}}, {{0.0, 0.5}, {0.5, 1.0}}},
      {"blocked point at 0", {{0.0, 0.0}}, {{0.0, 1.0}}},
      {"blocked point at 1", {{1.0, 1.0}}, {{0.0, 1.0}}},
      {"blocked from 0", {{0.0, 0.3}}, {{0.3, 1.0}}},
      {"blocked to 1", {{0.7, 1.0}}, {{0.0, 0.7}}},
      {"blocked middle", {{0.3, 0.6}}, {{0.0, 0.3}, {0.6, 1.0}}},
      {"two blocks", {{0.1, 0.2}, {0.5, 0.6}}, {{0.0, 0.1}, {0.2, 0.5}, {0.6, 1.0}}},
      {"both ends blocked", {{0.0, 0.2}, {0.8, 1.0}}, {{0.2, 0.8}}},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.name);
    ExpectIntervals(Union(c.blocked).ComplementInUnit(), c.clear);
  }
  EXPECT_EQ(IntervalSet::Empty().ComplementInUnit(), IntervalSet::Unit());
  EXPECT_TRUE(IntervalSet::Unit().ComplementInUnit().empty());
}

TEST(IntervalSet, RandomUnionAndComplementMatchPointMembership) {
  std::mt19937_64 rng(99);
  std::uniform_real_distribution<double> u(-0.2, 1.2);
  std::uniform_int_distribution<int> count(0, 6);
  for (int iter = 0; iter < 500; ++iter) {
    std::vector<Interval> raw;
    const int n = count(rng);
    for (int i = 0; i < n; ++i) {
      double a = u(rng), b = u(rng);
      if (a > b) std::swap(a, b);
      raw.push_back({a, b});
    }
    const std::vector<Interval> copy = raw;
    const IntervalSet blocked = IntervalSet::UnionOf(&raw);
    const IntervalSet clear = blocked.ComplementInUnit();
    SCOPED_TRACE(absl::StrCat("iteration ", iter, " ", Str(blocked)));
    // Invariants: sorted, disjoint, non-touching, inside [0, 1].
    for (size_t i = 0; i < blocked.size(); ++i) {
      const Interval& iv = blocked.intervals()[i];
      ASSERT_LE(0.0, iv.lo);
      ASSERT_LE(iv.lo, iv.hi);
      ASSERT_LE(iv.hi, 1.0);
      if (i > 0) {
        ASSERT_LT(blocked.intervals()[i - 1].hi, iv.lo);
      }
    }
    // Membership agrees at sample points and at every input end.
    std::vector<double> probes;
    for (int k = 0; k <= 1000; ++k) probes.push_back(k / 1000.0);
    for (const Interval& iv : copy) {
      probes.push_back(iv.lo);
      probes.push_back(iv.hi);
    }
    for (double v : probes) {
      if (v < 0.0 || v > 1.0) continue;
      bool in_raw = false;
      for (const Interval& iv : copy) in_raw = in_raw || (iv.lo <= v && v <= iv.hi);
      ASSERT_EQ(blocked.Contains(v), in_raw) << v;
      // The clear set's closure holds every unblocked point.
      if (!in_raw) {
        ASSERT_TRUE(clear.Contains(v)) << v;
      }
      // Its interior holds no blocked point.
      bool in_clear_interior = false;
      for (const Interval& iv : clear.intervals()) {
        in_clear_interior = in_clear_interior || (iv.lo < v && v < iv.hi);
      }
      if (in_raw) {
        ASSERT_FALSE(in_clear_interior) << v;
      }
    }
    EXPECT_NEAR(blocked.Measure() + clear.Measure(), 1.0, 1e-15);
  }
}

// ---------------------------------------------------------------------------
// Contains, DistanceTo, Measure, ApproxEquals

TEST(IntervalSet, ContainsTable) {
  const IntervalSet s = Union({{0.1, 0.2}, {0.5, 0.5}, {0.8, 1.0}});
  struct Case {
    double v;
    bool in;
  };
  const Case cases[] = {
      {0.0, false},       {0.1, true},   {0.15, true}, {0.2, true},
      {0.2000001, false}, {0.49, false}, {0.5, true},  {0.51, false},
      {0.8, true},        {1.0, true},   {1.1, false}, {-0.1, false},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.v);
    EXPECT_EQ(s.Contains(c.v), c.in);
  }
  EXPECT_FALSE(IntervalSet::Empty().Contains(0.5));
  EXPECT_TRUE(IntervalSet::Unit().Contains(0.0));
  EXPECT_TRUE(IntervalSet::Unit().Contains(1.0));
}

TEST(IntervalSet, DistanceToTable) {
  const IntervalSet s = Union({{0.1, 0.2}, {0.6, 0.7}});
  struct Case {
    double v;
    double d;
  };
  const Case cases[] = {
      {0.15, 0.0}, {0.1, 0.0}, {0.7, 0.0}, {0.0, 0.1},  {0.3, 0.1},
      {0.5, 0.1},  {0.4, 0.2}, {1.0, 0.3}, {0.65, 0.0},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.v);
    EXPECT_NEAR(s.DistanceTo(c.v), c.d, 1e-15);
  }
  EXPECT_EQ(IntervalSet::Empty().DistanceTo(0.5), kInf);
}

TEST(IntervalSet, MeasureSumsLengths) {
  EXPECT_EQ(IntervalSet::Empty().Measure(), 0.0);
  EXPECT_EQ(IntervalSet::Unit().Measure(), 1.0);
  EXPECT_NEAR(Union({{0.1, 0.2}, {0.5, 0.5}, {0.75, 1.5}}).Measure(), 0.35, 1e-15);
  EXPECT_NEAR(Union({{0.1, 0.4}, {0.3, 0.6}}).Measure(), 0.5, 1e-15);
}

TEST(IntervalSet, ApproxEqualsTable) {
  const IntervalSet a = Union({{0.1, 0.2}, {0.6, 0.7}});
  EXPECT_TRUE(a.ApproxEquals(a, 0.0));
  EXPECT_TRUE(a.ApproxEquals(Union({{0.1 + 1e-12, 0.2}, {0.6, 0.7 - 1e-12}}), 1e-11));
  EXPECT_FALSE(a.ApproxEquals(Union({{0.1 + 1e-9, 0.2}, {0.6, 0.7}}), 1e-11));
  EXPECT_FALSE(a.ApproxEquals(Union({{0.1, 0.2}}), 1.0)) << "different sizes";
  EXPECT_FALSE(a.ApproxEquals(IntervalSet::Empty(), 1.0));
  EXPECT_TRUE(IntervalSet::Empty().ApproxEquals(IntervalSet::Empty(), 0.0));
}

TEST(IntervalSet, EqualityIsExact) {
  EXPECT_EQ(Union({{0.1, 0.2}}), Union({{0.1, 0.15}, {0.15, 0.2}}));
  EXPECT_FALSE(Union({{0.1, 0.2}}) == Union({{0.1, 0.2 + 1e-16}}));
  EXPECT_EQ(IntervalSet::Unit(), Union({{-1, 2}}));
}

// ClearSetBuilder must give exactly UnionOf(...).ComplementInUnit() for any
// mix of intervals: reaching below 0 or above 1, infinite, empty, and enough of
// them (> 32) to take the bucket-sort path, with ties and nested intervals.
TEST(ClearSetBuilder, MatchesUnionAndComplementOnRandomMixes) {
  std::mt19937 rng(77);
  std::uniform_real_distribution<double> u(-0.2, 1.2);
  std::uniform_int_distribution<int> count(0, 400);
  std::uniform_int_distribution<int> kind(0, 9);
  ClearSetBuilder builder;
  for (int trial = 0; trial < 2000; ++trial) {
    SCOPED_TRACE(trial);
    std::vector<Interval> all;
    const int n = count(rng);
    for (int i = 0; i < n; ++i) {
      double a = u(rng);
      double b = a + 0.02 * std::abs(u(rng));
      switch (kind(rng)) {
        case 0:
          b = kInf;
          break;
        case 1:
          a = -kInf;
          break;
        case 2:
          std::swap(a, b);
          break;  // Empty.
        case 3:
          if (!all.empty()) a = all.back().lo;
          break;  // A tie.
        default:
          break;
      }
      all.push_back({a, b});
    }
    builder.Reset();
    for (const Interval& i : all) builder.Add(i);
    const IntervalSet got = builder.ClearSet();
    std::vector<Interval> copy = all;
    const IntervalSet want = IntervalSet::UnionOf(&copy).ComplementInUnit();
    EXPECT_EQ(got, want);
  }
}

TEST(ClearSetBuilder, ResetForgetsEverything) {
  ClearSetBuilder builder;
  builder.Add({-1.0, 2.0});
  EXPECT_TRUE(builder.ClearSet().empty());
  builder.Reset();
  EXPECT_EQ(builder.ClearSet(), IntervalSet::Unit());
  builder.Reset();
  builder.Add({0.25, 0.5});
  EXPECT_EQ(builder.ClearSet(), Union({{0.0, 0.25}, {0.5, 1.0}}));
}

}  // namespace
}  // namespace parapath
