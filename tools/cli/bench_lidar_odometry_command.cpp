// rtr bench lidar-odometry: thread CPU time per LiDAR scan of the LiDAR pipeline's preprocessing
// plus its point-to-plane odometry on one core. Scans come from one of two sources, both with
// known truth and a 100 Hz gyro:
//   - synthetic (default): a 1024 x 128 sequence in a yard of buildings, cars and posts
//     (tools/eval/synthetic_lidar.hpp), a 1 m/s slalom at 10 Hz, each column cast from its pose;
//   - --dataset DIR: a recorded Boreas-layout LiDAR sequence, e.g. the simulated Ouster on the
//     Parking Loop (`rtr dataset scenarios/ci/tiny_lidar_dataset.yaml --set
//     sensors.lidar.columns=1024 -o DIR`), its truth from applanix/lidar_poses.csv.
// Scans are read or rendered before timing; only preprocessing + onScan are timed. The baseline is
// one pass computing every return's range (the least any preprocessing must do), timed in the
// same run, so the ratio carries across machines.
#include <nlohmann/json.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <ctime>
#include <functional>
#include <iostream>
#include <numbers>

#include "autonomy/lidar/lidar_config.hpp"
#include "autonomy/lidar/preprocessor.hpp"
#include "autonomy/odometry/icp_gyro_odometry.hpp"
#include "tools/cli/boreas_sequence.hpp"
#include "tools/cli/command.hpp"
#include "tools/cli/sequence_playback.hpp"
#include "tools/eval/slalom.hpp"
#include "tools/eval/synthetic_lidar.hpp"

