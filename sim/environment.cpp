#include "sim/environment.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "autonomy/common/config_error.hpp"
#include "autonomy/common/random.hpp"

namespace rtr::sim {
namespace {
constexpr double kDeg = std::numbers::pi / 180.0;
}  // namespace

void EnvironmentConfig::validate() const {
  const worlds::Interval& g = grass_lean_deg;
  checkConfig(std::isfinite(g.min) && std::isfinite(g.max) && 0.0 <= g.min && g.min <= g.max &&
                  g.max <= 60.0,
              "grass_lean_deg", "must be [min, max] with 0 <= min <= max <= 60 deg");
  checkConfig(std::isfinite(grass_lean_jitter_deg) && grass_lean_jitter_deg >= 0.0 &&
                  grass_lean_jitter_deg <= 30.0,
              "grass_lean_jitter_deg", "must be in [0, 30] deg");
}

bool EnvironmentConfig::changes(const worlds::WorldDescription& world) const {
  if (!changesWorld()) return false;
  return std::any_of(world.meshes.begin(), world.meshes.end(),
                     [&](const worlds::Mesh& m) { return worlds::isTallGrass(world, m); });
}

std::map<std::string, double> RepeatEnvironment::json() const {
  return {{"grass_lean_deg", grass_lean_deg},
          {"grass_heading_deg", grass_heading_deg},
          {"grass_sheets_leaned", grass_sheets_leaned}};
}

RepeatEnvironment applyEnvironment(const EnvironmentConfig& config, std::uint64_t repeat_seed,
                                   worlds::WorldDescription& world) {
  config.validate();
  RepeatEnvironment out;
  if (!config.changesWorld()) return out;
  Rng rng = makeRng(repeat_seed, "environment/wind");
  worlds::GrassLean lean;
  lean.lean_rad = rng.uniform(config.grass_lean_deg.min, config.grass_lean_deg.max) * kDeg;
  lean.heading_rad = rng.uniform(-std::numbers::pi, std::numbers::pi);
  lean.jitter_rad = config.grass_lean_jitter_deg * kDeg;
  out.grass_lean_deg = lean.lean_rad / kDeg;
  out.grass_heading_deg = lean.heading_rad / kDeg;
  out.grass_sheets_leaned = worlds::leanGrass(world, lean, rng);
  return out;
}

}  // namespace rtr::sim
