#pragma once
// WorkerPool: a fixed set of threads that run index ranges together with the calling thread.
// RadarModel::scan() has two parallel phases per scan; starting threads for each of them cost
// about 0.5 ms of CPU a scan (thread start-up, fresh stacks, fresh scratch buffers), a tenth of
// the model's own work. Which thread runs which index depends on timing, so callers keep results
// per index (the radar's output does not depend on it).
//
// Waiting threads (workers between runs, the caller at the end of a run) first spin for up to
// kSpin before they sleep on a condition variable: waking a sleeping thread takes tens of
// microseconds on a virtual machine, and a scan has two runs back to back.
//
// The workers can run at a lower scheduling priority than the caller (`nice`, Linux per-thread
// nice levels): in the closed loop the radar has slack until its scan is due, while the physics
// and the autonomy are on the critical path (SimulatorConfig::radar_nice).
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <functional>
#include <mutex>
#include <thread>
#include <vector>

namespace rtr::sensors {

/// Lowers the calling thread's scheduling priority to nice level `nice` in [0, 19] (Linux nice
/// levels are per thread; 19 runs it only when the other threads leave a core free). Results never
/// depend on it. Returns false if the system refused (the thread then keeps its priority).
bool lowerThreadPriority(int nice);

class WorkerPool {
 public:
  /// `threads` >= 1 threads in all: the caller of run() and threads - 1 started here, which run
  /// at nice level `nice` (0: the default priority; see lowerThreadPriority()).
  explicit WorkerPool(int threads, int nice = 0);
  ~WorkerPool();
  WorkerPool(const WorkerPool&) = delete;
  WorkerPool& operator=(const WorkerPool&) = delete;

  int size() const { return static_cast<int>(threads_.size()) + 1; }

  /// Calls body(worker, i) once for every i in [0, n), in chunks of `chunk` consecutive indices
  /// taken in turn by the threads; worker is 0 for the caller, 1 .. size() - 1 for the others.
  /// Returns when every call has returned, with the CPU time the threads spent in them (s).
  /// One run at a time (not reentrant); body must not throw.
  double run(int n, int chunk, const std::function<void(int, int)>& body);

  /// Longest spin of a waiting thread before it sleeps.
  static constexpr std::chrono::microseconds kSpin{200};

 private:
  void work(int worker);
  void loop(int worker);

  std::vector<std::thread> threads_;
  std::mutex mutex_;  // with the condition variables, for threads that sleep
  std::condition_variable start_, done_;
  // Written by run() before it publishes a new generation_, read by the workers after it.
  const std::function<void(int, int)>* body_ = nullptr;
  int n_ = 0, chunk_ = 1;
  std::atomic<int> next_{0};  // next index to hand out
  std::atomic<std::uint64_t> generation_{0};
  std::atomic<int> running_{0};  // workers (not the caller) still in this run
  std::atomic<bool> stop_{false};
  std::vector<double> cpu_s_;
};

}  // namespace rtr::sensors
