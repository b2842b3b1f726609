#include "tools/eval/odometry_drift.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>

namespace rtr::eval {

DriftResult kittiDrift(const std::vector<SE3>& gt, const std::vector<SE3>& est,
                       const DriftOptions& options) {
  if (gt.size() != est.size()) throw std::invalid_argument("kittiDrift: gt and est differ in size");
  DriftResult out;
  const std::size_t n = gt.size();
  if (n < 2) return out;
  std::vector<double> dist(n, 0.0);  // ground-truth path length up to each frame
  for (std::size_t i = 1; i < n; ++i) {
    dist[i] = dist[i - 1] + (gt[i].translation() - gt[i - 1].translation()).norm();
  }
  double t_sum = 0.0, r_sum = 0.0;
  for (std::size_t a = 0; a < n; a += static_cast<std::size_t>(options.step_frames)) {
    for (double len : options.lengths_m) {
      const auto it = std::lower_bound(dist.begin() + a, dist.end(), dist[a] + len);
      if (it == dist.end()) continue;
      const std::size_t b = static_cast<std::size_t>(it - dist.begin());
      const SE3 E = (est[a].inverse() * est[b]).inverse() * (gt[a].inverse() * gt[b]);
      t_sum += E.translation().norm() / len;
      r_sum += E.rotation().log().norm() / len;
      ++out.segments;
    }
  }
  if (out.segments > 0) {
    out.translational_drift_pct = 100.0 * t_sum / out.segments;
    out.rotational_drift_deg_per_m = r_sum / out.segments * 180.0 / std::numbers::pi;
  }
  return out;
}

std::vector<SE3> planarPoses(const std::vector<SE3>& poses) {
  std::vector<SE3> out;
  out.reserve(poses.size());
  for (const SE3& T : poses) {
    const Mat3 R = T.rotation().matrix();
    out.push_back(
        SE3::fromXyYaw(T.translation().x(), T.translation().y(), std::atan2(R(1, 0), R(0, 0))));
  }
  return out;
}

}  // namespace rtr::eval
