// Tests of server/lru_store.h: the byte budget, least-recently-used eviction,
// the refresh on Get and on a repeated Put, the error for an oversized value,
// and consistent totals under concurrent Put and Get (also run under
// ThreadSanitizer: scripts/test-sanitizers.sh tsan).

#include "server/lru_store.h"

#include <cstddef>
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include "absl/strings/str_cat.h"
#include "gmock/gmock.h"
#include "gtest/gtest.h"

namespace parapath {
namespace {

struct Blob {
  size_t bytes;
  int tag;
  [[nodiscard]] size_t ByteSize() const { return bytes; }
};

std::shared_ptr<const Blob> MakeBlob(size_t bytes, int tag = 0) {
  return std::make_shared<const Blob>(Blob{bytes, tag});
}

// A second kind of value, as Scene3 is to Scene.
struct Brick {
  size_t bytes;
  [[nodiscard]] size_t ByteSize() const { return bytes; }
};

TEST(LruStoreTest, GetReturnsWhatPutStoredAndNullForUnknownIds) {
  LruStore<Blob> store(1000);
  ASSERT_TRUE(store.Put("a", MakeBlob(10, 7)).ok());
  const std::shared_ptr<const Blob> a = store.Get<Blob>("a");
  ASSERT_NE(a, nullptr);
  EXPECT_EQ(a->tag, 7);
  EXPECT_EQ(store.Get<Blob>("b"), nullptr);
  EXPECT_EQ(store.size(), 1u);
  EXPECT_EQ(store.bytes(), 10u + 1u);  // The value and its id.
}

TEST(LruStoreTest, EvictsTheLeastRecentlyUsedEntryFirst) {
  LruStore<Blob> store(3 * 11);  // Room for three 10-byte values with 1-byte ids.
  ASSERT_TRUE(store.Put("a", MakeBlob(10)).ok());
  ASSERT_TRUE(store.Put("b", MakeBlob(10)).ok());
  ASSERT_TRUE(store.Put("c", MakeBlob(10)).ok());
  ASSERT_NE(store.Get<Blob>("a"), nullptr);  // Now b is the least recently used.
  ASSERT_TRUE(store.Put("d", MakeBlob(10)).ok());
  EXPECT_EQ(store.Get<Blob>("b"), nullptr);
  EXPECT_NE(store.Get<Blob>("a"), nullptr);
  EXPECT_NE(store.Get<Blob>("c"), nullptr);
  EXPECT_NE(store.Get<Blob>("d"), nullptr);
  EXPECT_EQ(store.size(), 3u);
  EXPECT_EQ(store.bytes(), 33u);
}

// A value that grows a cache after it was stored (as a scene's grown edges):
// Recount charges the growth and evicts others, never the value itself.
struct Growing {
  mutable size_t bytes;
  [[nodiscard]] size_t ByteSize() const { return bytes; }
};

TEST(LruStoreTest, RecountChargesAValuesGrowthAndEvictsOthers) {
  LruStore<Blob, Growing> store(3 * 11);
  ASSERT_TRUE(store.Put("a", MakeBlob(10)).ok());
  ASSERT_TRUE(store.Put("b", MakeBlob(10)).ok());
  auto g = std::make_shared<const Growing>(Growing{10});
  ASSERT_TRUE(store.Put("g", g).ok());
  EXPECT_EQ(store.bytes(), 33u);
  g->bytes = 15;  // Grew by 5: over the budget once counted.
  store.Recount("g");
  EXPECT_EQ(store.Get<Blob>("a"), nullptr);  // The least recently used went.
  EXPECT_NE(store.Get<Blob>("b"), nullptr);
  EXPECT_EQ(store.bytes(), 11u + 16u);
  EXPECT_EQ(store.stats<Growing>().bytes, 16u);
  EXPECT_EQ(store.stats<Blob>().evictions, 1u);
  g->bytes = 40;  // Larger than the whole budget: it stays, alone.
  store.Recount("g");
  EXPECT_NE(store.Get<Growing>("g"), nullptr);
  EXPECT_EQ(store.size(), 1u);
  EXPECT_EQ(store.bytes(), 41u);
  store.Recount("nobody");  // Unknown ids: nothing.
  EXPECT_EQ(store.bytes(), 41u);
}

TEST(LruStoreTest, RepeatedPutKeepsTheFirstValueAndRefreshesIt) {
  LruStore<Blob> store(2 * 11);
  ASSERT_TRUE(store.Put("a", MakeBlob(10, 1)).ok());
  ASSERT_TRUE(store.Put("b", MakeBlob(10, 2)).ok());
  ASSERT_TRUE(store.Put("a", MakeBlob(10, 3)).ok());  // Same id: a refresh.
  ASSERT_TRUE(store.Put("c", MakeBlob(10, 4)).ok());  // Evicts b, not a.
  ASSERT_NE(store.Get<Blob>("a"), nullptr);
  EXPECT_EQ(store.Get<Blob>("a")->tag, 1);
  EXPECT_EQ(store.Get<Blob>("b"), nullptr);
  EXPECT_EQ(store.bytes(), 22u);
}

TEST(LruStoreTest, AValueLargerThanTheBudgetIsResourceExhaustedAndNamesTheFlag) {
  LruStore<Blob> store(100);
  const absl::Status s = store.Put("a", MakeBlob(100));  // 100 + 1 > 100.
  EXPECT_EQ(s.code(), absl::StatusCode::kResourceExhausted);
  EXPECT_THAT(std::string(s.message()), testing::HasSubstr("--scene-store-bytes"));
  EXPECT_THAT(std::string(s.message()), testing::HasSubstr("101 bytes"));
  EXPECT_EQ(store.size(), 0u);
  EXPECT_EQ(store.bytes(), 0u);
}

TEST(LruStoreTest, ValuesOutliveTheirEviction) {
  LruStore<Blob> store(11);
  ASSERT_TRUE(store.Put("a", MakeBlob(10, 5)).ok());
  const std::shared_ptr<const Blob> held = store.Get<Blob>("a");
  ASSERT_TRUE(store.Put("b", MakeBlob(10)).ok());  // Evicts a.
  EXPECT_EQ(store.Get<Blob>("a"), nullptr);
  EXPECT_EQ(held->tag, 5);
}

TEST(LruStoreTest, ConcurrentPutsAndGetsKeepTheTotalsConsistent) {
  constexpr int kThreads = 4;
  constexpr int kIds = 40;
  constexpr int kRounds = 2000;
  constexpr size_t kBudget = 10 * 12;  // Ten 10-byte values with 2-byte ids.
  LruStore<Blob> store(kBudget);
  std::vector<std::thread> threads;
  std::vector<int> wrong(kThreads, 0);
  for (int t = 0; t < kThreads; ++t) {
    threads.emplace_back([&, t] {
      for (int r = 0; r < kRounds; ++r) {
        const int i = (r * 7 + t * 13) % kIds;
        const std::string id = absl::StrCat(i < 10 ? "0" : "", i);
        if ((r + t) % 3 == 0) {
          if (!store.Put(id, MakeBlob(10, i)).ok()) ++wrong[t];
        } else if (const std::shared_ptr<const Blob> b = store.Get<Blob>(id)) {
          if (b->tag != i) ++wrong[t];  // A value under another id.
        }
        if (store.bytes() > kBudget) ++wrong[t];
      }
    });
  }
  for (std::thread& th : threads) th.join();
  for (int t = 0; t < kThreads; ++t) EXPECT_EQ(wrong[t], 0) << "thread " << t;
  EXPECT_LE(store.bytes(), kBudget);
  EXPECT_EQ(store.bytes(), store.size() * 12);
  EXPECT_GT(store.size(), 0u);
}

// Two kinds share one budget: a Put of either evicts the least recently
// used entries whatever their kind, and each kind's bytes, entries and
// evictions are counted.
TEST(LruStoreTest, OneBudgetAcrossKindsEvictsTheLeastRecentlyUsedOfEither) {
  LruStore<Blob, Brick> store(3 * 11);  // Three 10-byte values with 1-byte ids.
  ASSERT_TRUE(store.Put("a", MakeBlob(10)).ok());
  ASSERT_TRUE(store.Put("b", std::make_shared<const Brick>(Brick{10})).ok());
  ASSERT_TRUE(store.Put("c", MakeBlob(10)).ok());
  EXPECT_EQ(store.bytes(), 33u);
  EXPECT_EQ(store.stats<Blob>().bytes, 22u);
  EXPECT_EQ(store.stats<Brick>().bytes, 11u);
  ASSERT_NE(store.Get<Blob>("a"), nullptr);  // b, a Brick, is now the oldest.
  ASSERT_TRUE(store.Put("d", MakeBlob(10)).ok());
  EXPECT_EQ(store.Get<Brick>("b"), nullptr);
  EXPECT_EQ(store.stats<Brick>().evictions, 1u);
  EXPECT_EQ(store.stats<Brick>().entries, 0u);
  EXPECT_EQ(store.stats<Brick>().bytes, 0u);
  EXPECT_EQ(store.stats<Blob>().entries, 3u);
  EXPECT_EQ(store.stats<Blob>().evictions, 0u);
  // A Brick needing room evicts the oldest Blob, c.
  ASSERT_TRUE(store.Put("e", std::make_shared<const Brick>(Brick{10})).ok());
  EXPECT_EQ(store.Get<Blob>("c"), nullptr);
  EXPECT_EQ(store.stats<Blob>().evictions, 1u);
  EXPECT_EQ(store.bytes(), 33u);
  EXPECT_EQ(store.size(), 3u);
}

TEST(LruStoreTest, GetOfAnotherKindFindsNothing) {
  LruStore<Blob, Brick> store(1000);
  ASSERT_TRUE(store.Put("a", MakeBlob(10, 7)).ok());
  EXPECT_EQ(store.Get<Brick>("a"), nullptr);
  ASSERT_NE(store.Get<Blob>("a"), nullptr);
  EXPECT_EQ(store.Get<Blob>("a")->tag, 7);
}

}  // namespace
}  // namespace parapath
