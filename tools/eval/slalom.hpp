#pragma once
// A slalom drive for the odometry benchmarks: forward at a constant speed with a sinusoidal yaw
// rate, w(t) = amplitude sin(omega t), integrated exactly (SE3::exp at the step's midpoint rate)
// on a 1 ms grid and interpolated between steps.
#include <vector>

#include "autonomy/common/se3.hpp"
#include "autonomy/common/time.hpp"

namespace rtr::eval {

class Slalom {
 public:
  /// From `start` (T_world_robot at t = 0) for `duration_s`; poses after it are the last one.
  Slalom(const SE3& start, double speed_mps, double amplitude_radps, double omega_radps,
         double duration_s);

  SE3 pose(Time t) const;            ///< T_world_robot(t).
  double yawRate(double t_s) const;  ///< The commanded w(t), rad/s.

 private:
  static constexpr double kStepS = 1e-3;
  double amplitude_radps_, omega_radps_;
  std::vector<SE3> poses_;  // at k * kStepS
};

}  // namespace rtr::eval
