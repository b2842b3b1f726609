// OBJ meshes of world files (`meshes:` entries, read by sim::loadWorldSpec with tinyobjloader): any
// bytes give a mesh or a rtr::ConfigError. The input is the OBJ file; a fixed small world places it
// (scaled, rotated, raised onto the ground) and is generated, so the vertices also pass through the
// terrain, the clearance computation and the content hash.
#include "autonomy/common/config_error.hpp"
#include "fuzz/fuzz_support.hpp"
#include "sim/world_file.hpp"

namespace {

const rtr::fuzz::fs::path& worldFile() {
  static const auto file = [] {
    const auto& dir = rtr::fuzz::scratchDir("obj_mesh");
    rtr::fuzz::writeFile(dir / "world.yaml",
                         "name: obj_fuzz\n"
                         "route:\n"
                         "  points: [[-8, -6], [8, -6], [8, 6], [-8, 6]]\n"
                         "terrain:\n"
                         "  margin_m: 4\n"
                         "  cell_m: 0.25\n"
                         "meshes:\n"
                         "  - {file: mesh.obj, material: concrete, position: [0, 0, 0], yaw_deg: 30, scale: 2}\n"
                         "  - {file: mesh.obj, material: foliage, y_up: true, on_ground: false}\n");
    return dir / "world.yaml";
  }();
  return file;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const auto& file = worldFile();
  rtr::fuzz::writeFile(file.parent_path() / "mesh.obj", data, size);
  rtr::fuzz::expectOnly<rtr::ConfigError>([&] { (void)rtr::sim::loadWorldFile(file); });
  return 0;
}
