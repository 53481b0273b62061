// Proves that the CPS does not depend on the thread count (design.md section
// 2; cps_mapper.h): CpsMapper on a ThreadPool of 1, 2 and 8 threads, and with
// no pool at all, gives bit-identical Cps values (Cps::operator==, which
// compares every slice's theta and every interval end with ==) for several
// fixed-seed random queries at N = 36, 360 and 1000 slices. Each pool maps
// every query twice, so a result that depended on scheduling would also have
// a chance to show up as a run-to-run difference.

#include <cstdint>
#include <vector>

#include "core/cps.h"
#include "core/cps_mapper.h"
#include "core/query_frame.h"
#include "core/thread_pool.h"
#include "gtest/gtest.h"
#include "tests/reference/random_scene.h"

namespace parapath::reference {
namespace {

Cps Map(const CpsMapper& mapper, const RandomQuery& q, uint32_t n, uint32_t chunk) {
  CpsMapperOptions options;
  options.theta_slices = n;
  options.slices_per_chunk = chunk;
  absl::StatusOr<Cps> cps = mapper.Map(
      q.scene.edges(), QueryFrame::Create(q.start, q.goal, q.scene.workspace()), options);
  EXPECT_TRUE(cps.ok()) << cps.status();
  return *std::move(cps);
}

TEST(Determinism, CpsIsBitIdenticalAtOneTwoAndEightThreads) {
  ThreadPool pool1(1);
  ThreadPool pool2(2);
  ThreadPool pool8(8);
  const CpsMapper serial(nullptr);
  struct Pooled {
    int threads;
    CpsMapper mapper;
  };
  const std::vector<Pooled> mappers = {
      {1, CpsMapper(&pool1)}, {2, CpsMapper(&pool2)}, {8, CpsMapper(&pool8)}};
  ASSERT_EQ(pool8.num_threads(), 8);
  for (uint32_t seed : {5u, 17u, 42u, 99u, 123u, 2024u}) {
    const RandomQuery q = MakeRandomQuery(seed);
    for (uint32_t n : {36u, 360u, 1000u}) {
      for (uint32_t chunk : {1u, 8u, 64u}) {
        SCOPED_TRACE(testing::Message()
                     << "seed " << seed << " N " << n << " chunk " << chunk);
        const Cps expected = Map(serial, q, n, chunk);
        ASSERT_EQ(expected.theta_slices(), n);
        for (const Pooled& m : mappers) {
          for (int repeat = 0; repeat < 2; ++repeat) {
            EXPECT_TRUE(Map(m.mapper, q, n, chunk) == expected)
                << "pool of " << m.threads << " threads, run " << repeat;
          }
        }
      }
    }
  }
}

// The chunk size only changes how slices are handed out, never a value.
TEST(Determinism, CpsDoesNotDependOnChunkSize) {
  ThreadPool pool(8);
  const CpsMapper mapper(&pool);
  const RandomQuery q = MakeRandomQuery(7);
  const Cps expected = Map(mapper, q, 1000, 8);
  for (uint32_t chunk : {1u, 3u, 7u, 100u, 1000u, 5000u}) {
    EXPECT_TRUE(Map(mapper, q, 1000, chunk) == expected) << "chunk " << chunk;
  }
}

}  // namespace
}  // namespace parapath::reference
