#include "sim/repeat_phase.hpp"

#include <unistd.h>

#include <algorithm>
#include <cstdint>
#include <fstream>
#include <optional>

#include "sim/cpu_clock.hpp"
#include "sim/csv_writer.hpp"
#include "sim/environment.hpp"
#include "sim/faults.hpp"
#include "sim/navigator_link.hpp"
#include "sim/phase_record.hpp"
#include "sim/repeat_commander.hpp"
#include "sim/run_directory.hpp"

namespace rtr::sim {
namespace {

/// Resident set size now (MiB) from /proc/self/statm (Linux); 0 where it cannot be read.
double residentMib() {
  std::ifstream statm("/proc/self/statm");
  long pages_total = 0, pages_resident = 0;
  if (!(statm >> pages_total >> pages_resident)) return 0.0;
  return static_cast<double>(pages_resident) * static_cast<double>(sysconf(_SC_PAGESIZE)) /
         (1024.0 * 1024.0);
}

/// The clocks at the start of a repeat (timing only).
struct RepeatClocks {
  SessionClock::time_point wall = SessionClock::now();
  double process_cpu_s = processCpuSeconds();
  double thread_cpu_s = threadCpuSeconds();
};

struct RepeatWorld {
  std::shared_ptr<SimWorld> world;
  int edits = 0;  ///< Made by the phase's world faults.
  RepeatEnvironment environment;
  DriveWeather weather;
};

/// The teach's world, or a copy changed by the phase's world faults (moved objects, obstacles,
/// ice) and the repeat's environment (the day's change, the wind on the grass); then the phase's
/// ground state.
RepeatWorld repeatWorld(const SessionContext& session, const Phase& phase, std::uint64_t seed) {
  const Scenario& sc = session.scenario;
  RepeatWorld out;
  out.world = session.world;
  if (phase.faults.changesWorld() || sc.environment.changes(session.world->world)) {
    worlds::WorldDescription changed = session.world->world;
    out.edits = applyWorldFaults(phase.faults, changed);
    out.environment = applyEnvironment(sc.environment, seed, changed);
    if (out.edits > 0 || out.environment.changed()) {
      out.world = buildSimWorld(std::move(changed));
    }
  }
  out.weather = driveWeather(phase.weather, out.world->world, seed);
  out.world = withGroundState(std::move(out.world), out.weather);
  return out;
}

/// The repeat's CPU split: the simulation thread's measured stages, its remainder, and the other
/// threads (process minus simulation thread).
CpuBreakdown cpuBreakdown(double process_s, double sim_thread_s, const NavigatorLink& link,
                          double command_s, double physics_s) {
  CpuBreakdown b;
  b.worker_threads_s = std::max(0.0, process_s - sim_thread_s);
  b.navigator_scans_s = link.scansCpuSeconds();
  b.navigator_gyro_s = link.gyroCpuSeconds();
  b.command_s = command_s;
  b.physics_s = physics_s;
  b.other_s = std::max(
      0.0, sim_thread_s - b.navigator_scans_s - b.navigator_gyro_s - command_s - physics_s);
  return b;
}

/// Wall, CPU and waits of the repeat since `start` (metrics.json `timing`).
void measureTiming(const RepeatClocks& start, const RunResult& r, const NavigatorLink& link,
                   const RepeatCommander& commander, RepeatScore& score) {
  score.wall_time_s = secondsSince(start.wall);
  score.cpu_time_s = processCpuSeconds() - start.process_cpu_s;
  const double sim_thread_cpu_s = threadCpuSeconds() - start.thread_cpu_s;
  score.cpu = cpuBreakdown(score.cpu_time_s, sim_thread_cpu_s, link, commander.commandCpuSeconds(),
                           r.physics_cpu_s);
  score.sim_thread_wait_s = std::max(0.0, score.wall_time_s - sim_thread_cpu_s);
  score.render_wait_s = r.render_wait_s;
  score.command_wait_s =
      std::max(0.0, commander.commandWallSeconds() - commander.commandCpuSeconds());
  score.resident_mib = residentMib();
}

/// What the stack, the simulator and the fault injection counted.
std::map<std::string, int> repeatCounters(const navigation::NavigatorStatus& st, const RunResult& r,
                                          const FaultCounts& fc, const FaultyGps& gps,
                                          const FaultyCommands& commands, int world_edits) {
  return {{"halts", st.halts},
          {"localization_failures", st.localization_failures},
          {"odometry_failures", st.odometry_failures},
          {"mpc_failures", st.mpc_failures},
          {"scans_received", st.scans},
          {"scans_processed", st.scans_processed},
          // Points the stack extracted from them (scan_points / scans_processed: per scan).
          {"scan_points", static_cast<int>(std::min<std::int64_t>(st.scan_points, INT32_MAX))},
          {"rejected_commands", r.final_state.rejected_commands},
          {"collisions", r.final_state.collisions},
          {"fault_radar_dropped", fc.radar_dropped},
          {"fault_radar_corrupted", fc.radar_corrupted},
          {"fault_gyro_dropped", fc.gyro_dropped},
          {"fault_gyro_biased", fc.gyro_biased},
          {"fault_gps_blocked", gps.blocked()},
          {"fault_nan_commands", commands.injected()},
          {"world_edits", world_edits}};
}

/// How the repeat went, by the commander's account (and the simulator's time limit).
void recordOutcome(const RepeatCommander& commander, const RunResult& r, RepeatScore& score) {
  score.interventions = commander.interventions();
  score.completed = commander.completed();
  score.outcome = commander.outcome();
  if (r.status == RunStatus::kTimeLimit) score.outcome = "time_limit";
  score.sim_time_s = r.sim_time.seconds();
}

/// One repeat's closed loop: the phase's models in its world, the faults between them and the
/// Navigator, and the commander deciding who drives; members in the order they are wired.
class RepeatLoop {
 public:
  RepeatLoop(const SessionContext& session, const Phase& phase, std::uint64_t seed,
             const RepeatWorld& world, const std::filesystem::path& dir)
      : session_(session),
        phase_(phase),
        rig_(buildRig(session.scenario, world.world, seed,
                      session.T_world_start * phase.start_offset.toSE3(),
                      sessionSensors(session.scenario), world.weather)),
        gps_(phase.faults, *rig_.gps),
        sim_(phaseSimConfig(session.scenario), partsOf(rig_, session.scenario, &gps_)),
        nav_(navigatorConfig(session.scenario, session.options.software_version)),
        points_(pointsFile(session.scenario, dir)),
        link_(nav_, stackSensorMount(session.scenario), points_ ? &*points_ : nullptr),
        faulty_(phase.faults, link_, seed),
        stack_(nav_),
        // The teach map's frame is the robot's pose when the teach odometry started: the start.
        commander_(stack_, phase, session.route, sim_.truth(), seed,
                   session.scenario.simulation.control_period_s, session.T_world_start),
        recorder_(commander_.driver()),
        commands_(phase.faults, commander_) {
    nav_.startRepeat(session.map_path);
    sim_.addConsumer(faulty_);
    sim_.addObserver(recorder_);
    sim_.setCommandSource(commands_);
  }

