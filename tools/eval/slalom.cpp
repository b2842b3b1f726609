#include "tools/eval/slalom.hpp"

#include <algorithm>
#include <cmath>

namespace rtr::eval {

Slalom::Slalom(const SE3& start, double speed_mps, double amplitude_radps, double omega_radps,
               double duration_s)
    : amplitude_radps_(amplitude_radps), omega_radps_(omega_radps), poses_{start} {
  const int steps = static_cast<int>(duration_s / kStepS);
  for (int k = 0; k < steps; ++k) {
    Vec6 w;
    w << speed_mps, 0, 0, 0, 0, yawRate((k + 0.5) * kStepS);
    poses_.push_back(poses_.back() * SE3::exp(kStepS * w));
  }
}

double Slalom::yawRate(double t_s) const { return amplitude_radps_ * std::sin(omega_radps_ * t_s); }

SE3 Slalom::pose(Time t) const {
  const int steps = static_cast<int>(poses_.size()) - 1;
  const double s = std::clamp(t.seconds() / kStepS, 0.0, steps - 1e-9);
  const int k = static_cast<int>(s);
  return SE3::interpolate(poses_[k], poses_[k + 1], s - k);
}

}  // namespace rtr::eval
