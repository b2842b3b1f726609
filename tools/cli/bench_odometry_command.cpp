// rtr bench odometry: thread CPU time per radar scan of point extraction plus radar-gyro odometry
// on one core, on a synthetic polar scan sequence with known truth (a walled yard with posts, a 1
// m/s slalom, 100 Hz gyro). Scans are rendered before timing; only extraction + onRadar are timed.
// The baseline is one table-lookup pass over the scan's bytes (the least any detector must do),
// timed in the same run, so the ratio carries across machines.
#include <nlohmann/json.hpp>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <ctime>
#include <iostream>
#include <numbers>

#include "autonomy/odometry/icp_gyro_odometry.hpp"
#include "autonomy/radar/point_extractor.hpp"
#include "tools/cli/command.hpp"
#include "tools/cli/detector_option.hpp"
#include "tools/eval/slalom.hpp"
#include "tools/eval/synthetic_scene.hpp"

namespace rtr::cli {
namespace {

// Thread CPU time: what one core spends on the work, unaffected by other processes sharing the
// machine (wall time is reported beside it).
struct Clock {
  using time_point = double;  // ms
  static time_point now() {
    timespec ts{};
    clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
    return ts.tv_sec * 1e3 + ts.tv_nsec * 1e-6;
  }
};
using Wall = std::chrono::steady_clock;

double msSince(Clock::time_point t0) { return Clock::now() - t0; }
double wallMsSince(Wall::time_point t0) {
  return std::chrono::duration<double, std::milli>(Wall::now() - t0).count();
}

double percentile(std::vector<double> v, double q) {
  std::sort(v.begin(), v.end());
  const double pos = q * (v.size() - 1);
  const auto lo = static_cast<std::size_t>(std::floor(pos));
  const auto hi = std::min(lo + 1, v.size() - 1);
  return v[lo] + (pos - lo) * (v[hi] - v[lo]);
}

class BenchOdometryCommand : public Command {
 public:
  void configure(CLI::App& app) override {
    app.add_option("--scans", scans_, "number of scans (4 Hz)")->check(CLI::Range(3, 10000));
    app.add_option("--seed", seed_, "scene and noise seed");
    addDetectorOption(app, method_);
    app.add_flag("--no-gyro", no_gyro_, "radar-only odometry");
    app.add_option("--rings", rings_, "radial artifacts: constant-range rings in every azimuth")
        ->check(CLI::Range(0, 50));
    app.add_option("--posts", posts_, "posts in the yard (fewer: less structure)")
        ->check(CLI::Range(0, 1000));
    app.add_option("--walls", walls_, "wall pieces in the yard")->check(CLI::Range(0, 1000));
    app.add_flag("--json", json_, "one JSON object on stdout");
  }

