// Tests of core/scene.h: the flat edge arrays the kernel reads.

#include "core/scene.h"

#include "gtest/gtest.h"

namespace parapath {
namespace {

TEST(EdgeArrays, RingClosesAndChainDoesNot) {
  EdgeArrays e;
  e.AppendRing({{0, 0}, {1, 0}, {1, 1}});
  e.AppendChain({{5, 5}, {6, 5}, {6, 6}});
  e.AppendSegment({9, 9}, {9, 8});
  ASSERT_EQ(e.num_vertices(), 8u);
  ASSERT_EQ(e.num_edges(), 3u + 2u + 1u);
  // The ring's last edge returns to its first vertex; edges share vertices.
  EXPECT_EQ(e.from[2], 2u);
  EXPECT_EQ(e.to[2], 0u);
  EXPECT_EQ(e.to[0], e.from[1]);
  // The chain's edges stay inside the chain.
  EXPECT_EQ(e.from[3], 3u);
  EXPECT_EQ(e.to[4], 5u);
  const Segment2 last = e.edge(5);
  EXPECT_EQ(last.a, (Point2{9, 9}));
  EXPECT_EQ(last.b, (Point2{9, 8}));
}

TEST(Scene, EdgesComeWorkspaceThenObstaclesThenWalls) {
  const Scene scene = Scene::Build(Polygon2{{{0, 0}, {10, 0}, {10, 10}, {0, 10}}},
                                   {Polygon2{{{4, 4}, {6, 4}, {5, 6}}}},
                                   {Polyline2{{{1, 1}, {2, 2}, {3, 1}}}});
  ASSERT_EQ(scene.num_edges(), 4u + 3u + 2u);
  EXPECT_EQ(scene.edges().edge(0).a, (Point2{0, 0}));
  EXPECT_EQ(scene.edges().edge(4).a, (Point2{4, 4}));
  EXPECT_EQ(scene.edges().edge(6).b, (Point2{4, 4}));  // The triangle closes.
  EXPECT_EQ(scene.edges().edge(7).a, (Point2{1, 1}));
  EXPECT_EQ(scene.edges().edge(8).b, (Point2{3, 1}));
  EXPECT_EQ(scene.obstacles().size(), 1u);
  EXPECT_EQ(scene.walls().size(), 1u);
  EXPECT_GT(scene.ByteSize(), 11 * 2 * sizeof(double));
}

}  // namespace
}  // namespace parapath
