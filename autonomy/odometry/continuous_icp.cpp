#include "autonomy/odometry/continuous_icp.hpp"

#include "autonomy/common/robust_loss.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>

#include "autonomy/common/config_error.hpp"
#include "autonomy/odometry/gyro_factors.hpp"

namespace rtr::odometry {

void IcpConfig::validate() const {
  checkConfig(max_iterations >= 1, "max_iterations", "must be at least 1");
  validateNested("pairing", pairing);
  checkConfig(cauchy_k > 0.0, "cauchy_k", "must be positive");
  checkConfig(point_sigma_m > 0.0, "point_sigma_m", "must be positive");
  checkConfig(std::isfinite(line_radius_m) && line_radius_m >= 0.0, "line_radius_m",
              "must be finite and >= 0 (0: point-to-point)");
  checkConfig(line_eigen_ratio > 0.0 && line_eigen_ratio < 1.0, "line_eigen_ratio",
              "must be in (0, 1)");
  checkConfig(std::isfinite(persistence_points) && persistence_points >= 0.0, "persistence_points",
              "must be finite and >= 0 (0: every map point weighs 1)");
  checkConfig(converged_translation_m > 0.0, "converged_translation_m", "must be positive");
  checkConfig(converged_rotation_rad > 0.0, "converged_rotation_rad", "must be positive");
  checkConfig(min_matched_points >= 1, "min_matched_points", "must be at least 1");
  checkConfig(initial_iterations >= 0, "initial_iterations", "must be >= 0 (0: no stages)");
  checkConfig(unfiltered_iterations >= 0 && unfiltered_iterations <= initial_iterations,
              "unfiltered_iterations", "must be in [0, initial_iterations]");
  checkConfig(std::isfinite(initial_planar_m) && initial_planar_m >= 0.0, "initial_planar_m",
              "must be finite and >= 0 (0: no gate)");
  checkConfig(std::isfinite(planar_m) && planar_m >= 0.0, "planar_m",
              "must be finite and >= 0 (0: no gate)");
}

const char* toString(IcpStatus status) {
  switch (status) {
    case IcpStatus::kConverged:
      return "converged";
    case IcpStatus::kMaxIterations:
      return "max_iterations";
    case IcpStatus::kTooFewMatches:
      return "too_few_matches";
    case IcpStatus::kDiverged:
      return "diverged";
  }
  return "unknown";
}

ScanTrajectory::ScanTrajectory(const TrajectoryState& state, const TrajectoryState* previous)
    : state_(state), previous_(previous) {
  if (previous != nullptr) interpolator_.emplace(*previous, state);
}

GpPose<12> ScanTrajectory::poseAt(Time t) const {
  if (previous_ == nullptr || t >= state_.stamp) return extrapolatePose(state_, t);
  if (t <= previous_->stamp) {  // older than the locked state: it alone places the point
    GpPose<12> out;
    out.T_world_robot = extrapolatePose(*previous_, t).T_world_robot;
    out.J.setZero();
    return out;
  }
  return interpolator_->poseWrtSecond(t);
}

GpPose<12> poseAtPointTime(const TrajectoryState& state, const TrajectoryState* previous, Time t) {
  return ScanTrajectory(state, previous).poseAt(t);
}

Vec3 pointError(const Vec3& p_map, const Vec3& p_robot, const SE3& T,
                Eigen::Matrix<double, 3, 6>* J) {
  if (J != nullptr) {
    // T exp(d) p ~ T p + C (rho + phi x p) = T p + C [I, -p^] d.
    J->leftCols<3>() = -T.rotation().matrix();
    J->rightCols<3>() = T.rotation().matrix() * hat(p_robot);
  }
  return p_map - T * p_robot;
}

IcpMap::IcpMap(std::vector<Vec3> points, double line_radius_m, double line_eigen_ratio,
               std::vector<PointMoments> moments, double persistence_points)
    : grid_(points, kGridCellM),
      points_(std::move(points)),
      radius_m_(line_radius_m),
      eigen_ratio_(line_eigen_ratio),
      moments_(std::move(moments)),
      persistence_points_(persistence_points),
      known_(points_.size(), 0),
      projection_(points_.size(), Mat3::Identity()) {}

IcpMap::IcpMap(std::vector<Vec3> points, const std::vector<Vec3>& normals)
    : grid_(points, kPlaneGridCellM),
      points_(std::move(points)),
      radius_m_(0.0),
      eigen_ratio_(0.5),
      persistence_points_(0.0),
      point_to_plane_(true),
      known_(points_.size(), 1),
      projection_(points_.size(), Mat3::Zero()) {
  // A point without a normal (zero) keeps P_m = 0: it pairs but adds nothing.
  for (std::size_t i = 0; i < points_.size() && i < normals.size(); ++i) {
    projection_[i] = normals[i] * normals[i].transpose();
  }
}

Vec3 IcpMap::lineDirection(int index) const {
  if (radius_m_ <= 0.0) return Vec3::Zero();
  const auto neighbours = grid_.radius(point(index), radius_m_);
  PointMoments m;
  const bool with_moments = moments_.size() == points_.size();
  for (const auto& n : neighbours) {
    if (with_moments) {
      m.add(moments_[n.index]);
    } else {
      m.add(point(n.index));
    }
  }
  if (m.count < 3.0) return Vec3::Zero();
  // Centred about the query point (numerically benign for world coordinates far from 0).
  const Vec3 o = point(index);
  const Vec3 mean = m.sum / m.count - o;
  const Mat3 cov = (m.outer - m.sum * o.transpose() - o * m.sum.transpose()) / m.count +
                   o * o.transpose() - mean * mean.transpose();
  const Eigen::SelfAdjointEigenSolver<Mat3> eig(cov);  // eigenvalues ascending
  const Vec3 ev = eig.eigenvalues();
  if (!(ev(2) > 0.0) || ev(1) >= eigen_ratio_ * ev(2)) return Vec3::Zero();
  return eig.eigenvectors().col(2);
}

double IcpMap::weight(int index) const {
  if (persistence_points_ <= 0.0 || moments_.size() != points_.size()) return 1.0;
  return std::min(1.0, moments_[static_cast<std::size_t>(index)].count / persistence_points_);
}

const Mat3& IcpMap::projection(int index) const {
  if (!known_[index]) {
    const Vec3 l = lineDirection(index);
    projection_[index] = Mat3::Identity() - l * l.transpose();
    known_[index] = 1;
  }
  return projection_[index];
}

namespace {

// Unknowns: [d_T (6); d_w (6); d_b (1)].
using Vec13 = Eigen::Matrix<double, 13, 1>;
using Mat13 = Eigen::Matrix<double, 13, 13>;

struct Linearization {
  Mat13 H = Mat13::Zero();
  Vec13 g = Vec13::Zero();
  double cost = 0.0;
  int matched = 0;
};

// The point terms of one azimuth (one GP pose): J_j = P_j Je_j J_pose shares J_pose (6 x 12), so
// the sums of eq. (11) are taken over the 6 pose unknowns, H6 = sum w Je^T P Je (P^T P = P), and
// mapped to the 12 state unknowns once per azimuth: H += J_pose^T H6 J_pose.
struct PoseBlock {
  Mat6 H = Mat6::Zero();
  Vec6 g = Vec6::Zero();
  bool empty = true;
  void flush(const GpPose<12>& pose, Eigen::Ref<Mat12> H12, Eigen::Ref<Vec12> g12) {
    if (empty) return;
    // Coefficient-based products: at these sizes (6 x 12 x 6) Eigen's default picks its blocked
    // GEMM kernel, whose packing cost more than the arithmetic (5-8 % of the odometry's time).
    const Eigen::Matrix<double, 6, 12> HJ = H.lazyProduct(pose.J);
    H12.noalias() += pose.J.transpose().lazyProduct(HJ);
    g12.noalias() += pose.J.transpose() * g;
    H.setZero();
    g.setZero();
    empty = true;
  }
};

// One scan point's last pairing search: where the point was (world frame), what it found and a
// lower bound on the distance from there to every other map point (NearestGrid::nearest's
// others_m). Once the point has moved by m, every other map point is still at least bound - m
// away (triangle inequality): while the neighbour found is nearer than that, the search would
// return it again, so it is kept without a search. Later Gauss-Newton steps move the points by
// millimetres to centimetres, while the map's voxels are decimetres apart.
struct LastPairing {
  Vec3 query = Vec3::Zero();
  int index = -1;          // -1: none within the pairing distance
  double others_m = -1.0;  // < 0: not searched yet
};

// The closest map point within max_distance, as map.nearest() gives it.
template <class Map>
std::optional<KdTree<3>::Neighbour> pairPoint(const Map& map, const Vec3& q, double max_distance,
                                              LastPairing& last) {
  // Covers the rounding of the distances compared (their errors are about 1e-12 m).
  constexpr double kMarginM = 1e-6;
  if (last.others_m >= 0.0) {
    const double moved = (q - last.query).norm() + kMarginM;
    if (last.index >= 0) {
      // The distance exactly as the grid computes it: the same squared distance as a search.
      const double d2 = (map.point(last.index) - q).squaredNorm();
      if (std::sqrt(d2) + moved < last.others_m) {
        if (d2 <= max_distance * max_distance) return KdTree<3>::Neighbour{last.index, d2};
        return std::nullopt;  // every other point is farther still
      }
    } else if (last.others_m - moved > max_distance) {
      return std::nullopt;
    }
  }
  double others = 0.0;
  const auto nn = map.nearest(q, max_distance, &others);
  last = {q, nn ? nn->index : -1, others};
  return nn;
}

// Eq. (9)-(10) point terms at the current estimate x (Cauchy IRLS weights).
// A positive `planar_m` drops pairs farther than it from the map point's plane (|e| of a
// point-to-plane residual).
template <class Map>
void addPointTerms(const std::vector<IcpPoint>& points, const Map& map, const TrajectoryState& x,
                   const TrajectoryState* previous, const IcpConfig& cfg, double pairing_m,
                   double planar_m, std::vector<LastPairing>& pairings, Linearization& lin) {
  const CauchyLoss loss(cfg.cauchy_k);
  const double inv_s2 = 1.0 / (cfg.point_sigma_m * cfg.point_sigma_m);
  const ScanTrajectory trajectory(x, previous);
  auto H = lin.H.topLeftCorner<12, 12>();
  auto g = lin.g.head<12>();
  GpPose<12> pose;
  Time pose_stamp{-1};
  bool have_pose = false;
  PoseBlock block;
  Eigen::Matrix<double, 3, 6> Je;
  for (std::size_t j = 0; j < points.size(); ++j) {
    const IcpPoint& pt = points[j];
    if (!have_pose || pt.stamp != pose_stamp) {  // points of one azimuth share their pose
      if (have_pose) block.flush(pose, H, g);
      pose = trajectory.poseAt(pt.stamp);
      pose_stamp = pt.stamp;
      have_pose = true;
    }
    const Vec3 p_world = pose.T_world_robot * pt.p_robot;
    const auto nn = pairPoint(map, p_world, pairing_m, pairings[j]);
    if (!nn) continue;
    const Mat3& P = map.projection(nn->index);
    const Vec3 e = P * pointError(map.point(nn->index), pt.p_robot, pose.T_world_robot, &Je);
    if (planar_m > 0.0 && e.squaredNorm() > planar_m * planar_m) continue;
    const double u = e.squaredNorm() * inv_s2;
    // IRLS weight of the Cauchy loss, eq. (10), times the map point's persistence weight.
    const double persistence = map.weight(nn->index);
    const double w = inv_s2 * loss.weight(u) * persistence;
    const Eigen::Matrix<double, 3, 6> PJe = P * Je;
    block.H.noalias() += w * PJe.transpose() * PJe;
    block.g.noalias() += w * PJe.transpose() * e;
    block.empty = false;
    lin.cost += persistence * loss.cost(u);
    ++lin.matched;
  }
  if (have_pose) block.flush(pose, H, g);
}

// Eq. (10)-(11) terms at the current estimate (x, b).
template <class Map>
Linearization linearize(const std::vector<IcpPoint>& points, const Map& map,
                        const TrajectoryState& x, double b, const IcpPriors& priors,
                        const IcpConfig& cfg, double pairing_m, double planar_m,
                        std::vector<LastPairing>& pairings) {
  Linearization lin;
  addPointTerms(points, map, x, priors.previous, cfg, pairing_m, planar_m, pairings, lin);
  auto H = lin.H.topLeftCorner<12, 12>();
  auto g = lin.g.head<12>();
  if (priors.pose) {
    // e_T = Log(T_prior^-1 T), de_T/dd_T = J_r^-1(e_T) (Barfoot 2017 eq. (7.95)).
    const Vec6 e = (priors.pose->T_world_robot.inverse() * x.T_world_robot).log();
    const Mat6 J = SE3::rightJacobianInverse(e);
    const Mat6& W = priors.pose->information;
    lin.H.topLeftCorner<6, 6>().noalias() += J.transpose() * W * J;
    lin.g.head<6>().noalias() += J.transpose() * W * e;
    lin.cost += 0.5 * e.dot(W * e);
  }
  if (priors.previous != nullptr) {
    const PriorError p = wnoaPriorError(*priors.previous, x);
    const double dt = (x.stamp - priors.previous->stamp).seconds();
    const Mat12 Qinv = wnoaCovariance(dt, priors.qc).inverse();
    H.noalias() += p.J_x2.transpose() * Qinv * p.J_x2;
    g.noalias() += p.J_x2.transpose() * Qinv * p.error;
    lin.cost += 0.5 * p.error.dot(Qinv * p.error);
    if (priors.gyro_dpsi_rad) {
      // Eq. (7) on the bias-corrected increment dpsi - b dt: de/db = -dt de/d(dpsi).
      const YawIncrementError y = yawIncrementError(priors.previous->T_world_robot, x.T_world_robot,
                                                    *priors.gyro_dpsi_rad - b * dt);
      const double inv_var = 1.0 / priors.gyro_variance_rad2;
      Vec13 J = Vec13::Zero();
      J.head<6>() = y.J_T2.transpose();
      J(12) = -y.J_dpsi * dt;
      lin.H.noalias() += inv_var * J * J.transpose();
      lin.g.noalias() += inv_var * J * y.error;
      lin.cost += 0.5 * inv_var * y.error * y.error;
    }
  }
  if (priors.gyro_rate_radps) {
    // Eq. (8): e = (w_gyro - b) - w_z, de/dw_z = -1, de/db = -1.
    const double e = *priors.gyro_rate_radps - b - x.w_robot(5);
    const double inv_var = 1.0 / priors.gyro_rate_variance;
    Vec13 J = Vec13::Zero();
    J(11) = -1.0;
    J(12) = -1.0;
    lin.H.noalias() += inv_var * J * J.transpose();
    lin.g.noalias() += inv_var * J * e;
    lin.cost += 0.5 * inv_var * e * e;
  }
  if (priors.gyro_bias) {
    const double e = b - priors.gyro_bias->mean_radps;
    const double inv_var = 1.0 / priors.gyro_bias->variance;
    lin.H(12, 12) += inv_var;
    lin.g(12) += inv_var * e;
    lin.cost += 0.5 * inv_var * e * e;
  }
  return lin;
}

template <class Map>
IcpResult solve(const std::vector<IcpPoint>& points, const Map& map, const TrajectoryState& guess,
                const IcpPriors& priors, const IcpConfig& cfg) {
  IcpResult result;
  result.state = guess;
  TrajectoryState x = guess;
  const bool with_bias = priors.gyro_bias.has_value();
  double b = with_bias ? priors.gyro_bias->mean_radps : 0.0;
  result.gyro_bias_radps = b;
  result.gyro_bias_variance = with_bias ? priors.gyro_bias->variance : 0.0;
  double pairing = cfg.pairing.initial_m;
  // Unknowns solved: the pose always; the velocity with a previous state (without it a scan taken
  // at one time cannot tell it); the bias with its prior.
  const bool with_velocity = priors.previous != nullptr;
  std::vector<int> active;
  for (int i = 0; i < 6; ++i) active.push_back(i);
  if (with_velocity)
    for (int i = 6; i < 12; ++i) active.push_back(i);
  if (with_bias) active.push_back(12);
  const int n = static_cast<int>(active.size());
  // The farthest point and the largest time offset bound how far a step moves any point.
  double r_far = 0.0, dt_far = 0.0;
  for (const IcpPoint& pt : points) {
    r_far = std::max(r_far, pt.p_robot.norm());
    dt_far = std::max(dt_far, std::abs((pt.stamp - guess.stamp).seconds()));
  }
  // The LiDAR's initial stage (IcpConfig::initial_iterations) runs before the schedule's
  // iterations; without it the loop is the pairing schedule alone.
  int initial_left = cfg.initial_iterations;
  bool refined_started = cfg.initial_iterations == 0;
  int refined = 0;
  const bool planar_gate = map.pointToPlane();
  std::vector<LastPairing> pairings(points.size());
  for (int it = 0; refined < cfg.max_iterations; ++it) {
    const bool initial = initial_left > 0;
    if (!initial && !refined_started) {
      pairing = cfg.pairing.final_m;  // the refined stage pairs at its final distance
      refined_started = true;
    }
    double planar = 0.0;
    if (planar_gate) {
      if (!initial) {
        planar = cfg.planar_m;
      } else if (it >= cfg.unfiltered_iterations) {
        planar = cfg.initial_planar_m;
      }
    }
    const Linearization lin = linearize(points, map, x, b, priors, cfg, pairing, planar, pairings);
    result.iterations = it + 1;
    result.matched = lin.matched;
    result.cost = lin.cost;
    result.matched_ratio = points.empty() ? 0.0 : static_cast<double>(lin.matched) / points.size();
    if (lin.matched < cfg.min_matched_points) {
      result.status = IcpStatus::kTooFewMatches;
      result.state = guess;
      return result;
    }
    Eigen::MatrixXd Hs(n, n);
    Eigen::VectorXd gs(n);
    for (int r = 0; r < n; ++r) {
      gs(r) = lin.g(active[r]);
      for (int c = 0; c < n; ++c) Hs(r, c) = lin.H(active[r], active[c]);
    }
    const Eigen::LDLT<Eigen::MatrixXd> ldlt(Hs);
    const Eigen::VectorXd ds = ldlt.solve(-gs);
    Vec13 d = Vec13::Zero();
    for (int r = 0; r < n; ++r) d(active[r]) = ds(r);
    if (!d.allFinite() || !std::isfinite(lin.cost)) {
      result.status = IcpStatus::kDiverged;
      result.state = guess;
      return result;
    }
    x.T_world_robot = x.T_world_robot * SE3::exp(d.head<6>());  // eq. (11)
    x.w_robot += d.segment<6>(6);
    b += d(12);
    if (with_bias) {
      // Posterior variance of b: its diagonal entry of the inverse Hessian.
      Eigen::VectorXd unit = Eigen::VectorXd::Zero(n);
      unit(n - 1) = 1.0;
      result.gyro_bias_variance = ldlt.solve(unit)(n - 1);
    }
    const bool small_step = d.head<3>().norm() < cfg.converged_translation_m &&
                            d.segment<3>(3).norm() < cfg.converged_rotation_rad;
    if (initial) {
      // The initial stage keeps its pairing distance; it ends after its budget or a small step
      // once the planar gate is on.
      --initial_left;
      if (small_step && it + 1 >= cfg.unfiltered_iterations) initial_left = 0;
      result.status = IcpStatus::kMaxIterations;
      continue;
    }
    const bool at_final = cfg.pairing.atFinal(pairing);
    const double moved = d.head<3>().norm() + r_far * d.segment<3>(3).norm() +
                         dt_far * (d.segment<3>(6).norm() + r_far * d.segment<3>(9).norm());
    pairing = cfg.pairing.next(pairing, moved);
    if (at_final && small_step) {
      result.status = IcpStatus::kConverged;
      break;
    }
    result.status = IcpStatus::kMaxIterations;
    ++refined;
  }
  result.state = x;
  result.gyro_bias_radps = b;
  return result;
}

}  // namespace

IcpResult solveIcp(const std::vector<IcpPoint>& points, const std::vector<Vec3>& map_world,
                   const TrajectoryState& guess, const IcpPriors& priors, const IcpConfig& cfg) {
  return solveIcp(points, IcpMap(map_world, cfg.line_radius_m, cfg.line_eigen_ratio), guess, priors,
                  cfg);
}

IcpResult solveIcp(const std::vector<IcpPoint>& points, const IcpMap& map,
                   const TrajectoryState& guess, const IcpPriors& priors, const IcpConfig& cfg) {
  return solve(points, map, guess, priors, cfg);
}

IcpResult solveIcp(const std::vector<IcpPoint>& points, const PlaneVoxelMap& map,
                   const TrajectoryState& guess, const IcpPriors& priors, const IcpConfig& cfg) {
  return solve(points, map, guess, priors, cfg);
}

}  // namespace rtr::odometry
