#pragma once
// Scenario: one scenario YAML file (scenarios/*.yaml), resolved and validated. Layout:
//
//   name: parking_loop                 # optional, defaults to the file's stem
//   world: worlds/parking_loop.yaml    # world file, relative to the scenario file
//   seed: 1                            # every random stream derives from it
//   vehicle: {model: warthog, warthog: {...}, kinematic: {...}}  # Bullet or first-order lags
//   sensors: {radar: {...}, gyro: {...}, gps: {...}}
//   calibration: {T_robot_radar: POSE, T_robot_gyro: POSE, T_robot_gps: POSE}  # the mounts
//   simulation: {control_period_s, radar_workers, radar_nice, lidar_nice, max_sim_time_s,
//                latency: {radar_s, ...}}
//   phases:                            # a teach first, then repeat phases
//     - kind: teach
//       pilot: {speed_mps: 1.0, lateral_offset_m: 0.0, wander_m: 0.03, distance_m: 0, ...}
//       # or, instead of the pilot: commands: [{duration_s: 5, v_mps: 1.0, w_radps: 0.0}, ...]
//     - kind: repeat
//       count: 3                       # repeats of the taught route (1 teach + 3 repeats)
//       driver: navigator              # or pilot: the pilot drives, the stack only localizes
//       pilot: {...}                   # the driver in `driver: pilot` repeats (lateral_offset_m
//                                      # for localization tests); interventions use its speed
//       start_offset: {x_m, y_m, yaw_deg}  # the robot starts off the teach start (robot frame)
//       intervention_distance_m: 5     # how far the pilot drives after a halt before handing back
//       faults: {...}                  # sim/faults.hpp
//       label: radar dropout           # shown in the table
//       weather: {fog: {visibility_m: 30}, precipitation: {kind: snow, rate_mmph: 1},
//                 dust: [{center: [x, y], radius_m, ...}], ground: wet, temperature_c: -2}
//                                      # worlds/weather.hpp; a teach may carry one too (default:
//                                      # clear and dry)
//   autonomy: {detector, extraction, odometry, teach_map, localization, mpc, ...}  # the stack
//   recording: {radar: true, truth_rate_hz: 100, time_origin_us: 1700000000000000}
//   environment: {grass_lean_deg: [0, 15], grass_lean_jitter_deg: 5}  # per repeat (sim/environment.hpp)
//
// POSE is {xyz_m: [x, y, z], rpy_deg: [roll, pitch, yaw]}. Every key is declared once by the
// serialize() of its struct: `rtr config keys` lists them all with type, unit, default and doc, and
// `rtr config show` prints a scenario's every setting. Unknown keys, wrong types and bad values
// throw rtr::ConfigError located at file:line:column.
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "autonomy/navigation/navigator.hpp"
#include "sim/environment.hpp"
#include "sim/faults.hpp"
#include "sim/kinematic_plant.hpp"
#include "sim/module_configs.hpp"
#include "sim/pilot.hpp"
#include "sim/simulator.hpp"
#include "worlds/weather.hpp"
#include "autonomy/common/robot_calibration.hpp"
#include "autonomy/common/serialize.hpp"
#include "sim/config_archive.hpp"

namespace rtr::sim {

enum class PhaseKind { kTeach, kRepeat };
inline std::span<const EnumName<PhaseKind>> enumNames(PhaseKind) {
  static constexpr EnumName<PhaseKind> kNames[] = {{PhaseKind::kTeach, "teach"},
                                                   {PhaseKind::kRepeat, "repeat"}};
  return kNames;
}
/// Who drives a repeat: the Navigator (the closed loop), or the pilot while the Navigator only
/// localizes (open loop, e.g. a drive offset from the teach to test localization).
enum class RepeatDriver { kNavigator, kPilot };
inline std::span<const EnumName<RepeatDriver>> enumNames(RepeatDriver) {
  static constexpr EnumName<RepeatDriver> kNames[] = {{RepeatDriver::kNavigator, "navigator"},
                                                      {RepeatDriver::kPilot, "pilot"}};
  return kNames;
}

/// Where a repeat starts, T_start_robot in the teach start's robot frame.
struct StartOffset {
  double x_m = 0.0;
  double y_m = 0.0;
  double yaw_deg = 0.0;

  SE2 pose() const;
  SE3 toSE3() const { return pose().toSE3(); }