  /// Runs the repeat; progress reports as repeat `index` of the session.
  RunResult run(int index, const RepeatClocks& clocks) {
    if (const auto& progress = session_.options.progress) {
      sim_.setProgressCallback([&](const Progress& p) {
        progress({"repeat", index, session_.total_repeats, p, session_.route.length(),
                  secondsSince(clocks.wall), commander_.interventions()});
      });
    }
    const RunResult r = sim_.run(session_.options.stop);
    if (r.status != RunStatus::kInterrupted && points_) points_->close();
    return r;
  }

  /// Scores the finished repeat against the teach and writes its files into `dir`.
  RepeatScore score(const TeachReferences& teach, const RunResult& r, const RepeatWorld& world,
                    const std::filesystem::path& dir) const {
    ScoredRepeat scored = scoreRepeat(recorder_.record(), commander_.estimates(), teach,
                                      phase_.driver == RepeatDriver::kPilot,
                                      session_.scenario.navigator.mpc.model.corridor_m);
    writeRepeatFiles(dir, recorder_.record(), scored, commander_.estimates(), commander_.solves());
    RepeatScore& score = scored.score;
    recordOutcome(commander_, r, score);
    score.counters =
        repeatCounters(nav_.status(), r, faulty_.counts(), gps_, commands_, world.edits);
    score.environment = world.environment.json();
    if (world.weather.weather.present()) {
      score.weather = world.weather.json();
      score.weather_summary = world.weather.summary();
    }
    score.label = phase_.label;
    return std::move(score);
  }

  void measure(const RepeatClocks& clocks, const RunResult& r, RepeatScore& score) const {
    measureTiming(clocks, r, link_, commander_, score);
  }

 private:
  /// repeat_<k>/points.bin when the scenario records the points (the directory is made here).
  static std::optional<PointsWriter> pointsFile(const Scenario& sc,
                                                const std::filesystem::path& dir) {
    std::filesystem::create_directories(dir);
    if (!sc.recording.points) return std::nullopt;
    return PointsWriter(dir / "points.bin");
  }

  const SessionContext& session_;
  const Phase& phase_;
  TeachRig rig_;
  FaultyGps gps_;
  Simulator sim_;
  navigation::Navigator nav_;
  std::optional<PointsWriter> points_;
  NavigatorLink link_;
  FaultyConsumer faulty_;
  NavigatorStack stack_;
  RepeatCommander commander_;
  PhaseRecorder recorder_;
  FaultyCommands commands_;
};

}  // namespace

RepeatResult runRepeat(const SessionContext& session, const Phase& phase, int index,
                       const TeachReferences& teach, const std::filesystem::path& dir) {
  const RepeatClocks clocks;
  const std::uint64_t seed = phaseSeed(session.scenario.seed, index);
  const RepeatWorld world = repeatWorld(session, phase, seed);
  RepeatLoop loop(session, phase, seed, world, dir);
  const RunResult r = loop.run(index, clocks);
  if (r.status == RunStatus::kInterrupted) return {RunStatus::kInterrupted, {}};
  RepeatResult result{r.status, loop.score(teach, r, world, dir)};
  result.score.index = index;
  loop.measure(clocks, r, result.score);
  return result;
}

}  // namespace rtr::sim
