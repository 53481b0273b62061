#include "core/thread_pool.h"

#include <algorithm>
#include <atomic>
#include <memory>

namespace parapath {
namespace {

// Shared state of one ParallelFor: helpers and the caller claim chunks from
// `next` until none are left; the caller waits for `pending` to reach zero.
struct LoopState {
  size_t n = 0;
  size_t chunk = 1;
  size_t num_chunks = 0;
  const std::function<void(size_t, size_t)>* body = nullptr;
  std::atomic<size_t> next{0};
  std::mutex mu;
  std::condition_variable done_cv;
  size_t pending = 0;  // GUARDED_BY(mu): chunks claimed or unclaimed, not finished.

  // Runs chunks until none are left to claim.
  void Drain() {
    for (;;) {
      const size_t c = next.fetch_add(1, std::memory_order_relaxed);
      if (c >= num_chunks) return;
      const size_t begin = c * chunk;
      (*body)(begin, std::min(n, begin + chunk));
      std::lock_guard<std::mutex> lock(mu);
      if (--pending == 0) done_cv.notify_all();
    }
  }
};

}  // namespace

ThreadPool::ThreadPool(int num_threads) {
  for (int i = 1; i < num_threads; ++i) workers_.emplace_back([this] { WorkerLoop(); });
}

ThreadPool::~ThreadPool() {
  {
    std::lock_guard<std::mutex> lock(mu_);
    stopping_ = true;
  }
  cv_.notify_all();
  for (std::thread& t : workers_) t.join();
}

int ThreadPool::HardwareThreads() {
  return std::max(1u, std::thread::hardware_concurrency());
}

size_t ThreadPool::QueueDepth() const {
  std::lock_guard<std::mutex> lock(mu_);
  return queue_.size();
}

void ThreadPool::WorkerLoop() {
  for (;;) {
    std::function<void()> task;
    {
      std::unique_lock<std::mutex> lock(mu_);
      cv_.wait(lock, [this] { return stopping_ || !queue_.empty(); });
      if (queue_.empty()) return;  // Stopping and drained.
      task = std::move(queue_.front());
      queue_.pop_front();
    }
    task();
  }
}

void ThreadPool::Schedule(std::function<void()> task) {
  if (workers_.empty()) {
    task();
    return;
  }
  {
    std::lock_guard<std::mutex> lock(mu_);
    queue_.push_back(std::move(task));
  }
  cv_.notify_one();
}

void ThreadPool::ParallelFor(size_t n, size_t chunk,
                             const std::function<void(size_t, size_t)>& body) {
  if (n == 0) return;
  chunk = std::max<size_t>(chunk, 1);
  const size_t num_chunks = n / chunk + (n % chunk != 0);  // No overflow for huge chunks.
  if (workers_.empty() || num_chunks == 1) {
    for (size_t begin = 0; begin < n; begin += chunk)
      body(begin, std::min(n, begin + chunk));
    return;
  }
  auto state = std::make_shared<LoopState>();
  state->n = n;
  state->chunk = chunk;
  state->num_chunks = num_chunks;
  state->body = &body;
  state->pending = num_chunks;
  const size_t helpers = std::min(workers_.size(), num_chunks - 1);
  {
    std::lock_guard<std::mutex> lock(mu_);
    // A helper that starts after the loop is finished finds no chunk and
    // returns at once; it holds `state` alive but never touches `body`.
    for (size_t i = 0; i < helpers; ++i) queue_.emplace_back([state] { state->Drain(); });
  }
  cv_.notify_all();
  state->Drain();
  std::unique_lock<std::mutex> lock(state->mu);
  state->done_cv.wait(lock, [&] { return state->pending == 0; });
}

}  // namespace parapath
