// Cameras against an independent pinhole model, the bev view's metric scale and orientation, the
// chase camera's first-order lag, and the lateral-error colour scale.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "tools/render/camera.hpp"
#include "tools/render/run_renderer.hpp"

namespace rtr::render {
namespace {

TEST(Camera, PerspectiveMatchesPinholeModel) {
  // Camera at (1, 2, 3) looking along +x (world); camera right = -y, up = +z.
  Camera c;
  c.view = lookAt({1, 2, 3}, {11, 2, 3}, Eigen::Vector3d::UnitZ());
  c.projection = perspective(60.0, 640.0 / 480.0, 0.5, 100.0);
  const double f = 240.0 / std::tan(std::numbers::pi / 6.0);  // pixels
  for (const Eigen::Vector3d& p : {Eigen::Vector3d(11, 2, 3), Eigen::Vector3d(9, 0.5, 4.2), Eigen::Vector3d(21, 5, 1)}) {
    const double depth = p.x() - 1.0, right = -(p.y() - 2.0), up = p.z() - 3.0;
    Eigen::Vector2d px;
    ASSERT_TRUE(projectToPixel(c, p, 640, 480, px));
    EXPECT_NEAR(px.x(), 320.0 + f * right / depth, 1e-9);
    EXPECT_NEAR(px.y(), 240.0 - f * up / depth, 1e-9);
  }
  Eigen::Vector2d px;
  EXPECT_FALSE(projectToPixel(c, {-5, 2, 3}, 640, 480, px)) << "behind the camera";
}

TEST(Camera, BevIsNorthUpWithTheConfiguredScale) {
  BevCameraConfig config;
  config.view_height_m = 24.0;  // 480 px: 20 px per metre
  const FollowTarget robot{{100, -50, 2}, 1.0};
  const Camera c = bevCamera(config, robot, 640.0 / 480.0);
  Eigen::Vector2d px;
  ASSERT_TRUE(projectToPixel(c, {100 + 5, -50 + 3, 0.0}, 640, 480, px));
  EXPECT_NEAR(px.x(), 320 + 5 * 20, 1e-6);  // east to the right
  EXPECT_NEAR(px.y(), 240 - 3 * 20, 1e-6);  // north up
  ASSERT_TRUE(projectToPixel(c, {100, -50, 7.0}, 640, 480, px));
  EXPECT_NEAR(px.x(), 320, 1e-6) << "orthographic: height does not move a point";
}

TEST(Camera, ChaseCameraLagsTheHeadingWithTheTimeConstant) {
  ChaseCameraConfig config;
  config.smoothing_s = 2.0;
  ChaseCamera chase(config);
  auto eyeOf = [](const Camera& c) -> Eigen::Vector3d {
    const Eigen::Matrix3d R = c.view.topLeftCorner<3, 3>();
    return -R.transpose() * c.view.topRightCorner<3, 1>();
  };
  // First call snaps: behind the robot heading east.
  Eigen::Vector3d eye = eyeOf(chase.update({{0, 0, 0}, 0.0}, 0.5, 16.0 / 9.0));
  EXPECT_NEAR(eye.x(), -config.distance_m, 1e-9);
  EXPECT_NEAR(eye.y(), 0.0, 1e-9);
  EXPECT_NEAR(eye.z(), config.height_m, 1e-9);
  // The robot turns to north at once; after one time constant the camera has turned 1 - 1/e.
  eye = eyeOf(chase.update({{0, 0, 0}, std::numbers::pi / 2}, 2.0, 16.0 / 9.0));
  const double yaw = std::atan2(-eye.y(), -eye.x());
  EXPECT_NEAR(yaw, (1.0 - std::exp(-1.0)) * std::numbers::pi / 2, 1e-9);
}

TEST(LateralErrorColor, GreenYellowRed) {
  EXPECT_EQ(lateralErrorColor(0.0, 0.5), (Rgb{0, 255, 0}));
  EXPECT_EQ(lateralErrorColor(-0.25, 0.5), (Rgb{255, 255, 0}));
  EXPECT_EQ(lateralErrorColor(0.5, 0.5), (Rgb{255, 0, 0}));
  EXPECT_EQ(lateralErrorColor(3.0, 0.5), (Rgb{255, 0, 0}));
  EXPECT_EQ(lateralErrorColor(0.125, 0.5), (Rgb{128, 255, 0}));
}

}  // namespace
}  // namespace rtr::render
