#include <gtest/gtest.h>

#include <atomic>
#include <stdexcept>
#include <thread>
#include <vector>

#include "handseg/core/parallel.hpp"
#include "handseg/core/thread_pool.hpp"

namespace handseg {
namespace {

TEST(ThreadPool, RunsEveryTaskOnceAndNeverMoreThreadsThanTheLimit) {
  ThreadPool pool(4);
  ASSERT_EQ(pool.size(), 4);
  for (int limit : {1, 2, 3, 4, 9}) {
    std::vector<std::atomic<int>> runs(1000);
    std::atomic<int> inside{0}, most{0};
    pool.run(runs.size(), limit, [&](std::size_t i) {
      const int now = ++inside;
      for (int seen = most.load(); now > seen && !most.compare_exchange_weak(seen, now);) {
      }
      ++runs[i];
      std::this_thread::yield();
      --inside;
    });
    for (const auto& r : runs) ASSERT_EQ(r.load(), 1) << "limit " << limit;
    EXPECT_LE(most.load(), std::min(limit, pool.size())) << "limit " << limit;
  }
}

TEST(ThreadPool, RethrowsTheFirstExceptionAndStaysUsable) {
  ThreadPool pool(3);
  EXPECT_THROW(pool.run(100, 3,
                        [](std::size_t i) {
                          if (i == 17) throw std::runtime_error("task 17");
                        }),
               std::runtime_error);
  std::atomic<int> done{0};
  pool.run(50, 3, [&](std::size_t) { ++done; });
  EXPECT_EQ(done.load(), 50);
}

TEST(ThreadPool, CallersOnSeveralThreadsAndNestedCallsShareIt) {
  ThreadPool pool(3);
  std::atomic<long> sum{0};
  std::vector<std::thread> callers;
  for (int c = 0; c < 4; ++c)
    callers.emplace_back([&] {
      for (int round = 0; round < 20; ++round)
        pool.run(8, 3, [&](std::size_t i) {
          pool.run(10, 3, [&](std::size_t j) { sum += static_cast<long>(i * 10 + j); });  // nested
        });
    });
  for (auto& t : callers) t.join();
  EXPECT_EQ(sum.load(), 4L * 20 * (79 * 80 / 2));  // each caller's round sums 0..79
}

TEST(ThreadPool, ParallelForRunsOnTheDefaultPool) {
  std::vector<std::atomic<int>> runs(257);
  parallel_for(runs.size(), 0, [&](std::size_t i) { ++runs[i]; });
  for (const auto& r : runs) EXPECT_EQ(r.load(), 1);
  EXPECT_GE(default_thread_pool().size(), 1);
}

// A program's own executor: here one that runs every task on the calling thread and counts.
class CountingExecutor : public Executor {
 public:
  int size() const override { return 1; }
  void run(std::size_t count, int, const std::function<void(std::size_t)>& task) override {
    ++calls;
    for (std::size_t i = 0; i < count; ++i) task(i);
  }
  int calls = 0;
};

TEST(ThreadPool, AnExecutorScopeRunsTheLibrarysStagesOnTheCallersExecutor) {
  CountingExecutor mine;
  std::vector<int> seen(64, 0);
  {
    const ExecutorScope scope(mine);
    EXPECT_EQ(&current_executor(), &mine);
    parallel_for(seen.size(), 4, [&](std::size_t i) { ++seen[i]; });
    ThreadPool inner(2);
    {
      const ExecutorScope nested(inner);
      EXPECT_EQ(&current_executor(), &inner);
    }
    EXPECT_EQ(&current_executor(), &mine);  // restored
  }
  EXPECT_EQ(mine.calls, 1);
  for (int v : seen) EXPECT_EQ(v, 1);
  EXPECT_EQ(&current_executor(), &default_thread_pool());
}

}  // namespace
}  // namespace handseg
