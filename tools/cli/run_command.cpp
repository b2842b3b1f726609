// rtr run SCENARIO.yaml: the main job, a scored teach-and-repeat scenario (sim/session.hpp).
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <ctime>
#include <filesystem>
#include <iostream>
#include <nlohmann/json.hpp>

#include "sim/scenario.hpp"
#include "sim/session.hpp"
#include "tools/cli/command.hpp"
#include "tools/cli/report.hpp"
#include "tools/cli/version.hpp"
#include "tools/cli/weather_scans.hpp"
#include "tools/cli/world_render.hpp"

namespace rtr::cli {
namespace {

std::atomic<bool> g_stop{false};
extern "C" void onRunSignal(int) { g_stop.store(true); }

/// runs/<scenario>/<UTC yyyymmddThhmmssZ> (docs/architecture.md §4.9).
std::filesystem::path defaultRunDir(const std::string& scenario) {
  const std::time_t now = std::time(nullptr);
  std::tm utc{};
  gmtime_r(&now, &utc);
  char stamp[32];
  std::strftime(stamp, sizeof stamp, "%Y%m%dT%H%M%SZ", &utc);
  return std::filesystem::path("runs") / scenario / stamp;
}

class RunCommand : public Command {
 public:
  void configure(CLI::App& app) override {
    app.add_option("scenario", scenario_, "scenario YAML file (e.g. scenarios/parking_loop.yaml)")
        ->required();
    app.add_option("--repeats", repeats_,
                   "number of repeats (replaces the scenario's repeat count)")
        ->check(CLI::Range(0, 100));
    app.add_option("--seed", seed_, "scenario seed (replaces the scenario's seed)");
    app.add_option("--set", sets_,
                   "override any scenario key: KEY=VALUE, e.g. "
                   "autonomy.detector.bfar_b=300 or autonomy.mpc.weights.position=20 (repeatable)");
    app.add_option("-o,--output", output_, "run directory (default runs/<scenario>/<UTC time>)");
    app.add_flag("--force", force_, "replace the run directory if it exists");
    app.add_flag("--no-report", no_report_,
                 "skip report.html and its figures (rtr report can make them later)");
    app.add_flag("--json", json_, "print metrics.json on stdout instead of the table");
    auto* progress = app.add_flag("--progress", progress_,
                                  "print progress on stderr even when it is not a terminal");
    app.add_flag("--quiet", quiet_, "no progress line")->excludes(progress);
  }

