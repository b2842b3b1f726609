#include "autonomy/odometry/gyro_factors.hpp"

#include <algorithm>

namespace rtr::odometry {

double robotYawRate(const GyroSample& sample, const SO3& C_robot_gyro) {
  return (C_robot_gyro * sample.rate_radps).z();
}

std::optional<double> integrateYaw(const std::deque<GyroSample>& samples, Time t1, Time t2,
                                   const SO3& C_robot_gyro, Time max_gap) {
  if (samples.empty() || t2 < t1) return std::nullopt;
  // First sample at or before t1: its rate holds from t1 on.
  auto it = std::upper_bound(samples.begin(), samples.end(), t1,
                             [](Time t, const GyroSample& s) { return t < s.stamp; });
  if (it == samples.begin()) return std::nullopt;
  if (t2 - samples.back().stamp > max_gap) return std::nullopt;
  --it;
  double dpsi = 0.0;
  Time t = t1;
  for (; it != samples.end() && t < t2; ++it) {
    const auto next = std::next(it);
    const Time end = (next == samples.end()) ? t2 : std::min(t2, next->stamp);
    if (end > t) dpsi += robotYawRate(*it, C_robot_gyro) * (end - t).seconds();
    t = std::max(t, end);
  }
  return dpsi;
}

YawIncrementError yawIncrementError(const SE3& T1, const SE3& T2, double dpsi) {
  const SO3 Cz = SO3::rotZ(dpsi);
  const SO3 E = T1.rotation().inverse() * T2.rotation() * Cz.inverse();
  const Vec3 phi = E.log();
  YawIncrementError out;
  out.error = phi.z();
  out.J_T1.setZero();
  out.J_T2.setZero();
  out.J_T1.tail<3>() = -SO3::leftJacobianInverse(phi).row(2);
  out.J_T2.tail<3>() = SO3::rightJacobianInverse(phi).row(2) * Cz.matrix();
  out.J_dpsi = -SO3::rightJacobianInverse(phi)(2, 2);
  return out;
}

}  // namespace rtr::odometry
