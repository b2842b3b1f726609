// Scenario files: what they resolve to, and the exact messages for bad input.
#include "sim/scenario.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <fstream>
#include <numbers>

#include "sim/sensor_suite.hpp"
#include "sim/teach_dataset.hpp"

namespace rtr::sim {
namespace {
namespace fs = std::filesystem;

class ScenarioFiles : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("rtr_scenario_test_" + std::to_string(::getpid()));
    fs::create_directories(dir_);
    std::ofstream(dir_ / "world.yaml") << "# a world file (content read by sim::loadWorldFile)\n";
  }
  void TearDown() override { fs::remove_all(dir_); }
  fs::path write(const std::string& name, const std::string& text) {
    std::ofstream(dir_ / name) << text;
    return dir_ / name;
  }
  std::string errorOf(const fs::path& file) {
    try {
      loadScenario(file);
    } catch (const ConfigError& e) {
      return e.what();
    }
    return "no error";
  }
  fs::path dir_;
};

TEST_F(ScenarioFiles, ResolvesAMinimalTeach) {
  const fs::path f = write("ok.yaml",
                           "world: world.yaml\n"
                           "seed: 42\n"
                           "vehicle: {model: kinematic}\n"
                           "simulation: {latency: {radar_s: 0.02}}\n"
                           "phases:\n"
                           "  - kind: teach\n"
                           "    pilot: {speed_mps: 0.8, lateral_offset_m: -0.3, distance_m: 25}\n"
                           "  - kind: repeat\n"
                           "    count: 2\n");
  const Scenario s = loadScenario(f);
  EXPECT_EQ(s.name, "ok");
  EXPECT_EQ(s.world_file, fs::absolute(dir_ / "world.yaml"));
  EXPECT_EQ(s.seed, 42u);
  EXPECT_EQ(s.vehicle_model, VehicleModel::kKinematic);
  EXPECT_DOUBLE_EQ(s.simulation.latency.radar_s, 0.02);
  ASSERT_EQ(s.phases.size(), 2u);
  EXPECT_DOUBLE_EQ(s.teach().pilot.speed_mps, 0.8);
  EXPECT_DOUBLE_EQ(s.teach().pilot.lateral_offset_m, -0.3);
  EXPECT_DOUBLE_EQ(s.teach().pilot.distance_m, 25.0);
  EXPECT_TRUE(s.hasRepeats());
  EXPECT_EQ(s.phases[1].repeat_count, 2);
  EXPECT_EQ(s.simulation.radar_workers, SimulatorConfig{}.radar_workers);
  EXPECT_EQ(radarWorkers(s), 2);  // a dataset recording has its own setting
}

TEST_F(ScenarioFiles, DatasetRadarWorkersAreASettingOfTheirOwn) {
  const fs::path f = write("workers.yaml",
                           "world: world.yaml\n"
                           "simulation: {radar_workers: 3, dataset_radar_workers: 1}\n"
                           "phases:\n"
                           "  - kind: teach\n"
                           "    pilot: {distance_m: 5}\n");
  const Scenario s = loadScenario(f);
  EXPECT_EQ(s.simulation.radar_workers, 3);
  EXPECT_EQ(radarWorkers(s), 1);
}

TEST_F(ScenarioFiles, ReadsScriptedCommandsAndPoses) {
  const fs::path f = write("cmd.yaml",
                           "world: world.yaml\n"
                           "calibration:\n"
                           "  T_robot_gyro: {xyz_m: [0.1, 0.2, 1.5], rpy_deg: [0, 0, 90]}\n"
                           "phases:\n"
                           "  - kind: teach\n"
                           "    commands:\n"
                           "      - {duration_s: 2, v_mps: 1.0}\n"
                           "      - {duration_s: 1.5, v_mps: 0.5, w_radps: 0.2}\n");
  const Scenario s = loadScenario(f);
  ASSERT_EQ(s.teach().commands.size(), 2u);
  EXPECT_DOUBLE_EQ(s.teach().commands[1].w_radps, 0.2);
  EXPECT_NEAR(s.T_robot_gyro.translation().y(), 0.2, 1e-12);
  EXPECT_NEAR(s.T_robot_gyro.yaw(), std::numbers::pi / 2, 1e-12);
}

