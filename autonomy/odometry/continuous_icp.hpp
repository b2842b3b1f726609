#pragma once
// Continuous-time point-to-point ICP for one scan (docs/method.md §3.2): solves for the state
// x_i = {T_i, w_i} at the scan stamp by Gauss-Newton with iteratively reweighted Cauchy residuals,
// the WNOA prior to the previous (locked) state x_{i-1}, and optionally the gyro yaw increment.
//
//  (9)  point residual  e_j = P_m (p_m - T(t_j) p_j),  p_j = T_robot_sensor q_j the point in the
//       robot frame, T(t_j) the GP pose at its timestamp (eqs. (3)-(4)); p_m its nearest map point
//       (1-NN in the world frame within the pairing distance). For a LiDAR (docs/method.md §12)
//       P_m = n_m n_m^T, n_m the map point's unit normal (point-to-plane), and a pair whose
//       point-to-plane distance |e_j| exceeds the stage's planar distance is dropped. For a radar
//       P_m = I (point-to-point, as published) unless the map around p_m is a line with direction l
//       (a fence, a wall, a row of cars seen by a 2-D radar): then P_m = I - l l^T drops the
//       component along the line. de_j/dd = -P_m C(t_j) [I, -p_j^] J_pose, J_pose from
//       interpolatePose/extrapolatePose. Why the projection: a radar samples a surface at its
//       azimuths, so the samples of consecutive scans sit at the same bearings, not at the same
//       places; pairing a sample with the nearest old sample along a surface pulls the estimate
//       towards the old sensor pose (on the simulated Parking Loop, point-to-point against the
//       previous scan alone came out 5 % short per scan). Across the line the pairing is unbiased.
//  (10) cost  J = sum_j rho(|e_j|^2 / s^2) + 1/2 e_p^T Q(dt)^-1 e_p + 1/2 e_g^2 / var_g
//                 + 1/2 e_r^2 / var_r + 1/2 (b - b_prior)^2 / var_b + 1/2 e_T^T Sigma^-1 e_T,
//       Cauchy rho(u) = k^2/2 ln(1 + u/k^2), IRLS weight rho'(u) = 1 / (1 + u/k^2);
//       e_g the yaw-increment factor with the gyro bias b removed from the preintegrated yaw
//       (dpsi - b dt), e_r = (w_gyro - b) - w_z the yaw-rate factor at t_i (eq. (8) of
//       gyro_factors.hpp), b the gyro's yaw-rate bias with its prior from the previous scans,
//       e_T = Log(T_prior^-1 T_i) an optional pose prior (the LiDAR localization's odometry prior;
//       de_T/dd_T = J_r^-1(e_T), Barfoot 2017 eq. (7.95)).
//  (11) Gauss-Newton step  (sum J^T W J) d = -(sum J^T W e);  T_i <- T_i exp(d_T), w_i += d_w,
//       b += d_b (the 13th unknown, only when a bias prior is given).
// Points before t_i are interpolated between x_{i-1} and x_i, points after it are extrapolated
// from x_i (no later state exists yet). Without a previous state only the pose is solved and the
// velocity is held at its guess (with no prior it is unobservable from a scan taken at one time).
#include <cstdint>
#include <optional>
#include <vector>

#include "autonomy/common/kdtree.hpp"
#include "autonomy/common/nearest_grid.hpp"
#include "autonomy/common/pairing_schedule.hpp"
#include "autonomy/odometry/plane_voxel_map.hpp"
#include "autonomy/odometry/voxel_map.hpp"
#include "autonomy/odometry/wnoa_trajectory.hpp"

