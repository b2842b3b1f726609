#pragma once
// CPU-time clocks for the closed loop's timing breakdown (metrics.json `timing`): where a repeat's
// CPU goes (radar rendering on the worker threads, the Navigator's scan processing, the MPC,
// physics). CPU time, not wall time, so the split is meaningful on a loaded machine. Not used for
// anything that affects results (DESIGN.md §4: compute latency is modelled, never measured).
#include <ctime>

namespace rtr::sim {

/// CPU time of the calling thread (s).
inline double threadCpuSeconds() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

/// CPU time of the whole process so far (s, all threads).
inline double processCpuSeconds() {
  timespec ts{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

/// Adds the calling thread's CPU time between construction and destruction to `total`.
class ScopedCpu {
 public:
  explicit ScopedCpu(double& total) : total_(total), start_(threadCpuSeconds()) {}
  ~ScopedCpu() { total_ += threadCpuSeconds() - start_; }
  ScopedCpu(const ScopedCpu&) = delete;
  ScopedCpu& operator=(const ScopedCpu&) = delete;

 private:
  double& total_;
  double start_;
};

}  // namespace rtr::sim
