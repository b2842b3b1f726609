// The scheduler of sim/simulator.hpp against a kinematic plant with exactly known motion and fake
// sensors: sampling times, frames, latencies, delivery order, and independence of the thread count.
#include "sim/simulator.hpp"

#include <gtest/gtest.h>

#include <numbers>

#include "autonomy/common/config_error.hpp"
#include "sim/kinematic_plant.hpp"
#include "tests/sim/fakes.hpp"

namespace rtr::sim {
namespace {

using test::ConstantCommand;
using test::FakeGps;
using test::FakeGyro;
using test::FakeRadar;
using test::RecordingConsumer;

class CollectingObserver : public SimObserver {
 public:
  void onRadar(const RadarScan& scan, const TruthSample& truth) override {
    scans.push_back(scan);
    truths.push_back(truth);
  }
  void onLidar(const LidarScan& scan, const TruthSample& truth) override {
    lidar_scans.push_back(scan);
    lidar_truths.push_back(truth);
  }
  void onGyro(const GyroSample& g, const Vec3&) override { gyro.push_back(g); }
  void onGps(const GpsFix& f, const Vec3& antenna) override {
    fixes.push_back(f);
    antennas.push_back(antenna);
  }
  void onTruth(const TruthSample& t) override { truth.push_back(t); }
  void onCommand(const VelocityCommand& c) override { commands.push_back(c); }
  std::vector<RadarScan> scans;
  std::vector<TruthSample> truths;
  std::vector<LidarScan> lidar_scans;
  std::vector<TruthSample> lidar_truths;
  std::vector<GyroSample> gyro;
  std::vector<GpsFix> fixes;
  std::vector<Vec3> antennas;
  std::vector<TruthSample> truth;
  std::vector<VelocityCommand> commands;
};

KinematicPlantConfig exactPlant() {
  KinematicPlantConfig c;
  c.speed_lag_s = 0.0;  // commands take effect at once: the motion is an exact arc
  c.yaw_rate_lag_s = 0.0;
  return c;
}

Time ceilToTick(Time t, Time dt) { return Time{(t.ns + dt.ns - 1) / dt.ns * dt.ns}; }

struct Rig {
  KinematicPlant plant{exactPlant(), SE3()};
  FakeGyro gyro;
  FakeGps gps;
  FakeRadar* radar0 = nullptr;
};

SimulatorParts makeParts(Rig& rig, int radars, const SE3& T_robot_gyro = SE3()) {
  SimulatorParts parts;
  parts.plant = &rig.plant;
  for (int i = 0; i < radars; ++i) parts.radars.push_back(std::make_unique<FakeRadar>());
  if (radars > 0) rig.radar0 = static_cast<FakeRadar*>(parts.radars.front().get());
  parts.gyro = &rig.gyro;
  parts.gps = &rig.gps;
  parts.T_robot_gyro = T_robot_gyro;
  parts.T_robot_gps = SE3(SO3(), Vec3(-0.25, 0.1, 1.45));
  return parts;
}

TEST(Simulator, SamplesEachSensorAtItsOwnTimeAndDeliversAfterItsLatency) {
  SimulatorConfig config;
  config.radar_workers = 0;
  config.latency.gyro_s = 0.003;  // not a multiple of the 2 ms step: delivered at the next tick
  config.latency.gps_s = 0.05;
  config.latency.radar_s = 0.01;
  Rig rig;
  Simulator sim(config, makeParts(rig, 1));
  RecordingConsumer consumer(sim.truth());
  CollectingObserver observer;
  ConstantCommand cmd(1.0, 0.2, Time::fromSeconds(3.0));
  sim.addConsumer(consumer);
  sim.addObserver(observer);
  sim.setCommandSource(cmd);
  const RunResult result = sim.run();
  EXPECT_EQ(result.status, RunStatus::kFinished);
  EXPECT_EQ(result.sim_time, Time::fromSeconds(3.0));

  // Gyro every 10 ms from t = 0; GPS every 100 ms; the true rate after the first command is 0.2.
  ASSERT_EQ(observer.gyro.size(), 301u);
  for (std::size_t k = 0; k < observer.gyro.size(); ++k) {
    EXPECT_EQ(observer.gyro[k].stamp, Time::fromMillis(10 * static_cast<std::int64_t>(k)));
    if (k > 0) {
      EXPECT_NEAR(observer.gyro[k].rate_radps.z(), 0.2, 1e-12);
    }
  }
  ASSERT_EQ(observer.fixes.size(), 31u);
  // 3 s = 12 scans of 250 ms; the 12th completes at 2.999375 s.
  ASSERT_EQ(observer.scans.size(), 12u);
  for (std::size_t i = 0; i < observer.scans.size(); ++i) {
    const RadarScan& s = observer.scans[i];
    EXPECT_EQ(s.azimuth_stamps.front(), Time::fromMillis(250 * static_cast<std::int64_t>(i)));
    EXPECT_EQ(s.azimuth_stamps.back() - s.azimuth_stamps.front(), Time::fromMicros(399 * 625));
  }

  const Time dt = rig.plant.physicsStep();
  const Time lat_g = Time::fromSeconds(0.003), lat_p = Time::fromSeconds(0.05),
             lat_r = Time::fromSeconds(0.01);
  Time last_due;
  for (const auto& e : consumer.entries) {
    const Time lat = e.stream == 'g' ? lat_g : e.stream == 'p' ? lat_p : lat_r;
    EXPECT_EQ(e.delivered, ceilToTick(e.stamp + lat, dt)) << e.stream << " at " << e.stamp.ns;
    EXPECT_GE(e.stamp + lat, last_due) << "deliveries out of time order";
    last_due = e.stamp + lat;
  }
  // Everything due by the end was delivered (the radar's by the blocking wait); the 12th scan is
  // due at 3.009375 s, after the end.
  EXPECT_EQ(consumer.scans.size(), 11u);
}

TEST(Simulator, RadarAzimuthsSeeThePoseAtTheirOwnTimestamp) {
  SimulatorConfig config;
  config.radar_workers = 0;
  Rig rig;
  Simulator sim(config, makeParts(rig, 1));
  ConstantCommand cmd(1.0, 0.3, Time::fromSeconds(1.0));
  sim.setCommandSource(cmd);
  CollectingObserver observer;
  sim.addObserver(observer);
  sim.run();
  ASSERT_EQ(observer.scans.size(), 4u);
  const auto& yaws = rig.radar0->yaws;
  ASSERT_EQ(yaws.size(), 4u * 400u);
  for (std::size_t i = 0; i < observer.scans.size(); ++i) {
    for (int k = 0; k < 400; ++k) {
      const double t = observer.scans[i].azimuth_stamps[k].seconds();
      EXPECT_NEAR(yaws[i * 400 + k], wrapAngle(0.3 * t), 1e-9);
    }
    // The truth handed to observers is the state at the scan stamp (the middle azimuth).
    EXPECT_EQ(observer.truths[i].stamp, observer.scans[i].stamp);
    EXPECT_NEAR(observer.truths[i].T_world_robot.yaw(),
                wrapAngle(0.3 * observer.scans[i].stamp.seconds()), 1e-9);
  }
}

// One run of a constant command with `workers` render threads, each radar taking `render_delay`
// of wall time per scan.
struct ThreadedRun {
  std::vector<RadarScan> scans;
  std::vector<VelocityCommand> commands;
  std::vector<RecordingConsumer::Entry> entries;
};
ThreadedRun runWithWorkers(int workers, Time duration,
                           std::chrono::milliseconds render_delay = std::chrono::milliseconds(0)) {
  SimulatorConfig config;
  config.radar_workers = workers;
  Rig rig;
  SimulatorParts parts = makeParts(rig, std::max(workers, 1));
  for (auto& r : parts.radars) static_cast<FakeRadar*>(r.get())->render_delay = render_delay;
  Simulator sim(config, std::move(parts));
  RecordingConsumer consumer(sim.truth());
  CollectingObserver observer;
  ConstantCommand cmd(0.8, -0.25, duration);
  sim.addConsumer(consumer);
  sim.addObserver(observer);
  sim.setCommandSource(cmd);
  sim.run();
  return {observer.scans, observer.commands, consumer.entries};
}

// The same messages in the same order. Inline rendering delivers each at the first tick at or
// after it is due; with render workers a scan still rendering (and what follows it) may come
// later, but never after the next control tick (100 ms), when the command source looks. Returns
// how many came later.
int expectSameDeliveries(const std::vector<RecordingConsumer::Entry>& inline_run,
                         const std::vector<RecordingConsumer::Entry>& threaded) {
  EXPECT_EQ(inline_run.size(), threaded.size());
  const Time control = Time::fromMillis(100);
  int held_back = 0;
  for (std::size_t i = 0; i < std::min(inline_run.size(), threaded.size()); ++i) {
    EXPECT_EQ(inline_run[i].stream, threaded[i].stream);
    EXPECT_EQ(inline_run[i].stamp, threaded[i].stamp);
    EXPECT_GE(threaded[i].delivered, inline_run[i].delivered) << i;
    EXPECT_LE(threaded[i].delivered, ceilToTick(inline_run[i].delivered, control)) << i;
    held_back += threaded[i].delivered > inline_run[i].delivered;
  }
  return held_back;
}

// A radar and a LiDAR together: each is its own scan stream with its own timing and latency;
// every LiDAR column sees the pose at its own time, and the deliveries of both streams and the
// gyro come in one time order, the same inline and with render workers.
std::vector<RecordingConsumer::Entry> runRadarAndLidar(int workers, CollectingObserver& observer,
                                                       std::vector<double>& lidar_yaws) {
  SimulatorConfig config;
  config.radar_workers = workers;
  config.lidar_workers = workers;
  config.latency.radar_s = 0.01;
  config.latency.lidar_s = 0.004;
  Rig rig;
  SimulatorParts parts = makeParts(rig, std::max(workers, 1));
  for (int i = 0; i < std::max(workers, 1); ++i)
    parts.lidars.push_back(std::make_unique<test::FakeLidar>());
  Simulator sim(config, std::move(parts));
  RecordingConsumer consumer(sim.truth());
  ConstantCommand cmd(1.0, 0.3, Time::fromSeconds(2.0));
  sim.addConsumer(consumer);
  sim.addObserver(observer);
  sim.setCommandSource(cmd);
  const RunResult result = sim.run();
  EXPECT_EQ(result.lidar_scans, static_cast<std::int64_t>(observer.lidar_scans.size()));
  for (const LidarScan& s : observer.lidar_scans) {
    for (const LidarPoint& p : s.points) lidar_yaws.push_back(p.xyz.x());
  }
  return consumer.entries;
}

TEST(Simulator, RadarAndLidarAreSeparateScanStreamsInOneDeliveryOrder) {
  CollectingObserver observer;
  std::vector<double> yaws;
  const auto entries = runRadarAndLidar(0, observer, yaws);
  // 64 columns of 1.562 ms: a 99.968 ms scan; 2 s hold 20 of them (the 20th ends at 1.998 s).
  ASSERT_EQ(observer.lidar_scans.size(), 20u);
  ASSERT_EQ(observer.scans.size(), 8u);
  for (std::size_t i = 0; i < observer.lidar_scans.size(); ++i) {
    const LidarScan& s = observer.lidar_scans[i];
    EXPECT_EQ(s.points.front().stamp, Time::fromMicros(99968 * static_cast<std::int64_t>(i)));
    EXPECT_EQ(observer.lidar_truths[i].stamp, s.stamp);
    for (const LidarPoint& p : s.points) {
      EXPECT_NEAR(p.xyz.x(), wrapAngle(0.3 * p.stamp.seconds()), 1e-9);
    }
  }
  int lidar_delivered = 0;
  Time last_due;
  for (const auto& e : entries) {
    const Time lat = Time::fromSeconds(e.stream == 'l'   ? 0.004
                                       : e.stream == 'r' ? 0.01
                                       : e.stream == 'g' ? 0.002
                                                         : 0.05);
    EXPECT_GE(e.stamp + lat, last_due) << "deliveries out of time order";
    last_due = e.stamp + lat;
    lidar_delivered += e.stream == 'l';
  }
  // The 20th scan is due at 2.002 s, after the end.
  EXPECT_EQ(lidar_delivered, 19);

  CollectingObserver threaded_observer;
  std::vector<double> threaded_yaws;
  const auto threaded = runRadarAndLidar(2, threaded_observer, threaded_yaws);
  expectSameDeliveries(entries, threaded);
  EXPECT_EQ(yaws, threaded_yaws);
}

TEST(Simulator, OutputDoesNotDependOnTheNumberOfRenderThreads) {
  const ThreadedRun a = runWithWorkers(0, Time::fromSeconds(4.0));
  const ThreadedRun b = runWithWorkers(2, Time::fromSeconds(4.0));
  ASSERT_EQ(a.scans.size(), 16u);
  ASSERT_EQ(a.scans.size(), b.scans.size());
  for (std::size_t i = 0; i < a.scans.size(); ++i) {
    EXPECT_EQ(a.scans[i].power, b.scans[i].power);
    EXPECT_EQ(a.scans[i].azimuth_stamps, b.scans[i].azimuth_stamps);
  }
  expectSameDeliveries(a.entries, b.entries);
}

// A radar slower than the physics: with render workers the scans are not ready when they are due,
// the physics runs on, and the consumer still gets every message in the same order, no later than
// the next control tick; the commands (which see the consumer's state) are the same.
TEST(Simulator, SlowRenderHoldsBackDeliveriesUntilTheNextControlTickAtTheLatest) {
  const auto slow = std::chrono::milliseconds(20);
  const ThreadedRun a = runWithWorkers(0, Time::fromSeconds(2.0), slow);
  const ThreadedRun b = runWithWorkers(2, Time::fromSeconds(2.0), slow);
  ASSERT_EQ(a.commands.size(), b.commands.size());
  for (std::size_t i = 0; i < a.commands.size(); ++i)
    EXPECT_EQ(a.commands[i].stamp, b.commands[i].stamp);
  const int held_back = expectSameDeliveries(a.entries, b.entries);
  // 20 ms of wall time per scan against microseconds of physics per step: the scans (and what
  // follows them) are held back; the inline run waits instead.
  EXPECT_GT(held_back, 0);
}

TEST(Simulator, GyroRatesAreRotatedIntoTheGyroFrame) {
  SimulatorConfig config;
  config.radar_workers = 0;
  Rig rig;
  // An upside-down gyro (rolled by pi): its z axis points down, so it reads -omega_z.
  Simulator sim(config,
                makeParts(rig, 0, SE3(SO3::fromRpy(std::numbers::pi, 0.0, 0.0), Vec3(0, 0, 1))));
  ConstantCommand cmd(1.0, 0.4, Time::fromSeconds(0.5));
  CollectingObserver observer;
  sim.addObserver(observer);
  sim.setCommandSource(cmd);
  sim.run();
  ASSERT_GT(observer.gyro.size(), 10u);
  EXPECT_NEAR(observer.gyro.back().rate_radps.z(), -0.4, 1e-12);
  EXPECT_NEAR(observer.gyro.back().rate_radps.x(), 0.0, 1e-12);
}

TEST(Simulator, GpsMeasuresTheAntennaNotTheRobotOrigin) {
  SimulatorConfig config;
  config.radar_workers = 0;
  Rig rig;
  Simulator sim(config, makeParts(rig, 0));
  ConstantCommand cmd(1.0, 0.5, Time::fromSeconds(2.0));
  CollectingObserver observer;
  sim.addObserver(observer);
  sim.setCommandSource(cmd);
  sim.run();
  ASSERT_EQ(observer.fixes.size(), 21u);
  // Exact arc: x = sin(w t) / w * v, y = (1 - cos(w t)) / w * v, yaw = w t.
  const GpsFix& f = observer.fixes.back();
  const double t = f.stamp.seconds(), w = 0.5;
  const SE3 T = SE3::fromXyYaw(std::sin(w * t) / w, (1.0 - std::cos(w * t)) / w, w * t);
  const Vec3 expected = T * Vec3(-0.25, 0.1, 1.45);
  EXPECT_NEAR((f.position_world - expected).norm(), 0.0, 1e-9);
}

/// A robot standing on a side slope: base_link rolled about its forward axis.
class RolledPlant : public Plant {
 public:
  explicit RolledPlant(double roll_rad) {
    state_.T_world_robot = SE3(SO3::fromRpy(roll_rad, 0.0, 0.0), Vec3(2.0, 3.0, 0.0));
  }
  void command(const VelocityCommand&) override {}
  void advanceTo(Time t) override { state_.stamp = t; }
  PlantState state() const override { return state_; }
  Time physicsStep() const override { return Time::fromMillis(2); }

