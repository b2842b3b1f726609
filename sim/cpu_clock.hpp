#pragma once
// ScopedCpu and ScopedWall for the closed loop's timing breakdown (metrics.json `timing`): where a repeat's CPU
// goes (radar rendering on the worker threads, the Navigator's scan processing, the MPC, physics).
// The clocks themselves are autonomy/common/cpu_clock.hpp's.
#include <chrono>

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

/// Adds the wall time between construction and destruction to `total` (s).
class ScopedWall {
 public:
  explicit ScopedWall(double& total) : total_(total), start_(std::chrono::steady_clock::now()) {}
  ~ScopedWall() {
    total_ += std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  }
  ScopedWall(const ScopedWall&) = delete;
  ScopedWall& operator=(const ScopedWall&) = delete;

 private:
  double& total_;
  std::chrono::steady_clock::time_point start_;
};

}  // namespace rtr::sim