TEST_F(ScenarioFiles, UnknownKeyIsReportedWithItsLocation) {
  const fs::path f = write("unknown.yaml",
                           "world: world.yaml\n"
                           "phases:\n"
                           "  - kind: teach\n"
                           "    pilot:\n"
                           "      speed_mps: 1.0\n"
                           "      sped_mps: 2.0\n");
  EXPECT_EQ(errorOf(f), f.string() +
                            ":6:7: phases[0].pilot.sped_mps: unknown key (known here: accel_mps2, "
                            "curvature_preview_m, distance_m, lateral_offset_m, lookahead_m, "
                            "max_yaw_rate_radps, min_speed_mps, offset_clearance_ahead_m, offset_clearance_back_m, "
                            "offset_clearance_margin_m, offset_follows_clearance, speed_mps, stall_time_s, wander_m, "
                            "wander_time_s)");
}

TEST_F(ScenarioFiles, MissingWorldFileIsReported) {
  const fs::path f = write("noworld.yaml", "seed: 1\nworld: worlds/nope.yaml\nphases: [{kind: teach}]\n");
  EXPECT_EQ(errorOf(f), f.string() + ":2:1: world: world file not found: " +
                            (dir_ / "worlds/nope.yaml").string());
}

// A world name the file system refuses (a component over 255 bytes) is a missing world file, not
// an escaped std::filesystem::filesystem_error.
TEST_F(ScenarioFiles, WorldNameTooLongForTheFileSystemIsReported) {
  const std::string name(300, 'w');
  const fs::path f =
      write("longname.yaml", "seed: 1\nworld: " + name + ".yaml\nphases: [{kind: teach}]\n");
  EXPECT_EQ(errorOf(f), f.string() + ":2:1: world: world file not found: " +
                            (dir_ / (name + ".yaml")).string() + " (File name too long)");
}

// Found by fuzz_scenario (tests/data/fuzz_regressions/fuzz_scenario/): the same, in a mangled file.
TEST_F(ScenarioFiles, FuzzRegressionWorldNameTooLong) {
  const fs::path src = fs::path(RTR_SOURCE_DIR) /
                       "tests/data/fuzz_regressions/fuzz_scenario/world_name_too_long.yaml";
  const fs::path f = dir_ / "a" / "b" / "c" / "scenario.yaml";
  fs::create_directories(f.parent_path());
  fs::copy_file(src, f);
  const std::string e = errorOf(f);
  EXPECT_NE(e.find(f.string() + ":"), std::string::npos) << e;
  EXPECT_NE(e.find(": world: world file not found: "), std::string::npos) << e;
  EXPECT_NE(e.find("(File name too long)"), std::string::npos) << e;
}

TEST_F(ScenarioFiles, NegativeSpeedIsReported) {
  const fs::path f = write("negative.yaml",
                           "world: world.yaml\n"
                           "phases:\n"
                           "  - kind: teach\n"
                           "    pilot: {speed_mps: -1}\n");
  EXPECT_EQ(errorOf(f), f.string() + ":4:13: phases[0].pilot.speed_mps: must be > 0 m/s, got -1");
}