namespace rtr::cli {
namespace {

double threadMs() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return ts.tv_sec * 1e3 + ts.tv_nsec * 1e-6;
}

double percentile(std::vector<double> v, double q) {
  std::sort(v.begin(), v.end());
  const double pos = q * (v.size() - 1);
  const auto lo = static_cast<std::size_t>(std::floor(pos));
  const auto hi = std::min(lo + 1, v.size() - 1);
  return v[lo] + (pos - lo) * (v[hi] - v[lo]);
}

/// What the timing loop runs on: scans in order, the gyro, and the LiDAR's true pose at each
/// scan's stamp relative to the first scan's (for the end error).
struct LidarSequence {
  std::string source;
  std::vector<LidarScan> scans;
  std::vector<GyroSample> gyro;  ///< Sorted; fed up to each scan's end.
  SE3 T_robot_lidar;
  SO3 C_robot_gyro;
  SE3 T_first_last_true;  ///< T_lidar(first)^-1 T_lidar(last), truth.
  double distance_m = 0.0;
};

LidarSequence syntheticSequence(int num_scans, int columns) {
  LidarSequence seq;
  seq.source = "synthetic";
  const eval::LidarWorld world = eval::makeLidarYard();
  seq.T_robot_lidar = SE3(SO3(), Vec3(0.0, 0.0, 1.0));
  // Slalom along the lane: 1 m/s, yaw rate 0.2 sin(0.5 t).
  const eval::Slalom slalom(SE3::fromXyYaw(-14.0, 0.0, 0.0), 1.0, 0.2, 0.5, (num_scans + 2) * 0.1);
  auto truth = [&](Time t) { return slalom.pose(t); };
  eval::LidarSpec spec;
  spec.columns = columns;
  for (int i = 0; i < num_scans; ++i) {
    seq.scans.push_back(eval::renderLidarScan(
        world, [&](Time t) { return truth(t) * seq.T_robot_lidar; }, Time::fromMillis(100 * i),
        spec));
  }
  for (Time t{}; t <= Time::fromMillis(100 * num_scans); t += Time::fromMillis(10)) {
    seq.gyro.push_back({t, Vec3(0, 0, slalom.yawRate(t.seconds()))});
  }
  seq.T_first_last_true = truth(seq.scans.front().stamp).inverse() * truth(seq.scans.back().stamp);
  seq.distance_m = 0.1 * (num_scans - 1);
  return seq;
}

LidarSequence recordedSequence(const std::string& dir, int max_scans) {
  const BoreasSequence boreas = openBoreasSequence(dir, navigation::Sensor::kLidar);
  LidarSequence seq;
  seq.source = dir;
  seq.T_robot_lidar = boreas.T_robot_lidar;
  seq.C_robot_gyro = boreas.T_robot_gyro.rotation();
  seq.gyro = boreas.gyro;
  std::vector<std::int64_t> stamps;
  playLidarSequence(
      boreas, false, [](const GyroSample&) {},
      [&](const LidarScan& scan, std::int64_t us) {
        if (static_cast<int>(seq.scans.size()) >= max_scans) return;
        seq.scans.push_back(scan);
        stamps.push_back(us);
      });
  if (seq.scans.size() < 3) throw CommandFailure(dir + ": fewer than 3 LiDAR scans");
  const auto first = boreas.T_world_sensor_truth.find(stamps.front());
  const auto last = boreas.T_world_sensor_truth.find(stamps.back());
  if (first == boreas.T_world_sensor_truth.end() || last == boreas.T_world_sensor_truth.end()) {
    throw CommandFailure(dir + ": applanix/lidar_poses.csv has no pose for the first or last scan");
  }
  seq.T_first_last_true = first->second.inverse() * last->second;
  for (std::size_t i = 1; i < stamps.size(); ++i) {
    seq.distance_m += (boreas.T_world_sensor_truth.at(stamps[i]).translation() -
                       boreas.T_world_sensor_truth.at(stamps[i - 1]).translation())
                          .norm();
  }
  return seq;
}

class BenchLidarOdometryCommand : public Command {
 public:
  void configure(CLI::App& app) override {
    app.add_option("--scans", scans_, "number of scans (10 Hz; a dataset's first N)")
        ->check(CLI::Range(3, 10000));
    app.add_option("--columns", columns_, "synthetic: columns per rotation (512, 1024 or 2048)")
        ->check(CLI::IsMember({512, 1024, 2048}));
    app.add_option("--dataset", dataset_,
                   "a Boreas-layout LiDAR sequence (lidar/, applanix/lidar_poses.csv) instead of "
                   "the synthetic yard");
    app.add_flag("--no-gyro", no_gyro_, "LiDAR-only odometry");
    app.add_flag("--json", json_, "one JSON object on stdout");
  }