namespace rtr::odometry {

struct IcpConfig {
  /// Gauss-Newton iterations at most (each re-pairs the points).
  int max_iterations = 20;
  /// Pairing distance (m): starts at 5 m (docs/method.md §3.2) and shrinks by 0.7 per iteration
  /// down to 1 m (two 0.5 m map voxels: a point of a surface always finds its voxel's point
  /// within it). Shrinking as ICP converges (docs/method.md §3.2): after a step that moved no scan
  /// point by more than m (bounded by |d_rho| + r |d_phi| + dt (|d_v| + r |d_omega|) for the
  /// scan's farthest point r and its largest time offset dt from the scan stamp), the next pairing
  /// distance is at most step_margin * m = 3 m: with the gyro and the WNOA prediction the first
  /// step is usually centimetres, and the geometric schedule from 5 m alone would take five
  /// iterations before convergence could even be tested. A guess that is metres off keeps the
  /// geometric schedule.
  PairingSchedule pairing{.initial_m = 5.0, .final_m = 1.0, .shrink = 0.7, .step_margin = 3.0};
  /// Cauchy scale k on the whitened residual (about 0.8, docs/method.md §3.2).
  double cauchy_k = 0.8;
  /// Point residual standard deviation (m) per axis: 1 m makes k act in metres, as published.
  double point_sigma_m = 1.0;
  /// Point-to-line residuals (eq. (9)): a map point whose neighbours within line_radius_m
  /// (at least 3 points) have a covariance with second eigenvalue below line_eigen_ratio times
  /// the first lies on a line, and residuals paired with it lose their component along that
  /// line. 1 m spans two 0.5 m map voxels each side; 0.1 = a spread across the line under a
  /// third of the spread along it. line_radius_m = 0 gives point-to-point everywhere.
  double line_radius_m = 1.0;
  double line_eigen_ratio = 0.1;
  /// Persistence weight: a residual paired with a map point whose voxel has collected c points
  /// (VoxelMap moments: about one per scan that observed it) is weighted min(1, c /
  /// persistence_points); 0 weighs every map point 1. Structure fixed in the world (posts, bushes,
  /// walls) is re-observed scan after scan; diffuse ground clutter (speckle peaks on grass slopes
  /// at 30-65 m) and sensor-fixed artefacts land in a fresh voxel each scan. In the sparse east of
  /// the simulated Mars Dome Loop such returns are ~90% of a scan, and unweighted they pulled the
  /// teach odometry's along-track estimate 20-80% off over seconds (10.3% KITTI drift on that
  /// 130 m; the teach map's vertices went backwards), so the repeats localized against a map
  /// that was wrong along the path. Weighted by persistence with 8 (2 s of scans at 4 Hz; 5-12
  /// gave 3.0-3.5% there, flat ground 1.8%): 3.3%. IcpGyroOdometry caps it at the number of
  /// scans in the map, so the first scans of a drive are weighed as before.
  /// Off (0) by default for now: with 8 the analytic corridor of IcpGyroOdometry's
  /// CorridorLengthIsRecoveredWithPointToLineResiduals comes out 2.8% short (limit 0.3%; likely
  /// because a long-lived voxel keeps its first point, which on posts seen from changing angles
  /// holds the estimate back). scenarios/mars_dome_loop.yaml turns it on (8).
  double persistence_points = 0.0;
  /// Convergence: step below these (m, rad) once the pairing distance is at its final value.
  double converged_translation_m = 1e-3;
  double converged_rotation_rad = 1e-4;
  /// Fewer matched points than this in the last iteration fails the scan.
  int min_matched_points = 20;
  /// The LiDAR's two-stage schedule (docs/method.md §12; vtr3 lidar odometry_icp, whose steps
  /// each re-pair and take one Gauss-Newton iteration): `initial_iterations` iterations pair
  /// within pairing.initial_m, the first `unfiltered_iterations` of them keeping every pair and
  /// the rest only pairs within `initial_planar_m` of the map point's plane; the stage ends early
  /// once a step falls below the convergence thresholds. Then at most max_iterations more pair
  /// within pairing.final_m and keep pairs within `planar_m`. 0 initial_iterations (the radar):
  /// the pairing schedule alone, max_iterations in all. Planar distances apply to point-to-plane
  /// maps only (0: no gate).
  int initial_iterations = 0;
  int unfiltered_iterations = 0;
  double initial_planar_m = 0.0;
  double planar_m = 0.0;

