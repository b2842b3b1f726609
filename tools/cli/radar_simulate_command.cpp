// rtr radar simulate WORLD.yaml --pose x,y,yaw [--speed v] [--count N] [--seed S] -o DIR:
// Boreas polar PNGs (DIR/radar/<us>.png) of the default radar on a standing (speed 0) or
// straight-driving robot, for quick looks and for tuning detectors on synthetic scans.
#include <cstdio>
#include <filesystem>

#include "sensors/constant_twist_trajectory.hpp"
#include "sensors/radar/boreas_png.hpp"
#include "sensors/radar/radar_model.hpp"
#include "sensors/raycast/embree_scene.hpp"
#include "sim/config_archive.hpp"
#include "sim/world_file.hpp"
#include "sim/yaml_reader.hpp"
#include "tools/cli/command.hpp"
#include "tools/cli/pose_option.hpp"
#include "tools/cli/set_options.hpp"

namespace rtr::cli {
namespace {

class RadarSimulateCommand : public Command {
 public:
  void configure(CLI::App& app) override {
    app.add_option("world", world_, "world YAML file (e.g. scenarios/worlds/parking_loop.yaml)")
        ->required();
    app.add_option("--pose", pose_, "start pose of the robot: x,y,yaw (m, m, rad)")->required();
    app.add_option("--speed", speed_, "forward speed (m/s), 0 = standing");
    app.add_option("--count", count_, "number of scans")->check(CLI::Range(1, 100000));
    app.add_option("--seed", seed_, "radar noise seed");
    app.add_option("-o,--output", output_, "output folder (scans go to OUTPUT/radar/)")->required();
    app.add_option("--set", sets_,
                   "override a radar setting as in a scenario's sensors.radar: section, e.g. "
                   "sensors.radar.psf_width_bins=9 (repeatable)");
  }

  // The `sensors.radar.*` keys of --set, read by the scenario's reader (unknown keys and bad
  // values fail with the key).
  void applyRadarSets(sensors::RadarConfig& config) const {
    if (sets_.empty()) return;
    sim::YamlReader root = setOptionsDocument(sets_, "sensors.radar.psf_width_bins=9");
    if (const auto sensors = root.optionalChild("sensors")) {
      if (const auto radar = sensors->optionalChild("radar")) sim::readConfig(*radar, config);
      sensors->finish();
    }
    root.finish();
    config.validate();
  }

  int run() override {
    const worlds::WorldDescription world = sim::loadWorldFile(world_);
    const auto scene = sensors::makeEmbreeScene(world);
    sensors::RadarConfig config;
    applyRadarSets(config);
    sensors::RadarModel model(config, *scene, world, seed_);
    const SE3 start = standingPose(world, pose_);
    Vec6 twist = Vec6::Zero();
    twist(0) = speed_;
    const sensors::ConstantTwistTrajectory truth(start, twist);
    const std::filesystem::path dir = std::filesystem::path(output_) / "radar";
    std::filesystem::create_directories(dir);
    for (int i = 0; i < count_; ++i) {
      const RadarScan scan = model.scan(truth, Time::fromNanos(model.scanPeriod().ns * i), i);
      const auto file = dir / sensors::boreasFileName(scan);
      sensors::writeBoreasPng(file, scan);
      std::printf("%s\n", file.string().c_str());
    }
    std::fprintf(stderr, "radar simulate: %d scans of %s (%zu triangles) in %s\n", count_,
                 world.name.c_str(), world.triangleCount(), dir.string().c_str());
    return 0;
  }

 private:
  std::vector<std::string> sets_;
  std::string world_, pose_, output_;
  double speed_ = 0.0;
  int count_ = 1;
  std::uint64_t seed_ = 1;
};

}  // namespace

RTR_REGISTER_COMMAND(
    RadarSimulateCommand, "radar simulate",
    "Boreas PNG scans of the simulated radar from a standing or straight-moving robot");

}  // namespace rtr::cli
