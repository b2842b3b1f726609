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
  /// The route coloured by clearance and the start arrow; off for a background on which other
  /// paths are drawn (a run's world_map.png under the lateral-error map of the report).
  bool route = true;
};

/// Where a map picture lies in the world (x east, y north, metres): pixel column
/// u = (x - x_min_m) * px_per_m, row v = (y_max_m - y) * px_per_m (row 0 at the top).
struct MapGeoref {
  double x_min_m = 0.0;
  double y_max_m = 0.0;
  double px_per_m = 1.0;
  int width_px = 0;
  int height_px = 0;
};

/// Writes a top-down PNG of the world's bounds and returns its georeference; throws
/// CommandFailure when the file cannot be written.
MapGeoref writeMapPng(const worlds::WorldDescription& world, const std::filesystem::path& path,
                      const MapOptions& options);

/// Writes the georeference as the run directory's world_map.json:
/// {"x_min_m", "y_max_m", "px_per_m", "width_px", "height_px"} in that order.
void writeMapGeoref(const MapGeoref& georef, const std::filesystem::path& json);

/// Writes path (.obj) and the .mtl beside it. terrain_step: one terrain vertex every N cells.
void writeObj(const worlds::WorldDescription& world, const std::filesystem::path& path,
              int terrain_step);

}  // namespace rtr::cli
