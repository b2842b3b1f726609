// Sweep files (sweep::parseSweepPlan): any bytes give a plan or a rtr::ConfigError. The sweep sits in
// scenarios/sweeps/ of a scratch copy of the CI scenarios (with empty world files), as the real
// sweeps do, so `scenarios: [../ci/...]` entries resolve and every run's overrides are checked
// against a real scenario.
#include "autonomy/common/config_error.hpp"
#include "fuzz/fuzz_support.hpp"
#include "tools/sweep/sweep_plan.hpp"

namespace {

const rtr::fuzz::fs::path& sweepFile() {
  static const auto file = [] {
    namespace fs = rtr::fuzz::fs;
    const auto root = rtr::fuzz::scratchDir("sweep") / "scenarios";
    fs::create_directories(root / "ci");
    for (const auto& e : fs::directory_iterator(fs::path(RTR_SOURCE_DIR) / "scenarios" / "ci")) {
      fs::copy_file(e.path(), root / "ci" / e.path().filename(), fs::copy_options::overwrite_existing);
    }
    for (const char* name : {"parking_loop", "mars_dome_loop", "grassy_loop", "woody_loop"}) {
      rtr::fuzz::writeFile(root / "worlds" / (std::string(name) + ".yaml"), "");
    }
    return root / "sweeps" / "sweep.yaml";
  }();
  return file;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  rtr::fuzz::expectOnly<rtr::ConfigError>([&] { (void)rtr::sweep::parseSweepPlan(text, sweepFile()); });
  return 0;
}
