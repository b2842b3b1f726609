// SerialWorker: tasks run one at a time in submission order, results and exceptions reach the
// futures, drain() waits for everything submitted, and destruction runs what was queued.
#include "autonomy/navigation/serial_worker.hpp"

#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <stdexcept>
#include <vector>

namespace rtr::navigation {
namespace {

TEST(SerialWorker, RunsTasksOneAtATimeInSubmissionOrder) {
  SerialWorker worker;
  std::vector<int> order;  // written by the worker only; read after drain()
  std::atomic<int> running{0}, overlaps{0};
  std::vector<std::future<int>> results;
  for (int i = 0; i < 200; ++i) {
    results.push_back(worker.submit([&, i] {
      if (running.fetch_add(1) != 0) overlaps.fetch_add(1);
      if (i % 50 == 0) std::this_thread::sleep_for(std::chrono::milliseconds(2));
      order.push_back(i);
      running.fetch_sub(1);
      return i * i;
    }));
  }
  worker.drain();
  ASSERT_EQ(order.size(), 200u);
  for (int i = 0; i < 200; ++i) {
    EXPECT_EQ(order[static_cast<std::size_t>(i)], i);
    EXPECT_EQ(results[static_cast<std::size_t>(i)].get(), i * i);
  }
  EXPECT_EQ(overlaps.load(), 0);
}

TEST(SerialWorker, AnExceptionReachesItsFutureAndLaterTasksStillRun) {
  SerialWorker worker;
  auto bad = worker.submit([]() -> int { throw std::runtime_error("no match"); });
  auto good = worker.submit([] { return 7; });
  EXPECT_THROW(bad.get(), std::runtime_error);
  EXPECT_EQ(good.get(), 7);
}

TEST(SerialWorker, DestructionRunsWhatWasQueued) {
  std::atomic<int> ran{0};
  {
    SerialWorker worker;
    for (int i = 0; i < 20; ++i) {
      worker.submit([&] {
        std::this_thread::sleep_for(std::chrono::milliseconds(1));
        ran.fetch_add(1);
      });
    }
  }
  EXPECT_EQ(ran.load(), 20);
}

}  // namespace
}  // namespace rtr::navigation
