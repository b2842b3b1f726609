#include "tools/render/camera.hpp"

#include <cmath>
#include <numbers>

#include "autonomy/common/config_error.hpp"

namespace rtr::render {

Eigen::Matrix4d lookAt(const Eigen::Vector3d& eye, const Eigen::Vector3d& target, const Eigen::Vector3d& up) {
  const Eigen::Vector3d f = (target - eye).normalized();
  const Eigen::Vector3d s = f.cross(up).normalized();
  const Eigen::Vector3d u = s.cross(f);
  Eigen::Matrix4d m = Eigen::Matrix4d::Identity();
  m.block<1, 3>(0, 0) = s.transpose();
  m.block<1, 3>(1, 0) = u.transpose();
  m.block<1, 3>(2, 0) = -f.transpose();
  m(0, 3) = -s.dot(eye);
  m(1, 3) = -u.dot(eye);
  m(2, 3) = f.dot(eye);
  return m;
}

Eigen::Matrix4d perspective(double fov_y_deg, double aspect, double near_m, double far_m) {
  const double f = 1.0 / std::tan(fov_y_deg * std::numbers::pi / 360.0);
  Eigen::Matrix4d m = Eigen::Matrix4d::Zero();
  m(0, 0) = f / aspect;
  m(1, 1) = f;
  m(2, 2) = (far_m + near_m) / (near_m - far_m);
  m(2, 3) = 2.0 * far_m * near_m / (near_m - far_m);
  m(3, 2) = -1.0;
  return m;
}

Eigen::Matrix4d orthographic(double left, double right, double bottom, double top, double near_m, double far_m) {
  Eigen::Matrix4d m = Eigen::Matrix4d::Identity();
  m(0, 0) = 2.0 / (right - left);
  m(1, 1) = 2.0 / (top - bottom);
  m(2, 2) = -2.0 / (far_m - near_m);
  m(0, 3) = -(right + left) / (right - left);
  m(1, 3) = -(top + bottom) / (top - bottom);
  m(2, 3) = -(far_m + near_m) / (far_m - near_m);
  return m;
}

bool projectToPixel(const Camera& camera, const Eigen::Vector3d& world, int width, int height,
                    Eigen::Vector2d& pixel) {
  const Eigen::Vector4d clip = camera.projection * camera.view * world.homogeneous();
  if (clip.w() <= 0.0) return false;
  const Eigen::Vector3d ndc = clip.head<3>() / clip.w();
  if ((ndc.array().abs() > 1.0).any()) return false;
  pixel = Eigen::Vector2d((ndc.x() + 1.0) * 0.5 * width, (1.0 - ndc.y()) * 0.5 * height);
  return true;
}

void ChaseCameraConfig::validate() const {
  checkConfig(distance_m > 0.0, "distance_m", "must be > 0");
  checkConfig(height_m > 0.0, "height_m", "must be > 0");
  checkConfig(fov_y_deg > 1.0 && fov_y_deg < 170.0, "fov_y_deg", "must be in (1, 170) degrees");
  checkConfig(smoothing_s >= 0.0, "smoothing_s", "must be >= 0");
  checkConfig(near_m > 0.0 && far_m > near_m, "near_m", "needs 0 < near_m < far_m");
}

ChaseCamera::ChaseCamera(const ChaseCameraConfig& config) : config_(config) { config_.validate(); }

Camera ChaseCamera::update(const FollowTarget& robot, double dt_s, double aspect) {
  if (!initialised_ || dt_s <= 0.0 || config_.smoothing_s <= 0.0) {
    yaw_ = robot.yaw_rad;
    z_ = robot.position.z();
    initialised_ = true;
  } else {
    const double a = 1.0 - std::exp(-dt_s / config_.smoothing_s);
    yaw_ += a * std::remainder(robot.yaw_rad - yaw_, 2.0 * std::numbers::pi);
    z_ += a * (robot.position.z() - z_);
  }
  const Eigen::Vector3d heading(std::cos(yaw_), std::sin(yaw_), 0.0);
  const Eigen::Vector3d base(robot.position.x(), robot.position.y(), z_);
  const Eigen::Vector3d eye = base - config_.distance_m * heading + Eigen::Vector3d(0, 0, config_.height_m);
  const Eigen::Vector3d target = base + config_.look_ahead_m * heading + Eigen::Vector3d(0, 0, config_.look_height_m);
  Camera c;
  c.view = lookAt(eye, target, Eigen::Vector3d::UnitZ());
  c.projection = perspective(config_.fov_y_deg, aspect, config_.near_m, config_.far_m);
  return c;
}

void BevCameraConfig::validate() const {
  checkConfig(view_height_m > 0.0, "view_height_m", "must be > 0");
  checkConfig(eye_height_m > 0.0, "eye_height_m", "must be > 0");
}

Camera bevCamera(const BevCameraConfig& config, const FollowTarget& robot, double aspect) {
  config.validate();
  const Eigen::Vector3d eye = robot.position + Eigen::Vector3d(0, 0, config.eye_height_m);
  Camera c;
  c.view = lookAt(eye, robot.position, Eigen::Vector3d::UnitY());
  const double h = 0.5 * config.view_height_m, w = h * aspect;
  c.projection = orthographic(-w, w, -h, h, 1.0, 2.0 * config.eye_height_m);
  return c;
}

}  // namespace rtr::render
