// Tests of core/thread_pool.h: ParallelFor covers [0, n) exactly once in
// chunks of at most `chunk`, from one caller or many at once, and a pool of
// one thread runs everything on the caller.

#include "core/thread_pool.h"

#include <atomic>
#include <chrono>
#include <cstddef>
#include <limits>
#include <mutex>
#include <set>
#include <thread>
#include <vector>

#include "absl/strings/str_cat.h"
#include "gtest/gtest.h"

namespace parapath {
namespace {

TEST(ThreadPool, NumThreadsCountsTheCaller) {
  for (int n : {0, 1, 2, 8}) {
    SCOPED_TRACE(n);
    ThreadPool pool(n);
    EXPECT_EQ(pool.num_threads(), n <= 1 ? 1 : n);
  }
  EXPECT_GE(ThreadPool::HardwareThreads(), 1);
}

TEST(ThreadPool, ParallelForVisitsEveryIndexExactlyOnce) {
  const size_t sizes[] = {0, 1, 2, 7, 64, 100, 1000, 4097};
  const size_t chunks[] = {0, 1, 3, 16, 1000, 10000};
  for (int threads : {1, 2, 8}) {
    ThreadPool pool(threads);
    for (size_t n : sizes) {
      for (size_t chunk : chunks) {
        SCOPED_TRACE(absl::StrCat("threads ", threads, " n ", n, " chunk ", chunk));
        std::vector<std::atomic<int>> visits(n);
        std::atomic<size_t> calls{0};
        std::atomic<bool> bad_range{false};
        const size_t max_chunk = chunk == 0 ? 1 : chunk;  // chunk 0 behaves as 1.
        pool.ParallelFor(n, chunk, [&](size_t begin, size_t end) {
          calls.fetch_add(1);
          if (!(begin < end && end <= n && end - begin <= max_chunk)) bad_range = true;
          for (size_t i = begin; i < end && i < n; ++i) visits[i].fetch_add(1);
        });
        EXPECT_FALSE(bad_range.load());
        for (size_t i = 0; i < n; ++i) ASSERT_EQ(visits[i].load(), 1) << "index " << i;
        // Chunks are as large as allowed: ceil(n / chunk) calls.
        EXPECT_EQ(calls.load(), (n + max_chunk - 1) / max_chunk);
      }
    }
  }
}

// Regression (once a bug in core/thread_pool.cc, ParallelFor): `(n + chunk - 1) / chunk`
// wraps around for a chunk near SIZE_MAX (a natural way to say "one chunk"), giving
// num_chunks = 0: on a pool with workers the body is never called and
// ParallelFor returns at once. Minimal repro: ThreadPool pool(2);
// pool.ParallelFor(10, SIZE_MAX, body) calls body 0 times (a pool of 1 takes
// the serial path and is correct). Fixed in core; kept as a regression test.
TEST(ThreadPool, HugeChunkVisitsEveryIndexOnce) {
  for (int threads : {1, 2, 8}) {
    ThreadPool pool(threads);
    for (size_t chunk :
         {std::numeric_limits<size_t>::max(), std::numeric_limits<size_t>::max() - 3}) {
      SCOPED_TRACE(absl::StrCat("threads ", threads, " chunk ", chunk));
      std::vector<std::atomic<int>> visits(10);
      pool.ParallelFor(10, chunk, [&](size_t begin, size_t end) {
        for (size_t i = begin; i < end && i < 10; ++i) visits[i].fetch_add(1);
      });
      for (size_t i = 0; i < 10; ++i) EXPECT_EQ(visits[i].load(), 1) << "index " << i;
    }
  }
}

TEST(ThreadPool, ChunksAreDisjointSoPlainWritesNeedNoLock) {
  ThreadPool pool(8);
  const size_t n = 100000;
  std::vector<double> out(n, -1.0);
  pool.ParallelFor(n, 37, [&](size_t begin, size_t end) {
    for (size_t i = begin; i < end; ++i) out[i] = 0.5 * static_cast<double>(i);
  });
  for (size_t i = 0; i < n; ++i) ASSERT_EQ(out[i], 0.5 * static_cast<double>(i)) << i;
}

TEST(ThreadPool, PoolOfOneRunsOnTheCaller) {
  for (int threads : {0, 1}) {
    SCOPED_TRACE(threads);
    ThreadPool pool(threads);
    const std::thread::id caller = std::this_thread::get_id();
    std::atomic<bool> elsewhere{false};
    pool.ParallelFor(1000, 7, [&](size_t, size_t) {
      if (std::this_thread::get_id() != caller) elsewhere = true;
    });
    EXPECT_FALSE(elsewhere.load());
    EXPECT_EQ(pool.QueueDepth(), 0u);
  }
}

TEST(ThreadPool, SingleChunkRunsOnTheCaller) {
  ThreadPool pool(8);
  const std::thread::id caller = std::this_thread::get_id();
  std::thread::id ran_on;
  pool.ParallelFor(10, 10, [&](size_t, size_t) { ran_on = std::this_thread::get_id(); });
  EXPECT_EQ(ran_on, caller);
}

TEST(ThreadPool, UsesSeveralThreadsWhenChunksBlock) {
  // Each chunk waits until a second thread has joined (or a timeout), so a
  // pool with workers must run chunks on more than one thread.
  ThreadPool pool(4);
  std::mutex mu;
  std::set<std::thread::id> ids;
  std::atomic<int> started{0};
  pool.ParallelFor(8, 1, [&](size_t, size_t) {
    {
      std::lock_guard<std::mutex> lock(mu);
      ids.insert(std::this_thread::get_id());
    }
    started.fetch_add(1);
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(2);
    while (started.load() < 2 && std::chrono::steady_clock::now() < deadline) {
      std::this_thread::yield();
    }
  });
  EXPECT_GE(ids.size(), 2u);
}

TEST(ThreadPool, ManyConcurrentCallersAllCompleteWithCorrectResults) {
  for (int threads : {1, 2, 8}) {
    SCOPED_TRACE(absl::StrCat("threads ", threads));
    ThreadPool pool(threads);
    const int callers = 16;
    const int rounds = 20;
    std::vector<int> failures(callers, 0);
    std::vector<std::thread> clients;
    for (int c = 0; c < callers; ++c) {
      clients.emplace_back([&, c] {
        for (int round = 0; round < rounds; ++round) {
          const size_t n = 500 + 37 * static_cast<size_t>(c) + static_cast<size_t>(round);
          std::vector<long> out(n, 0);
          pool.ParallelFor(n, 1 + static_cast<size_t>(c % 5),
                           [&](size_t begin, size_t end) {
                             for (size_t i = begin; i < end; ++i)
                               out[i] += static_cast<long>(i) * (c + 1);
                           });
          long sum = 0;
          for (long v : out) sum += v;
          const long n_l = static_cast<long>(n);
          if (sum != static_cast<long>(c + 1) * n_l * (n_l - 1) / 2) ++failures[c];
        }
      });
    }
    for (std::thread& t : clients) t.join();
    for (int c = 0; c < callers; ++c) EXPECT_EQ(failures[c], 0) << "caller " << c;
  }
}

TEST(ThreadPool, NestedParallelForCompletes) {
  // A body may itself call ParallelFor on the same pool: the caller works on
  // its own loop, so this cannot deadlock even when every worker is busy.
  ThreadPool pool(2);
  std::atomic<long> total{0};
  pool.ParallelFor(8, 1, [&](size_t, size_t) {
    pool.ParallelFor(100, 10, [&](size_t begin, size_t end) {
      total.fetch_add(static_cast<long>(end - begin));
    });
  });
  EXPECT_EQ(total.load(), 800);
}

TEST(ThreadPool, QueueDepthReturnsToZero) {
  ThreadPool pool(3);
  std::vector<std::thread> clients;
  for (int c = 0; c < 8; ++c) {
    clients.emplace_back([&] {
      for (int round = 0; round < 50; ++round) {
        pool.ParallelFor(64, 1, [](size_t, size_t) {});
      }
    });
  }
  for (std::thread& t : clients) t.join();
  // Helpers queued for loops that already finished return at once when a
  // worker picks them up.
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(5);
  while (pool.QueueDepth() != 0 && std::chrono::steady_clock::now() < deadline) {
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  EXPECT_EQ(pool.QueueDepth(), 0u);
}

TEST(ThreadPool, DestructorJoinsAfterWork) {
  std::atomic<int> done{0};
  {
    ThreadPool pool(8);
    pool.ParallelFor(1000, 1, [&](size_t, size_t) { done.fetch_add(1); });
  }
  EXPECT_EQ(done.load(), 1000);
}

}  // namespace
}  // namespace parapath
