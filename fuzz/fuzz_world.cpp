// World YAML (sim::loadWorldSpec, then sim::loadWorldFile = the seeded generator): any bytes give a
// world or a rtr::ConfigError. The scratch folder holds a small OBJ box and a 16-bit heightmap under
// the names the seeds use, so `meshes:` and `terrain.heightmap:` entries load.
//
// Generation is run only for specs whose cost (worlds::checkGenerationCost, which the generator
// enforces itself with clear errors) is below a tenth of the field worlds' (about 60 k terrain cells
// and 2 k objects), to keep a few executions per second; the limits themselves are checked for
// every input that parses.
#include <opencv2/imgcodecs.hpp>

#include "autonomy/common/config_error.hpp"
#include "fuzz/fuzz_support.hpp"
#include "sim/world_file.hpp"
#include "worlds/generator.hpp"

namespace {

const rtr::fuzz::fs::path& worldFile() {
  static const auto file = [] {
    const auto& dir = rtr::fuzz::scratchDir("world");
    const char* box =
        "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nv 0 0 1\nv 1 0 1\nv 1 1 1\nv 0 1 1\n"
        "f 1 2 3 4\nf 5 6 7 8\nf 1 2 6 5\nf 2 3 7 6\nf 3 4 8 7\nf 4 1 5 8\n";
    for (const char* name : {"mesh.obj", "box.obj"}) rtr::fuzz::writeFile(dir / name, box);
    cv::Mat ramp(64, 64, CV_16UC1);
    for (int r = 0; r < ramp.rows; ++r) {
      for (int c = 0; c < ramp.cols; ++c) ramp.at<std::uint16_t>(r, c) = static_cast<std::uint16_t>(100 * c);
    }
    for (const char* name : {"heightmap.png", "ramp.png"}) cv::imwrite((dir / name).string(), ramp);
    return dir / "world.yaml";
  }();
  return file;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const auto& file = worldFile();
  rtr::fuzz::writeFile(file, data, size);
  rtr::worlds::WorldSpec spec;
  if (!rtr::fuzz::expectOnly<rtr::ConfigError>([&] { spec = rtr::sim::loadWorldSpec(file); })) return 0;
  rtr::worlds::GenerationCost cost;
  if (!rtr::fuzz::expectOnly<rtr::ConfigError>([&] { cost = rtr::worlds::checkGenerationCost(spec); })) {
    return 0;
  }
  if (cost.terrain_cells > 60e3 || cost.objects > 2e3 || cost.raster_visits > 1e6) return -1;
  rtr::fuzz::expectOnly<rtr::ConfigError>([&] { (void)rtr::sim::loadWorldFile(file); });
  return 0;
}
