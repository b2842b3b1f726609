#include "sensors/radar/worker_pool.hpp"

#include <time.h>

#include <algorithm>

namespace rtr::sensors {
namespace {

double threadCpuSeconds() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

}  // namespace

WorkerPool::WorkerPool(int threads) : cpu_s_(static_cast<std::size_t>(std::max(1, threads)), 0.0) {
  for (int w = 1; w < threads; ++w) threads_.emplace_back([this, w] { loop(w); });
}

WorkerPool::~WorkerPool() {
  {
    const std::lock_guard lock(mutex_);
    stop_ = true;
  }
  start_.notify_all();
  for (std::thread& t : threads_) t.join();
}

double WorkerPool::run(int n, int chunk, const std::function<void(int, int)>& body) {
  {
    const std::lock_guard lock(mutex_);
    body_ = &body;
    n_ = n;
    chunk_ = std::max(1, chunk);
    next_ = 0;
    running_ = static_cast<int>(threads_.size());
    ++generation_;
  }
  start_.notify_all();
  work(0);
  std::unique_lock lock(mutex_);
  done_.wait(lock, [this] { return running_ == 0; });
  body_ = nullptr;
  double total = 0.0;
  for (const double s : cpu_s_) total += s;
  return total;
}

void WorkerPool::work(int worker) {
  const double c0 = threadCpuSeconds();
  for (;;) {
    int i0;
    {
      const std::lock_guard lock(mutex_);
      i0 = next_;
      next_ = std::min(n_, next_ + chunk_);
    }
    if (i0 >= n_) break;
    for (int i = i0; i < std::min(n_, i0 + chunk_); ++i) (*body_)(worker, i);
  }
  cpu_s_[static_cast<std::size_t>(worker)] = threadCpuSeconds() - c0;
}

void WorkerPool::loop(int worker) {
  std::uint64_t seen = 0;
  for (;;) {
    {
      std::unique_lock lock(mutex_);
      start_.wait(lock, [&] { return stop_ || generation_ != seen; });
      if (stop_) return;
      seen = generation_;
    }
    work(worker);
    const std::lock_guard lock(mutex_);
    if (--running_ == 0) done_.notify_one();
  }
}

}  // namespace rtr::sensors
