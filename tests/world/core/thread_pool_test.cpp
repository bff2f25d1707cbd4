#include "world/core/thread_pool.h"

#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <mutex>
#include <set>
#include <stdexcept>
#include <thread>
#include <vector>

namespace swarm::world {
namespace {

TEST(ThreadPool, RunsEveryIndexExactlyOnceOnEveryThreadCount) {
  for (const int threads : {1, 2, 3}) {
    ThreadPool pool(threads);
    EXPECT_EQ(pool.threads(), threads);
    for (int round = 0; round < 50; ++round) {
      const size_t count = static_cast<size_t>(round % 7) * 13;  // 0 too
      std::vector<std::atomic<int>> calls(count);
      std::vector<int> workers(count, -1);
      pool.ParallelFor(count, [&](size_t i, int worker) {
        calls[i].fetch_add(1);
        workers[i] = worker;
      });
      for (size_t i = 0; i < count; ++i) {
        ASSERT_EQ(calls[i].load(), 1) << threads << " threads, index " << i;
        ASSERT_GE(workers[i], 0);
        ASSERT_LT(workers[i], threads);
      }
    }
  }
}

TEST(ThreadPool, UsesMoreThanOneThreadWhenItHasThem) {
  ThreadPool pool(2);
  std::set<std::thread::id> seen;
  std::mutex mutex;
  pool.ParallelFor(64, [&](size_t, int) {
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
    std::lock_guard<std::mutex> lock(mutex);
    seen.insert(std::this_thread::get_id());
  });
  EXPECT_EQ(seen.size(), 2u);
}

TEST(ThreadPool, RethrowsTheBodysExceptionAfterTheLoopAndStaysUsable) {
  ThreadPool pool(2);
  std::atomic<int> calls{0};
  EXPECT_THROW(pool.ParallelFor(20,
                                [&](size_t i, int) {
                                  calls.fetch_add(1);
                                  if (i == 5) throw std::runtime_error("body failed");
                                }),
               std::runtime_error);
  EXPECT_EQ(calls.load(), 20);
  calls = 0;
  pool.ParallelFor(10, [&](size_t, int) { calls.fetch_add(1); });
  EXPECT_EQ(calls.load(), 10);
}

TEST(ThreadPool, RejectsAThreadCountOutsideItsRange) {
  EXPECT_THROW(ThreadPool(0), std::invalid_argument);
  EXPECT_THROW(ThreadPool(ThreadPool::kMaxThreads + 1), std::invalid_argument);
}

}  // namespace
}  // namespace swarm::world
