#include "autonomy/odometry/icp_gyro_odometry.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>

#include "autonomy/common/config_error.hpp"
#include "autonomy/odometry/gyro_factors.hpp"

namespace rtr::odometry {
namespace {
constexpr std::size_t kMaxBuffered = 2000;  // gyro samples / extrapolated states (20 s at 100 Hz)
}  // namespace

void OdometryConfig::validate() const {
  checkConfig((qc.array() > 0.0).all() && qc.allFinite(), "qc", "every entry must be positive");
  checkConfig(gyro_variance_rad2 > 0.0, "gyro_variance_rad2", "must be positive");
  checkConfig(gyro_rate_variance > 0.0, "gyro_rate_variance", "must be positive");
  checkConfig(max_gyro_gap_s > 0.0, "max_gyro_gap_s", "must be positive");
  checkConfig(gyro_bias_sigma_radps > 0.0, "gyro_bias_sigma_radps", "must be positive");
  checkConfig(gyro_bias_walk_radps_per_sqrt_s >= 0.0, "gyro_bias_walk_radps_per_sqrt_s",
              "must be >= 0");
  checkConfig(map_voxel_m > 0.0, "map_voxel_m", "must be positive");
  checkConfig(map_lifetime_scans >= 1, "map_lifetime_scans", "must be at least 1");
  checkConfig(scan_voxel_m >= 0.0, "scan_voxel_m", "must be >= 0 (0 keeps every point)");
  validateNested("icp", icp);
}

const char* toString(OdometryStatus status) {
  switch (status) {
    case OdometryStatus::kInitialized:
      return "initialized";
    case OdometryStatus::kConverged:
      return "converged";
    case OdometryStatus::kMaxIterations:
      return "max_iterations";
    case OdometryStatus::kTooFewPoints:
      return "too_few_points";
    case OdometryStatus::kTooFewMatches:
      return "too_few_matches";
    case OdometryStatus::kDiverged:
      return "diverged";
    case OdometryStatus::kOutOfOrder:
      return "out_of_order";
  }
  return "unknown";
}

IcpGyroOdometry::IcpGyroOdometry(const OdometryConfig& config)
    : config_((config.validate(), config)),
      map_(config.map_voxel_m, config.map_lifetime_scans),
      bias_variance_(config.gyro_bias_sigma_radps * config.gyro_bias_sigma_radps) {
  if (config_.point_to_plane) plane_map_.emplace(config.map_voxel_m, config.map_lifetime_scans);
}

double IcpGyroOdometry::correctedRate(const GyroSample& sample) const {
  return robotYawRate(sample, config_.C_robot_gyro) - bias_;
}

TrajectoryState IcpGyroOdometry::gyroExtrapolate(const TrajectoryState& locked,
                                                 const GyroSample& sample) const {
  // Gauss-Newton on x = {T, w} at the sample time: WNOA prior (eq. (2)) from the locked state and
  // the yaw-rate factor (eq. (8)). Starting at the prior mean the problem is almost linear: two
  // iterations reach machine precision on the yaw rate.
  TrajectoryState x = extrapolateState(locked, sample.stamp);
  const double dt = (sample.stamp - locked.stamp).seconds();
  if (dt <= 0.0) return x;
  const Mat12 Qinv = wnoaCovariance(dt, config_.qc).inverse();
  const double rate = correctedRate(sample);
  for (int it = 0; it < 2; ++it) {
    const PriorError p = wnoaPriorError(locked, x);
    Mat12 H = p.J_x2.transpose() * Qinv * p.J_x2;
    Vec12 g = p.J_x2.transpose() * Qinv * p.error;
    const double e = rate - x.w_robot(5);  // de/dw_z = -1
    H(11, 11) += 1.0 / config_.gyro_rate_variance;
    g(11) += -e / config_.gyro_rate_variance;
    const Vec12 d = H.ldlt().solve(-g);
    if (!d.allFinite()) return extrapolateState(locked, sample.stamp);
    x.T_world_robot = x.T_world_robot * SE3::exp(d.head<6>());
    x.w_robot += d.tail<6>();
  }
  return x;
}

std::vector<TrajectoryState> IcpGyroOdometry::gyroChain(const TrajectoryState& scan_state,
                                                        Time until) const {
  std::vector<TrajectoryState> chain(1, scan_state);
  if (!config_.use_gyro) return chain;
  for (const GyroSample& s : gyro_) {
    if (s.stamp <= scan_state.stamp || s.stamp > until) continue;
    chain.push_back(gyroExtrapolate(chain.back(), s));
  }
  return chain;
}

void IcpGyroOdometry::onGyro(const GyroSample& sample) {
  if (!config_.use_gyro) return;
  if (!gyro_.empty() && sample.stamp <= gyro_.back().stamp) return;
  gyro_.push_back(sample);
  // Bounded memory while no scan arrives (before the first, or if the radar stops): 20 s of
  // samples; the next scan then simply has no gyro factor over the gap.
  while (gyro_.size() > kMaxBuffered) gyro_.pop_front();
  if (!chain_.empty() && sample.stamp > chain_.back().stamp) {
    chain_.push_back(gyroExtrapolate(chain_.back(), sample));
    if (chain_.size() > kMaxBuffered) {  // keep the scan state and the newest half
      chain_.erase(chain_.begin() + 1, chain_.begin() + 1 + kMaxBuffered / 2);
    }
  }
}

SE3 IcpGyroOdometry::T_world_robot(Time t) const {
  if (chain_.empty()) return SE3();
  if (t >= chain_.back().stamp) return extrapolatePose(chain_.back(), t).T_world_robot;
  // Known states in time order: the previous scan's, then the chain.
  std::vector<const TrajectoryState*> known;
  if (scan_history_.size() == 2) known.push_back(&scan_history_.front());
  for (const auto& s : chain_) known.push_back(&s);
  if (t <= known.front()->stamp) return extrapolatePose(*known.front(), t).T_world_robot;
  for (std::size_t k = 1; k < known.size(); ++k) {
    if (t <= known[k]->stamp) return interpolatePose(*known[k - 1], *known[k], t).T_world_robot;
  }
  return extrapolatePose(chain_.back(), t).T_world_robot;
}

OdometryResult IcpGyroOdometry::onScan(const PointCloud& cloud, Time scan_stamp,
                                       const std::vector<Vec3>& normals) {
  return applyScan(solveScan(prepareScan(cloud, scan_stamp, normals)));
}

IcpPriors IcpGyroOdometry::gyroPriors(const PointCloud& cloud, const TrajectoryState& previous,
                                      Time scan_stamp) const {
  IcpPriors priors;
  priors.qc = config_.qc;
  if (!config_.use_gyro) return priors;
  const Time max_gap = Time::fromSeconds(config_.max_gyro_gap_s);
  priors.gyro_dpsi_rad =
      integrateYaw(gyro_, previous.stamp, scan_stamp, config_.C_robot_gyro, max_gap);
  priors.gyro_variance_rad2 = config_.gyro_variance_rad2;
  if (config_.gyro_rate_in_scan && !cloud.points.empty()) {
    // The mean rate over the window the scan spans symmetrically about its stamp: the rate
    // at the stamp when the rate changes linearly (the WNOA model).
    Time first = cloud.points.front().stamp, last = first;
    for (const Point& p : cloud.points) {
      first = std::min(first, p.stamp);
      last = std::max(last, p.stamp);
    }
    const Time half = std::min(scan_stamp - first, last - scan_stamp);
    if (half > Time{}) {
      const auto dpsi =
          integrateYaw(gyro_, scan_stamp - half, scan_stamp + half, config_.C_robot_gyro, max_gap);
      if (dpsi) priors.gyro_rate_radps = *dpsi / (2.0 * half.seconds());
      priors.gyro_rate_variance = config_.gyro_rate_variance;
    }
  }
  if (config_.estimate_gyro_bias && (priors.gyro_dpsi_rad || priors.gyro_rate_radps)) {
    const double dt = (scan_stamp - previous.stamp).seconds();
    const double walk = config_.gyro_bias_walk_radps_per_sqrt_s;
    priors.gyro_bias = GyroBiasPrior{bias_, bias_variance_ + walk * walk * dt};
  } else if (priors.gyro_dpsi_rad) {
    *priors.gyro_dpsi_rad -= bias_ * (scan_stamp - previous.stamp).seconds();
  }
  if (!priors.gyro_bias && priors.gyro_rate_radps) *priors.gyro_rate_radps -= bias_;
  return priors;
}

ScanJob IcpGyroOdometry::prepareScan(const PointCloud& cloud, Time scan_stamp,
                                     const std::vector<Vec3>& normals) const {
  ScanJob job;
  job.stamp = scan_stamp;
  job.first = chain_.empty();
  if (!job.first && scan_stamp <= scan_history_.back().stamp) {
    job.out_of_order = true;
    // What is reported for it: the estimate at its stamp when it arrived.
    job.guess = TrajectoryState{scan_stamp, T_world_robot(scan_stamp), velocity()};
    return job;
  }
  job.cloud = cloud;
  job.normals = normals;
  // The prior: the gyro chain (or constant velocity) from the last scan state to this stamp.
  job.guess = TrajectoryState{scan_stamp, SE3(), Vec6::Zero()};
  if (job.first) {
    if (config_.use_gyro && !gyro_.empty() && gyro_.back().stamp <= scan_stamp) {
      // The first scan's velocity is unknown but its yaw rate is measured: starting while
      // turning then does not shear the first map. Only when no later sample is buffered yet:
      // in the closed loop a scan arrives after its last azimuth, so the first state starts at
      // rest (the robot starts standing). The gyro rate measured at the stamp would start the
      // standing robot turning at the gyro's noise and bias, and the Mars Dome Loop's teach map
      // is sensitive enough to that for its repeats to lose the sparse east
      // (docs/validation.md §7).
      job.guess.w_robot(5) = correctedRate(gyro_.back());
    }
    return job;
  }
  job.previous = scan_history_.back();
  job.guess = extrapolateState(gyroChain(job.previous, scan_stamp).back(), scan_stamp);
  job.priors = gyroPriors(cloud, job.previous, scan_stamp);
  return job;
}

std::shared_ptr<const IcpMap> IcpGyroOdometry::buildIcpMap() const {
  if (plane_map_) return nullptr;  // the sliding map is its own ICP map
  // A voxel of the first scans cannot have been observed more often than the map has scans.
  const double persistence =
      std::min(config_.icp.persistence_points, static_cast<double>(scan_index_));
  return std::make_shared<const IcpMap>(map_.points(), config_.icp.line_radius_m,
                                        config_.icp.line_eigen_ratio, map_.moments(), persistence);
}

namespace {
OdometryStatus statusOf(IcpStatus s) {
  switch (s) {
    case IcpStatus::kConverged:
      return OdometryStatus::kConverged;
    case IcpStatus::kMaxIterations:
      return OdometryStatus::kMaxIterations;
    case IcpStatus::kTooFewMatches:
      return OdometryStatus::kTooFewMatches;
    case IcpStatus::kDiverged:
      return OdometryStatus::kDiverged;
  }
  return OdometryStatus::kDiverged;
}
}  // namespace

ScanSolution IcpGyroOdometry::solveScan(ScanJob job) const {
  ScanSolution out;
  out.result.stamp = job.stamp;
  out.estimate = job.guess;
  if (job.out_of_order) {
    out.result.status = OdometryStatus::kOutOfOrder;
    out.job = std::move(job);
    return out;
  }
  // Points into the robot frame, thinned (first point per voxel, scan order kept).
  const PointCloud& cloud = job.cloud;
  std::vector<IcpPoint>& points = out.points;
  // Point-to-plane needs a normal per point: a scan without them has no usable point.
  const bool with_normals = config_.point_to_plane;
  const bool normals_ok = !with_normals || job.normals.size() == cloud.points.size();
  const Mat3 C_robot_sensor = config_.T_robot_sensor.rotation().matrix();
  auto keep = [&](std::size_t i) {
    points.push_back({config_.T_robot_sensor * cloud.points[i].xyz, cloud.points[i].stamp});
    if (with_normals) out.normals.push_back(C_robot_sensor * job.normals[i]);
  };
  if (!normals_ok) {
    // no points: reported as kTooFewPoints below
  } else if (config_.scan_voxel_m > 0.0) {
    std::vector<Vec3> p_radar;
    p_radar.reserve(cloud.points.size());
    for (const Point& p : cloud.points) p_radar.push_back(p.xyz);
    for (int i : voxelDownsample(p_radar, config_.scan_voxel_m)) keep(static_cast<std::size_t>(i));
  } else {
    points.reserve(cloud.points.size());
    for (std::size_t i = 0; i < cloud.points.size(); ++i) keep(i);
  }
  out.result.num_points = static_cast<int>(points.size());
  const bool enough = static_cast<int>(points.size()) >= config_.icp.min_matched_points;

  if (job.first) {
    out.result.status = enough ? OdometryStatus::kInitialized : OdometryStatus::kTooFewPoints;
  } else if (!enough) {
    out.result.status = OdometryStatus::kTooFewPoints;
  } else if (plane_map_ ? plane_map_->empty() : map_.empty()) {
    // Every voxel expired (a run of rejected scans): restart the map at the prior.
    out.result.status = OdometryStatus::kInitialized;
  } else {
    job.priors.previous = &job.previous;
    out.result.gyro_used = job.priors.gyro_dpsi_rad.has_value();
    if (plane_map_) {
      out.icp = solveIcp(points, *plane_map_, job.guess, job.priors, config_.icp);
    } else {
      const std::shared_ptr<const IcpMap> icp_map = job.map ? job.map : buildIcpMap();
      out.icp = solveIcp(points, *icp_map, job.guess, job.priors, config_.icp);
    }
    out.result.iterations = out.icp->iterations;
    out.result.matched_ratio = out.icp->matched_ratio;
    out.result.cost = out.icp->cost;
    out.result.status = statusOf(out.icp->status);
    if (out.result.accepted()) out.estimate = out.icp->state;
  }
  job.priors.previous = nullptr;  // the job moves: no pointer into it survives
  job.map.reset();                // used: the next scan registers against an updated map
  out.job = std::move(job);
  return out;
}

OdometryResult IcpGyroOdometry::applyScan(const ScanSolution& s) {
  OdometryResult result = s.result;
  const ScanJob& job = s.job;
  if (job.out_of_order) {
    result.T_world_robot = job.guess.T_world_robot;
    result.velocity = job.guess.w_robot;
    return result;
  }
  if (s.icp && job.priors.gyro_bias) {
    if (result.accepted()) {
      bias_ = s.icp->gyro_bias_radps;
      bias_variance_ = s.icp->gyro_bias_variance;
    } else {
      bias_variance_ = job.priors.gyro_bias->variance;  // the walk goes on without a measurement
    }
  }
  const TrajectoryState& estimate = s.estimate;
  const TrajectoryState* previous = job.first ? nullptr : &job.previous;
  if (result.accepted()) {
    // Motion-compensated map update: each point at its own time's pose.
    std::vector<Vec3> world;
    world.reserve(s.points.size());
    ScanPoses poses(estimate, previous);
    if (plane_map_) {
      std::vector<Vec3> normals_world;
      normals_world.reserve(s.points.size());
      for (std::size_t i = 0; i < s.points.size(); ++i) {
        const SE3& T = poses.T_world_robot(s.points[i].stamp);
        world.push_back(T * s.points[i].p_robot);
        normals_world.push_back(T.rotation().matrix() * s.normals[i]);
      }
      plane_map_->insert(world, normals_world, scan_index_);
    } else {
      for (const IcpPoint& p : s.points) world.push_back(poses.T_world_robot(p.stamp) * p.p_robot);
      map_.insert(world, scan_index_);
    }
  }
  if (!job.first || result.accepted()) {
    if (plane_map_) {
      plane_map_->prune(scan_index_);
    } else {
      map_.prune(scan_index_);
    }
    ++scan_index_;
  }
  if (job.first && !result.accepted()) {
    result.T_world_robot = estimate.T_world_robot;
    return result;  // no state yet: the next scan tries to start again
  }

  scan_history_.push_back(estimate);
  if (scan_history_.size() > 2) scan_history_.erase(scan_history_.begin());
  // Gyro samples up to the previous scan are no longer needed, except the one holding at it.
  const Time keep_from = scan_history_.front().stamp;
  while (gyro_.size() > 1 && gyro_[1].stamp <= keep_from) gyro_.pop_front();
  chain_ = gyroChain(estimate, gyro_.empty() ? job.stamp : std::max(job.stamp, gyro_.back().stamp));

  result.T_world_robot = estimate.T_world_robot;
  result.velocity = estimate.w_robot;
  result.map_points = static_cast<int>(plane_map_ ? plane_map_->size() : map_.size());
  result.gyro_bias_radps = bias_;
  return result;
}

}  // namespace rtr::odometry
