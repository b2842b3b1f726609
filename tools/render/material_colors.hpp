#pragma once
// Display colours of materials, shared by the top-down map (tools/cli/world_render.cpp) and the
// 3-D renderer (tools/render/scene_renderer.hpp), so a material looks the same in both.
#include <array>
#include <string>
#include <vector>

#include "worlds/world_description.hpp"

namespace rtr::render {

using Rgb = std::array<unsigned char, 3>;

/// Display colour of a material (RGB, 0..255); unknown names get a stable hashed colour.
Rgb materialColor(const std::string& name);

/// materialColor() of every material of the world, indexed by MaterialId.
std::vector<Rgb> materialColors(const worlds::WorldDescription& world);

/// Opacity of a material in pictures: vegetation the robot drives through (tall grass, canopies)
/// 0.55, other semi-transparent materials (fences, shrubs) 0.8, everything else 1.
double materialOpacity(const worlds::Material& material);

}  // namespace rtr::render
