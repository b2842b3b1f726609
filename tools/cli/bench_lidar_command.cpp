// rtr bench lidar [--json]: speed of the LiDAR model against raw Embree on the same rays.
//   scans_per_s     scans per second of wall time with --threads workers;
//   rays_per_s      rays the model casts (central rays, sub-rays, gap continuations) per second;
//   scans_per_s_cpu_bound  --threads / CPU seconds per scan: the rate on --threads free cores
//                   (wall time on a shared machine also counts other processes' turns);
//   overhead_ratio  model time / time of bare rtcIntersect1 calls over exactly the rays those
//                   scans cast (recorded beforehand by a single-threaded replica: the model is
//                   deterministic, so it casts the same rays), on the same number of threads;
//                   model scans and bare casts alternate in blocks of 4 scans.
// With --weather KIND:VALUE (fog:<visibility m>, snow:<mm/h>, rain:<mm/h>, dust:<g/m^3>, the dust
// a 20 m cloud 3 m high over the start) a second model scans the same poses in that weather,
// alternating with the clear one block by block:
//   weather_ratio   weather model time / clear model time (and per CPU second).
// Both are measured in the same run (docs/architecture.md §5: ratios, not absolute timings).
#include <nlohmann/json.hpp>

#include <chrono>
#include <cstdio>
#include <ctime>
#include <iostream>
#include <thread>

#include "autonomy/common/config_error.hpp"
#include "sensors/constant_twist_trajectory.hpp"
#include "sensors/lidar/lidar_model.hpp"
#include "sensors/raycast/embree_scene.hpp"
#include "sim/world_file.hpp"
#include "tools/cli/command.hpp"
#include "tools/cli/ray_bench.hpp"
#include "tools/cli/weather_option.hpp"

namespace rtr::cli {
namespace {

using Clock = std::chrono::steady_clock;

class BenchLidarCommand : public Command {
 public:
  void configure(CLI::App& app) override {
    app.add_flag("--json", json_, "print one JSON object");
    app.add_option("--world", world_file_, "world YAML (default: the Parking Loop)");
    app.add_option("--scans", scans_, "timed scans")->check(CLI::Range(1, 1000));
    app.add_option("--threads", threads_, "worker threads of the model and of the baseline")
        ->check(CLI::Range(1, 64));
    app.add_option("--columns", columns_, "columns per rotation: 512, 1024 or 2048");
    app.add_option("--rate", rate_hz_, "rotations per second: 10 or 20");
    app.add_option("--weather", weather_,
                   "also time scans in weather: fog:<visibility m>, snow:<mm/h>, rain:<mm/h> or "
                   "dust:<g/m^3> (comma-separated items combine, e.g. snow:2.5,ground:snow)");
  }

