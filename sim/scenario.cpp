#include "sim/scenario.hpp"

#include <cmath>
#include <numbers>

#include "autonomy/common/config_error.hpp"
#include "sim/config_archive.hpp"
#include "sim/file_status.hpp"

namespace rtr::sim {
namespace {

constexpr double kDegToRad = std::numbers::pi / 180.0;

/// Sets the members the program derives from the settings: the sensors' mounts from the
/// calibration (for the simulated sensors and, as the robot's extrinsics, for the stack), the
/// sample periods from the rates, the map's name from the scenario's.
void deriveSettings(Scenario& sc) {
  sc.T_robot_gyro = sc.calibration.T_robot_gyro.pose();
  sc.T_robot_gps = sc.calibration.T_robot_gps.pose();
  sc.modules.radar.T_robot_radar = sc.calibration.T_robot_radar.pose();
  sc.modules.radar.thread_nice = sc.simulation.radar_nice;
  sc.simulation.gyro_period_s = gyroPeriod(sc.modules);
  sc.simulation.gps_period_s = gpsPeriod(sc.modules);
  sc.modules.lidar.T_robot_lidar = sc.calibration.T_robot_lidar.pose();
  sc.modules.lidar.thread_nice = sc.simulation.lidar_nice;
  // The stack is told the calibration, errors included; the simulated sensors keep the mounts.
  sc.navigator.odometry.T_robot_sensor = RobotCalibration::stackExtrinsic(
      sc.calibration.T_robot_radar, sc.calibration.radar_extrinsic_error);
  sc.navigator.lidar.odometry.T_robot_sensor = RobotCalibration::stackExtrinsic(
      sc.calibration.T_robot_lidar, sc.calibration.lidar_extrinsic_error);
  sc.navigator.lidar.odometry.C_robot_gyro = sc.T_robot_gyro.rotation();
  sc.navigator.odometry.C_robot_gyro = sc.T_robot_gyro.rotation();
  sc.navigator.map_name = sc.name;
}

}  // namespace

SE2 StartOffset::pose() const { return SE2(x_m, y_m, yaw_deg * kDegToRad); }

void StartOffset::validate() const {
  checkConfig(std::isfinite(x_m) && std::abs(x_m) <= 20.0, "x_m", "must be in [-20, 20] m");
  checkConfig(std::isfinite(y_m) && std::abs(y_m) <= 20.0, "y_m", "must be in [-20, 20] m");
  checkConfig(std::isfinite(yaw_deg) && std::abs(yaw_deg) <= 180.0, "yaw_deg",
              "must be in [-180, 180] deg");
}

std::vector<Phase> Phase::keyExamples() {
  Phase repeat;
  repeat.kind = PhaseKind::kRepeat;
  return {Phase{}, repeat};
}

void Phase::validate() const {
  validateNested("pilot", pilot);
  weather.validate("weather");
  if (kind == PhaseKind::kTeach) return;
  checkConfig(repeat_count >= 1 && repeat_count <= 100, "count", "must be in [1, 100]");
  validateNested("start_offset", start_offset);
  checkConfig(std::isfinite(intervention_distance_m) && intervention_distance_m >= 0.5 &&
                  intervention_distance_m <= 100.0,
              "intervention_distance_m", "must be in [0.5, 100] m");
  checkConfig(max_interventions >= 0 && max_interventions <= 1000, "max_interventions",
              "must be in [0, 1000]");
  validateNested("faults", faults);
}

void Scenario::validate() const {
  validateNested("calibration", calibration);
  checkConfig(!phases.empty(), "phases", "expected at least one phase (a teach)");
  checkConfig(phases.front().kind == PhaseKind::kTeach, "phases[0].kind",
              "the first phase must be a teach");
  for (std::size_t i = 1; i < phases.size(); ++i) {
    checkConfig(phases[i].kind != PhaseKind::kTeach, "phases[" + std::to_string(i) + "].kind",
                "only one teach phase is supported");
  }
}

void RecordingConfig::validate() const {
  checkConfig(std::isfinite(truth_rate_hz) && truth_rate_hz > 0.0 && truth_rate_hz <= 500.0,
              "truth_rate_hz", "must be in (0, 500] Hz (the physics rate)");
  checkConfig(time_origin_us >= 0 && time_origin_us < 4000000000000000LL, "time_origin_us",
              "must be in [0, 4e15] us");
}

int Scenario::repeatCount() const {
  int n = 0;
  for (const auto& p : phases) {
    if (p.kind == PhaseKind::kRepeat) n += p.repeat_count;
  }
  return n;
}

void applyOverrides(Scenario& sc, const ScenarioOverrides& o) {
  if (o.seed) sc.seed = *o.seed;
  if (!o.repeats) return;
  checkConfig(*o.repeats >= 0 && *o.repeats <= 100, "--repeats", "must be in [0, 100]");
  // Keep the first repeat phase's settings (driver, faults) for the new count.
  Phase repeat;
  repeat.kind = PhaseKind::kRepeat;
  for (const auto& p : sc.phases) {
    if (p.kind == PhaseKind::kRepeat) {
      repeat = p;
      break;
    }
  }
  std::erase_if(sc.phases, [](const Phase& p) { return p.kind == PhaseKind::kRepeat; });
  repeat.repeat_count = *o.repeats;
  if (*o.repeats > 0) sc.phases.push_back(repeat);
}

bool Scenario::hasRepeats() const {
  for (const auto& p : phases) {
    if (p.kind == PhaseKind::kRepeat) return true;
  }
  return false;
}

Scenario loadScenario(const std::filesystem::path& file, const std::vector<std::string>& sets) {
  YamlReader root = YamlReader::loadFile(file);
  for (const std::string& s : sets) {
    const auto eq = s.find('=');
    if (eq == std::string::npos || eq == 0) {
      throw ConfigError(s, "expected KEY=VALUE (e.g. autonomy.detector.bfar_b=300)", "--set");
    }
    root.set(s.substr(0, eq), s.substr(eq + 1));
  }
  Scenario sc;
  sc.file = file;
  sc.sets = sets;
  sc.name = file.stem().string();
  // The world first: a scenario without its world cannot be anything else.
  std::filesystem::path world_path(root.require<std::string>("world"));
  if (world_path.is_relative()) world_path = file.parent_path() / world_path;
  world_path = world_path.lexically_normal();
  std::error_code ec;
  if (!std::filesystem::is_regular_file(world_path, ec)) {
    root.fail("world", "world file not found: " + world_path.string() + notFoundReason(ec));
  }
  sc.world_file = std::filesystem::absolute(world_path);
  if (!root.has("phases")) root.fail("phases", "required key is missing");
  readConfig(root, sc);
  root.finish();
  deriveSettings(sc);
  return sc;
}

std::vector<ConfigKey> scenarioKeys() {
  Scenario sc;
  // One phase of each kind, so that the list has the keys of both.
  sc.phases = Phase::keyExamples();
  std::vector<ConfigKey> keys;
  listKeys(keys, "", sc);
  return keys;
}

std::string effectiveConfigYaml(const Scenario& scenario) {
  Scenario sc = scenario;
  sc.world = sc.world_file.string();
  return "# The whole configuration of scenario " + sc.name + ", defaults included: `rtr run` on\n" +
         "# this file runs the same scenario (`rtr config keys` documents each key).\n" +
         writeConfig(sc);
}

}  // namespace rtr::sim
