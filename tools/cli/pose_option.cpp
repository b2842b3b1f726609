#include "tools/cli/pose_option.hpp"

#include <sstream>

#include "autonomy/common/config_error.hpp"

namespace rtr::cli {

SE3 standingPose(const worlds::WorldDescription& world, double x, double y, double yaw) {
  // Wheel radius 0.30 m (vehicle/warthog_config.hpp): base_link is that far above the ground.
  const double z = (world.terrain.nx > 0 ? world.terrain.height(x, y) : 0.0) + 0.30;
  const SE3 planar = SE3::fromXyYaw(x, y, yaw);
  return SE3(planar.rotation(), Vec3(x, y, z));
}

SE3 standingPose(const worlds::WorldDescription& world, const std::string& text) {
  double x = 0, y = 0, yaw = 0;
  char c1 = 0, c2 = 0;
  std::istringstream in(text);
  if (!(in >> x >> c1 >> y >> c2 >> yaw) || c1 != ',' || c2 != ',' || !in.eof()) {
    throw ConfigError("--pose",
                      "expected x,y,yaw (three numbers separated by commas), got '" + text + "'");
  }
  return standingPose(world, x, y, yaw);
}

}  // namespace rtr::cli