TEST_F(ScenarioFiles, OtherBadInput) {
  EXPECT_EQ(errorOf(write("nophase.yaml", "world: world.yaml\n")),
            (dir_ / "nophase.yaml").string() + ":1:1: phases: required key is missing");
  EXPECT_EQ(errorOf(write("kind.yaml", "world: world.yaml\nphases: [{kind: drive}]\n")),
            (dir_ / "kind.yaml").string() + ":2:11: phases[0].kind: expected teach or repeat, got \"drive\"");
  EXPECT_EQ(errorOf(write("first.yaml", "world: world.yaml\nphases: [{kind: repeat}]\n")),
            (dir_ / "first.yaml").string() + ":2:11: phases[0].kind: the first phase must be a teach");
  EXPECT_EQ(errorOf(write("model.yaml", "world: world.yaml\nvehicle: {model: tank}\nphases: [{kind: teach}]\n")),
            (dir_ / "model.yaml").string() + ":2:11: vehicle.model: expected warthog or kinematic, got \"tank\"");
  EXPECT_EQ(errorOf(write("lat.yaml", "world: world.yaml\nsimulation:\n  latency: {gps_s: -1}\nphases: [{kind: teach}]\n")),
            (dir_ / "lat.yaml").string() + ":3:13: simulation.latency.gps_s: must be in [0, 10] s, got -1");
  EXPECT_EQ(errorOf(write("nice.yaml", "world: world.yaml\nsimulation: {radar_nice: 25}\nphases: [{kind: teach}]\n")),
            (dir_ / "nice.yaml").string() + ":2:14: simulation.radar_nice: must be in [0, 19], got 25");
  EXPECT_EQ(errorOf(write("type.yaml", "world: world.yaml\nseed: abc\nphases: [{kind: teach}]\n")),
            (dir_ / "type.yaml").string() + ":2:1: seed: expected a non-negative integer, got \"abc\"");
}

TEST_F(ScenarioFiles, ReadsTheEnvironmentAndReportsBadLeans) {
  const fs::path f = write("wind.yaml",
                           "world: world.yaml\n"
                           "phases: [{kind: teach}]\n"
                           "environment: {grass_lean_deg: [2, 12], grass_lean_jitter_deg: 3}\n");
  const Scenario s = loadScenario(f);
  EXPECT_DOUBLE_EQ(s.environment.grass_lean_deg.min, 2.0);
  EXPECT_DOUBLE_EQ(s.environment.grass_lean_deg.max, 12.0);
  EXPECT_DOUBLE_EQ(s.environment.grass_lean_jitter_deg, 3.0);
  EXPECT_TRUE(s.environment.changesWorld());
  EXPECT_FALSE(loadScenario(write("calm.yaml", "world: world.yaml\nphases: [{kind: teach}]\n"))
                   .environment.changesWorld());
  EXPECT_EQ(errorOf(write("steep.yaml", "world: world.yaml\nphases: [{kind: teach}]\n"
                                        "environment: {grass_lean_deg: [10, 70]}\n")),
            (dir_ / "steep.yaml").string() +
                ":3:15: environment.grass_lean_deg: must be [min, max] with 0 <= min <= max <= 60 deg");
  EXPECT_EQ(errorOf(write("one.yaml", "world: world.yaml\nphases: [{kind: teach}]\n"
                                      "environment: {grass_lean_deg: [10]}\n")),
            (dir_ / "one.yaml").string() +
                ":3:15: environment.grass_lean_deg: expected a list of 2 numbers, got 1");
  EXPECT_EQ(errorOf(write("gust.yaml",
                          "world: world.yaml\nphases: [{kind: teach}]\n"
                          "environment: {gust_mps: 3}\n")),
            (dir_ / "gust.yaml").string() +
                ":3:15: environment.gust_mps: unknown key (known here: day_change, grass_lean_deg, "
                "grass_lean_jitter_deg)");
}

TEST_F(ScenarioFiles, ReadsTheDayChange) {
  const fs::path f = write("days.yaml",
                           "world: world.yaml\n"
                           "phases: [{kind: teach}]\n"
                           "environment: {day_change: {fraction: [0.02, 0.09], car_share: 0}}\n");
  const Scenario s = loadScenario(f);
  EXPECT_DOUBLE_EQ(s.environment.day_change.fraction.max, 0.09);
  EXPECT_DOUBLE_EQ(s.environment.day_change.car_share, 0.0);
  EXPECT_TRUE(s.environment.changesWorld());
  EXPECT_EQ(errorOf(write("much.yaml",
                          "world: world.yaml\nphases: [{kind: teach}]\n"
                          "environment: {day_change: {fraction: [0, 0.8]}}\n")),
            (dir_ / "much.yaml").string() +
                ":3:28: environment.day_change.fraction: must be [min, max] with 0 <= min <= max "
                "<= 0.5");
}

