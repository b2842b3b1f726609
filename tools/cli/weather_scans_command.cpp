// rtr weather scans WORLD.yaml [--pose x,y,yaw] [--weather SPEC]... -o FILE.png: the LiDAR and the
// radar standing at one pose in clear weather and in each --weather (tools/cli/weather_scans.hpp
// draws the picture; tools/cli/weather_option.hpp reads SPEC). Prints each row's LiDAR counts.
#include <cstdio>

#include "sim/config_archive.hpp"
#include "sim/sensor_suite.hpp"
#include "sim/world_file.hpp"
#include "sim/yaml_reader.hpp"
#include "tools/cli/command.hpp"
#include "tools/cli/pose_option.hpp"
#include "tools/cli/set_options.hpp"
#include "tools/cli/weather_option.hpp"
#include "tools/cli/weather_scans.hpp"

namespace rtr::cli {
namespace {

class WeatherScansCommand : public Command {
 public:
  void configure(CLI::App& app) override {
    app.add_option("world", world_, "world YAML file (e.g. scenarios/worlds/parking_loop.yaml)")
        ->required();
    app.add_option("--pose", pose_,
                   "where the robot stands: x,y,yaw (m, m, rad; default: the route's start)");
    app.add_option("--weather", weathers_,
                   "a weather row, comma-separated KIND:VALUE items: fog:<visibility m>, "
                   "snow:<mm/h>, rain:<mm/h>, dust:<g/m^3> (a cloud over the pose), "
                   "ground:dry|wet|snow, temperature:<deg C> (repeatable; default: fog:30 and "
                   "snow:2.5,temperature:-3)");
    app.add_option("--columns", columns_, "LiDAR columns per rotation: 512, 1024 or 2048");
    app.add_option("--seed", seed_, "noise and particle seed");
    app.add_option("--set", sets_,
                   "override a sensor setting as in a scenario's sensors: section, e.g. "
                   "sensors.lidar.weather_effects.pulse_half_power_width_ns=5 (repeatable)");
    app.add_option("-o,--output", output_,
                   "the picture: FILE.png, or FILE.jpg (smaller, for documents)")
        ->required();
  }

  // The `sensors.lidar.*` and `sensors.radar.*` keys of --set, read by the scenario's reader
  // (unknown keys and bad values fail with the key).
  void applySensorSets(sensors::LidarConfig& lidar, sensors::RadarConfig& radar) const {
    if (!sets_.empty()) {
      sim::YamlReader root =
          setOptionsDocument(sets_, "sensors.lidar.weather_effects.overlap_full_m=2");
      if (const auto sensors = root.optionalChild("sensors")) {
        if (const auto l = sensors->optionalChild("lidar")) sim::readConfig(*l, lidar);
        if (const auto r = sensors->optionalChild("radar")) sim::readConfig(*r, radar);
        sensors->finish();
      }
      root.finish();
    }
    lidar.validate();
    radar.validate();
  }

  int run() override {
    const worlds::WorldDescription world = sim::loadWorldFile(world_);
    const SE2& s = world.start_pose;
    const SE3 T_world_robot =
        pose_.empty() ? standingPose(world, s.x(), s.y(), s.theta()) : standingPose(world, pose_);
    std::vector<WeatherScanCase> cases(1);
    cases[0].label = "clear";
    for (const std::string& spec : weathers_) {
      WeatherScanCase c;
      c.weather.weather =
          parseWeatherOption(spec, world, T_world_robot.translation().head<2>(), "--weather");
      c.weather.seed = seed_;
      c.label = c.weather.summary();
      cases.push_back(c);
    }
    sensors::LidarConfig lidar;
    lidar.columns = columns_;
    sensors::RadarConfig radar;
    applySensorSets(lidar, radar);
    const auto rows = writeWeatherScans(lidar, radar, sim::buildSimWorld(world), T_world_robot,
                                        cases, seed_, output_);
    for (const WeatherScanRow& r : rows) {
      std::printf("%-48s %7zu LiDAR points, %7llu from the medium, %7llu from particles\n",
                  r.label.c_str(), r.lidar_points,
                  static_cast<unsigned long long>(r.medium_returns),
                  static_cast<unsigned long long>(r.particle_returns));
    }
    std::fprintf(stderr, "weather scans: %zu rows in %s\n", rows.size(), output_.c_str());
    return 0;
  }

 private:
  std::string world_, pose_, output_;
  std::vector<std::string> sets_;
  std::vector<std::string> weathers_{"fog:30", "snow:2.5,temperature:-3"};
  int columns_ = 512;
  std::uint64_t seed_ = 1;
};

}  // namespace

RTR_REGISTER_COMMAND(WeatherScansCommand, "weather scans",
                     "a picture of the LiDAR and the radar at one pose in clear weather and in "
                     "fog, snow, rain or dust");

}  // namespace rtr::cli
