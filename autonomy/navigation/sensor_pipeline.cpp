#include "autonomy/navigation/sensor_pipeline.hpp"

namespace rtr::navigation {

std::vector<Vec3> robotFramePoints(const PointCloud& sensor_points, const SE3& T_robot_sensor,
                                   const odometry::ScanSolution& solution) {
  // Motion compensation: each point moved from its azimuth's robot pose to the scan stamp's.
  std::vector<Vec3> out;
  out.reserve(sensor_points.points.size());
  const odometry::ScanJob& job = solution.job;
  odometry::ScanPoses poses(solution.estimate, job.first ? nullptr : &job.previous);
  const SE3 T_robot_world = solution.estimate.T_world_robot.inverse();
  // The points of one azimuth share its stamp (and come together): one transform per azimuth.
  std::optional<Time> last_stamp;
  SE3 T;
  for (const Point& p : sensor_points.points) {
    if (!last_stamp || p.stamp != *last_stamp) {
      T = T_robot_world * poses.T_world_robot(p.stamp) * T_robot_sensor;
      last_stamp = p.stamp;
    }
    out.push_back(T.rotation().matrix() * p.xyz + T.translation());
  }
  return out;
}

namespace {

class RadarPipeline final : public SensorPipeline {
 public:
  RadarPipeline(const radar::PointExtractorConfig& extraction,
                const radar::DetectorConfig& detector, const odometry::OdometryConfig& odometry,
                const localization::LocalizerConfig& localization)
      : extractor_(extraction, detector), odometry_(odometry), localization_(localization) {}

  std::optional<SensorPoints> extract(const RadarScan& scan) override {
    SensorPoints out;
    out.cloud = extractor_.extract(scan);
    out.delivered = scan.azimuth_stamps.empty() ? scan.stamp : scan.azimuth_stamps.back();
    return out;
  }
  const odometry::OdometryConfig& odometryConfig() const override { return odometry_; }

  mapping::TeachUpdate teachFrame(mapping::TeachMapBuilder& builder,
                                  const odometry::ScanSolution& solution,
                                  const odometry::OdometryResult& odo,
                                  const odometry::IcpGyroOdometry& odometry) const override {
    const std::vector<Vec3> map_points = odometry.map().points();
    // A rejected scan's pose is the odometry's prior: its points are not placed well enough for
    // a submap (the sliding map skips them too).
    const std::vector<Vec3> scan_points =
        odo.accepted() ? robotFramePoints(solution.job.cloud, odometry_.T_robot_sensor, solution)
                       : std::vector<Vec3>{};
    mapping::OdometryFrame frame;  // views of the two vectors above
    frame.stamp = solution.job.stamp;
    frame.T_world_robot = odo.T_world_robot;
    frame.scan_points_robot = scan_points;
    frame.map_points_world = map_points;
    return builder.add(frame);
  }

  std::unique_ptr<localization::ScanLocalizer> makeLocalizer(
      const mapping::TeachMap& map) const override {
    return std::make_unique<localization::Localizer>(map, localization_);
  }

 private:
  radar::PointExtractor extractor_;
  odometry::OdometryConfig odometry_;
  localization::LocalizerConfig localization_;
};

class LidarPipeline final : public SensorPipeline {
 public:
  explicit LidarPipeline(const lidar::LidarConfig& config)
      : config_(config), preprocessor_(config.preprocessing) {}

  std::optional<SensorPoints> extract(const LidarScan& scan) override {
    lidar::PreprocessedScan p = preprocessor_.process(scan);
    SensorPoints out;
    out.cloud = std::move(p.cloud);
    out.normals = std::move(p.normals);
    out.delivered = scan.stamp;
    for (const LidarPoint& q : scan.points) out.delivered = std::max(out.delivered, q.stamp);
    return out;
  }
  const odometry::OdometryConfig& odometryConfig() const override { return config_.odometry; }

  mapping::TeachUpdate teachFrame(mapping::TeachMapBuilder& builder,
                                  const odometry::ScanSolution& solution,
                                  const odometry::OdometryResult& odo,
                                  const odometry::IcpGyroOdometry& odometry) const override {
    // The payload: the sliding map's points and normals (its voxels hold each surface where the
    // scans of the last two seconds saw it, placed by the point-to-plane odometry).
    const std::vector<Vec3> map_points = odometry.planeMap()->points();
    const std::vector<Vec3> map_normals = odometry.planeMap()->normals();
    mapping::OdometryFrame frame;
    frame.stamp = solution.job.stamp;
    frame.T_world_robot = odo.T_world_robot;
    frame.map_points_world = map_points;
    frame.map_normals_world = map_normals;
    return builder.add(frame);
  }

  std::unique_ptr<localization::ScanLocalizer> makeLocalizer(
      const mapping::TeachMap& map) const override {
    return std::make_unique<lidar::LidarLocalizer>(map, config_.localization);
  }

 private:
  lidar::LidarConfig config_;
  lidar::LidarPreprocessor preprocessor_;
};

}  // namespace

std::unique_ptr<SensorPipeline> makeRadarPipeline(
    const radar::PointExtractorConfig& extraction, const radar::DetectorConfig& detector,
    const odometry::OdometryConfig& odometry, const localization::LocalizerConfig& localization) {
  return std::make_unique<RadarPipeline>(extraction, detector, odometry, localization);
}

std::unique_ptr<SensorPipeline> makeLidarPipeline(const lidar::LidarConfig& config) {
  return std::make_unique<LidarPipeline>(config);
}

}  // namespace rtr::navigation
