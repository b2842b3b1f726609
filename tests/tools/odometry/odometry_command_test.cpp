// `rtr odometry` end to end: the test renders a 120 m drive through a corridor of walls and posts
// as a Boreas-layout sequence (PNG scans through the Boreas writer, imu.csv, radar_poses.csv,
// metadata.yaml, calib/), runs the command, and checks the benchmark file and the KITTI drift.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "sensors/radar/boreas_png.hpp"
#include "tools/eval/synthetic_scene.hpp"
#include "tests/tools/rtr_process.hpp"

namespace rtr {
namespace {
namespace fs = std::filesystem;

constexpr std::int64_t kOriginUs = 1700000000000000;
constexpr int kScans = 121;  // 30 s at 4 Hz

eval::SyntheticScene corridor() {
  Rng rng = makeRng(61, "test/corridor");
  eval::SyntheticScene s;
  s.segments = {{{-30, -14}, {200, -14}},
                {{-30, 14}, {200, 14}},
                {{-30, -14}, {-30, 14}},
                {{200, -14}, {200, 14}}};
  for (double x = -25; x < 195; x += 4.0) {
    for (double side : {-1.0, 1.0}) {
      s.circles.push_back(
          {Vec2(x + rng.uniform(-1.5, 1.5), side * rng.uniform(6.0, 12.0)), rng.uniform(0.1, 0.3)});
    }
    if (rng.uniform() < 0.2) {
      const double y = rng.uniform(-12, 12);
      s.segments.push_back({{x, y}, {x + rng.uniform(1, 3), y + rng.uniform(-1, 1)}});
    }
  }
  return s;
}

// 4 m/s with a slalom yaw rate 0.15 sin(0.4 t), exact integration on a 1 ms grid (t from 0).
class Drive {
 public:
  Drive() {
    poses_.push_back(SE3::fromXyYaw(0.0, 0.0, 0.0));
    for (int k = 0; k < 32000; ++k) {
      poses_.push_back(
          poses_.back() *
          SE3::exp((Vec6() << 4.0, 0, 0, 0, 0, rate((k + 0.5) * 1e-3)).finished() * 1e-3));
    }
  }
  static double rate(double t) { return 0.15 * std::sin(0.4 * t); }
  SE3 pose(double t) const {
    const double s = std::clamp(t / 1e-3, 0.0, 31999.999);
    const int k = static_cast<int>(s);
    return SE3::interpolate(poses_[k], poses_[k + 1], s - k);
  }

 private:
  std::vector<SE3> poses_;
};

std::string secondsText(std::int64_t us) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%lld.%06lld", static_cast<long long>(us / 1000000),
                static_cast<long long>(us % 1000000));
  return buf;
}

void writeDataset(const fs::path& dir) {
  fs::create_directories(dir / "radar");
  fs::create_directories(dir / "applanix");
  fs::create_directories(dir / "calib");
  const SE3 T_robot_radar(SO3(), Vec3(0.0, 0.0, 1.2));
  const Drive drive;
  const eval::SyntheticScene scene = corridor();
  eval::ScanSpec spec;
  spec.num_bins = 800;
  spec.range_resolution_m = 0.0876;
  spec.max_range_m = 70.0;
  Rng rng = makeRng(61, "test/corridor_scans");
  const Time origin = Time::fromMicros(kOriginUs);
  auto T_world_radar = [&](Time t) { return drive.pose((t - origin).seconds()) * T_robot_radar; };
  std::ofstream poses(dir / "applanix/radar_poses.csv");
  poses << "GPSTime,easting,northing,altitude,vel_east,vel_north,vel_up,roll,pitch,heading,angvel_"
           "z,angvel_y,angvel_x\n";
  for (int i = 0; i < kScans; ++i) {
    const RadarScan scan =
        eval::renderPolarScan(scene, T_world_radar, origin + Time::fromMillis(250 * i), spec, rng);
    sensors::writeBoreasPng(dir / "radar" / sensors::boreasFileName(scan), scan);
    const SE3 T = T_world_radar(scan.stamp);
    const Vec3 rph = T.rotation().inverse().rpy();  // pyboreas angles of C_radar_world
    char row[256];
    std::snprintf(row, sizeof row, "%lld,%.6f,%.6f,%.6f,0,0,0,%.9f,%.9f,%.9f,0,0,0\n",
                  static_cast<long long>(scan.stamp.micros()), T.translation().x(),
                  T.translation().y(), T.translation().z(), rph.x(), rph.y(), rph.z());
    poses << row;
  }
  std::ofstream imu(dir / "applanix/imu.csv");
  imu << "GPSTime,angvel_z,angvel_y,angvel_x,accelz,accely,accelx\n";
  for (std::int64_t us = 0; us <= 250000LL * kScans + 250000; us += 10000) {
    char row[128];
    std::snprintf(row, sizeof row, "%s,%.9f,0,0,nan,nan,nan\n", secondsText(kOriginUs + us).c_str(),
                  Drive::rate(us * 1e-6));
    imu << row;
  }
  std::ofstream(dir / "metadata.yaml") << "format: boreas\nradar:\n  range_resolution_m: 0.0876\n"
                                          "  range_offset_m: 0.0\n  encoder_counts_per_rev: 5600\n";
  std::ofstream(dir / "calib/T_robot_radar.txt") << "1 0 0 0\n0 1 0 0\n0 0 1 1.2\n0 0 0 1\n";
}

