// Tests of core/packed_rtree.h and core/edge_index.h: every query against a
// brute-force loop over the items (the tree may name more items than the
// exact shape test accepts, never fewer), nearest-first order and its early
// stop, and the ellipse helpers against dense sampling.

#include "core/edge_index.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <set>
#include <vector>

#include "core/ellipse_filter.h"
#include "core/geometry.h"
#include "core/packed_rtree.h"
#include "core/scene.h"
#include "gtest/gtest.h"

namespace parapath {
namespace {

class Rand {
 public:
  explicit Rand(uint32_t seed) : gen_(seed) {}
  double Uniform(double lo, double hi) {
    return lo + (hi - lo) * (static_cast<double>(gen_()) / 4294967296.0);
  }

 private:
  std::mt19937 gen_;
};

std::vector<Segment2> RandomSegments(Rand& r, int n, double extent, double len) {
  std::vector<Segment2> out;
  for (int i = 0; i < n; ++i) {
    const Point2 a{r.Uniform(-extent, extent), r.Uniform(-extent, extent)};
    const Point2 b{a.x + r.Uniform(-len, len), a.y + r.Uniform(-len, len)};
    out.push_back({a, b});
  }
  return out;
}

EdgeArrays Arrays(const std::vector<Segment2>& segs) {
  EdgeArrays e;
  for (const Segment2& s : segs) e.AppendSegment(s.a, s.b);
  return e;
}

double PlainSegmentDistance(const Segment2& s, const Segment2& t) {
  if (SegmentsIntersect(s, t)) return 0.0;
  return std::min({PointSegmentDistance(s.a, t), PointSegmentDistance(s.b, t),
                   PointSegmentDistance(t.a, s), PointSegmentDistance(t.b, s)});
}

std::set<uint32_t> Collect(auto&& query) {
  std::set<uint32_t> out;
  query([&](uint32_t i) { EXPECT_TRUE(out.insert(i).second) << "named twice: " << i; });
  return out;
}

TEST(PackedRTree, EmptyAndSingleItemTrees) {
  const PackedRTree empty = PackedRTree::Build({});
  EXPECT_TRUE(empty.empty());
  int calls = 0;
  empty.SearchBox({-1, -1, 1, 1}, [&](uint32_t) { ++calls; });
  empty.NearestFirst([](const Box2&) { return 0.0; },
                     [&](uint32_t, double) { return ++calls, 0.0; });
  EXPECT_EQ(calls, 0);
  const PackedRTree one = PackedRTree::Build({Box2{0, 0, 1, 1}});
  EXPECT_EQ(one.size(), 1u);
  EXPECT_EQ(Collect([&](auto f) {
              one.SearchBox({1, 1, 2, 2}, f);
            }),
            std::set<uint32_t>{0});  // Touching counts.
  EXPECT_TRUE(Collect([&](auto f) { one.SearchBox({1.5, 1.5, 2, 2}, f); }).empty());
}

TEST(PackedRTree, BoxSearchNamesExactlyTheIntersectingBoxes) {
  Rand r(1);
  for (int n : {1, 15, 16, 17, 255, 256, 257, 5000}) {
    SCOPED_TRACE(n);
    std::vector<Box2> boxes;
    for (int i = 0; i < n; ++i) {
      const double x = r.Uniform(-100, 100);
      const double y = r.Uniform(-100, 100);
      boxes.push_back({x, y, x + r.Uniform(0, 5), y + r.Uniform(0, 5)});
    }
    const PackedRTree t = PackedRTree::Build(boxes);
    EXPECT_EQ(t.size(), static_cast<size_t>(n));
    for (int q = 0; q < 50; ++q) {
      const double x = r.Uniform(-110, 110);
      const double y = r.Uniform(-110, 110);
      const Box2 query{x, y, x + r.Uniform(0, 30), y + r.Uniform(0, 30)};
      std::set<uint32_t> want;
      for (int i = 0; i < n; ++i) {
        if (boxes[i].Intersects(query)) want.insert(static_cast<uint32_t>(i));
      }
      EXPECT_EQ(Collect([&](auto f) { t.SearchBox(query, f); }), want);
    }
  }
}

TEST(PackedRTree, NearestFirstVisitsInKeyOrderAndStopsAtTheBound) {
  Rand r(2);
  std::vector<Box2> boxes;
  for (int i = 0; i < 3000; ++i) {
    const Point2 p{r.Uniform(-50, 50), r.Uniform(-50, 50)};
    boxes.push_back(Box2::Of(p));
  }
  const PackedRTree t = PackedRTree::Build(boxes);
  const Point2 q{3, -4};
  // All items, nondecreasing distance.
  std::vector<double> keys;
  t.NearestFirst([&](const Box2& b) { return PointBoxDistance(q, b); },
                 [&](uint32_t i, double key) {
                   EXPECT_EQ(key, PointBoxDistance(q, boxes[i]));
                   keys.push_back(key);
                   return std::numeric_limits<double>::infinity();
                 });
  ASSERT_EQ(keys.size(), boxes.size());
  EXPECT_TRUE(std::is_sorted(keys.begin(), keys.end()));
  // The 10 nearest, then stop: a bound at the 10th key visits no more than
  // the items at most that far.
  int visited = 0;
  double bound = std::numeric_limits<double>::infinity();
  t.NearestFirst([&](const Box2& b) { return PointBoxDistance(q, b); },
                 [&](uint32_t, double key) {
                   ++visited;
                   if (visited == 10) bound = key;
                   return bound;
                 });
  const auto at_most =
      std::count_if(keys.begin(), keys.end(), [&](double k) { return k <= keys[9]; });
  EXPECT_EQ(visited, at_most);
}

TEST(EdgeIndex, SegmentQueryNamesEveryEdgeWithinTheDistance) {
  Rand r(3);
  const std::vector<Segment2> segs = RandomSegments(r, 4000, 100, 4);
  const EdgeArrays edges = Arrays(segs);
  const EdgeIndex index = EdgeIndex::Build(edges);
  int named = 0;
  int within = 0;
  for (int q = 0; q < 300; ++q) {
    const Point2 a{r.Uniform(-100, 100), r.Uniform(-100, 100)};
    const Point2 b{a.x + r.Uniform(-30, 30), a.y + r.Uniform(-30, 30)};
    const double d = q % 3 == 0 ? 0.0 : r.Uniform(0, 3);
    const std::set<uint32_t> got =
        Collect([&](auto f) { index.ForEachNearSegment(a, b, d, f); });
    named += static_cast<int>(got.size());
    for (uint32_t i = 0; i < segs.size(); ++i) {
      const double dist = PlainSegmentDistance({a, b}, segs[i]);
      if (dist <= d) {
        ++within;
        EXPECT_TRUE(got.count(i)) << "query " << q << " misses edge " << i;
      }
      // Named edges have boxes near the segment: the box meets the segment
      // grown by a square of half side d, so the edge is at most d sqrt(2)
      // plus its own length from it.
      if (got.count(i)) {
        EXPECT_LE(PlainSegmentDistance({a, b}, segs[i]),
                  d * std::sqrt(2.0) + Norm(segs[i].b - segs[i].a) + 1e-9);
      }
    }
  }
  EXPECT_GT(within, 300);
  EXPECT_LT(named, 20 * within);  // It prunes (not a full scan).
}

TEST(EdgeIndex, TriangleQueryNamesEveryEdgeThatMeetsTheTriangle) {
  Rand r(4);
  const std::vector<Segment2> segs = RandomSegments(r, 3000, 100, 5);
  const EdgeIndex index = EdgeIndex::Build(Arrays(segs));
  int hits = 0;
  for (int q = 0; q < 300; ++q) {
    const Point2 a{r.Uniform(-100, 100), r.Uniform(-100, 100)};
    const Point2 b{a.x + r.Uniform(-40, 40), a.y + r.Uniform(-40, 40)};
    const Point2 c = q % 10 == 0
                         ? 0.5 * (a + b)  // Degenerate: a segment.
                         : Point2{a.x + r.Uniform(-40, 40), a.y + r.Uniform(-40, 40)};
    const std::set<uint32_t> got =
        Collect([&](auto f) { index.ForEachInTriangle(a, b, c, f); });
    const Polygon2 tri{{a, b, c}};
    for (uint32_t i = 0; i < segs.size(); ++i) {
      const Segment2& s = segs[i];
      const bool meets = SegmentsIntersect(s, {a, b}) || SegmentsIntersect(s, {b, c}) ||
                         SegmentsIntersect(s, {c, a}) ||
                         ClassifyPoint(tri, s.a) != RingSide::kOutside;
      if (meets) {
        ++hits;
        EXPECT_TRUE(got.count(i)) << "query " << q << " misses edge " << i;
      }
    }
  }
  EXPECT_GT(hits, 1000);
}

TEST(EdgeIndex, EllipseQueryNamesEveryEdgeThatMeetsTheEllipse) {
  Rand r(5);
  const std::vector<Segment2> segs = RandomSegments(r, 3000, 100, 5);
  const EdgeIndex index = EdgeIndex::Build(Arrays(segs));
  int hits = 0;
  for (int q = 0; q < 120; ++q) {
    const Point2 f1{r.Uniform(-80, 80), r.Uniform(-80, 80)};
    const Point2 f2{f1.x + r.Uniform(-40, 40), f1.y + r.Uniform(-40, 40)};
    const double length = Norm(f2 - f1) * r.Uniform(1.0, 1.5) + r.Uniform(0, 2);
    const std::set<uint32_t> got =
        Collect([&](auto f) { index.ForEachInEllipse(f1, f2, length, f); });
    for (uint32_t i = 0; i < segs.size(); ++i) {
      // Dense sampling: a sampled point inside means the segment meets it.
      bool meets = false;
      for (int k = 0; k <= 64 && !meets; ++k) {
        const Point2 p = segs[i].a + (k / 64.0) * (segs[i].b - segs[i].a);
        meets = Norm(p - f1) + Norm(p - f2) <= length;
      }
      if (meets) {
        ++hits;
        EXPECT_TRUE(got.count(i)) << "query " << q << " misses edge " << i;
        EXPECT_LE(DistanceSum(segs[i], f1, f2), length * (1.0 + 1e-12));
      }
    }
  }
  EXPECT_GT(hits, 500);
}

TEST(EdgeIndex, SceneBuildIndexesEveryEdge) {
  const Scene scene = Scene::Build(Polygon2{{{0, 0}, {10, 0}, {10, 10}, {0, 10}}},
                                   {Polygon2{{{2, 2}, {3, 2}, {3, 3}}}},
                                   {Polyline2{{{5, 5}, {6, 6}, {7, 5}}}});
  EXPECT_TRUE(scene.edges().has_index());
  EXPECT_EQ(scene.edges().index.size(), scene.num_edges());
  const std::set<uint32_t> all = Collect([&](auto f) {
    scene.edges().index.ForEachInBox({-1, -1, 11, 11}, f);
  });
  EXPECT_EQ(all.size(), scene.num_edges());
  // A plain EdgeArrays has none until built.
  EXPECT_FALSE(EdgeArrays{}.has_index());
  EXPECT_EQ(scene.ObstacleOfEdge(0), 1u);  // Workspace edge: no obstacle.
  EXPECT_EQ(scene.ObstacleOfEdge(4), 0u);
  EXPECT_EQ(scene.ObstacleOfEdge(6), 0u);
  EXPECT_EQ(scene.ObstacleOfEdge(7), 1u);  // Wall edge.
}

TEST(EdgeIndex, BytesPerEdge) {
  Rand r(7);
  const EdgeArrays edges = Arrays(RandomSegments(r, 100000, 1000, 2));
  const EdgeIndex index = EdgeIndex::Build(edges);
  const double per_edge = static_cast<double>(index.ByteSize()) / 100000.0;
  // 32 bytes of box and 4 of id per edge, plus the upper levels (1/15 of the
  // boxes): about 38.1.
  EXPECT_GT(per_edge, 36.0);
  EXPECT_LT(per_edge, 39.0);
}

}  // namespace
}  // namespace parapath