  template <class Archive>
  void serialize(Archive& a) {
    RTR_FIELD(a, x_m, "forward of the teach start");
    RTR_FIELD(a, y_m, "left of the teach start");
    RTR_FIELD(a, yaw_deg, "heading against the teach start's");
  }
  void validate() const;
};

/// One phase of a scenario: the teach (the pilot drives the route, or explicit commands do), or
/// `count` repeats of it. Each kind has its own keys.
struct Phase {
  PhaseKind kind = PhaseKind::kTeach;
  PilotConfig pilot;                    ///< The route pilot (a repeat's: after a halt, or as driver).
  std::vector<CommandSegment> commands; ///< teach: explicit commands instead of the pilot.
  int repeat_count = 1;                 ///< repeat: number of repeats.
  RepeatDriver driver = RepeatDriver::kNavigator;
  StartOffset start_offset;             ///< repeat: where the robot starts.
  /// repeat: distance the pilot drives along the route after a halt before it hands back (m).
  double intervention_distance_m = 5.0;
  /// repeat: interventions after which the repeat is abandoned (the route is not repeatable).
  int max_interventions = 20;
  FaultConfig faults;                   ///< repeat: injected faults.
  std::string label;                    ///< repeat: a name for the table ("radar dropout").
  /// The weather the phase drives in (worlds/weather.hpp; default: a clear, dry day): the media the
  /// sensors see through and the ground's surface state. Each repeat phase carries its own.
  worlds::Weather weather;

  template <class Archive>
  void serialize(Archive& a) {
    RTR_FIELD(a, kind, "a teach, or repeats of it");
    if (kind == PhaseKind::kTeach) {
      RTR_FIELD(a, pilot, "the route pilot that drives the teach");
      RTR_FIELD(a, commands, "explicit commands instead of the pilot (when non-empty)");
      RTR_FIELD(a, weather, "the weather of the teach (default: clear and dry)");
      return;
    }
    a.field("count", repeat_count, "repeats of the taught route");
    RTR_FIELD(a, driver, "who drives: the stack (navigator), or the pilot while it localizes");
    RTR_FIELD(a, pilot, "the pilot: the driver after a halt, or the driver of a pilot repeat");
    RTR_FIELD(a, start_offset, "the robot starts off the teach start");
    RTR_FIELD(a, intervention_distance_m, "the pilot drives this far after a halt");
    RTR_FIELD(a, max_interventions, "interventions after which the repeat is abandoned");
    RTR_FIELD(a, faults, "faults injected between the simulator and the stack (sim/faults.hpp)");
    RTR_FIELD(a, label, "a name for the table");
    RTR_FIELD(a, weather, "the weather of these repeats (default: clear and dry)");
  }
  /// A teach and a repeat: the key list holds the keys of both kinds.
  static std::vector<Phase> keyExamples();
  void validate() const;
};

enum class VehicleModel { kWarthog, kKinematic };
inline std::span<const EnumName<VehicleModel>> enumNames(VehicleModel) {
  static constexpr EnumName<VehicleModel> kNames[] = {{VehicleModel::kWarthog, "warthog"},
                                                      {VehicleModel::kKinematic, "kinematic"}};
  return kNames;
}

struct RecordingConfig {
  bool radar = true;             ///< Write radar/<us>.png (false: poses and IMU only).
  /// `rtr dataset`: also simulate the LiDAR and write lidar/<us>.bin. Off by default: at 512 x 128
  /// a scan file is about 1.5 MB, 5.5 GB for the Parking Loop's teach at 10 Hz.
  bool lidar = false;
  bool points = true;            ///< `rtr run`: write repeat_<k>/points.bin (extracted points).
  double truth_rate_hz = 100.0;  ///< Rate of applanix/gps_post_process.csv (Boreas: 200 Hz).
  /// Microseconds of sim time 0 in the files' time base: 16-digit Boreas-like stamps, so the
  /// radar file names sort in time order as text (2023-11-14T22:13:20Z).
  std::int64_t time_origin_us = 1700000000000000;

