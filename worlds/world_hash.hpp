#pragma once
// The content hash of a world: 64-bit FNV-1a over every field of the description (materials,
// terrain, meshes, route, friction patches when there are any, start pose, bounds; not
// content_hash itself), in a fixed order and byte layout, so equal worlds hash equal on any run
// and any thread count.
#include <cstdint>

#include "worlds/world_description.hpp"

namespace rtr::worlds {

std::uint64_t computeContentHash(const WorldDescription& world);

}  // namespace rtr::worlds
