#pragma once
// Pictures of weather as both sensors see it (`rtr weather scans`, and weather_scans.png in a run
// directory whose drives had weather): the robot standing at one pose, one row per weather case
// (clear first), each row holding
//   - the LiDAR scan from above (+-40 m, x forward up, y left to the left, as in the radar's
//     Cartesian picture) and from the side (a corridor |y| < 8 m seen from the right, x forward to
//     the right, height drawn at twice the horizontal scale), points coloured by range;
//   - the radar scan of the same pose (sensors::renderCartesian, +-75 m).
// Each row's title gives the LiDAR's point count and how many came from the medium (fog, dust)
// and from particles (snow flakes, rain drops).
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "sensors/lidar/lidar_model.hpp"
#include "sensors/radar/radar_model.hpp"
#include "sim/phase_weather.hpp"

namespace rtr::sim {
struct Scenario;
struct SimWorld;
}  // namespace rtr::sim

namespace rtr::cli {

struct WeatherScanCase {
  std::string label;          ///< The row's title, e.g. DriveWeather::summary().
  sim::DriveWeather weather;  ///< Its media, ground state and particle seed.
};

struct WeatherScanRow {
  std::string label;
  std::size_t lidar_points = 0;
  std::uint64_t medium_returns = 0;    ///< LiDAR returns from fog or dust.
  std::uint64_t particle_returns = 0;  ///< LiDAR returns from snow flakes or rain drops.
};

/// Scans both sensors (models built from `lidar` and `radar`, noise seeded with `seed`) standing
/// at `T_world_robot` in each case's weather, on `world` with the case's ground state applied,
/// and writes the picture to `png` (CommandFailure when it cannot be written).
std::vector<WeatherScanRow> writeWeatherScans(const sensors::LidarConfig& lidar,
                                              const sensors::RadarConfig& radar,
                                              const std::shared_ptr<sim::SimWorld>& world,
                                              const SE3& T_world_robot,
                                              const std::vector<WeatherScanCase>& cases,
                                              std::uint64_t seed, const std::filesystem::path& png);

/// For a run of `scenario` in `world` whose drives had weather: weather_scans.png in the run
/// directory `dir`, the scenario's LiDAR and radar in clear weather and in each distinct weather
/// of its drives (each with the seed of the first drive that had it), standing level on the teach
/// path: over the first dust cloud's centre when there is one, else halfway along the teach
/// (dir/teach/truth.csv). Returns false, writing nothing, when no drive had weather.
bool writeRunWeatherScans(const sim::Scenario& scenario, const worlds::WorldDescription& world,
                          const std::filesystem::path& dir);

}  // namespace rtr::cli
