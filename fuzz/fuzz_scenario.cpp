// Scenario YAML (sim::loadScenario): any bytes give a Scenario or a rtr::ConfigError.
// The scenario sits three folders deep in the scratch folder, with (empty) world files wherever the
// seed scenarios point (worlds/, ../worlds/, ../../../scenarios/worlds/), so that mutations get past
// the world-file check to the rest of the file. loadScenario does not read the world itself.
#include "autonomy/common/config_error.hpp"
#include "fuzz/fuzz_support.hpp"
#include "sim/scenario.hpp"

namespace {

const rtr::fuzz::fs::path& scenarioFile() {
  static const auto file = [] {
    const auto& dir = rtr::fuzz::scratchDir("scenario");
    const auto nested = dir / "a" / "b" / "c";
    for (const auto& worlds : {nested / "worlds", dir / "a" / "b" / "worlds", dir / "scenarios" / "worlds"}) {
      for (const char* name : {"parking_loop", "mars_dome_loop", "grassy_loop", "woody_loop", "w"}) {
        rtr::fuzz::writeFile(worlds / (std::string(name) + ".yaml"), "");
      }
    }
    return nested / "scenario.yaml";
  }();
  return file;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const auto& file = scenarioFile();
  rtr::fuzz::writeFile(file, data, size);
  rtr::fuzz::expectOnly<rtr::ConfigError>([&] { (void)rtr::sim::loadScenario(file); });
  return 0;
}
