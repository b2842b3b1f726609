#pragma once
// Simulator: the clock and scheduler of one run (docs/architecture.md §3), in integer nanoseconds.
//
// Every physics step (the plant's step, 2 ms for the Warthog) the plant advances and its state is
// appended to the truth history. Sensor events are scheduled at exact times and handled at the first
// physics tick at or after them, reading the truth interpolated at their own time:
//   - radar scan i covers [i * scanPeriod, i * scanPeriod + (N - 1) * azimuthPeriod]; it is handed
//     to the render pool once its last azimuth's time has passed (the radar model casts each azimuth
//     at its own timestamp from the truth window); LiDAR scans likewise, column by column, in a
//     render pool of their own (the two are independent scan streams);
//   - gyro samples every gyro period: the true body rate rotated into the gyro frame;
//   - GPS fixes every GPS period at the antenna position T_world_robot * r_robot_gps;
//   - the command source is asked for a command every control period; the command reaches the
//     plant after the command latency.
// Messages reach the SensorConsumers at (production time + latency) of their stream, where the
// production time of a radar scan is its last azimuth's time (a scan is published when complete) and
// of a gyro sample or GPS fix its stamp; ties go in production order (the radar's scans before the
// LiDAR's at the same tick). Deliveries happen at the first
// tick at or after their time, in that order, except that a scan still being rendered by a worker
// (and every message after it) may be held back while the physics runs on, at the latest until the
// next control tick: the command source, the only one who sees the consumers' state, is asked
// after every message due by then, so the consumers see the same calls in the same order and a
// run is deterministic whatever the thread count.
// SimObservers see every message as soon as it exists (radar scans in scan order).
#include <atomic>
#include <functional>
#include <memory>
#include <vector>

#include "sim/plant.hpp"
#include "sim/render_pool.hpp"
#include "sim/sensor_interfaces.hpp"

namespace rtr::sim {

/// Per-stream latency between a message's production and its delivery to the consumers (s).
struct LatencyConfig {
  double radar_s = 0.010;    ///< Driver and network time after the last azimuth (Navtech over Ethernet).
  /// Driver time after the last column: the Ouster streams UDP packets of 16 columns as it
  /// measures them and the driver publishes the scan once its last packet is in (a few ms).
  double lidar_s = 0.010;
  double gyro_s = 0.002;     ///< Serial IMU driver.
  double gps_s = 0.050;      ///< NMEA/RTK solution output delay of a typical receiver.
  /// The stack's compute between the control tick and the published command (0: the MPC's
  /// solve is not charged). The drive chain's own delay after it is the vehicle's
  /// (vehicle.warthog.drive_latency_s).
  double command_s = 0.0;

  template <class Archive>
  void serialize(Archive& a) {
    RTR_FIELD(a, radar_s,
              "radar delay after the last azimuth: driver and network (Navtech on Ethernet)");
    RTR_FIELD(a, lidar_s, "LiDAR delay after the last column: the driver assembling its packets");
    RTR_FIELD(a, gyro_s, "gyro delivery delay of the serial IMU driver");
    RTR_FIELD(a, gps_s, "GPS delivery delay: NMEA/RTK solution output of a typical receiver");
    RTR_FIELD(a, command_s,
              "command delay: the stack's compute (the drive chain's is vehicle.warthog's)");
  }
  void validate() const;
};

struct SimulatorConfig {
  double control_period_s = 0.1;   ///< docs/architecture.md §3: commands every 100 ms.
  double gyro_period_s = 0.01;     ///< docs/architecture.md §3: 100 Hz gyro (GyroConfig::rate_hz).
  double gps_period_s = 0.1;       ///< docs/architecture.md §3: 10 Hz GPS.
  double truth_period_s = 0.01;    ///< Ground-truth recording rate for observers (100 Hz).
  double max_sim_time_s = 7200.0;  ///< Safety stop: a run never simulates longer than this.
  double progress_period_s = 5.0;  ///< Sim time between progress callbacks.
  /// Worker threads rendering radar scans (0 = render on the simulation thread). Output is the
  /// same for any count when the radar model derives its noise from (seed, scan index).
  /// One worker whose radar model casts each scan on its own 2 threads (RadarConfig::threads)
  /// beats two workers of one thread each in the closed loop on 2 cores: the scan due at the next
  /// control tick catches up with the physics twice as fast (docs/performance.md §1).
  int radar_workers = 1;
  /// radar_workers when `rtr dataset` records the teach: without a stack to run, the simulation
  /// thread only steps the physics, and two scans rendered at once on one thread each beat one
  /// worker of two threads.
  int dataset_radar_workers = 2;
  /// Worker threads rendering LiDAR scans (0 = on the simulation thread); like radar_workers,
  /// the output does not depend on it.
  int lidar_workers = 1;
  /// Nice level of the radar's threads (its render workers and the model's own workers;
  /// sensors::lowerThreadPriority()), 0 = the default priority. The radar's ray casting has slack
  /// until its scan is due, while the physics, the commands and the Navigator's scan job are on
  /// the critical path: at 19 the radar takes whatever core they leave free. Results do not
  /// depend on it. Short CI repeat on 2 cores, 10 alternating pairs: median real-time factor
  /// 11.6x at 0, 13.0x at 19 (identical metrics.json).
  int radar_nice = 19;
  /// Nice level of the LiDAR's threads (its render workers and the model's own workers). The
  /// LiDAR scan costs four times the radar's and the simulation thread waits for it at the
  /// control tick after next: it has no slack, and at 19 a render thread that loses its core to
  /// the Navigator's scan job holds up the whole scan (docs/performance.md §2.1).
  int lidar_nice = 0;
  LatencyConfig latency;

