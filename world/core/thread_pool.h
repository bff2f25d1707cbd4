#pragma once

#include <condition_variable>
#include <cstddef>
#include <exception>
#include <functional>
#include <mutex>
#include <thread>
#include <vector>

namespace swarm::world {

// A fixed set of worker threads for data-parallel loops. ParallelFor runs body(i, worker) for
// every i in [0, count) exactly once, spread over the caller's thread (worker 0) and
// threads - 1 workers (1 .. threads - 1), and returns when all calls have returned. Which
// worker runs which index is unspecified: the body must write only to slot i and to the
// worker's own scratch for the result to be independent of the thread count. The first
// exception a body throws is rethrown by ParallelFor after the loop (the remaining indices
// still run). Not reentrant: one ParallelFor at a time per pool.
class ThreadPool {
 public:
  // Throws std::invalid_argument unless 1 <= threads <= kMaxThreads.
  explicit ThreadPool(int threads);
  ~ThreadPool();
  ThreadPool(const ThreadPool&) = delete;
  ThreadPool& operator=(const ThreadPool&) = delete;

  int threads() const { return static_cast<int>(workers_.size()) + 1; }

  void ParallelFor(size_t count, const std::function<void(size_t index, int worker)>& body);

  static constexpr int kMaxThreads = 64;

 private:
  void WorkerLoop(int worker);
  void RunIndices(int worker);

  std::vector<std::thread> workers_;
  std::mutex mutex_;
  std::condition_variable work_ready_;
  std::condition_variable work_done_;
  // Guarded by mutex_.
  const std::function<void(size_t, int)>* body_ = nullptr;
  size_t count_ = 0;
  size_t next_index_ = 0;
  int busy_workers_ = 0;
  unsigned long long generation_ = 0;
  bool stopping_ = false;
  std::exception_ptr first_error_;
};

}  // namespace swarm::world
