#include "sensors/radar/worker_pool.hpp"

#include <pthread.h>
#include <sys/resource.h>
#include <sys/syscall.h>
#include <unistd.h>

#include <algorithm>

#include "autonomy/common/cpu_clock.hpp"

namespace rtr::sensors {
namespace {

// Spins until ready() or WorkerPool::kSpin has passed; returns ready().
template <class Ready>
bool spinUntil(const Ready& ready) {
  const auto end = std::chrono::steady_clock::now() + WorkerPool::kSpin;
  for (;;) {
    for (int i = 0; i < 64; ++i) {
      if (ready()) return true;
#if defined(__x86_64__) || defined(__i386__)
      __builtin_ia32_pause();
#endif
    }
    if (std::chrono::steady_clock::now() >= end) return ready();
  }
}

}  // namespace

bool lowerThreadPriority(int nice) {
  if (nice <= 0) return true;
  // PRIO_PROCESS with a thread id sets that thread's nice level only (setpriority(2), NOTES).
  const auto tid = static_cast<id_t>(syscall(SYS_gettid));
  return setpriority(PRIO_PROCESS, tid, std::min(nice, 19)) == 0;
}

WorkerPool::WorkerPool(int threads, int nice)
    : cpu_s_(static_cast<std::size_t>(std::max(1, threads)), 0.0) {
  for (int w = 1; w < threads; ++w) {
    threads_.emplace_back([this, w, nice] {
      lowerThreadPriority(nice);
      pthread_setname_np(pthread_self(), "rtr-radar");  // for top -H, perf, gdb
      loop(w);
    });
  }
}

WorkerPool::~WorkerPool() {
  {
    const std::lock_guard lock(mutex_);
    stop_.store(true, std::memory_order_release);
  }
  start_.notify_all();
  for (std::thread& t : threads_) t.join();
}

double WorkerPool::run(int n, int chunk, const std::function<void(int, int)>& body) {
  body_ = &body;
  n_ = n;
  chunk_ = std::max(1, chunk);
  next_.store(0, std::memory_order_relaxed);
  running_.store(static_cast<int>(threads_.size()), std::memory_order_relaxed);
  {
    // Under the mutex: a worker about to sleep checks generation_ under it, so it cannot miss
    // this one.
    const std::lock_guard lock(mutex_);
    generation_.fetch_add(1, std::memory_order_release);
  }
  start_.notify_all();
  work(0);
  const auto finished = [this] { return running_.load(std::memory_order_acquire) == 0; };
  if (!spinUntil(finished)) {
    std::unique_lock lock(mutex_);
    done_.wait(lock, finished);
  }
  body_ = nullptr;
  double total = 0.0;
  for (const double s : cpu_s_) total += s;
  return total;
}

void WorkerPool::work(int worker) {
  const double c0 = threadCpuSeconds();
  for (;;) {
    const int i0 = next_.fetch_add(chunk_, std::memory_order_relaxed);
    if (i0 >= n_) break;
    for (int i = i0; i < std::min(n_, i0 + chunk_); ++i) (*body_)(worker, i);
  }
  cpu_s_[static_cast<std::size_t>(worker)] = threadCpuSeconds() - c0;
}

void WorkerPool::loop(int worker) {
  std::uint64_t seen = 0;
  for (;;) {
    const auto started = [&] {
      return stop_.load(std::memory_order_acquire) ||
             generation_.load(std::memory_order_acquire) != seen;
    };
    if (!spinUntil(started)) {
      std::unique_lock lock(mutex_);
      start_.wait(lock, started);
    }
    if (stop_.load(std::memory_order_acquire)) return;
    seen = generation_.load(std::memory_order_acquire);
    work(worker);
    if (running_.fetch_sub(1, std::memory_order_acq_rel) == 1) {
      // Under the mutex: the caller checks running_ under it before it sleeps.
      const std::lock_guard lock(mutex_);
      done_.notify_one();
    }
  }
}

}  // namespace rtr::sensors
