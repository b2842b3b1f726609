#pragma once
// generateWorld: the seeded procedural generator. Same spec and seed -> byte-identical world (and
// content hash); each part draws from its own stream makeRng(seed, "worlds/<part>/<index>"), so
// adding an object group never changes the others.
//
// Order: the route centreline (route_builder.hpp), the terrain (terrain.hpp), structures (buildings,
// domes, garages, gates, fences), object groups in the listed order (trees, bushes, tall grass,
// parked vehicles), user meshes, then the route clearance (clearance.hpp) and the content hash.
// Colliding objects are never placed within the robot's half width plus their keep-out of the
// centreline, so the route is drivable by construction; the clearance records how tight it is.
#include "worlds/world_description.hpp"
#include "worlds/world_spec.hpp"

namespace rtr::worlds {

/// What generating a spec costs, counted before anything large is allocated.
struct GenerationCost {
  std::size_t route_points = 0;  ///< Centreline points.
  double terrain_cells = 0.0;    ///< Heightfield cells.
  double objects = 0.0;          ///< Objects of every group (scatter targets, row slots).
  double fence_posts = 0.0;      ///< Posts of every fence and gate wing.
  double raster_visits = 0.0;    ///< Steps of the track, patch, pothole and scatter loops.
};

/// Validates `spec` and counts its cost; throws ConfigError naming the key to change when a count
/// exceeds its limit (worlds::limits in world_spec.hpp). generateWorld does the same first.
GenerationCost checkGenerationCost(const WorldSpec& spec);

/// Throws ConfigError (key = dotted path into the spec) for an invalid spec, or one beyond the
/// limits of checkGenerationCost.
WorldDescription generateWorld(const WorldSpec& spec);

}  // namespace rtr::worlds
