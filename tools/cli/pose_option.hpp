#pragma once
// The --pose x,y,yaw option of the `simulate` and `weather scans` commands: the robot standing on
// the terrain at (x, y) with heading yaw, base_link on the axle plane of the Warthog's 0.30 m
// wheels.
#include <string>

#include "autonomy/common/lie_types.hpp"
#include "worlds/world_description.hpp"

namespace rtr::cli {

/// T_world_robot standing at (x, y) with heading yaw.
SE3 standingPose(const worlds::WorldDescription& world, double x, double y, double yaw);
/// The same from the option's text; ConfigError naming --pose when `text` is not three
/// comma-separated numbers.
SE3 standingPose(const worlds::WorldDescription& world, const std::string& text);

}  // namespace rtr::cli
