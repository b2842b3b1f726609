#pragma once
// Fault injection for a repeat phase (`faults:` in a repeat phase of a scenario). Each fault is
// applied between the simulator and the autonomy (or the drive), never inside either, so what the
// stack sees is exactly what a robot with that fault would give it:
//   radar_drop_probability   each scan is lost with this probability (seeded), e.g. 0.2;
//   radar_outages            [{start_s, duration_s}]: every scan delivered inside is lost (bursts);
//   radar_corrupt_probability a delivered scan has its power bytes replaced by random bytes;
//   gyro_outages             [{start_s, duration_s}]: no gyro samples reach the stack;
//   gyro_bias_step           {at_s, bias_radps}: a constant added to the z rate from at_s on;
//   gps_outages              [{start_s, duration_s}]: the RTK receiver has no fix (scoring only);
//   nan_commands_at_s        [t, ...]: the command sent to the drive at the first control tick at or
//                            after t is NaN (the low-level controller must reject it).
// Times are seconds since the start of the repeat. World faults change the world the repeat is
// simulated in (worlds/world_edits.hpp; both the radar and the vehicle see the change):
//   friction_patches         [{center: [x, y], radius_m, friction}]: low-friction ground;
//   obstacles                [{center: [x, y], size_m: [l, w, h], yaw_deg, material}]: new boxes;
//   moved_objects            [{center: [x, y], radius_m, shift_m: [dx, dy], yaw_deg}]: the objects
//                            whose footprint centre lies in the disc are moved after the teach.
#include <cstdint>
#include <vector>

#include "autonomy/common/random.hpp"
#include "sim/sensor_interfaces.hpp"
#include "worlds/world_edits.hpp"

namespace rtr::sim {

struct TimeWindow {
  double start_s = 0.0;
  double duration_s = 0.0;
  bool contains(double t_s) const { return t_s >= start_s && t_s < start_s + duration_s; }
};

struct GyroBiasStep {
  double at_s = -1.0;        ///< < 0: no step.
  double bias_radps = 0.0;
};

struct MovedObjects {
  Eigen::Vector2d center = Eigen::Vector2d::Zero();  ///< m, world frame.
  double radius_m = 1.0;
  Eigen::Vector2d shift_m = Eigen::Vector2d::Zero();
  double yaw_rad = 0.0;
};

struct FaultConfig {
  double radar_drop_probability = 0.0;
  std::vector<TimeWindow> radar_outages;
  double radar_corrupt_probability = 0.0;
  std::vector<TimeWindow> gyro_outages;
  GyroBiasStep gyro_bias_step;
  std::vector<TimeWindow> gps_outages;
  std::vector<double> nan_commands_at_s;
  std::vector<worlds::FrictionPatch> friction_patches;
  std::vector<worlds::BoxObstacle> obstacles;
  std::vector<MovedObjects> moved_objects;
  bool changesWorld() const;
  bool any() const;
  void validate() const;
};

/// The world of a repeat with the faults' edits applied; returns the number of edits made (a moved
/// object that matches nothing throws ConfigError naming it: the scenario is wrong).
int applyWorldFaults(const FaultConfig& config, worlds::WorldDescription& world);

/// Counts of what was injected (recorded in metrics.json).
struct FaultCounts {
  int radar_dropped = 0;
  int radar_corrupted = 0;
  int gyro_dropped = 0;
  int gyro_biased = 0;
  int gps_blocked = 0;
  int nan_commands = 0;
};

/// Sits between the simulator and the stack's consumer; applies the radar and gyro faults.
class FaultyConsumer : public SensorConsumer {
 public:
  FaultyConsumer(const FaultConfig& config, SensorConsumer& inner, std::uint64_t seed);
  void onRadar(const RadarScan& scan) override;
  void onGyro(const GyroSample& sample) override;
  void onGps(const GpsFix& fix) override { inner_.onGps(fix); }
  const FaultCounts& counts() const { return counts_; }

 private:
  FaultConfig config_;
  SensorConsumer& inner_;
  Rng rng_;
  FaultCounts counts_;
};

/// Wraps the GPS model: no RTK fix inside the outage windows.
class FaultyGps : public GpsSensor {
 public:
  FaultyGps(const FaultConfig& config, GpsSensor& inner) : config_(config), inner_(inner) {}
  GpsFix fix(Time t, const Vec3& antenna_world) override;
  int blocked() const { return blocked_; }

 private:
  FaultConfig config_;
  GpsSensor& inner_;
  int blocked_ = 0;
};

/// Wraps the driver: replaces the command at the configured times by NaN.
class FaultyCommands : public CommandSource {
 public:
  FaultyCommands(const FaultConfig& config, CommandSource& inner);
  VelocityCommand command(Time t) override;
  bool done() const override { return inner_.done(); }
  int injected() const { return injected_; }

 private:
  std::vector<double> pending_s_;
  CommandSource& inner_;
  int injected_ = 0;
};

}  // namespace rtr::sim
