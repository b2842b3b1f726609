#include "tools/render/material_colors.hpp"

#include <map>

#include "autonomy/common/random.hpp"

namespace rtr::render {

Rgb materialColor(const std::string& name) {
  static const std::map<std::string, Rgb> kColors = {
      {"asphalt", {92, 92, 98}},        {"gravel", {168, 152, 128}},
      {"short_grass", {118, 158, 84}},  {"forest_floor", {104, 110, 66}},
      {"tall_grass", {186, 196, 92}},   {"bark", {96, 62, 36}},
      {"foliage", {34, 110, 44}},       {"shrub", {66, 128, 60}},
      {"chain_link_fence", {200, 200, 210}}, {"steel_post", {40, 40, 48}},
      {"car_metal", {40, 90, 200}},     {"concrete", {196, 184, 170}},
      {"dome_panels", {230, 230, 240}},
  };
  const auto it = kColors.find(name);
  if (it != kColors.end()) return it->second;
  const std::uint64_t h = hashName(name);
  return {static_cast<unsigned char>(64 + (h & 127)), static_cast<unsigned char>(64 + ((h >> 8) & 127)),
          static_cast<unsigned char>(64 + ((h >> 16) & 127))};
}

std::vector<Rgb> materialColors(const worlds::WorldDescription& world) {
  std::vector<Rgb> out;
  out.reserve(world.materials.size());
  for (const auto& m : world.materials) out.push_back(materialColor(m.name));
  return out;
}

double materialOpacity(const worlds::Material& m) {
  return m.vegetation && !m.collides ? 0.55 : (m.transmission > 0 ? 0.8 : 1.0);
}

}  // namespace rtr::render
