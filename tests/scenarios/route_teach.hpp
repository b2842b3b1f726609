#pragma once
// A scenario's teach drive with the scenario's vehicle (the Bullet Warthog for the field routes) and
// route pilot through the scheduler, without sensors (they do not change the drive: the pilot reads
// the true pose). Used by the route teach tests.
#include <optional>
#include <string>

#include "sim/pilot.hpp"
#include "sim/route_path.hpp"
#include "sim/scenario.hpp"
#include "sim/sensor_suite.hpp"

namespace rtr::sim::test {

struct TeachOutcome {
  bool completed = false;  ///< The pilot drove its whole distance and stopped.
  bool stuck = false;      ///< The pilot gave up (the robot stopped advancing).
  double progress_m = 0.0;
  double route_length_m = 0.0;
  double distance_m = 0.0;
  double sim_time_s = 0.0;
  int collisions = 0;
  Vec3 final_position = Vec3::Zero();
};

inline TeachOutcome driveTeach(const std::filesystem::path& scenario_file,
                               std::optional<std::uint64_t> seed = std::nullopt) {
  Scenario sc = loadScenario(scenario_file);
  if (seed) sc.seed = *seed;
  sc.simulation.radar_workers = 0;
  TeachRig rig = buildTeachRig(sc);
  SimulatorParts parts;
  parts.plant = rig.plant.get();
  Simulator sim(sc.simulation, std::move(parts));
  const RoutePath route(rig.world->route);
  RoutePilot pilot(sc.teach().pilot, route, sim.truth(), sc.seed, sc.simulation.control_period_s);
  sim.setCommandSource(pilot);
  const RunResult r = sim.run();
  TeachOutcome out;
  out.stuck = pilot.stuck();
  out.completed = r.status == RunStatus::kFinished && pilot.done() && !pilot.stuck();
  out.progress_m = pilot.progress();
  out.route_length_m = route.length();
  out.distance_m = r.distance_m;
  out.sim_time_s = r.sim_time.seconds();
  out.collisions = r.final_state.collisions;
  out.final_position = r.final_state.T_world_robot.translation();
  return out;
}

}  // namespace rtr::sim::test
