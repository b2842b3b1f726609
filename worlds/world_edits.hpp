#pragma once
// Edits of a generated world, for faults injected after the teach (sim/): a low-friction patch, a
// box obstacle dropped on the route, a mesh or an object moved. Each edit validates its input
// (rtr::ConfigError naming the field), changes the WorldDescription in place and refreshes its
// content_hash. Models built from the description afterwards (the Embree ray caster, the Bullet
// Warthog) see the change; models built before do not (the Warthog's friction patches can also be
// replaced while it runs: vehicle::Warthog::setFrictionPatches). The route and its clearance are
// left as generated: they describe the taught route, not the edited world.
//
// Meshes are identified by index into world.meshes or by name. The generator groups objects into
// one mesh per (group, material) ("vehicles/car_metal", "trees/bark"...), so moving a mesh moves
// the whole group; moveObjectsNear() moves single objects: the connected mesh pieces whose
// footprint centre lies in a disc, across all meshes (a car's body and cabin, a tree's trunk and
// canopy together).
#include <cstddef>
#include <limits>
#include <string>

#include "autonomy/common/random.hpp"
#include "autonomy/common/se3.hpp"
#include "worlds/world_description.hpp"

namespace rtr::worlds {

/// Validates `patch` and appends it to world.friction_patches (it wins where it overlaps earlier
/// patches). Returns its index.
std::size_t addFrictionPatch(WorldDescription& world, const FrictionPatch& patch);

/// A box obstacle: footprint centre (world x, y), full size (length along its yaw, width, height),
/// yaw about z, and a material of the world's table.
struct BoxObstacle {
  std::string name = "obstacle/box";            ///< Name of the mesh it becomes.
  Eigen::Vector2d center = Eigen::Vector2d::Zero();  ///< m, world frame.
  Eigen::Vector3d size_m = Eigen::Vector3d(0.6, 0.6, 0.6);  ///< A crate-sized default (m).
  double yaw_rad = 0.0;
  std::string material = "concrete";            ///< Colliding, radar-visible (materials.cpp).
  /// Height of the bottom face (m, world z). NaN (default): the lowest terrain height under the
  /// footprint, so the box meets the ground all round, however the ground slopes.
  double bottom_z_m = std::numeric_limits<double>::quiet_NaN();
  void validate() const;
};

/// Appends the box as a new closed mesh (12 triangles) and returns its index in world.meshes.
/// Throws ConfigError for an unknown material, a non-positive size or a centre outside the
/// world's bounds.
std::size_t addBoxObstacle(WorldDescription& world, const BoxObstacle& box);

/// Index of the mesh called `name`; ConfigError("mesh", ...) listing the names when there is none.
std::size_t meshIndex(const WorldDescription& world, const std::string& name);

/// Applies the rigid motion T_moved_original (world frame: p' = T * p) to every vertex of
/// world.meshes[index]. ConfigError("mesh", ...) for an index out of range.
void transformMesh(WorldDescription& world, std::size_t index, const SE3& T_moved_original);

/// Moves the objects near `center` (world x, y): every connected piece of any mesh (triangles
/// sharing vertices) whose footprint centre (the middle of its x-y bounding box) lies within
/// `radius_m` of `center` is turned by `yaw_rad` about the vertical through `center`, shifted by
/// `shift_m`, and raised by the terrain's height change between `center` and `center + shift_m`
/// (so it stays on the ground). Returns the number of pieces moved (0: the world is unchanged).
int moveObjectsNear(WorldDescription& world, const Eigen::Vector2d& center, double radius_m,
                    const Eigen::Vector2d& shift_m, double yaw_rad = 0.0);

/// Wind on tall grass, different from one drive to the next: each tuft sheet turns about the
/// horizontal axis through its foot, perpendicular to `heading_rad`, by `lean_rad`, both varied
/// per sheet by up to `jitter_rad` (uniform). The radar, 1.2 m up, sees the upper part of grass
/// nearly as tall as the robot, so the returns a submap kept move by up to h sin(lean) between
/// the teach and a repeat: a localization bias that varies along the route, as on the field's
/// Grassy Loop, where the estimate believes the robot on the path when it is not.
struct GrassLean {
  double heading_rad = 0.0;  ///< Direction the tops lean towards (world frame, from +x, CCW).
  double lean_rad = 0.0;     ///< Mean lean from the vertical (rad, [0, pi/3]).
  double jitter_rad = 0.0;   ///< Per-sheet uniform spread of lean and heading (rad, >= 0).
  void validate() const;
};

/// Whether `mesh` is of the generator's tall grass (material_names::kTallGrass), the material
/// leanGrass() bends.
bool isTallGrass(const WorldDescription& world, const Mesh& mesh);

/// Leans the connected pieces of every mesh whose material is the generator's tall grass
/// (material_names::kTallGrass); `rng` draws the per-sheet jitter in mesh and piece order. Returns the
/// number of pieces leaned.
int leanGrass(WorldDescription& world, const GrassLean& lean, Rng& rng);

}  // namespace rtr::worlds
