// Heightmap images of world files (`terrain.heightmap.file`, read by sim::loadWorldSpec with
// OpenCV): any bytes give a heightfield or a rtr::ConfigError. The input is the image file; the
// world around it is fixed and small, and is generated when the image covers the route.
#include "autonomy/common/config_error.hpp"
#include "fuzz/fuzz_support.hpp"
#include "sim/world_file.hpp"
#include "worlds/generator.hpp"

namespace {

const rtr::fuzz::fs::path& worldFile() {
  static const auto file = [] {
    const auto& dir = rtr::fuzz::scratchDir("heightmap");
    rtr::fuzz::writeFile(dir / "world.yaml",
                         "name: heightmap_fuzz\n"
                         "route:\n"
                         "  points: [[2, 2], [6, 2], [6, 6], [2, 6]]\n"
                         "terrain:\n"
                         "  heightmap: {file: heightmap.png, origin: [0, 0], cell_m: 0.25, scale_m: 0.001}\n");
    return dir / "world.yaml";
  }();
  return file;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const auto& file = worldFile();
  std::vector<std::uint8_t> bytes(data, data + size);
  for (int pass = 0; pass < 2; ++pass) {
    // Second pass: the same bytes with every PNG chunk CRC made valid, so mutated image data
    // reaches the decoder (libpng rejects a bad CRC before decoding).
    if (pass == 1 && !rtr::fuzz::repairPngCrcs(bytes)) break;
    rtr::fuzz::writeFile(file.parent_path() / "heightmap.png", bytes);
    rtr::worlds::WorldSpec spec;
    if (!rtr::fuzz::expectOnly<rtr::ConfigError>([&] { spec = rtr::sim::loadWorldSpec(file); })) continue;
    rtr::worlds::GenerationCost cost;
    if (!rtr::fuzz::expectOnly<rtr::ConfigError>([&] { cost = rtr::worlds::checkGenerationCost(spec); })) {
      continue;
    }
    if (cost.terrain_cells > 100e3) continue;
    rtr::fuzz::expectOnly<rtr::ConfigError>([&] { (void)rtr::sim::loadWorldFile(file); });
  }
  return 0;
}
