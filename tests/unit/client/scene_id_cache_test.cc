// SceneIdCache: keys that follow the scene's content, and a bounded LRU map.

#include "client/scene_id_cache.h"

#include <cmath>
#include <optional>
#include <string>
#include <thread>
#include <utility>
#include <vector>

#include "absl/strings/str_cat.h"
#include "gtest/gtest.h"
#include "parapath/v1/scene.pb.h"
#include "proto/json.h"

namespace parapath {
namespace {

v1::Scene Square(double size) {
  v1::Scene scene;
  v1::Polygon2* ring = scene.mutable_workspace();
  for (const auto& [x, y] :
       {std::pair{0.0, 0.0}, {size, 0.0}, {size, size}, {0.0, size}}) {
    v1::Point2* p = ring->add_points();
    p->set_x(x);
    p->set_y(y);
  }
  return scene;
}

TEST(SceneIdCacheKey, IsTheSha256ContentId) {
  EXPECT_EQ(SceneIdCache::KeyOf(Square(10)).size(), 7u + 64u);  // "sha256:" + hex.
  // An empty scene serializes to no bytes: SHA-256 of the empty string.
  EXPECT_EQ(SceneIdCache::KeyOf(v1::Scene()),
            "sha256:e3b0c44298fc1c149afbf4c8996fb92427ae41e4649b934ca495991b7852b855");
}

TEST(SceneIdCacheKey, EqualScenesHaveEqualKeys) {
  EXPECT_EQ(SceneIdCache::KeyOf(Square(10)), SceneIdCache::KeyOf(Square(10)));

  // The same scene read from JSON (both field-name forms) keys the same.
  v1::Scene a;
  v1::Scene b;
  ASSERT_TRUE(ParseJson(R"({"workspace": {"points": [{"x": 0, "y": 0}, {"x": 10},
                           {"x": 10, "y": 10}, {"y": 10}]}})",
                        "a", &a)
                  .ok());
  ASSERT_TRUE(ParseJson(R"({"workspace": {"points": [{"x": 0.0, "y": 0}, {"x": 1e1},
                           {"x": 10, "y": 10}, {"y": 10, "x": 0}]}})",
                        "b", &b)
                  .ok());
  EXPECT_EQ(SceneIdCache::KeyOf(a), SceneIdCache::KeyOf(Square(10)));
  EXPECT_EQ(SceneIdCache::KeyOf(b), SceneIdCache::KeyOf(Square(10)));
}

TEST(SceneIdCacheKey, DiffersWhenTheSceneDiffers) {
  const SceneIdCache::Key square = SceneIdCache::KeyOf(Square(10));
  v1::Scene moved = Square(10);
  moved.mutable_workspace()->mutable_points(2)->set_x(std::nextafter(10.0, 11.0));
  EXPECT_NE(SceneIdCache::KeyOf(moved), square);

  // The same points as an obstacle or as a wall are different scenes.
  v1::Scene with_obstacle = Square(10);
  *with_obstacle.add_obstacles()->mutable_points() = Square(2).workspace().points();
  v1::Scene with_wall = Square(10);
  *with_wall.add_walls()->mutable_points() = Square(2).workspace().points();
  EXPECT_NE(SceneIdCache::KeyOf(with_obstacle), square);
  EXPECT_NE(SceneIdCache::KeyOf(with_wall), square);
  EXPECT_NE(SceneIdCache::KeyOf(with_obstacle), SceneIdCache::KeyOf(with_wall));
}

TEST(SceneIdCache, FindsWhatWasInserted) {
  SceneIdCache cache;
  const SceneIdCache::Key key = SceneIdCache::KeyOf(Square(10));
  EXPECT_FALSE(cache.Find(key).has_value());
  cache.Insert(key, "sha256:abc");
  EXPECT_EQ(cache.Find(key), "sha256:abc");
  cache.Insert(key, "sha256:def");  // Replaces.
  EXPECT_EQ(cache.Find(key), "sha256:def");
  EXPECT_EQ(cache.size(), 1u);
  cache.Erase(key);
  EXPECT_FALSE(cache.Find(key).has_value());
  EXPECT_EQ(cache.size(), 0u);
  cache.Erase(key);  // Absent: a no-op.
}

TEST(SceneIdCache, DropsTheLeastRecentlyUsedWhenFull) {
  SceneIdCache cache(2);
  cache.Insert("a", "id-a");
  cache.Insert("b", "id-b");
  EXPECT_EQ(cache.Find("a"), "id-a");  // Now b is the least recently used.
  cache.Insert("c", "id-c");
  EXPECT_EQ(cache.size(), 2u);
  EXPECT_EQ(cache.Find("a"), "id-a");
  EXPECT_FALSE(cache.Find("b").has_value());
  EXPECT_EQ(cache.Find("c"), "id-c");
}

TEST(SceneIdCache, SharedByThreads) {
  SceneIdCache cache(64);
  std::vector<std::thread> threads;
  for (int t = 0; t < 4; ++t) {
    threads.emplace_back([&cache, t] {
      for (int i = 0; i < 1000; ++i) {
        const std::string key = absl::StrCat((t * 1000 + i) % 100);
        cache.Insert(key, "id-" + key);
        const std::optional<std::string> id = cache.Find(key);
        if (id.has_value()) {
          EXPECT_EQ(*id, "id-" + key);
        }
      }
    });
  }
  for (std::thread& t : threads) t.join();
  EXPECT_LE(cache.size(), 64u);
}

}  // namespace
}  // namespace parapath