  template <class Archive>
  void serialize(Archive& a) {
    RTR_FIELD(a, radar, "write radar/<us>.png (false: poses and IMU only)");
    RTR_FIELD(a, lidar, "`rtr dataset`: also simulate the LiDAR and write lidar/<us>.bin");
    RTR_FIELD(a, points, "`rtr run`: write repeat_<k>/points.bin (extracted points)");
    RTR_FIELD(a, truth_rate_hz, "rate of applanix/gps_post_process.csv (Boreas: 200 Hz)");
    RTR_FIELD(a, time_origin_us,
              "sim time 0 in the files' time base (16-digit Boreas-like stamps sort as text)");
  }
  void validate() const;
};

/// A mapping of the scenario file whose fields live in several members (`vehicle:`, `sensors:`):
/// `visit(archive)` declares them.
template <class Visit>
struct Section {
  Visit visit;
  template <class Archive>
  void serialize(Archive& a) {
    visit(a);
  }
};
template <class Visit>
Section<Visit> section(Visit visit) {
  return {std::move(visit)};
}

struct Scenario {
  std::filesystem::path file;
  std::vector<std::string> sets;      ///< The KEY=VALUE overrides applied (`--set`).
  std::string name;
  std::string world;                  ///< The world file as written (relative to `file`).
  std::filesystem::path world_file;   ///< Absolute.
  std::uint64_t seed = 0;
  VehicleModel vehicle_model = VehicleModel::kWarthog;
  KinematicPlantConfig kinematic;
  ModuleConfigs modules;
  /// The sensors' mounts, given both to the simulated sensors and to the stack.
  RobotCalibration calibration;
  SE3 T_robot_gyro;                   ///< calibration.T_robot_gyro.
  SE3 T_robot_gps;                    ///< calibration.T_robot_gps.
  SimulatorConfig simulation;
  RecordingConfig recording;
  /// Conditions that differ between the teach and each repeat (wind on the grass).
  EnvironmentConfig environment;
  /// The stack's configuration (autonomy: overrides), with the robot's calibrated extrinsics.
  navigation::NavigatorConfig navigator;
  std::vector<Phase> phases;

  /// Every setting of the scenario file, in the file's layout.
  template <class Archive>
  void serialize(Archive& a) {
    RTR_FIELD(a, name, "the scenario's name (default: the file's stem)");
    RTR_FIELD(a, world, "world file, relative to the scenario file");
    RTR_FIELD(a, seed, "every random stream derives from it");
    auto vehicle = section([this](auto& v) {
      v.field("model", vehicle_model, "warthog (Bullet dynamics) or kinematic (first-order lags)");
      v.field("warthog", modules.warthog, "the Warthog's dynamics (model: warthog)");
      v.field("kinematic", kinematic, "the kinematic plant (model: kinematic)");
    });
    a.field("vehicle", vehicle, "the robot's dynamics");
    auto sensors = section([this](auto& s) {
      s.field("radar", modules.radar, "the FMCW scanning radar");
      s.field("lidar", modules.lidar, "the spinning multi-beam LiDAR (Ouster OS1-128)");
      s.field("gyro", modules.gyro, "the yaw gyro (the Ouster's IMU)");
      s.field("gps", modules.gps, "the RTK GPS (scoring only)");
    });
    a.field("sensors", sensors, "the simulated sensors");
    RTR_FIELD(a, calibration, "the sensors' mounts on the robot");
    RTR_FIELD(a, simulation, "the closed loop's clock, threads and latencies");
    RTR_FIELD(a, recording, "what the run directory or dataset records");
    RTR_FIELD(a, environment, "conditions that change between the teach and each repeat");
    a.field("autonomy", navigator, "the radar teach-and-repeat stack");
    RTR_FIELD(a, phases, "a teach, then repeat phases");
  }
  void validate() const;

  /// The first teach phase (validation guarantees there is one, first).
  const Phase& teach() const { return phases.front(); }
  bool hasRepeats() const;
  /// Total number of repeats over all repeat phases.
  int repeatCount() const;
};

/// Loads and validates a scenario file (throws ConfigError with file:line:column). `sets` are
/// KEY=VALUE overrides of any key (YamlReader::set) applied before reading (`rtr run --set`).
Scenario loadScenario(const std::filesystem::path& file, const std::vector<std::string>& sets = {});
/// Command-line overrides of a loaded scenario (`rtr run --seed --repeats`).
struct ScenarioOverrides {
  std::optional<std::uint64_t> seed;
  std::optional<int> repeats;  ///< Replaces the repeat phases by one of this count (driver kept).
};
void applyOverrides(Scenario& scenario, const ScenarioOverrides& overrides);

/// Every settable key of a scenario file (`rtr config keys`), with its default.
std::vector<ConfigKey> scenarioKeys();
/// The whole configuration the scenario runs with, defaults included, as a scenario file
/// (effective_config.yaml): loading it gives the same scenario (the world as an absolute path).
std::string effectiveConfigYaml(const Scenario& scenario);

}  // namespace rtr::sim