  int run() override {
    const worlds::WorldDescription world = sim::loadWorldFile(world_file_);
    const SE3 start =
        SE3::fromXyYaw(world.start_pose.x(), world.start_pose.y(), world.start_pose.theta());
    const auto t_build = Clock::now();
    const sensors::EmbreeScene scene(world);
    const double build_s = seconds(Clock::now() - t_build);

    sensors::LidarConfig config;
    config.columns = columns_;
    config.rotation_hz = rate_hz_;
    config.threads = threads_;
    const sensors::ConstantTwistTrajectory truth = benchDrive(world, start);

    sensors::LidarConfig single = config;
    single.threads = 1;
    RecordingCaster recorder(scene);
    sensors::LidarModel replay(single, recorder, world, 1);
    const auto scanStart = [&](int i) { return Time::fromNanos(replay.scanPeriod().ns * i); };
    const std::vector<std::size_t> scan_end = recordScanRays(replay, recorder, truth, scans_);
    const std::vector<sensors::Ray>& recorded = recorder.rays();
    std::vector<float> distance(recorded.size());

    constexpr int kBlock = 4;
    sensors::LidarModel model(config, scene, world, 1);
    model.scan(truth, Time{}, -1);  // warm-up
    std::unique_ptr<sensors::LidarModel> weathered;
    if (!weather_.empty()) {
      weathered = std::make_unique<sensors::LidarModel>(config, scene, world, 1);
      weathered->setWeather(
          parseWeatherOption(weather_, world, start.translation().head<2>(), "--weather"), 1,
          Time{});
      weathered->scan(truth, Time{}, -1);
    }
    std::uint64_t w_points = 0, w_soft = 0, w_particle = 0;
    double w_s = 0.0, w_cpu_s = 0.0;
    std::uint64_t rays = 0, resolved = 0, beams = 0, points = 0;
    double model_s = 0.0, model_cpu_s = 0.0, raw_s = 0.0, raw_cpu_s = 0.0;
    for (int i0 = 0; i0 < scans_; i0 += kBlock) {
      const int i1 = std::min(scans_, i0 + kBlock);
      const double c0 = processCpuS();
      const auto t0 = Clock::now();
      for (int i = i0; i < i1; ++i) {
        points += model.scan(truth, scanStart(i), i).points.size();
        rays += model.lastStats().rays;
        resolved += model.lastStats().resolved_beams;
        beams += model.lastStats().central_rays;
      }
      model_s += seconds(Clock::now() - t0);
      model_cpu_s += processCpuS() - c0;
      if (weathered) {
        const double cw = processCpuS();
        const auto tw = Clock::now();
        for (int i = i0; i < i1; ++i) {
          w_points += weathered->scan(truth, scanStart(i), i).points.size();
          w_soft += weathered->lastStats().soft_returns;
          w_particle += weathered->lastStats().particle_returns;
        }
        w_s += seconds(Clock::now() - tw);
        w_cpu_s += processCpuS() - cw;
      }

      const std::size_t r0 = i0 > 0 ? scan_end[i0 - 1] : 0, r1 = scan_end[i1 - 1];
      const double c1 = processCpuS();
      const auto t1 = Clock::now();
      std::vector<std::thread> pool;
      const std::size_t chunk = (r1 - r0 + threads_ - 1) / threads_;
      for (int t = 0; t < threads_; ++t) {
        const std::size_t a = std::min(r1, r0 + t * chunk), b = std::min(r1, a + chunk);
        pool.emplace_back(
            [&, a, b] { scene.intersectRaw(recorded.data() + a, b - a, distance.data() + a); });
      }
      for (auto& th : pool) th.join();
      raw_s += seconds(Clock::now() - t1);
      raw_cpu_s += processCpuS() - c1;
    }
    if (recorded.size() != rays)
      throw CommandFailure("bench lidar: recorded ray count differs from the model's");

    const double scans_per_s = scans_ / model_s;
    const double rays_per_s = static_cast<double>(rays) / model_s;
    const double ratio = model_s / raw_s;
    const double rays_per_scan = static_cast<double>(rays) / scans_;
    const double resolved_fraction = static_cast<double>(resolved) / static_cast<double>(beams);
    if (json_) {
      nlohmann::json j = {{"world", world.name},
                          {"triangles", scene.triangleCount()},
                          {"scene_build_s", build_s},
                          {"threads", threads_},
                          {"columns", columns_},
                          {"beams", config.num_beams},
                          {"rotation_hz", rate_hz_},
                          {"scans", scans_},
                          {"scans_per_s", scans_per_s},
                          {"scans_per_s_cpu_bound", threads_ * scans_ / model_cpu_s},
                          {"rays_per_s", rays_per_s},
                          {"overhead_ratio", ratio},
                          {"overhead_ratio_cpu", model_cpu_s / raw_cpu_s},
                          {"rays_per_scan", rays_per_scan},
                          {"points_per_scan", static_cast<double>(points) / scans_},
                          {"resolved_beam_fraction", resolved_fraction},
                          {"raw_mrays_per_s", static_cast<double>(rays) / raw_s * 1e-6},
                          {"model_ms_per_scan", 1e3 * model_s / scans_},
                          {"raw_ms_per_scan", 1e3 * raw_s / scans_},
                          {"model_cpu_ms_per_scan", 1e3 * model_cpu_s / scans_},
                          {"raw_cpu_ms_per_scan", 1e3 * raw_cpu_s / scans_}};
      if (weathered) {
        j["weather"] = weather_;
        j["weather_ms_per_scan"] = 1e3 * w_s / scans_;
        j["weather_cpu_ms_per_scan"] = 1e3 * w_cpu_s / scans_;
        j["weather_ratio"] = w_s / model_s;
        j["weather_ratio_cpu"] = w_cpu_s / model_cpu_s;
        j["weather_points_per_scan"] = static_cast<double>(w_points) / scans_;
        j["weather_soft_returns_per_scan"] = static_cast<double>(w_soft) / scans_;
        j["weather_particle_returns_per_scan"] = static_cast<double>(w_particle) / scans_;
      }
      std::cout << j.dump() << "\n";
    } else {
      std::printf("world            %s (%zu triangles, built in %.2f s)\n", world.name.c_str(),
                  scene.triangleCount(), build_s);
      std::printf("lidar            %d x %d at %.0f Hz, %d threads\n", columns_, config.num_beams,
                  rate_hz_, threads_);
      std::printf(
          "scans_per_s      %.1f  (%.2f ms per scan, %d scans); %.1f on %d free cores (%.2f ms "
          "of CPU per scan)\n",
          scans_per_s, 1e3 * model_s / scans_, scans_, threads_ * scans_ / model_cpu_s, threads_,
          1e3 * model_cpu_s / scans_);
      std::printf(
          "rays_per_s       %.2f M (%.0f rays, %.0f points per scan; %.1f%% of beams "
          "resolved into sub-rays)\n",
          rays_per_s * 1e-6, rays_per_scan, static_cast<double>(points) / scans_,
          100.0 * resolved_fraction);
      std::printf(
          "overhead_ratio   %.3f  (bare rtcIntersect1 over the same rays: %.2f ms per scan); "
          "cpu %.3f\n",
          ratio, 1e3 * raw_s / scans_, model_cpu_s / raw_cpu_s);
      if (weathered) {
        std::printf(
            "weather          %s: %.2f ms per scan (%.2f ms of CPU) against %.2f (%.2f) clear; "
            "%.0f points per scan (%.0f from the medium, %.0f from particles)\n",
            weather_.c_str(), 1e3 * w_s / scans_, 1e3 * w_cpu_s / scans_, 1e3 * model_s / scans_,
            1e3 * model_cpu_s / scans_, static_cast<double>(w_points) / scans_,
            static_cast<double>(w_soft) / scans_, static_cast<double>(w_particle) / scans_);
        std::printf("weather_ratio    %.3f  (weather / clear scan time); cpu %.3f\n", w_s / model_s,
                    w_cpu_s / model_cpu_s);
      }
    }
    return 0;
  }

 private:
  static double seconds(Clock::duration d) { return std::chrono::duration<double>(d).count(); }
  bool json_ = false;
  std::string world_file_ = "scenarios/worlds/parking_loop.yaml";
  int scans_ = 20;
  int threads_ = 2;
  int columns_ = 1024;
  double rate_hz_ = 10.0;
  std::string weather_;
};

}  // namespace

RTR_REGISTER_COMMAND(BenchLidarCommand, "bench lidar",
                     "LiDAR model speed: scans/s, rays/s and overhead over raw Embree on the same "
                     "rays");

}  // namespace rtr::cli
