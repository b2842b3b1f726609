#pragma once
// ScopedCpu for the closed loop's timing breakdown (metrics.json `timing`): where a repeat's CPU
// goes (radar rendering on the worker threads, the Navigator's scan processing, the MPC, physics).
// The clocks themselves are autonomy/common/cpu_clock.hpp's.
#include "autonomy/common/cpu_clock.hpp"

namespace rtr::sim {

using rtr::processCpuSeconds;
using rtr::threadCpuSeconds;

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
