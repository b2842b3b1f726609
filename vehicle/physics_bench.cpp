#include "vehicle/physics_bench.hpp"

#include <chrono>
#include <cmath>

#include "autonomy/common/cpu_clock.hpp"
#include "vehicle/bullet_scene.hpp"
#include "vehicle/warthog.hpp"

namespace rtr::vehicle {
namespace {

using Clock = std::chrono::steady_clock;

double secondsSince(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

}  // namespace

PhysicsBenchResult benchPhysics(const worlds::WorldDescription& world, const WarthogConfig& config,
                                double sim_s) {
  PhysicsBenchResult r;
  const SE3 start = world.start_pose.toSE3();
  r.steps = static_cast<std::int64_t>(std::llround(sim_s / config.step_s));
  r.sim_s = static_cast<double>(r.steps) * config.step_s;

  Warthog robot(world, config, start);
  Vec3 last = robot.state().T_world_robot.translation();
  const int command_every = static_cast<int>(std::lround(0.1 / config.step_s));
  auto t0 = Clock::now();
  const double cpu0 = threadCpuSeconds();
  for (std::int64_t k = 0; k < r.steps; ++k) {
    if (k % command_every == 0) {
      const double t = static_cast<double>(k) * config.step_s;
      robot.command({robot.state().stamp, 1.0, 0.1 * std::sin(0.2 * t)});
    }
    robot.step();
    const Vec3 p = robot.state().T_world_robot.translation();
    r.distance_m += (p - last).norm();
    last = p;
  }
  r.cpu_s = threadCpuSeconds() - cpu0;
  r.wall_s = secondsSince(t0);
  r.real_time_factor = r.sim_s / r.cpu_s;
  r.wall_real_time_factor = r.sim_s / r.wall_s;
  r.us_per_step = 1e6 * r.cpu_s / static_cast<double>(r.steps);

  // Baselines on a scene of the same world: the rigid-body step alone, then the rays alone.
  BulletScene scene(world, config, robot.state().T_world_robot * SE3(SO3(), config.com_robot_m));
  scene.chassis().setGravity(btVector3(0, 0, 0));
  double c0 = threadCpuSeconds();
  for (std::int64_t k = 0; k < r.steps; ++k) scene.step(config.step_s);
  r.bullet_step_us = 1e6 * (threadCpuSeconds() - c0) / static_cast<double>(r.steps);

  const Vec3 hub = robot.state().T_world_robot.translation();
  const int rays = kNumWheels * config.tyre_rays;
  int hits = 0;
  c0 = threadCpuSeconds();
  for (std::int64_t k = 0; k < r.steps; ++k) {
    for (int j = 0; j < rays; ++j) {
      const Vec3 from = hub + Vec3(0.01 * j, 0.001 * static_cast<double>(k % 1000), 0.1);
      hits +=
          scene.castTerrain(from, from - Vec3(0.0, 0.0, config.wheel_radius_m + 0.1)).hit ? 1 : 0;
    }
  }
  r.terrain_rays_us = 1e6 * (threadCpuSeconds() - c0) / static_cast<double>(r.steps);
  if (hits < 0) r.terrain_rays_us = 0.0;  // keeps the loop observable
  return r;
}

}  // namespace rtr::vehicle