  int run() override {
    const LidarSequence seq =
        dataset_.empty() ? syntheticSequence(scans_, columns_) : recordedSequence(dataset_, scans_);
    const lidar::LidarConfig config;
    lidar::LidarPreprocessor pre(config.preprocessing);
    odometry::OdometryConfig ocfg = config.odometry;
    ocfg.T_robot_sensor = seq.T_robot_lidar;
    ocfg.C_robot_gyro = seq.C_robot_gyro;
    ocfg.use_gyro = !no_gyro_ && !seq.gyro.empty();
    odometry::IcpGyroOdometry odo(ocfg);

    std::vector<double> total_ms, pre_ms, odo_ms, baseline_ms;
    double returns = 0.0, points = 0.0, iterations = 0.0;
    int accepted = 0;
    std::size_t next_gyro = 0;
    SE3 T_world_lidar_first, T_world_lidar_last;  // The estimates when each scan was processed.
    volatile double sink = 0.0;
    for (const LidarScan& scan : seq.scans) {
      Time end = scan.stamp;
      for (const LidarPoint& p : scan.points) end = std::max(end, p.stamp);
      for (; next_gyro < seq.gyro.size() && seq.gyro[next_gyro].stamp <= end; ++next_gyro) {
        if (ocfg.use_gyro) odo.onGyro(seq.gyro[next_gyro]);
      }
      double t0 = threadMs();
      double s = 0.0;
      for (const LidarPoint& p : scan.points) s += p.xyz.norm();
      sink = sink + s;
      baseline_ms.push_back(threadMs() - t0);
      t0 = threadMs();
      const lidar::PreprocessedScan ps = pre.process(scan);
      const double t1 = threadMs();
      const odometry::OdometryResult r = odo.onScan(ps.cloud, scan.stamp, ps.normals);
      const double t2 = threadMs();
      pre_ms.push_back(t1 - t0);
      odo_ms.push_back(t2 - t1);
      total_ms.push_back(t2 - t0);
      returns += static_cast<double>(scan.points.size());
      points += r.num_points;
      iterations += r.iterations;
      accepted += r.accepted();
      T_world_lidar_last = r.T_world_robot * seq.T_robot_lidar;
      if (&scan == &seq.scans.front()) T_world_lidar_first = T_world_lidar_last;
    }
    const SE3 T_first_last_est = T_world_lidar_first.inverse() * T_world_lidar_last;
    const Vec6 err = (seq.T_first_last_true.inverse() * T_first_last_est).log();
    const int n = static_cast<int>(seq.scans.size());

    nlohmann::json j;
    j["source"] = seq.source;
    j["scans"] = n;
    j["columns"] = seq.scans.front().num_columns;
    j["beams"] = seq.scans.front().num_beams;
    j["gyro"] = ocfg.use_gyro;
    j["median_ms"] = percentile(total_ms, 0.5);
    j["p99_ms"] = percentile(total_ms, 0.99);
    j["preprocessing_median_ms"] = percentile(pre_ms, 0.5);
    j["odometry_median_ms"] = percentile(odo_ms, 0.5);
    j["baseline_range_pass_median_ms"] = percentile(baseline_ms, 0.5);
    j["ratio_median_to_baseline"] = percentile(total_ms, 0.5) / percentile(baseline_ms, 0.5);
    j["mean_returns_per_scan"] = returns / n;
    j["mean_points_per_scan"] = points / n;
    j["mean_iterations"] = iterations / n;
    j["accepted_scans"] = accepted;
    j["distance_m"] = seq.distance_m;
    j["end_translation_error_pct"] = 100.0 * err.head<3>().norm() / seq.distance_m;
    j["end_yaw_error_deg"] = std::abs(err(5)) * 180.0 / std::numbers::pi;
    j["target_median_ms"] = 25.0;
    if (json_) {
      std::cout << j.dump() << "\n";
      return 0;
    }
    std::cout << "lidar odometry bench (" << n << " " << seq.source << " "
              << j["columns"].get<int>() << " x " << j["beams"].get<int>() << " scans, "
              << (ocfg.use_gyro ? "gyro" : "no gyro") << ", one core)\n"
              << "  per scan: median " << j["median_ms"].get<double>() << " ms, p99 "
              << j["p99_ms"].get<double>() << " ms thread CPU time (target median <= 25 ms)\n"
              << "  preprocessing median " << j["preprocessing_median_ms"].get<double>()
              << " ms, odometry median " << j["odometry_median_ms"].get<double>() << " ms\n"
              << "  baseline range pass " << j["baseline_range_pass_median_ms"].get<double>()
              << " ms; ratio " << j["ratio_median_to_baseline"].get<double>() << "\n"
              << "  " << j["mean_returns_per_scan"].get<double>() << " returns, "
              << j["mean_points_per_scan"].get<double>() << " points and "
              << j["mean_iterations"].get<double>() << " iterations per scan; " << accepted
              << " accepted; end error " << j["end_translation_error_pct"].get<double>() << " % of "
              << seq.distance_m << " m, " << j["end_yaw_error_deg"].get<double>() << " deg\n";
    return 0;
  }

 private:
  int scans_ = 30;
  int columns_ = 1024;
  std::string dataset_;
  bool no_gyro_ = false;
  bool json_ = false;
};

}  // namespace

RTR_REGISTER_COMMAND(
    BenchLidarOdometryCommand, "bench lidar-odometry",
    "time LiDAR preprocessing + point-to-plane odometry per scan (synthetic or recorded)");

}  // namespace rtr::cli
