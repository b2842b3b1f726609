#include "sim/scenario.hpp"

#include <cmath>
#include <numbers>

#include "autonomy/common/config_error.hpp"
#include "sim/autonomy_config.hpp"
#include "sim/file_status.hpp"

namespace rtr::sim {
namespace {

constexpr double kDegToRad = std::numbers::pi / 180.0;

void readPilot(const YamlReader& r, PilotConfig& c) {
  r.read("speed_mps", c.speed_mps);
  r.read("min_speed_mps", c.min_speed_mps);
  r.read("max_yaw_rate_radps", c.max_yaw_rate_radps);
  r.read("accel_mps2", c.accel_mps2);
  r.read("lookahead_m", c.lookahead_m);
  r.read("curvature_preview_m", c.curvature_preview_m);
  r.read("lateral_offset_m", c.lateral_offset_m);
  r.read("offset_follows_clearance", c.offset_follows_clearance);
  r.read("offset_clearance_margin_m", c.offset_clearance_margin_m);
  r.read("offset_clearance_back_m", c.offset_clearance_back_m);
  r.read("offset_clearance_ahead_m", c.offset_clearance_ahead_m);
  r.read("wander_m", c.wander_m);
  r.read("wander_time_s", c.wander_time_s);
  r.read("distance_m", c.distance_m);
  r.read("stall_time_s", c.stall_time_s);
  r.validate(c);
}

Eigen::Vector2d readXy(const YamlReader& r, const char* key) {
  const auto v = r.require<std::vector<double>>(key);
  if (v.size() != 2) r.fail(key, "expected 2 numbers [x, y] (m), got " + std::to_string(v.size()));
  return {v[0], v[1]};
}

std::vector<TimeWindow> readWindows(const YamlReader& r, const char* key) {
  std::vector<TimeWindow> out;
  for (const auto& w : r.children(key)) {
    TimeWindow tw;
    tw.start_s = w.require<double>("start_s", Range<double>::between(0.0, 1e6));
    tw.duration_s = w.require<double>("duration_s", Range<double>::greaterThan(0.0));
    out.push_back(tw);
  }
  return out;
}

void readFaults(const YamlReader& r, FaultConfig& c) {
  r.read("radar_drop_probability", c.radar_drop_probability, Range<double>::between(0.0, 1.0));
  c.radar_outages = readWindows(r, "radar_outages");
  r.read("radar_corrupt_probability", c.radar_corrupt_probability, Range<double>::between(0.0, 1.0));
  c.gyro_outages = readWindows(r, "gyro_outages");
  if (auto b = r.optionalChild("gyro_bias_step")) {
    c.gyro_bias_step.at_s = b->require<double>("at_s", Range<double>::between(0.0, 1e6));
    c.gyro_bias_step.bias_radps = b->require<double>("bias_radps", Range<double>::between(-1.0, 1.0));
  }
  c.gps_outages = readWindows(r, "gps_outages");
  r.read("nan_commands_at_s", c.nan_commands_at_s);
  for (const auto& f : r.children("friction_patches")) {
    worlds::FrictionPatch p;
    p.name = "fault/friction_" + std::to_string(c.friction_patches.size());
    p.center = readXy(f, "center");
    p.radius_m = f.require<double>("radius_m", Range<double>::greaterThan(0.0));
    p.friction = f.require<double>("friction", Range<double>::between(0.0, 2.0));
    f.validate(p);
    c.friction_patches.push_back(p);
  }
  for (const auto& o : r.children("obstacles")) {
    worlds::BoxObstacle b;
    b.name = "fault/obstacle_" + std::to_string(c.obstacles.size());
    b.center = readXy(o, "center");
    std::vector<double> size{b.size_m.x(), b.size_m.y(), b.size_m.z()};
    o.read("size_m", size);
    if (size.size() != 3) o.fail("size_m", "expected 3 numbers [length, width, height] (m)");
    b.size_m = Vec3(size[0], size[1], size[2]);
    double yaw_deg = 0.0;
    o.read("yaw_deg", yaw_deg, Range<double>::between(-360.0, 360.0));
    b.yaw_rad = yaw_deg * kDegToRad;
    o.read("material", b.material);
    o.validate(b);
    c.obstacles.push_back(b);
  }
  for (const auto& m : r.children("moved_objects")) {
    MovedObjects mo;
    mo.center = readXy(m, "center");
    mo.radius_m = m.require<double>("radius_m", Range<double>::greaterThan(0.0));
    mo.shift_m = readXy(m, "shift_m");
    double yaw_deg = 0.0;
    m.read("yaw_deg", yaw_deg, Range<double>::between(-360.0, 360.0));
    mo.yaw_rad = yaw_deg * kDegToRad;
    c.moved_objects.push_back(mo);
  }
  r.validate(c);
}

Phase readPhase(const YamlReader& r) {
  Phase phase;
  phase.location = r.where();
  const std::string kind = r.require<std::string>("kind");
  if (kind == "teach") {
    phase.kind = PhaseKind::kTeach;
    const auto pilot = r.optionalChild("pilot");
    const auto commands = r.children("commands");
    if (pilot && !commands.empty()) r.fail("commands", "give either pilot or commands, not both");
    if (pilot) readPilot(*pilot, phase.pilot);
    for (const auto& c : commands) {
      CommandSegment seg;
      seg.duration_s = c.require<double>("duration_s", Range<double>::greaterThan(0.0));
      c.read("v_mps", seg.v_mps, Range<double>::between(-5.0, 5.0));
      c.read("w_radps", seg.w_radps, Range<double>::between(-4.0, 4.0));
      phase.commands.push_back(seg);
    }
  } else if (kind == "repeat") {
    phase.kind = PhaseKind::kRepeat;
    r.read("count", phase.repeat_count, Range<int>::between(1, 100));
    std::string driver = "navigator";
    r.read("driver", driver);
    if (driver == "navigator") {
      phase.driver = RepeatDriver::kNavigator;
    } else if (driver == "pilot") {
      phase.driver = RepeatDriver::kPilot;
    } else {
      r.fail("driver", "expected navigator or pilot, got \"" + driver + "\"");
    }
    if (auto pilot = r.optionalChild("pilot")) readPilot(*pilot, phase.pilot);
    if (auto off = r.optionalChild("start_offset")) {
      double x = 0.0, y = 0.0, yaw_deg = 0.0;
      off->read("x_m", x, Range<double>::between(-20.0, 20.0));
      off->read("y_m", y, Range<double>::between(-20.0, 20.0));
      off->read("yaw_deg", yaw_deg, Range<double>::between(-180.0, 180.0));
      phase.start_offset = SE2(x, y, yaw_deg * kDegToRad);
    }
    r.read("intervention_distance_m", phase.intervention_distance_m,
           Range<double>::between(0.5, 100.0));
    r.read("max_interventions", phase.max_interventions, Range<int>::between(0, 1000));
    if (auto f = r.optionalChild("faults")) readFaults(*f, phase.faults);
    r.read("label", phase.label);
  } else {
    r.fail("kind", "expected teach or repeat, got \"" + kind + "\"");
  }
  return phase;
}

void readSimulation(const YamlReader& r, SimulatorConfig& c, bool& radar_workers_set) {
  r.read("control_period_s", c.control_period_s);
  r.read("max_sim_time_s", c.max_sim_time_s);
  radar_workers_set = r.read("radar_workers", c.radar_workers);
  r.read("radar_nice", c.radar_nice);
  if (auto lat = r.optionalChild("latency")) {
    lat->read("radar_s", c.latency.radar_s);
    lat->read("gyro_s", c.latency.gyro_s);
    lat->read("gps_s", c.latency.gps_s);
    lat->read("command_s", c.latency.command_s);
  }
  r.validate(c);
}

void readEnvironment(const YamlReader& r, EnvironmentConfig& c) {
  std::vector<double> lean;
  if (r.read("grass_lean_deg", lean)) {
    if (lean.size() != 2) r.fail("grass_lean_deg", "expected [min, max] in degrees");
    c.grass_lean_deg = {lean[0], lean[1]};
  }
  r.read("grass_lean_jitter_deg", c.grass_lean_jitter_deg);
  r.validate(c);
}

void readRecording(const YamlReader& r, RecordingConfig& c) {
  r.read("radar", c.radar);
  r.read("points", c.points);
  r.read("truth_rate_hz", c.truth_rate_hz);
  long long origin = c.time_origin_us;
  r.read("time_origin_us", origin);
  c.time_origin_us = origin;
  r.validate(c);
}

}  // namespace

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

SE3 readPose(const YamlReader& r) {
  std::vector<double> xyz{0.0, 0.0, 0.0}, rpy{0.0, 0.0, 0.0};
  r.read("xyz", xyz);
  r.read("rpy_deg", rpy);
  if (xyz.size() != 3) r.fail("xyz", "expected 3 numbers [x, y, z] (m), got " + std::to_string(xyz.size()));
  if (rpy.size() != 3) {
    r.fail("rpy_deg", "expected 3 numbers [roll, pitch, yaw] (deg), got " + std::to_string(rpy.size()));
  }
  return SE3(SO3::fromRpy(rpy[0] * kDegToRad, rpy[1] * kDegToRad, rpy[2] * kDegToRad),
             Vec3(xyz[0], xyz[1], xyz[2]));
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
  root.read("name", sc.name);

  const auto world = root.require<std::string>("world");
  std::filesystem::path world_path(world);
  if (world_path.is_relative()) world_path = file.parent_path() / world_path;
  world_path = world_path.lexically_normal();
  std::error_code ec;
  if (!std::filesystem::is_regular_file(world_path, ec)) {
    root.fail("world", "world file not found: " + world_path.string() + notFoundReason(ec));
  }
  sc.world_file = std::filesystem::absolute(world_path);

  unsigned long long seed = 0;
  root.read("seed", seed);
  sc.seed = seed;

  // Mounting of the gyro (the radar's and the GPS antenna's are in their own configs).
  sc.T_robot_gyro = SE3(SO3(), Vec3(0.0, 0.0, 0.9));
  if (auto vehicle = root.optionalChild("vehicle")) {
    std::string model = "warthog";
    vehicle->read("model", model);
    if (model == "warthog") {
      sc.vehicle_model = VehicleModel::kWarthog;
      readWarthogConfig(*vehicle, sc.modules);
    } else if (model == "kinematic") {
      sc.vehicle_model = VehicleModel::kKinematic;
      vehicle->read("speed_lag_s", sc.kinematic.speed_lag_s);
      vehicle->read("yaw_rate_lag_s", sc.kinematic.yaw_rate_lag_s);
      vehicle->validate(sc.kinematic);
    } else {
      vehicle->fail("model", "expected warthog or kinematic, got \"" + model + "\"");
    }
  }
  if (auto sensors = root.optionalChild("sensors")) {
    if (auto p = sensors->optionalChild("T_robot_gyro")) sc.T_robot_gyro = readPose(*p);
    readSensorConfigs(*sensors, sc.modules);
  }
  sc.T_robot_gps = antennaMount(sc.modules);
  if (auto sim = root.optionalChild("simulation")) readSimulation(*sim, sc.simulation, sc.radar_workers_set);
  sc.simulation.gyro_period_s = gyroPeriod(sc.modules);
  sc.simulation.gps_period_s = gpsPeriod(sc.modules);
  if (auto rec = root.optionalChild("recording")) readRecording(*rec, sc.recording);
  if (auto env = root.optionalChild("environment")) readEnvironment(*env, sc.environment);
  // The stack gets the robot's calibration: the mounts the simulated sensors use.
  sc.navigator.odometry.T_robot_radar = sc.modules.radar.T_robot_radar;
  sc.navigator.odometry.C_robot_gyro = sc.T_robot_gyro.rotation();
  sc.navigator.map_name = sc.name;
  if (auto autonomy = root.optionalChild("autonomy")) readAutonomyConfig(*autonomy, sc.navigator);

  if (!root.has("phases")) root.fail("phases", "required key is missing");
  for (const auto& p : root.children("phases")) sc.phases.push_back(readPhase(p));
  if (sc.phases.empty()) root.fail("phases", "expected at least one phase (a teach)");
  if (sc.phases.front().kind != PhaseKind::kTeach) {
    throw ConfigError("phases[0].kind", "the first phase must be a teach", sc.phases.front().location);
  }
  for (std::size_t i = 1; i < sc.phases.size(); ++i) {
    if (sc.phases[i].kind == PhaseKind::kTeach) {
      throw ConfigError("phases[" + std::to_string(i) + "].kind", "only one teach phase is supported",
                        sc.phases[i].location);
    }
  }
  root.finish();
  return sc;
}

}  // namespace rtr::sim
