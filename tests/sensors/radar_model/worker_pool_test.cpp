// WorkerPool: every index runs exactly once per run, runs follow each other without a lost
// wake-up (a hang here fails by the ctest timeout), and the CPU total covers the work.
#include "sensors/radar/worker_pool.hpp"

#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <thread>
#include <vector>

#include "autonomy/common/cpu_clock.hpp"

namespace rtr::sensors {
namespace {

TEST(WorkerPool, EveryIndexRunsOnceInEveryRun) {
  for (const int threads : {1, 2, 4}) {
    WorkerPool pool(threads);
    ASSERT_EQ(pool.size(), threads);
    std::vector<std::atomic<int>> calls(403);
    for (int run = 0; run < 200; ++run) {
      // Sizes that do and do not divide into chunks, and an empty run.
      const int n = (run * 37) % 404;
      const int chunk = 1 + run % 5;
      for (auto& c : calls) c.store(0);
      std::atomic<int> bad_worker{0};
      pool.run(n, chunk, [&](int worker, int i) {
        if (worker < 0 || worker >= threads) bad_worker.fetch_add(1);
        calls[static_cast<std::size_t>(i)].fetch_add(1);
      });
      ASSERT_EQ(bad_worker.load(), 0);
      for (int i = 0; i < 403; ++i)
        ASSERT_EQ(calls[static_cast<std::size_t>(i)].load(), i < n ? 1 : 0)
            << "threads " << threads << ", run " << run << ", index " << i;
    }
  }
}

TEST(WorkerPool, RunsAfterTheWorkersFellAsleepStillStart) {
  // Longer than the spin: the workers are asleep on the condition variable when run() comes.
  WorkerPool pool(2);
  for (int run = 0; run < 5; ++run) {
    std::this_thread::sleep_for(WorkerPool::kSpin * 3);
    std::atomic<int> sum{0};
    pool.run(100, 4, [&](int, int i) { sum.fetch_add(i); });
    ASSERT_EQ(sum.load(), 99 * 100 / 2);
  }
}

TEST(WorkerPool, ReportsTheCpuTimeOfTheWork) {
  WorkerPool pool(2);
  const double cpu = pool.run(8, 1, [](int, int) {
    // 5 ms of this thread's CPU per index (CPU time, not wall time: the machine may be busy).
    const double end = threadCpuSeconds() + 0.005;
    volatile double x = 0.0;
    while (threadCpuSeconds() < end) x = x + 1.0;
  });
  // 40 ms of work in all, plus the pool's own little (the spin of an idle thread included).
  EXPECT_GE(cpu, 0.040);
  EXPECT_LT(cpu, 0.5);
}

}  // namespace
}  // namespace rtr::sensors