  int run() override {
    if (!std::filesystem::exists(scenario_))
      throw CommandFailure(scenario_ + ": scenario file not found");
    sim::Scenario scenario = sim::loadScenario(scenario_, sets_);  // file:line:column errors
    sim::ScenarioOverrides overrides;
    if (seed_) overrides.seed = *seed_;
    if (repeats_) overrides.repeats = *repeats_;
    sim::applyOverrides(scenario, overrides);

    sim::SessionOptions options;
    options.output =
        output_.empty() ? defaultRunDir(scenario.name) : std::filesystem::path(output_);
    options.replace = force_;
    options.software_version = std::string(versionString()) + " (git " + gitRevision() + ")";
    options.stop = &g_stop;
    const bool tty = ::isatty(STDERR_FILENO) != 0;
    if (!quiet_ && (progress_ || tty)) options.progress = progressPrinter(tty);
    options.before_commit = [this, &scenario](const std::filesystem::path& dir,
                                              const worlds::WorldDescription& world) {
      MapOptions map;
      map.legend = false;
      map.route = false;  // the report draws the paths coloured by error over it
      map.px_per_m = 8.0;
      writeMapGeoref(writeMapPng(world, dir / "world_map.png", map), dir / "world_map.json");
      writeRunWeatherScans(scenario, world, dir);  // weather_scans.png when a drive had weather
      if (!no_report_) writeReport({dir}, dir);    // CommandFailure with the script's message
    };

    const auto wall_start = std::chrono::steady_clock::now();
    std::signal(SIGINT, onRunSignal);
    std::signal(SIGTERM, onRunSignal);
    const sim::SessionResult result = sim::runSession(scenario, options);
    std::signal(SIGINT, SIG_DFL);
    std::signal(SIGTERM, SIG_DFL);
    if (options.progress && tty) std::cerr << "\n";
    if (result.status == sim::RunStatus::kInterrupted) {
      std::cerr << "rtr: run interrupted; no run directory was completed at "
                << options.output.string() << "\n";
      return 130;
    }
    const double wall_s =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
    if (json_) {
      std::cout << sim::metricsJson(result.info, result.repeats).dump(2) << "\n";
      return 0;
    }
    std::cout << result.table << "\n";
    const sim::RepeatScore all = sim::poolScores(result.repeats);
    std::printf(
        "teach %.1f m, %d vertices, map %.2f MB; repeats %.1f m in %.1f s of sim time, "
        "%.1f s wall (%.1fx real time); whole run %.1f s wall\n",
        result.info.teach_distance_m, result.info.teach_vertices,
        static_cast<double>(result.info.map_bytes) / 1e6, all.distance_m, all.sim_time_s,
        all.wall_time_s, all.wall_time_s > 0.0 ? all.sim_time_s / all.wall_time_s : 0.0, wall_s);
    if (all.sim_time_s > 0.0) {
      // CPU per simulated second of the repeats, by stage (metrics.json timing.cpu_breakdown_s).
      const double k = 1e3 / all.sim_time_s;
      const sim::CpuBreakdown& c = all.cpu;
      std::printf(
          "repeat CPU per simulated second: %.0f ms (other threads %.0f, scans %.0f, "
          "gyro %.0f, commands %.0f, physics %.0f, other %.0f)\n",
          k * c.total(), k * c.worker_threads_s, k * c.navigator_scans_s, k * c.navigator_gyro_s,
          k * c.command_s, k * c.physics_s, k * c.other_s);
      // Where the rest of the wall time went (metrics.json timing.simulation_thread_wait_s).
      std::printf(
          "simulation thread idle %.1f s of the repeats' %.1f s wall: %.1f s waiting for "
          "radar renders, %.1f s in the commands (the Navigator's scan results), %.1f s "
          "preempted elsewhere\n",
          all.sim_thread_wait_s, all.wall_time_s, all.render_wait_s, all.command_wait_s,
          std::max(0.0, all.sim_thread_wait_s - all.render_wait_s - all.command_wait_s));
    }
    std::printf("run directory: %s\n", result.directory.c_str());
    return 0;
  }

 private:
  std::function<void(const sim::SessionProgress&)> progressPrinter(bool tty) const {
    return [tty](const sim::SessionProgress& p) {
      const double rtf = p.wall_time_s > 0.0 ? p.sim.sim_time.seconds() / p.wall_time_s : 0.0;
      const double fraction =
          p.route_length_m > 0.0 ? std::min(1.0, p.sim.distance_m / p.route_length_m) : 0.0;
      const double left = fraction > 1e-3 ? p.wall_time_s * (1.0 - fraction) / fraction : 0.0;
      char phase[32];
      if (p.repeat == 0) {
        std::snprintf(phase, sizeof phase, "teach");
      } else {
        std::snprintf(phase, sizeof phase, "repeat %d/%d", p.repeat, p.repeats);
      }
      char line[200];
      std::snprintf(line, sizeof line,
                    "%s: sim %6.1f s  %6.1f m (%3.0f%%)  %5.1fx real time  %3.0f s left  "
                    "interventions %d",
                    phase, p.sim.sim_time.seconds(), p.sim.distance_m, 100.0 * fraction, rtf, left,
                    p.interventions);
      std::cerr << (tty ? "\r" : "") << line << (tty ? "\033[K" : "\n") << std::flush;
    };
  }

  std::string scenario_, output_;
  std::vector<std::string> sets_;
  std::optional<int> repeats_;
  std::optional<std::uint64_t> seed_;
  bool force_ = false, json_ = false, progress_ = false, quiet_ = false, no_report_ = false;
};

}  // namespace

RTR_REGISTER_COMMAND(RunCommand, "run", "run a scored teach-and-repeat scenario");

}  // namespace rtr::cli
