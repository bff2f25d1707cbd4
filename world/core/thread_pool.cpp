#include "world/core/thread_pool.h"

#include <stdexcept>
#include <string>

namespace swarm::world {

ThreadPool::ThreadPool(int threads) {
  if (threads < 1 || threads > kMaxThreads) {
    throw std::invalid_argument("threads = " + std::to_string(threads) + " (must be 1 to " +
                                std::to_string(kMaxThreads) + ")");
  }
  workers_.reserve(static_cast<size_t>(threads - 1));
  for (int worker = 1; worker < threads; ++worker) {
    workers_.emplace_back([this, worker] { WorkerLoop(worker); });
  }
}

ThreadPool::~ThreadPool() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stopping_ = true;
  }
  work_ready_.notify_all();
  for (std::thread& worker : workers_) worker.join();
}

// Claims indices one at a time under the lock: the bodies here cost tens of microseconds or
// more (a robot's scan), so the lock is never the bottleneck, and claiming dynamically keeps
// both cores busy when robots cost unequal amounts.
void ThreadPool::RunIndices(int worker) {
  std::unique_lock<std::mutex> lock(mutex_);
  while (next_index_ < count_) {
    const size_t index = next_index_++;
    const auto* body = body_;
    lock.unlock();
    try {
      (*body)(index, worker);
    } catch (...) {
      lock.lock();
      if (!first_error_) first_error_ = std::current_exception();
      continue;
    }
    lock.lock();
  }
}

void ThreadPool::WorkerLoop(int worker) {
  unsigned long long seen = 0;
  std::unique_lock<std::mutex> lock(mutex_);
  while (true) {
    work_ready_.wait(lock, [&] { return stopping_ || generation_ != seen; });
    if (stopping_) return;
    seen = generation_;
    ++busy_workers_;
    lock.unlock();
    RunIndices(worker);
    lock.lock();
    if (--busy_workers_ == 0) work_done_.notify_one();
  }
}

void ThreadPool::ParallelFor(size_t count,
                             const std::function<void(size_t index, int worker)>& body) {
  if (workers_.empty() || count <= 1) {
    for (size_t i = 0; i < count; ++i) body(i, 0);
    return;
  }
  {
    std::lock_guard<std::mutex> lock(mutex_);
    body_ = &body;
    count_ = count;
    next_index_ = 0;
    first_error_ = nullptr;
    ++generation_;
  }
  work_ready_.notify_all();
  RunIndices(0);
  std::exception_ptr error;
  {
    std::unique_lock<std::mutex> lock(mutex_);
    // A worker that wakes late finds no index left and leaves at once; wait for the ones
    // still inside a body.
    work_done_.wait(lock, [&] { return busy_workers_ == 0 && next_index_ >= count_; });
    body_ = nullptr;
    count_ = 0;
    next_index_ = 0;
    error = first_error_;
    first_error_ = nullptr;
  }
  if (error) std::rethrow_exception(error);
}

}  // namespace swarm::world