  int run() override {
    const eval::SyntheticScene scene = eval::makeYardScene(seed_, 40.0, posts_, walls_);
    const SE3 T_robot_radar(SO3(), Vec3(0.0, 0.0, 1.2));
    // Slalom: 1 m/s, yaw rate 0.3 sin(0.4 t).
    const eval::Slalom slalom(SE3::fromXyYaw(-20.0, -10.0, 0.3), 1.0, 0.3, 0.4,
                              (scans_ + 2) * 0.25);
    auto truth = [&](Time t) { return slalom.pose(t); };
    eval::ScanSpec spec;
    Rng rng = makeRng(seed_, "bench/odometry_scans");
    for (int k = 0; k < rings_; ++k) spec.ring_ranges_m.push_back(rng.uniform(5.0, 60.0));
    std::vector<RadarScan> scans;
    for (int i = 0; i < scans_; ++i) {
      scans.push_back(eval::renderPolarScan(
          scene, [&](Time t) { return truth(t) * T_robot_radar; }, Time::fromMillis(250 * i), spec,
          rng));
    }

    radar::DetectorConfig dcfg;
    dcfg.method = method_;
    radar::PointExtractor extractor(radar::PointExtractorConfig{}, dcfg);
    odometry::OdometryConfig ocfg;
    ocfg.T_robot_sensor = T_robot_radar;
    ocfg.use_gyro = !no_gyro_;
    odometry::IcpGyroOdometry odo(ocfg);

    std::array<double, 256> table{};
    for (int b = 0; b < 256; ++b) table[b] = radar::powerOfByte(static_cast<std::uint8_t>(b));
    std::vector<double> total_ms, extract_ms, odo_ms, baseline_ms, wall_ms;
    double points = 0.0, iterations = 0.0;
    int accepted = 0;
    Time next_gyro{};
    volatile double sink = 0.0;
    for (int i = 0; i < scans_; ++i) {
      const RadarScan& scan = scans[i];
      for (const Time end = Time::fromMillis(250 * (i + 1)); next_gyro <= end;
           next_gyro += Time::fromMillis(10)) {
        odo.onGyro({next_gyro, Vec3(0, 0, slalom.yawRate(next_gyro.seconds()))});
      }
      auto t0 = Clock::now();
      double s = 0.0;
      for (std::uint8_t b : scan.power) s += table[b];  // one table pass over the bytes
      sink = sink + s;
      baseline_ms.push_back(msSince(t0));
      const auto w0 = Wall::now();
      t0 = Clock::now();
      const PointCloud cloud = extractor.extract(scan);
      const double te = msSince(t0);
      const auto t1 = Clock::now();
      const odometry::OdometryResult r = odo.onScan(cloud, scan.stamp);
      const double to = msSince(t1);
      wall_ms.push_back(wallMsSince(w0));
      extract_ms.push_back(te);
      odo_ms.push_back(to);
      total_ms.push_back(te + to);
      points += r.num_points;
      iterations += r.iterations;
      accepted += r.accepted();
    }
    const Time last = scans.back().stamp;
    const SE3 rel_true = truth(scans.front().stamp).inverse() * truth(last);
    const Vec6 err = (rel_true.inverse() * odo.T_world_robot(last)).log();
    const double distance = 0.25 * (scans_ - 1);

    nlohmann::json j;
    j["scans"] = scans_;
    j["detector"] = radar::toString(method_);
    j["gyro"] = !no_gyro_;
    j["rings"] = rings_;
    j["posts"] = posts_;
    j["walls"] = walls_;
    j["median_ms"] = percentile(total_ms, 0.5);
    j["p95_ms"] = percentile(total_ms, 0.95);
    j["wall_median_ms"] = percentile(wall_ms, 0.5);
    j["extract_median_ms"] = percentile(extract_ms, 0.5);
    j["odometry_median_ms"] = percentile(odo_ms, 0.5);
    j["baseline_byte_pass_median_ms"] = percentile(baseline_ms, 0.5);
    j["ratio_median_to_baseline"] = percentile(total_ms, 0.5) / percentile(baseline_ms, 0.5);
    j["mean_points_per_scan"] = points / scans_;
    j["mean_iterations"] = iterations / scans_;
    j["accepted_scans"] = accepted;
    j["end_translation_error_pct"] = 100.0 * err.head<3>().norm() / distance;
    j["end_yaw_error_deg"] = std::abs(err(5)) * 180.0 / std::numbers::pi;
    j["target_median_ms"] = 5.0;
    if (json_) {
      std::cout << j.dump() << "\n";
    } else {
      std::cout << "odometry bench (" << scans_ << " synthetic scans, " << radar::toString(method_)
                << (no_gyro_ ? ", no gyro" : ", gyro") << ", one core)\n"
                << "  per scan: median " << j["median_ms"].get<double>() << " ms, p95 "
                << j["p95_ms"].get<double>()
                << " ms thread CPU time (target median <= 5 ms); wall median "
                << j["wall_median_ms"].get<double>() << " ms\n"
                << "  extraction median " << j["extract_median_ms"].get<double>()
                << " ms, odometry median " << j["odometry_median_ms"].get<double>() << " ms\n"
                << "  baseline byte pass " << j["baseline_byte_pass_median_ms"].get<double>()
                << " ms; ratio " << j["ratio_median_to_baseline"].get<double>() << "\n"
                << "  " << j["mean_points_per_scan"].get<double>() << " points and "
                << j["mean_iterations"].get<double>() << " iterations per scan; " << accepted
                << " accepted; end error " << j["end_translation_error_pct"].get<double>()
                << " % of " << distance << " m, " << j["end_yaw_error_deg"].get<double>()
                << " deg\n";
    }
    return 0;
  }

 private:
  int scans_ = 40;
  std::uint64_t seed_ = 1;
  radar::DetectorMethod method_ = radar::DetectorMethod::kBfar;
  bool no_gyro_ = false;
  bool json_ = false;
  int rings_ = 0;
  int posts_ = 60;
  int walls_ = 16;
};

}  // namespace

RTR_REGISTER_COMMAND(BenchOdometryCommand, "bench odometry",
                     "time radar point extraction + odometry per scan on a synthetic sequence");

}  // namespace rtr::cli
