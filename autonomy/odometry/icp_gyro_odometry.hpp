#pragma once
// IcpGyroOdometry: the odometry of both sensor pipelines (docs/method.md §3, §12). Per scan (a
// radar's extracted points or a LiDAR's preprocessed points with their normals), continuous-time
// ICP (continuous_icp.hpp) against a sliding voxel map, with the WNOA prior to the
// previous scan's state and the gyro's preintegrated yaw; between scans, each 100 Hz gyro sample
// extrapolates the state by a small Gauss-Newton problem (last state locked, WNOA prior, yaw-rate
// factor eq. (8)). The scan's ICP result replaces the extrapolated state once it is processed, and
// the gyro samples newer than the scan are re-applied on top of it.
//
// Frames: `world` is the odometry frame, equal to the robot frame at the first scan; poses are
// T_world_robot, velocities the robot's body twist [v; omega] in the robot frame. Inputs are
// exactly the drivers' messages: points in the sensor frame with their azimuth (radar) or column
// (LiDAR) stamps, gyro samples. With point_to_plane (the LiDAR pipeline) each scan point comes
// with its surface normal (sensor frame), the map keeps the normal of each voxel's point and the
// residuals are point-to-plane (P_m = n n^T in eq. (9)). A scan that fails (too few points or
// matches, a non-finite step) is reported in the result and the estimator continues on its prior
// (the gyro/constant-velocity prediction); the map is only updated from accepted scans. Nothing
// here throws or prints after construction.
#include <deque>
#include <memory>
#include <optional>
#include <vector>

#include "autonomy/common/messages.hpp"
#include "autonomy/common/serialize.hpp"
#include "autonomy/odometry/continuous_icp.hpp"
#include "autonomy/odometry/plane_voxel_map.hpp"
#include "autonomy/odometry/voxel_map.hpp"

namespace rtr::odometry {

struct OdometryConfig {
  /// Sensor extrinsic (robot calibration): maps sensor-frame points into the robot frame.
  SE3 T_robot_sensor;
  /// Gyro mounting: rotates gyro-frame rates into the robot frame (identity: axes aligned).
  SO3 C_robot_gyro;
  /// Use the gyro (preintegration factor and 100 Hz extrapolation); false = radar-only odometry.
  bool use_gyro = true;
  /// WNOA power spectral density Qc for (x, y, z, roll, pitch, yaw) on the Warthog
  /// (docs/method.md §3.1; units m^2/s^3 and rad^2/s^3; *tunable*).
  Vec6 qc = (Vec6() << 1.0, 1e-4, 1e-4, 1e-4, 1e-4, 0.01).finished();
  /// Variance of the preintegrated yaw increment between scans (rad^2, docs/method.md §3.3).
  double gyro_variance_rad2 = 1e-7;
  /// Variance of the yaw-rate factor ((rad/s)^2, docs/method.md §3.5): in the 100 Hz extrapolation
  /// and, on the scan's mean rate, in the scan's own problem (pins its yaw rate to the gyro).
  double gyro_rate_variance = 1e-7;
  /// The yaw-rate factor in each scan's problem (eq. (8) at the scan stamp, the gyro's mean rate
  /// over the scan). Without it the yaw rate comes from the motion compensation of the points,
  /// which the WNOA prior turns into sideways drift when it is biased.
  bool gyro_rate_in_scan = true;
  /// Online gyro bias: a yaw-rate bias b estimated with each scan (the radar sees the rotation
  /// the gyro integrates), a random walk between scans. Initial sigma: the residual of the
  /// driver's standstill calibration of an ICM-20948-class MEMS gyro (datasheet temperature
  /// drift +/-0.05 deg/s per degC, read as 0.05 deg/s = 8.7e-4 rad/s). Walk: 5e-6 rad/s per
  /// sqrt(s) lets b move by a bias instability of about 20 deg/h (1e-4 rad/s) in 400 s; a
  /// faster walk lets local radar rotation errors into b (measured on the simulated loops).
  bool estimate_gyro_bias = true;
  double gyro_bias_sigma_radps = 8.7e-4;
  double gyro_bias_walk_radps_per_sqrt_s = 5e-6;
  /// A held gyro rate older than this (s) is stale: no gyro factor for that scan (five samples
  /// missing at 100 Hz).
  double max_gyro_gap_s = 0.05;
  /// Sliding map: voxel edge (m) and lifetime in scans without re-observation. docs/method.md §3.4
  /// gives about 3 scans; 6 (1.5 s) here. Detections with no fixed place in the world (speckle
  /// peaks in ground and grass clutter, whose density is centred on the sensor) make a map of
  /// the last few scans pull each new scan towards the previous pose: radar-only on the simulated
  /// Parking Loop with speckle, turns come out 6 % short in yaw with 3 scans and 0.1 % with 6,
  /// and the heading error feeds the gyro bias estimate (with the gyro, 2.4 % drift over the
  /// first 175 m with 3 scans, 1.3 % with 6). Without speckle 3 and 6 agree.
  double map_voxel_m = 0.5;
  int map_lifetime_scans = 6;
  /// Scan points are thinned to one per voxel of this size (radar frame, m) before ICP: the map
  /// holds one point per 0.5 m voxel, so denser scan points add cost, not information.
  double scan_voxel_m = 0.5;
  /// Point-to-plane residuals against the normals of the map points (the LiDAR pipeline,
  /// docs/method.md §12); scans then come with a normal per point. False: the radar's
  /// point-to-point/point-to-line residuals (IcpConfig::line_radius_m).
  bool point_to_plane = false;
  IcpConfig icp;