using rtr::test::CommandRun;
using rtr::test::rtr;

class OdometryCommandTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = fs::temp_directory_path() / ("rtr_odometry_command_" + std::to_string(::getpid()));
    fs::remove_all(dir_);
    writeDataset(dir_ / "seq");
  }
  static void TearDownTestSuite() { fs::remove_all(dir_); }
  static fs::path dir_;
};
fs::path OdometryCommandTest::dir_;

nlohmann::json lastJsonLine(const std::string& out) {
  const auto pos = out.rfind("\n{");
  return nlohmann::json::parse(out.substr(pos == std::string::npos ? 0 : pos + 1));
}

TEST_F(OdometryCommandTest, WritesBenchmarkFileAndDrift) {
  for (const char* gyro : {"", "--no-gyro"}) {
    const fs::path out = dir_ / (std::string("odom") + gyro + ".txt");
    const CommandRun r =
        rtr("odometry " + (dir_ / "seq").string() + " " + gyro + " -o " + out.string() + " --json");
    ASSERT_EQ(r.exit_code, 0) << r.out;
    const auto j = lastJsonLine(r.out);
    std::printf("rtr odometry %s: %s\n", gyro, j.dump().c_str());
    EXPECT_EQ(j["scans"], kScans);
    EXPECT_GT(j["path_length_m"].get<double>(), 119.0);
    EXPECT_GE(j["segments"].get<int>(), 1);
    EXPECT_LT(j["translational_drift_pct"].get<double>(), 3.0);
    EXPECT_LT(j["rotational_drift_deg_per_m"].get<double>(), 0.03);
    EXPECT_GE(j["statuses"].value("converged", 0) + j["statuses"].value("max_iterations", 0),
              kScans - 3);

    std::ifstream in(out);
    std::string line;
    int rows = 0;
    while (std::getline(in, line)) {
      std::istringstream ss(line);
      long long us = 0;
      ss >> us;
      std::vector<double> v;
      for (double x; ss >> x;) v.push_back(x);
      ASSERT_EQ(v.size(), 12u) << line;
      if (rows == 0) {  // T_0_0 = identity
        EXPECT_EQ(v, (std::vector<double>{1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0})) << line;
      }
      EXPECT_GT(us, kOriginUs);
      ++rows;
    }
    EXPECT_EQ(rows, kScans);
    EXPECT_FALSE(fs::exists(out.string() + ".partial"));
  }
}

TEST_F(OdometryCommandTest, BadInputIsAnActionableError) {
  CommandRun r = rtr("odometry " + dir_.string() + " -o " + (dir_ / "x.txt").string());
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.out.find("no radar/ folder: not a Boreas sequence"), std::string::npos) << r.out;
  r = rtr("odometry " + (dir_ / "seq").string() + " --detector cfar -o " +
          (dir_ / "x.txt").string());
  EXPECT_EQ(r.exit_code, 2);  // an unknown detector is a usage error
  EXPECT_NE(r.out.find("--detector"), std::string::npos) << r.out;
  r = rtr("odometry " + (dir_ / "seq").string());
  EXPECT_EQ(r.exit_code, 2) << r.out;  // -o is required: a usage error
}

}  // namespace
}  // namespace rtr
