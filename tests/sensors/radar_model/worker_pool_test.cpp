// WorkerPool: every index runs exactly once per run, runs follow each other without a lost
// wake-up (a hang here fails by the ctest timeout), and the CPU total covers the work.
#include "sensors/radar/worker_pool.hpp"

#include <gtest/gtest.h>

#include <sys/resource.h>
#include <sys/syscall.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cerrno>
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

// The nice level of the calling thread (Linux: per thread).
int threadNice() {
  errno = 0;
  return getpriority(PRIO_PROCESS, static_cast<id_t>(syscall(SYS_gettid)));
}

TEST(WorkerPool, WorkersRunAtTheRequestedNiceLevelAndTheCallerKeepsItsOwn) {
  std::thread([] {  // a fresh thread, so the test runner's own priority is never touched
    const int before = threadNice();
    const int requested = std::max(before, 7);
    WorkerPool pool(3, requested);
    std::vector<std::atomic<int>> nice(3);
    for (auto& n : nice) n.store(-100);
    // Which worker runs which index depends on timing: each records its level whenever it runs.
    // The workers sleep between the indices so that each of them gets some.
    pool.run(60, 1, [&](int worker, int) {
      nice[static_cast<std::size_t>(worker)] = threadNice();
      std::this_thread::sleep_for(std::chrono::microseconds(200));
    });
    EXPECT_EQ(nice[0].load(), before);  // the caller
    for (int w = 1; w < 3; ++w) {
      EXPECT_EQ(nice[static_cast<std::size_t>(w)].load(), requested) << "worker " << w;
    }
    EXPECT_EQ(threadNice(), before);
  }).join();
}

TEST(WorkerPool, LowerThreadPriorityChangesOnlyTheCallingThread) {
  const int main_before = threadNice();
  int inside = -100;
  bool ok = false;
  std::thread([&] {
    ok = lowerThreadPriority(std::max(main_before, 12));
    inside = threadNice();
  }).join();
  EXPECT_TRUE(ok);
  EXPECT_EQ(inside, std::max(main_before, 12));
  EXPECT_EQ(threadNice(), main_before);
  EXPECT_TRUE(lowerThreadPriority(0));  // 0: leave the priority as it is
  EXPECT_EQ(threadNice(), main_before);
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