// Each scanning sensor's threads get their own nice level: the radar's has slack, the LiDAR's not.
TEST_F(ScenarioFiles, EachScanningSensorGetsItsOwnNiceLevel) {
  const Scenario defaults =
      loadScenario(write("nice_default.yaml", "world: world.yaml\nphases: [{kind: teach}]\n"));
  EXPECT_EQ(defaults.modules.radar.thread_nice, 19);
  EXPECT_EQ(defaults.modules.lidar.thread_nice, 0);
  const Scenario set = loadScenario(write(
      "nice_set.yaml",
      "world: world.yaml\nsimulation: {radar_nice: 5, lidar_nice: 7}\nphases: [{kind: teach}]\n"));
  EXPECT_EQ(set.modules.radar.thread_nice, 5);
  EXPECT_EQ(set.modules.lidar.thread_nice, 7);
  EXPECT_EQ(set.simulation.lidar_nice, 7);
}

// A calibration error reaches the stack's extrinsic and not the simulated sensor's mount.
TEST_F(ScenarioFiles, AnExtrinsicErrorIsWhatTheStackIsToldNotTheMount) {
  const fs::path f =
      write("calib.yaml",
            "world: world.yaml\n"
            "phases: [{kind: teach}]\n"
            "calibration:\n"
            "  T_robot_radar: {xyz_m: [0.1, 0, 1.2], rpy_deg: [0, 0, 90]}\n"
            "  radar_extrinsic_error: {xyz_m: [0, 0.01, 0], rpy_deg: [0.1, -0.2, 0.3]}\n"
            "  lidar_extrinsic_error: {xyz_m: [0.02, 0, 0]}\n");
  const Scenario s = loadScenario(f);
  constexpr double kDeg = std::numbers::pi / 180.0;
  const SE3 mount(SO3::rotZ(90.0 * kDeg), Vec3(0.1, 0.0, 1.2));
  EXPECT_TRUE(s.modules.radar.T_robot_radar.matrix().isApprox(mount.matrix(), 1e-12));
  const SO3 error = SO3::fromRpy(0.1 * kDeg, -0.2 * kDeg, 0.3 * kDeg);
  const SE3& told = s.navigator.odometry.T_robot_sensor;
  // The rotation error turns the sensor about its own origin; the translation error adds.
  EXPECT_TRUE(told.rotation().matrix().isApprox((error * mount.rotation()).matrix(), 1e-12));
  EXPECT_TRUE(told.translation().isApprox(Vec3(0.1, 0.01, 1.2), 1e-12));
  EXPECT_TRUE(stackSensorMount(s).matrix().isApprox(told.matrix(), 1e-12));
  EXPECT_TRUE(s.modules.lidar.T_robot_lidar.translation().isApprox(Vec3(0, 0, 0.95), 1e-12));
  EXPECT_TRUE(
      s.navigator.lidar.odometry.T_robot_sensor.translation().isApprox(Vec3(0.02, 0, 0.95), 1e-12));
  // Without an error the stack is told the mount exactly.
  const Scenario exact =
      loadScenario(write("exact.yaml", "world: world.yaml\nphases: [{kind: teach}]\n"));
  EXPECT_EQ(exact.navigator.odometry.T_robot_sensor.matrix(),
            exact.modules.radar.T_robot_radar.matrix());
  EXPECT_EQ(errorOf(write("big.yaml",
                          "world: world.yaml\nphases: [{kind: teach}]\n"
                          "calibration: {radar_extrinsic_error: {rpy_deg: [0, 0, 15]}}\n")),
            (dir_ / "big.yaml").string() +
                ":3:39: calibration.radar_extrinsic_error.rpy_deg: a calibration error must be "
                "within 10 deg about each axis");
}

}  // namespace
}  // namespace rtr::sim