  template <class Archive>
  void serialize(Archive& a) {
    RTR_FIELD(a, max_iterations, "Gauss-Newton iterations at most (each re-pairs the points)");
    RTR_FIELD(a, pairing, "pairing distance schedule");
    RTR_FIELD(a, cauchy_k, "Cauchy loss scale on the whitened residual");
    RTR_FIELD(a, point_sigma_m, "point residual standard deviation per axis");
    RTR_FIELD(a, line_radius_m, "neighbourhood of the point-to-line test (0: point-to-point)");
    RTR_FIELD(a, line_eigen_ratio, "eigenvalue ratio below which map points lie on a line");
    RTR_FIELD(a, persistence_points, "map points observed this often weigh 1 (0: all weigh 1)");
    RTR_FIELD(a, converged_translation_m,
              "converged when the translation step is below this at the final pairing distance");
    RTR_FIELD(a, converged_rotation_rad,
              "converged when the rotation step is below this, too, at the final pairing distance");
    RTR_FIELD(a, min_matched_points, "fewer matches in the last iteration fail the scan");
    RTR_FIELD(a, initial_iterations,
              "iterations of the initial stage at the initial pairing distance (0: no stages)");
    RTR_FIELD(a, unfiltered_iterations, "first initial-stage iterations without the planar gate");
    RTR_FIELD(a, initial_planar_m, "initial stage: largest point-to-plane distance of a pair");
    RTR_FIELD(a, planar_m, "refined stage: largest point-to-plane distance of a pair (0: off)");
  }
  void validate() const;
};

struct IcpPoint {
  Vec3 p_robot;  ///< the point in the robot frame (T_robot_radar already applied)
  Time stamp;    ///< its azimuth's timestamp
};

/// The gyro's yaw-rate bias as an unknown: its prior mean and variance (from the previous scans).
struct GyroBiasPrior {
  double mean_radps = 0.0;
  double variance = 0.0;
};

/// Terms besides the points. `previous` (locked) enables interpolation and the WNOA prior.
struct IcpPriors {
  const TrajectoryState* previous = nullptr;
  Vec6 qc = Vec6::Ones();
  std::optional<double> gyro_dpsi_rad;  ///< raw preintegrated yaw over [previous, scan], eq. (6)
  double gyro_variance_rad2 = 1e-7;
  /// Raw gyro yaw rate at the scan stamp (the mean over the scan) and its variance: eq. (8).
  std::optional<double> gyro_rate_radps;
  double gyro_rate_variance = 1e-7;
  /// Estimate the gyro bias b (the gyro terms use rate - b); without it b = 0 and is not solved.
  std::optional<GyroBiasPrior> gyro_bias;
  /// A prior on the pose T_i: mean and information (inverse covariance, right perturbation).
  struct PosePrior {
    SE3 T_world_robot;
    Mat6 information = Mat6::Identity();
  };
  std::optional<PosePrior> pose;
};

enum class IcpStatus {
  kConverged,      ///< the step fell below the thresholds at the final pairing distance
  kMaxIterations,  ///< the iteration budget ran out (the estimate is still used)
  kTooFewMatches,  ///< fewer than min_matched_points pairs: the scan is rejected
  kDiverged,       ///< a non-finite step or cost: the scan is rejected
};
const char* toString(IcpStatus status);

struct IcpResult {
  IcpStatus status = IcpStatus::kTooFewMatches;
  TrajectoryState state;  ///< the estimate (the guess if rejected)
  int iterations = 0;
  int matched = 0;
  double matched_ratio = 0.0;
  double cost = 0.0;  ///< eq. (10) at the final linearisation point
  /// With a bias prior: the bias estimate and its variance (the inverse Gauss-Newton Hessian).
  double gyro_bias_radps = 0.0;
  double gyro_bias_variance = 0.0;
};

/// The map of one registration: the points in a pairing grid and, per point, the projection P_m of
/// eq. (9), computed the first time a residual pairs with that point (not thread-safe). The line
/// test uses the points within line_radius_m, or, when `moments` are given (one per point, e.g.
/// VoxelMap::moments()), every point those map points stand for: at grazing incidence a wall's
/// kept points are metres apart, but each voxel has seen the wall at several places.
class IcpMap {
 public:
  IcpMap(std::vector<Vec3> points, double line_radius_m, double line_eigen_ratio,
         std::vector<PointMoments> moments = {}, double persistence_points = 0.0);
  /// A point-to-plane map: P_m = n n^T with the unit normal of each point (eq. (9)).
  IcpMap(std::vector<Vec3> points, const std::vector<Vec3>& normals);
  /// Whether P_m comes from normals (the planar distance gate then applies).
  bool pointToPlane() const { return point_to_plane_; }
  std::size_t size() const { return points_.size(); }
  const Vec3& point(int index) const { return points_[static_cast<std::size_t>(index)]; }
  /// The closest map point within `max_distance` (m): KdTree<3>::nearest's result by a grid
  /// (NearestGrid3), faster for the ICP's pairing queries.
  /// `others_m`: NearestGrid's bound on the distance to every other point.
  std::optional<KdTree<3>::Neighbour> nearest(const Vec3& p, double max_distance,
                                              double* others_m = nullptr) const {
    return grid_.nearest(p, max_distance, others_m);
  }
  /// Cell side of the pairing grid (m): about the final pairing distance; it changes only the
  /// speed, never a pairing.
  static constexpr double kGridCellM = 1.0;
  /// The same for point-to-plane maps: LiDAR maps are 3-D and their voxels 0.3 m apart, so a 1 m
  /// column of the x-y grid holds a wall's whole height of points; cells of one voxel keep each
  /// query's candidates to the few voxels around it (8-10 % less time per LiDAR scan on the
  /// Parking Loop, `rtr bench lidar-odometry --dataset`; pairings are the same).
  static constexpr double kPlaneGridCellM = 0.3;
  /// P_m: I, or I - l l^T for a point on a line (eq. (9)).
  const Mat3& projection(int index) const;
  /// The line direction at the point, or zero when it is not on a line.
  Vec3 lineDirection(int index) const;
  /// The persistence weight of residuals paired with the point (1 without moments).
  double weight(int index) const;