  template <class Archive>
  void serialize(Archive& a) {
    RTR_DERIVED(a, T_robot_sensor, "the robot calibration's extrinsic of the sensor");
    RTR_DERIVED(a, C_robot_gyro, "the rotation of the robot calibration's T_robot_gyro");
    RTR_FIELD(a, use_gyro, "use the gyro's yaw-rate factors");
    RTR_FIELD(a, qc, "WNOA power spectral density diag(x, y, z, roll, pitch, yaw)");
    RTR_FIELD(a, gyro_variance_rad2, "variance of the preintegrated yaw change between scans");
    RTR_FIELD(a, gyro_rate_variance, "variance of a yaw-rate sample inside a scan (rad^2/s^2)");
    RTR_FIELD(a, gyro_rate_in_scan, "yaw-rate factors at the gyro samples inside each scan");
    RTR_FIELD(a, estimate_gyro_bias, "estimate the gyro's bias with the states");
    RTR_FIELD(a, gyro_bias_sigma_radps, "prior standard deviation of the gyro bias");
    RTR_FIELD(a, gyro_bias_walk_radps_per_sqrt_s, "random walk of the gyro bias");
    RTR_FIELD(a, max_gyro_gap_s, "a longer gap between gyro samples drops the gyro factor");
    RTR_FIELD(a, map_voxel_m, "voxel of the sliding map (one point per voxel)");
    RTR_FIELD(a, map_lifetime_scans, "scans a voxel lives unless re-observed");
    RTR_FIELD(a, scan_voxel_m, "voxel the scan is thinned to before the ICP");
    RTR_FIELD(a, point_to_plane, "point-to-plane residuals against the map's normals (LiDAR)");
    RTR_FIELD(a, icp, "the continuous-time ICP");
  }
  void validate() const;
};

enum class OdometryStatus {
  kInitialized,    ///< first scan: it started the map
  kConverged,      ///< ICP converged
  kMaxIterations,  ///< ICP used its iteration budget; the estimate is accepted
  kTooFewPoints,   ///< the scan had fewer points than icp.min_matched_points: rejected
  kTooFewMatches,  ///< too few pairs with the map: rejected
  kDiverged,       ///< a non-finite step: rejected
  kOutOfOrder,     ///< scan stamp not after the last scan's: ignored
};
const char* toString(OdometryStatus status);

struct OdometryResult {
  OdometryStatus status = OdometryStatus::kTooFewPoints;
  Time stamp;
  int iterations = 0;
  double matched_ratio = 0.0;    ///< matched / points used, last iteration
  double cost = 0.0;             ///< ICP cost (eq. (10)) at the solution
  int num_points = 0;            ///< scan points used after thinning
  int map_points = 0;            ///< sliding map size after the update
  bool gyro_used = false;        ///< the preintegration factor was part of the problem
  double gyro_bias_radps = 0.0;  ///< the gyro yaw-rate bias estimate after this scan
  SE3 T_world_robot;             ///< the state at the scan stamp (the prior if rejected)
  Vec6 velocity = Vec6::Zero();
  /// The scan's estimate came from ICP (converged or used its budget) or started the map.
  bool accepted() const {
    return status == OdometryStatus::kInitialized || status == OdometryStatus::kConverged ||
           status == OdometryStatus::kMaxIterations;
  }
};

/// What one scan's registration needs, copied from the odometry by prepareScan(): the ICP can
/// then run on another thread while onGyro() and the pose queries go on.
struct ScanJob {
  Time stamp;
  bool out_of_order = false;  ///< not after the last scan: applyScan() reports kOutOfOrder
  bool first = false;         ///< no state yet: this scan starts the map
  PointCloud cloud;           ///< sensor frame, per-point azimuth or column stamps
  std::vector<Vec3> normals;  ///< point_to_plane: one unit normal per cloud point, sensor frame
  TrajectoryState previous;   ///< the last scan's state (unless first)
  /// The gyro chain (or constant velocity) from it to the stamp; for an out-of-order scan, the
  /// estimate at its stamp when it arrived (what is reported for it).
  TrajectoryState guess;
  IcpPriors priors;  ///< gyro and bias terms; `previous` is set by solveScan()
  /// The map to register against, from buildIcpMap() after the last applyScan(); null:
  /// solveScan() builds it (the same map either way). Unused with point_to_plane: the LiDAR's
  /// sliding map is kept ready as its own ICP map.
  std::shared_ptr<const IcpMap> map;
};

/// A solved ScanJob, for applyScan().
struct ScanSolution {
  ScanJob job;
  OdometryResult result;         ///< status, iterations, matched ratio, cost, num_points
  TrajectoryState estimate;      ///< the ICP's state if accepted, else the guess
  std::vector<IcpPoint> points;  ///< the thinned scan, robot frame
  std::vector<Vec3> normals;     ///< point_to_plane: their normals, robot frame
  std::optional<IcpResult> icp;
};

class IcpGyroOdometry {
 public:
  explicit IcpGyroOdometry(const OdometryConfig& config);