  template <class Archive>
  void serialize(Archive& a) {
    RTR_FIELD(a, control_period_s, "period of the control ticks at which commands are computed");
    RTR_DERIVED(a, gyro_period_s, "1 / sensors.gyro.rate_hz");
    RTR_DERIVED(a, gps_period_s, "1 / sensors.gps.rate_hz");
    RTR_FIELD(a, truth_period_s, "period at which ground truth is recorded for observers");
    RTR_FIELD(a, max_sim_time_s, "safety stop: a run never simulates longer than this");
    RTR_FIELD(a, progress_period_s, "sim time between progress callbacks");
    RTR_FIELD(a, radar_workers,
              "threads rendering radar scans (0: on the simulation thread); results do not vary");
    RTR_FIELD(a, dataset_radar_workers, "radar_workers used while `rtr dataset` records the teach");
    RTR_FIELD(a, lidar_workers,
              "threads rendering LiDAR scans (0: on the simulation thread); results do not vary");
    RTR_FIELD(a, radar_nice,
              "nice level of the radar's threads (0: default priority); results do not vary");
    RTR_FIELD(a, lidar_nice,
              "nice level of the LiDAR's threads (0: default priority); results do not vary");
    RTR_FIELD(a, latency, "delivery delay of each message stream to the stack");
  }
  void validate() const;
};

/// What the simulator drives. Null sensors are simply not simulated.
struct SimulatorParts {
  Plant* plant = nullptr;
  /// One radar per render worker (or one when radar_workers is 0); empty: no radar.
  std::vector<std::unique_ptr<RadarSensor>> radars;
  /// One LiDAR per LiDAR render worker (or one when lidar_workers is 0); empty: no LiDAR.
  std::vector<std::unique_ptr<LidarSensor>> lidars;
  GyroSensor* gyro = nullptr;
  GpsSensor* gps = nullptr;
  SE3 T_robot_gyro;
  SE3 T_robot_gps;
};

struct Progress {
  Time sim_time;
  double distance_m = 0.0;
  std::int64_t scans = 0;
};

enum class RunStatus { kFinished, kTimeLimit, kInterrupted };

struct RunResult {
  RunStatus status = RunStatus::kFinished;
  Time sim_time;             ///< Time of the last physics tick.
  double distance_m = 0.0;   ///< Path length driven (3-D, from the truth at every physics step).
  std::int64_t scans = 0;  ///< Radar scans.
  std::int64_t lidar_scans = 0;
  std::int64_t gyro_samples = 0;
  std::int64_t gps_fixes = 0;
  std::int64_t commands = 0;
  PlantState final_state;
  /// CPU time of the simulation thread in the vehicle's physics steps (s; timing only): one step
  /// in 16 is timed and the sum scaled by 16.
  double physics_cpu_s = 0.0;
  /// Wall time the simulation thread waited for radar scans still rendering when their
  /// delivery was due before a control tick (s; timing only, varies run to run).
  double render_wait_s = 0.0;
};

class Simulator {
 public:
  Simulator(const SimulatorConfig& config, SimulatorParts parts);
  ~Simulator();

  void addConsumer(SensorConsumer& consumer) { consumers_.push_back(&consumer); }
  void addObserver(SimObserver& observer) { observers_.push_back(&observer); }
  void setCommandSource(CommandSource& source) { source_ = &source; }
  /// Runs on a render worker after each scan (see RenderPool::AfterRender).
  void setAfterRender(RenderPool::AfterRender after) { after_render_ = std::move(after); }
  void setProgressCallback(std::function<void(const Progress&)> cb) { progress_ = std::move(cb); }

  /// The truth so far (the last few seconds are kept); the scripted pilot reads it.
  const TruthHistory& truth() const { return truth_; }

  /// Runs until the command source is done, the time limit, or `*stop` becomes true.
  RunResult run(const std::atomic<bool>* stop = nullptr);

 private:
  struct Impl;
  class Loop;  // one run()
  std::unique_ptr<Impl> impl_;
  SimulatorConfig config_;
  SimulatorParts parts_;
  TruthHistory truth_;
  std::vector<SensorConsumer*> consumers_;
  std::vector<SimObserver*> observers_;
  CommandSource* source_ = nullptr;
  RenderPool::AfterRender after_render_;
  std::function<void(const Progress&)> progress_;
};

}  // namespace rtr::sim