 private:
  NearestGrid3 grid_;  // before points_: built from the points before points_ takes them
  std::vector<Vec3> points_;
  double radius_m_, eigen_ratio_;
  std::vector<PointMoments> moments_;
  double persistence_points_;
  bool point_to_plane_ = false;
  mutable std::vector<std::int8_t> known_;  // 0 unknown, 1 computed
  mutable std::vector<Mat3> projection_;
};

/// Registers `points` against `map` (world frame) starting from `guess` (its stamp is t_i).
IcpResult solveIcp(const std::vector<IcpPoint>& points, const IcpMap& map,
                   const TrajectoryState& guess, const IcpPriors& priors, const IcpConfig& config);
/// The same against the LiDAR odometry's sliding map, which is its own point-to-plane map.
IcpResult solveIcp(const std::vector<IcpPoint>& points, const PlaneVoxelMap& map,
                   const TrajectoryState& guess, const IcpPriors& priors, const IcpConfig& config);
/// The same against bare points with config.line_radius_m (a convenience for tests and tools).
IcpResult solveIcp(const std::vector<IcpPoint>& points, const std::vector<Vec3>& map_world,
                   const TrajectoryState& guess, const IcpPriors& priors, const IcpConfig& config);

/// The pose of the robot at a point's time given the solved state and the previous one (may be
/// null), the same choice of interpolation/extrapolation as solveIcp; Jacobian w.r.t. x_i.
GpPose<12> poseAtPointTime(const TrajectoryState& state, const TrajectoryState* previous, Time t);

/// poseAtPointTime for many times of one scan, sharing the interpolation's common terms.
class ScanTrajectory {
 public:
  ScanTrajectory(const TrajectoryState& state, const TrajectoryState* previous);
  GpPose<12> poseAt(Time t) const;

 private:
  const TrajectoryState& state_;
  const TrajectoryState* previous_;
  std::optional<GpInterpolator> interpolator_;
};

/// The robot pose (no Jacobian) at the times of one scan's points, asked in point order: the
/// points of an azimuth share their stamp and come together, so the pose is computed once per
/// azimuth. For moving a scan's points with the trajectory the ICP solved.
class ScanPoses {
 public:
  ScanPoses(const TrajectoryState& state, const TrajectoryState* previous)
      : trajectory_(state, previous) {}
  const SE3& T_world_robot(Time t) {
    if (!stamp_ || t != *stamp_) {
      T_ = trajectory_.poseAt(t).T_world_robot;
      stamp_ = t;
    }
    return T_;
  }

 private:
  ScanTrajectory trajectory_;
  std::optional<Time> stamp_;
  SE3 T_;
};

/// Eq. (9) for one pair: the residual and its Jacobian with respect to the pose perturbation.
Vec3 pointError(const Vec3& p_map, const Vec3& p_robot, const SE3& T_world_robot,
                Eigen::Matrix<double, 3, 6>* J_pose);

}  // namespace rtr::odometry