  /// Processes one scan; `points_sensor` in the sensor frame with per-point azimuth (column)
  /// stamps, `scan_stamp` the middle azimuth's time (the state's stamp), `normals_sensor` one per
  /// point with point_to_plane (else empty). The same as
  /// applyScan(solveScan(prepareScan(points_sensor, scan_stamp, normals_sensor))).
  OdometryResult onScan(const PointCloud& points_sensor, Time scan_stamp,
                        const std::vector<Vec3>& normals_sensor = {});

  /// onRadar() in three steps, so that the ICP can run on another thread (the Navigator's
  /// background processing): prepareScan() and applyScan() on the thread that calls onGyro();
  /// solveScan() on any thread, reading only the configuration and the map, which nothing but
  /// applyScan() changes. One scan at a time: apply a scan before the next one is prepared.
  ScanJob prepareScan(const PointCloud& points_sensor, Time scan_stamp,
                      const std::vector<Vec3>& normals_sensor = {}) const;
  ScanSolution solveScan(ScanJob job) const;
  /// The ICP map of the next scan (the pairing grid and voxel moments of the sliding map as the
  /// last applyScan() left it), for ScanJob::map; null with point_to_plane (nothing to build).
  /// Reads what solveScan() reads, so it may run on another thread until the next applyScan(): the
  /// Navigator builds it on its background thread while the commands go on, which takes it off the
  /// path from a scan's arrival to its result.
  std::shared_ptr<const IcpMap> buildIcpMap() const;
  /// Installs the scan's state, updates the map and re-applies the gyro samples received since
  /// the scan's stamp on top of the new state.
  OdometryResult applyScan(const ScanSolution& solution);
  /// Buffers a gyro sample and extrapolates the state to its stamp. Samples not after the last
  /// one are ignored.
  void onGyro(const GyroSample& sample);

  /// The pose at `t`: GP-interpolated between known states, extrapolated past the newest one
  /// (which is the gyro-extrapolated state between scans).
  SE3 T_world_robot(Time t) const;
  /// Body velocity of the newest state.
  Vec6 velocity() const { return chain_.empty() ? Vec6::Zero() : chain_.back().w_robot; }
  /// Newest state (the last scan's, or extrapolated from it by the gyro).
  const TrajectoryState& latestState() const { return chain_.back(); }
  bool initialized() const { return !chain_.empty(); }
  /// The radar's sliding map (empty with point_to_plane).
  const VoxelMap& map() const { return map_; }
  /// The LiDAR's sliding map (point_to_plane only, else null).
  const PlaneVoxelMap* planeMap() const { return plane_map_ ? &*plane_map_ : nullptr; }
  const OdometryConfig& config() const { return config_; }
  /// The gyro yaw-rate bias estimate (rad/s) and its variance.
  double gyroBias() const { return bias_; }
  double gyroBiasVariance() const { return bias_variance_; }

 private:
  /// Eq. (8) problem: the state at `sample.stamp` from `locked`.
  TrajectoryState gyroExtrapolate(const TrajectoryState& locked, const GyroSample& sample) const;
  /// The scan state, then one state per gyro sample in (scan stamp, until].
  std::vector<TrajectoryState> gyroChain(const TrajectoryState& scan_state, Time until) const;
  /// The gyro and bias terms of a scan at `scan_stamp` after `previous`; the points' first and
  /// last stamps bound the window of the mean gyro rate (eq. (8)).
  IcpPriors gyroPriors(const PointCloud& cloud, const TrajectoryState& previous,
                       Time scan_stamp) const;

  OdometryConfig config_;
  VoxelMap map_;
  std::optional<PlaneVoxelMap> plane_map_;  // point_to_plane: the sliding map instead of map_
  std::int64_t scan_index_ = 0;
  std::deque<GyroSample> gyro_;
  std::vector<TrajectoryState> scan_history_;  // the last two scan states
  std::vector<TrajectoryState> chain_;         // scan state + gyro-extrapolated states after it
  double bias_ = 0.0, bias_variance_ = 0.0;    // gyro yaw-rate bias estimate (rad/s)
  /// Yaw rate of a sample in the robot frame with the bias estimate removed.
  double correctedRate(const GyroSample& sample) const;
};

}  // namespace rtr::odometry