 private:
  PlantState state_;
};

TEST(Simulator, GpsAntennaFollowsRollAndPitchWithoutTiltCorrection) {
  // The field evaluation compares raw antenna fixes: 1 deg of roll moves an antenna 1 m above
  // base_link about 1.7 cm sideways. The fix is the antenna under the full 6-DoF pose.
  for (const double roll_deg : {1.0, -3.0}) {
    const double roll = roll_deg * M_PI / 180.0;
    RolledPlant plant(roll);
    FakeGps gps;
    SimulatorParts parts;
    parts.plant = &plant;
    parts.gps = &gps;
    parts.T_robot_gps = SE3(SO3(), Vec3(0.0, 0.0, 1.0));
    SimulatorConfig config;
    config.radar_workers = 0;
    Simulator sim(config, std::move(parts));
    ConstantCommand cmd(0.0, 0.0, Time::fromSeconds(0.5));
    CollectingObserver observer;
    sim.addObserver(observer);
    sim.setCommandSource(cmd);
    sim.run();
    ASSERT_FALSE(observer.fixes.empty());
    const Vec3 p = observer.fixes.back().position_world;
    EXPECT_NEAR(p.y() - 3.0, -std::sin(roll), 1e-9);  // rolled right-side down: antenna to -y
    EXPECT_NEAR(p.z(), std::cos(roll), 1e-9);
    EXPECT_NEAR(std::abs(p.y() - 3.0), 0.0175 * std::abs(roll_deg), 0.0003);
  }
}

TEST(Simulator, CommandsReachThePlantAfterTheCommandLatency) {
  SimulatorConfig config;
  config.radar_workers = 0;
  config.latency.command_s = 0.1;
  Rig rig;
  Simulator sim(config, makeParts(rig, 0));
  ConstantCommand cmd(1.0, 0.0, Time::fromSeconds(1.0));
  CollectingObserver observer;
  sim.addObserver(observer);
  sim.setCommandSource(cmd);
  sim.run();
  // 100 Hz truth: still at rest at 0.1 s, then moving at 1 m/s.
  ASSERT_GT(observer.truth.size(), 50u);
  EXPECT_NEAR(observer.truth[10].T_world_robot.translation().x(), 0.0, 1e-12);
  EXPECT_NEAR(observer.truth[50].T_world_robot.translation().x(), 0.4, 1e-9);
}

TEST(Simulator, StopsWhenInterrupted) {
  SimulatorConfig config;
  config.radar_workers = 0;
  Rig rig;
  Simulator sim(config, makeParts(rig, 1));
  ConstantCommand cmd(1.0, 0.0, Time::fromSeconds(100.0));
  sim.setCommandSource(cmd);
  std::atomic<bool> stop{true};
  EXPECT_EQ(sim.run(&stop).status, RunStatus::kInterrupted);
}

TEST(Simulator, RejectsBadConfigNamingTheKey) {
  SimulatorConfig config;
  config.latency.gps_s = -0.1;
  try {
    config.validate();
    FAIL() << "no error";
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.key(), "latency.gps_s");
    EXPECT_EQ(e.message(), "must be in [0, 10] s, got -0.1");
  }
  // Periods so short that a run would never end, and a sim time beyond what rtr::Time holds.
  auto messageOf = [](const SimulatorConfig& c) {
    try {
      c.validate();
    } catch (const ConfigError& e) {
      return std::string(e.what());
    }
    return std::string("(no error)");
  };
  config = {};
  config.control_period_s = 1e-300;
  EXPECT_EQ(messageOf(config), "control_period_s: must be in [0.0001, 3600] s, got 1e-300");
  config = {};
  config.max_sim_time_s = 1e300;
  EXPECT_EQ(messageOf(config), "max_sim_time_s: must be in (0, 1e6] s, got 1e+300");
  config = {};
  config.radar_nice = 20;
  EXPECT_EQ(messageOf(config), "radar_nice: must be in [0, 19], got 20");
  config.radar_nice = -1;
  EXPECT_EQ(messageOf(config), "radar_nice: must be in [0, 19], got -1");
  config = {};
  config.lidar_nice = 20;
  EXPECT_EQ(messageOf(config), "lidar_nice: must be in [0, 19], got 20");
}

}  // namespace
}  // namespace rtr::sim
