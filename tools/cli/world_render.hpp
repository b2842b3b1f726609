#pragma once
// Pictures and files of a world for `rtr world show|export`: a top-down map (terrain shading,
// objects coloured by material, the route coloured by clearance, the start pose) and a Wavefront
// OBJ + MTL of the terrain and meshes for any 3-D viewer.
#include <array>
#include <filesystem>
#include <string>

#include "tools/render/material_colors.hpp"
#include "worlds/world_description.hpp"

namespace rtr::cli {

/// Display colour of a material (tools/render/material_colors.hpp, shared with `rtr render`).
using render::materialColor;

struct MapOptions {
  double px_per_m = 4.0;   ///< Picture scale; the longest side is capped at max_px.
  int max_px = 1400;
  bool legend = true;
};

/// Writes a top-down PNG; throws CommandFailure when the file cannot be written.
void writeMapPng(const worlds::WorldDescription& world, const std::filesystem::path& path,
                 const MapOptions& options);

/// Writes path (.obj) and the .mtl beside it. terrain_step: one terrain vertex every N cells.
void writeObj(const worlds::WorldDescription& world, const std::filesystem::path& path,
              int terrain_step);

}  // namespace rtr::cli
