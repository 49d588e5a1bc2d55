#include "mavex/core/parallel.h"

#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <stdexcept>

namespace mavex {
namespace {

// The bands as [begin, end) pairs, filled from whichever thread ran each.
std::vector<std::pair<int, int>> BandsOf(WorkerPool& pool, int count, int bands) {
  std::mutex mutex;
  std::vector<std::pair<int, int>> seen;
  pool.Run(count, bands, [&](int begin, int end) {
    const std::lock_guard<std::mutex> lock(mutex);
    seen.emplace_back(begin, end);
  });
  std::sort(seen.begin(), seen.end());
  return seen;
}

TEST(WorkerPool, SplitsTheRangeIntoContiguousBandsEachRunOnce) {
  WorkerPool pool;
  for (const auto& [count, bands] : {std::pair{10, 3}, std::pair{480, 2}, std::pair{2, 5}, std::pair{0, 4}}) {
    const auto seen = BandsOf(pool, count, bands);
    ASSERT_EQ(seen.size(), static_cast<std::size_t>(std::clamp(bands, 1, std::max(count, 1))));
    int next = 0;
    for (const auto& [begin, end] : seen) {
      EXPECT_EQ(begin, next);
      EXPECT_GE(end, begin);
      next = end;
    }
    EXPECT_EQ(next, count);
  }
}

TEST(WorkerPool, StartsItsThreadsOnceNotPerCall) {
  // A thread's first band counts it (thread_local: a thread started per call would count anew,
  // even where it reuses an earlier thread's id).
  WorkerPool pool;
  std::atomic<int> threads{0};
  for (int call = 0; call < 200; ++call) {
    pool.Run(4, 2, [&](int, int) {
      thread_local bool counted = false;
      if (!counted) ++threads;
      counted = true;
    });
  }
  EXPECT_LE(threads.load(), 2);  // the caller and one worker, over all 200 calls
}

TEST(WorkerPool, CallersOnSeveralThreadsAtOnceAllFinish) {
  WorkerPool pool;
  std::atomic<long> sum{0};
  std::vector<std::thread> callers;
  for (int c = 0; c < 4; ++c) {
    callers.emplace_back([&] {
      for (int call = 0; call < 100; ++call)
        pool.Run(100, 3, [&](int begin, int end) {
          for (int i = begin; i < end; ++i) sum += i;
        });
    });
  }
  for (std::thread& caller : callers) caller.join();
  EXPECT_EQ(sum.load(), 4L * 100 * (99 * 100 / 2));
}

TEST(WorkerPool, ABandsExceptionReachesTheCallerAfterEveryBandEnded) {
  WorkerPool pool;
  std::atomic<int> ran{0};
  EXPECT_THROW(pool.Run(8, 4,
                        [&](int begin, int) {
                          ++ran;
                          if (begin > 0) throw std::runtime_error("band failed");
                        }),
               std::runtime_error);
  EXPECT_EQ(ran.load(), 4);
  BandsOf(pool, 8, 4);  // still usable
}

TEST(WorkerPool, AnAsyncJobRunsBesideTheCallerAndWaitReturnsAfterIt) {
  WorkerPool pool;
  std::atomic<bool> ran{false};
  WorkerPool::Task task = pool.Async([&] { ran = true; });
  EXPECT_TRUE(task.pending());
  task.Wait();
  EXPECT_TRUE(ran.load());
  EXPECT_FALSE(task.pending());
  task.Wait();  // once more: nothing
  WorkerPool::Task failing = pool.Async([] { throw std::runtime_error("render failed"); });
  EXPECT_THROW(failing.Wait(), std::runtime_error);
}

TEST(WorkerPool, WaitRunsAJobNoWorkerHasStartedOnTheWaitingThread) {
  WorkerPool pool;
  std::atomic<bool> release{false}, first_started{false};
  WorkerPool::Task first = pool.Async([&] {  // holds the pool's one worker
    first_started = true;
    while (!release) std::this_thread::yield();
  });
  while (!first_started) std::this_thread::yield();
  std::thread::id ran_on;
  WorkerPool::Task second = pool.Async([&] { ran_on = std::this_thread::get_id(); });
  second.Wait();  // would never return if it waited for a worker
  EXPECT_EQ(ran_on, std::this_thread::get_id());
  release = true;
  first.Wait();
}

TEST(WorkerPool, ATaskNotWaitedForIsWaitedForWhenDestroyed) {
  WorkerPool pool;
  std::atomic<int> ran{0};
  {
    WorkerPool::Task task = pool.Async([&] {
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
      ++ran;
    });
    WorkerPool::Task thrown = pool.Async([] { throw std::runtime_error("dropped"); });
  }
  EXPECT_EQ(ran.load(), 1);
}

TEST(ForBands, RunsOnTheCallingThreadAloneForOneThread) {
  const std::thread::id caller = std::this_thread::get_id();
  ForBands(100, 1, [&](int begin, int end) {
    EXPECT_EQ(std::this_thread::get_id(), caller);
    EXPECT_EQ(begin, 0);
    EXPECT_EQ(end, 100);
  });
}

}  // namespace
}  // namespace mavex
