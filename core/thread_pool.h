// A fixed-size pool of worker threads with a blocking parallel-for.
//
// One pool is meant to live for a whole program (the server owns one for its
// lifetime) and to be shared by many concurrent callers. ParallelFor is safe to
// call from any number of threads at once: the calling thread works on its own
// loop too, so a loop always finishes even when every worker is busy with
// other callers' loops, and loops never deadlock on each other.
//
// Thread-safe. The destructor joins the workers; no ParallelFor may be running.

#ifndef PARAPATH_CORE_THREAD_POOL_H_
#define PARAPATH_CORE_THREAD_POOL_H_

#include <condition_variable>
#include <cstddef>
#include <deque>
#include <functional>
#include <mutex>
#include <thread>
#include <vector>

namespace parapath {

class ThreadPool {
 public:
  // Starts `num_threads - 1` workers: the caller of ParallelFor is the last
  // thread. num_threads <= 1 runs every loop on the caller alone.
  explicit ThreadPool(int num_threads);
  ~ThreadPool();
  ThreadPool(const ThreadPool&) = delete;
  ThreadPool& operator=(const ThreadPool&) = delete;

  // Total threads a loop may use (workers + caller).
  [[nodiscard]] int num_threads() const { return static_cast<int>(workers_.size()) + 1; }

  // Calls body(begin, end) over [0, n) in chunks of at most `chunk` indices,
  // possibly on several threads, and returns when all chunks are done. Chunks
  // are disjoint, so a body writing only to its own indices needs no locking.
  void ParallelFor(size_t n, size_t chunk,
                   const std::function<void(size_t begin, size_t end)>& body);

  // Runs `task` on a worker thread, after the tasks queued before it; with no
  // workers (num_threads <= 1) it runs on the caller, before Schedule returns.
  // Every scheduled task runs before the destructor returns.
  void Schedule(std::function<void()> task);

  // Tasks waiting for a worker (scheduled tasks and loop helpers not started).
  [[nodiscard]] size_t QueueDepth() const;

  // The number of hardware threads, at least 1.
  [[nodiscard]] static int HardwareThreads();

 private:
  void WorkerLoop();

  mutable std::mutex mu_;
  std::condition_variable cv_;
  std::deque<std::function<void()>> queue_;  // GUARDED_BY(mu_)
  bool stopping_ = false;                    // GUARDED_BY(mu_)
  // Constant after construction.
  std::vector<std::thread> workers_;
};

}  // namespace parapath

#endif  // PARAPATH_CORE_THREAD_POOL_H_
