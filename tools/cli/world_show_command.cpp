// rtr world show WORLD.yaml -o map.png [--georef map.json]: a top-down picture of a world (tools/cli/world_render.hpp).
#include <iostream>

#include "sim/world_file.hpp"
#include "tools/cli/command.hpp"
#include "tools/cli/world_render.hpp"

namespace rtr::cli {
namespace {

class WorldShowCommand : public Command {
 public:
  void configure(CLI::App& app) override {
    app.add_option("world", world_, "world YAML file (e.g. scenarios/worlds/parking_loop.yaml)")->required();
    app.add_option("-o,--output", output_, "PNG file to write")->required();
    app.add_option("--px-per-m", options_.px_per_m, "picture scale (pixels per metre)")
        ->check(CLI::PositiveNumber)->capture_default_str();
    app.add_option("--max-px", options_.max_px, "cap of the longest side (pixels)")
        ->check(CLI::PositiveNumber)->capture_default_str();
    app.add_flag("!--no-legend", options_.legend, "leave out the material legend");
    app.add_flag("!--no-route", options_.route, "leave out the route and the start pose");
    app.add_option("--georef", georef_, "also write the picture's georeference (JSON, as world_map.json of a run)");
  }

  int run() override {
    const auto world = sim::loadWorldFile(world_);
    const MapGeoref georef = writeMapPng(world, output_, options_);
    std::cerr << "wrote " << output_ << "\n";
    if (!georef_.empty()) {
      writeMapGeoref(georef, georef_);
      std::cerr << "wrote " << georef_ << "\n";
    }
    return 0;
  }

 private:
  std::string world_, output_, georef_;
  MapOptions options_;
};

}  // namespace

RTR_REGISTER_COMMAND(WorldShowCommand, "world show", "draw a top-down picture of a world");

}  // namespace rtr::cli
