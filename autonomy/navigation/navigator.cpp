#include "autonomy/navigation/navigator.hpp"

#include <cmath>
#include <limits>

#include "autonomy/common/config_error.hpp"

namespace rtr::navigation {

const char* toString(NavigatorState s) {
  switch (s) {
    case NavigatorState::kIdle: return "idle";
    case NavigatorState::kTeach: return "teach";
    case NavigatorState::kRepeat: return "repeat";
    case NavigatorState::kHalted: return "halted";
  }
  return "unknown";
}

const char* toString(HaltReason r) {
  switch (r) {
    case HaltReason::kNone: return "none";
    case HaltReason::kMpcInfeasible: return "mpc_infeasible";
    case HaltReason::kMpcFailure: return "mpc_failure";
    case HaltReason::kLocalizationLost: return "localization_lost";
  }
  return "unknown";
}

void NavigatorConfig::validate() const {
  validateNested("detector", detector);
  validateNested("extraction", extraction);
  validateNested("odometry", odometry);
  validateNested("teach_map", teach_map);
  validateNested("localization", localization);
  validateNested("mpc", mpc);
  validateNested("lidar", lidar);
  checkConfig(control_period.ns > 0, "control_period_s", "must be positive");
  checkConfig(odometry_latency.ns >= 0 && odometry_latency <= Time::fromSeconds(2.0),
              "odometry_latency_s", "must be in [0, 2] s");
  checkConfig(localization_latency >= odometry_latency, "localization_latency_s",
              "must not be shorter than odometry_latency_s (the localization starts from "
              "the scan's odometry)");
  checkConfig(localization_latency <= Time::fromSeconds(2.0), "localization_latency_s",
              "must be in [0, 2] s");
  checkConfig(std::isfinite(goal_tolerance_m) && goal_tolerance_m >= 0.01 && goal_tolerance_m <= 5.0,
              "goal_tolerance_m", "must be in [0.01, 5] m");
}

Navigator::Navigator(const NavigatorConfig& config)
    : config_((config.validate(), config)),
      pipeline_(config.sensor == Sensor::kLidar
                    ? makeLidarPipeline(config.lidar)
                    : makeRadarPipeline(config.extraction, config.detector, config.odometry,
                                        config.localization)) {
  if (config_.background_localization) localization_worker_ = std::make_unique<SerialWorker>();
}

Navigator::~Navigator() { finishLocalizations(); }

void Navigator::finishLocalizations() {
  if (localization_worker_) localization_worker_->drain();
}

void Navigator::startTeach(const std::filesystem::path& map_path) {
  stop();
  mapping::MapMetadata meta;
  meta.name = config_.map_name;
  meta.software_version = config_.software_version;
  writer_ = std::make_unique<mapping::MapWriter>(map_path, meta);  // throws for an existing file
  builder_ = std::make_unique<mapping::TeachMapBuilder>(config_.teach_map, meta);
  odometry_ = std::make_unique<odometry::IcpGyroOdometry>(pipeline_->odometryConfig());
  status_.state = NavigatorState::kTeach;
  status_.map_vertices = 0;
  status_.repeat_completed = false;
}

int Navigator::finishTeach() {
  if (status_.state != NavigatorState::kTeach) return 0;
  writer_->appendAll(builder_->map());
  writer_->close();
  const int written = static_cast<int>(writer_->verticesWritten());
  writer_.reset();
  builder_.reset();
  odometry_.reset();
  status_.map_vertices = written;
  status_.state = NavigatorState::kIdle;
  return written;
}

control::TeachPath Navigator::controlPathOf(const mapping::TeachMap& map) {
  std::vector<SE3> poses;
  poses.reserve(map.graph.numVertices());
  for (const mapping::Vertex& v : map.graph.vertices()) poses.push_back(v.T_world_vertex);
  return control::TeachPath::fromSE3(poses);
}

void Navigator::startRepeat(const std::filesystem::path& map_path, const SE3& T_vertex0_robot) {
  stop();
  repeat_map_ = std::make_unique<mapping::TeachMap>(mapping::loadMap(map_path));
  control_path_ = controlPathOf(*repeat_map_);  // throws ConfigError for < 2 vertices
  localizer_ = pipeline_->makeLocalizer(*repeat_map_);
  const Mat3 cov = (Vec3() << 0.25, 0.25, 0.01).finished().asDiagonal();  // 0.5 m, 0.1 rad
  localizer_->reset(0, T_vertex0_robot, cov);
  odometry_ = std::make_unique<odometry::IcpGyroOdometry>(pipeline_->odometryConfig());
  if (!mpc_) mpc_ = std::make_unique<control::PathTrackingMpc>(config_.mpc);
  mpc_->reset();
  T_teach_odom_start_ = repeat_map_->graph.vertex(0).T_world_vertex * T_vertex0_robot;
  T_teach_robot_loc_.reset();
  pending_.clear();
  last_solve_.reset();
  last_command_ = {};
  last_mpc_.reset();
  status_.state = NavigatorState::kRepeat;
  status_.halt_reason = HaltReason::kNone;
  status_.intervention_requested = false;
  status_.repeat_completed = false;
  status_.map_vertices = static_cast<int>(repeat_map_->graph.numVertices());
  status_.path_remaining_m = control_path_.length();
}

void Navigator::resumeRepeat() {
  if (status_.state != NavigatorState::kHalted || !repeat_map_) return;
  // Restart the localizer at the vertex closest to the current estimate: the latest localization
  // (it kept running while the robot was driven back) chained with the odometry since (a scan
  // still within its latency is not used yet, as for the commands).
  applyReadyScans(last_message_);
  // Later scans' localizations started before this reset, as they would have run inside
  // onRadar() without the background thread: they finish first, and are applied when ready.
  finishLocalizations();
  const SE3 T_teach_robot = estimatedPose(last_message_);
  const auto& vertices = repeat_map_->graph.vertices();
  mapping::VertexId best = 0;
  double best_d = std::numeric_limits<double>::infinity();
  for (const mapping::Vertex& v : vertices) {
    const double d = (v.T_world_vertex.translation() - T_teach_robot.translation()).head<2>().norm();
    if (d < best_d) best_d = d, best = v.id;
  }
  const Mat3 cov = (Vec3() << 0.25, 0.25, 0.01).finished().asDiagonal();
  localizer_->reset(best, repeat_map_->graph.vertex(best).T_world_vertex.inverse() * T_teach_robot,
                    cov);
  mpc_->reset();
  last_solve_.reset();
  status_.state = NavigatorState::kRepeat;
  status_.halt_reason = HaltReason::kNone;
  status_.intervention_requested = false;
}

void Navigator::stop() {
  if (status_.state == NavigatorState::kTeach) finishTeach();
  finishLocalizations();
  localizer_.reset();
  repeat_map_.reset();
  next_icp_map_ = {};  // after finishLocalizations(): it was built or never will be
  odometry_.reset();
  pending_.clear();
  T_teach_robot_loc_.reset();
  control_path_ = control::TeachPath();
  status_.state = NavigatorState::kIdle;
  status_.intervention_requested = false;
}

const mapping::TeachMap* Navigator::map() const {
  if (builder_) return &builder_->map();
  return repeat_map_.get();
}

void Navigator::onGyro(const GyroSample& sample) {
  ++status_.gyro_samples;
  last_message_ = std::max(last_message_, sample.stamp);
  if (odometry_) odometry_->onGyro(sample);
}

void Navigator::onRadar(const RadarScan& scan) {
  ++status_.scans;
  last_message_ = std::max(last_message_,
                           scan.azimuth_stamps.empty() ? scan.stamp : scan.azimuth_stamps.back());
  if (!processesScans()) return;
  onScan(pipeline_->extract(scan), scan.stamp);
}

void Navigator::onLidar(const LidarScan& scan) {
  ++status_.scans;
  Time last = scan.stamp;
  for (const LidarPoint& p : scan.points) last = std::max(last, p.stamp);
  last_message_ = std::max(last_message_, last);
  if (!processesScans()) return;
  onScan(pipeline_->extract(scan), scan.stamp);
}

bool Navigator::processesScans() const {
  return odometry_ &&
         (status_.state == NavigatorState::kTeach || status_.state == NavigatorState::kRepeat ||
          status_.state == NavigatorState::kHalted);
}

void Navigator::onScan(std::optional<SensorPoints> points, Time scan_stamp) {
  if (!points) return;  // the other sensor's scan
  ++status_.scans_processed;
  status_.scan_points += static_cast<std::int64_t>(points->cloud.points.size());
  last_points_ = points->cloud;
  if (status_.state == NavigatorState::kTeach) {
    onTeachScan(*points);
  } else {
    // Repeat (and halted: keep localizing so the estimate stays current for the pilot's return).
    onRepeatScan(*points, scan_stamp);
  }
}

void Navigator::onTeachScan(const SensorPoints& points) {
  const odometry::ScanSolution solution = odometry_->solveScan(
      odometry_->prepareScan(points.cloud, points.cloud.stamp, points.normals));
  const odometry::OdometryResult odo = odometry_->applyScan(solution);
  status_.last_odometry = odo;
  if (odo.status == odometry::OdometryStatus::kOutOfOrder) return;
  if (!odo.accepted()) ++status_.odometry_failures;
  const mapping::TeachUpdate update = pipeline_->teachFrame(*builder_, solution, odo, *odometry_);
  if (update.vertex_added) writer_->appendVertex(builder_->map(), update.vertex);
  status_.map_vertices = static_cast<int>(writer_->verticesWritten());
}

void Navigator::onRepeatScan(const SensorPoints& points, Time scan_stamp) {
  // One scan at a time in the odometry: the previous scan's results are used now at the latest.
  // This keeps at most one scan in flight, which is what makes it safe: its jobs read the sliding
  // map that only applyScan() changes.
  applyReadyScans(last_message_, true);
  const Time delivered = points.delivered;
  PendingScan p;
  p.odometry_ready = delivered + config_.odometry_latency;
  p.localization_ready = delivered + config_.localization_latency;
  p.solution = std::make_shared<odometry::ScanSolution>();
  // The jobs own their inputs; the odometry job reads the odometry's map, which only applyScan()
  // changes, and the localization job the localizer, which only jobs use. The worker runs them
  // in order, so the localization job sees the solution the odometry job wrote.
  auto solve = [odometry = odometry_.get(), solution = p.solution,
                job = odometry_->prepareScan(points.cloud, scan_stamp, points.normals),
                map = std::move(next_icp_map_)]() mutable {
    if (map.valid()) job.map = map.get();  // built before this job on the same thread
    *solution = odometry->solveScan(std::move(job));
  };
  auto localize = [localizer = localizer_.get(),
                   T_robot_sensor = pipeline_->odometryConfig().T_robot_sensor,
                   solution = p.solution]() -> std::optional<localization::LocalizationResult> {
    const odometry::ScanSolution& odo = *solution;
    if (odo.result.status == odometry::OdometryStatus::kOutOfOrder) return std::nullopt;
    const std::vector<Vec3> xyz = robotFramePoints(odo.job.cloud, T_robot_sensor, odo);
    localization::LocalizationInput input;  // views xyz
    input.stamp = odo.job.stamp;
    input.T_odom_robot = odo.estimate.T_world_robot;
    input.points_robot = xyz;
    return localizer->localize(input);
  };
  if (localization_worker_) {
    p.odometry = localization_worker_->submit(std::move(solve));
    p.localization = localization_worker_->submit(std::move(localize));
  } else {
    std::promise<void> solved;
    solve();
    solved.set_value();
    p.odometry = solved.get_future();
    std::promise<std::optional<localization::LocalizationResult>> localized;
    localized.set_value(localize());
    p.localization = localized.get_future();
  }
  pending_.push_back(std::move(p));
}

void Navigator::applyReadyScans(Time t, bool all) {
  bool applied = false;
  while (!pending_.empty()) {
    PendingScan& p = pending_.front();
    if (!p.T_odom_robot) {
      if (!all && p.odometry_ready > t) break;
      applied = true;
      if (!applyOdometry(p)) {
        pending_.pop_front();  // ignored by the odometry: no localization either
        continue;
      }
    }
    if (!all && p.localization_ready > t) break;
    std::future<std::optional<localization::LocalizationResult>> ready = std::move(p.localization);
    const SE3 T_odom_robot = *p.T_odom_robot;
    pending_.pop_front();  // first: a job that threw does not block the ones after it
    const std::optional<localization::LocalizationResult> result = ready.get();
    if (result) applyLocalization(*result, T_odom_robot);
  }
  // The next scan's map is now known: its ICP map (pairing grid, voxel moments) is built in the
  // background meanwhile (the worker runs it before the next scan's jobs, which read it; only
  // applyScan() changes the map).
  if (applied && localization_worker_) {
    next_icp_map_ = localization_worker_->submit(
        [odometry = odometry_.get()] { return odometry->buildIcpMap(); });
  }
}

bool Navigator::applyOdometry(PendingScan& p) {
  std::future<void> solved = std::move(p.odometry);
  try {
    solved.get();
  } catch (...) {
    pending_.pop_front();  // a job that threw does not block the ones after it
    throw;
  }
  const odometry::OdometryResult odo = odometry_->applyScan(*p.solution);
  status_.last_odometry = odo;
  if (odo.status == odometry::OdometryStatus::kOutOfOrder) return false;
  if (!odo.accepted()) ++status_.odometry_failures;
  p.T_odom_robot = odo.T_world_robot;
  return true;
}

void Navigator::applyLocalization(const localization::LocalizationResult& result,
                                  const SE3& T_odom_robot) {
  if (result.status != localization::LocalizationResult::Status::kLocalized) {
    ++status_.localization_failures;
  }
  status_.last_localization = result;
  // The prior-only estimate of a poor match is still the best one (the odometry chained).
  T_teach_robot_loc_ = result.T_world_robot;
  T_odom_robot_loc_ = T_odom_robot;
  if (result.status == localization::LocalizationResult::Status::kLost &&
      status_.state == NavigatorState::kRepeat) {
    halt(HaltReason::kLocalizationLost);
  }
}

SE3 Navigator::estimatedPose(Time t) const {
  if (!odometry_ || !odometry_->initialized() || !repeat_map_) return SE3();
  const SE3 T_odom_robot = odometry_->T_world_robot(t);
  if (!T_teach_robot_loc_) return T_teach_odom_start_ * T_odom_robot;
  return *T_teach_robot_loc_ * T_odom_robot_loc_.inverse() * T_odom_robot;
}

void Navigator::halt(HaltReason reason) {
  status_.state = NavigatorState::kHalted;
  status_.halt_reason = reason;
  status_.intervention_requested = true;
  ++status_.halts;
}

void Navigator::update(Time t) {
  if (status_.state == NavigatorState::kRepeat || status_.state == NavigatorState::kHalted) {
    applyReadyScans(t);
  }
}

VelocityCommand Navigator::command(Time t) {
  VelocityCommand stop_cmd;
  stop_cmd.stamp = t;
  update(t);
  // No command before the first localization is usable: the initial guess alone never drives.
  if (status_.state != NavigatorState::kRepeat || !odometry_ || !odometry_->initialized() ||
      !T_teach_robot_loc_) {
    last_command_ = stop_cmd;
    return stop_cmd;
  }
  if (last_solve_ && t - *last_solve_ < config_.control_period) {
    VelocityCommand c = last_command_;
    c.stamp = t;
    return c;
  }
  last_solve_ = t;
  const SE3 T_teach_robot = estimatedPose(t);
  control::MpcResult r = mpc_->solve(t, T_teach_robot, odometry_->velocity(), control_path_);
  ++status_.mpc_solves;
  status_.last_mpc_status = r.status;
  status_.last_mpc_lateral_error_m = r.lateral_error_m;
  status_.path_remaining_m = r.remaining_m;
  VelocityCommand cmd = stop_cmd;
  if (r.halt) {
    ++status_.mpc_failures;
    halt(r.status == control::MpcStatus::kInfeasible ? HaltReason::kMpcInfeasible
                                                      : HaltReason::kMpcFailure);
  } else if (r.remaining_m < config_.goal_tolerance_m) {
    status_.state = NavigatorState::kIdle;
    status_.repeat_completed = true;
  } else {
    cmd = r.command;
    cmd.stamp = t;
  }
  last_mpc_ = std::move(r);
  last_command_ = cmd;
  return cmd;
}

}  // namespace rtr::navigation
