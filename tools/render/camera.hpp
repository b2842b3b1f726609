#pragma once
// Cameras for the renderer: view and projection matrices (OpenGL conventions: camera looks along
// -z, clip depth -1..1) and the two views of `rtr render`: a smoothed chase camera behind and above
// the robot, and a north-up orthographic bird's-eye view centred on the robot.
#include <Eigen/Core>
#include <Eigen/Geometry>

namespace rtr::render {

struct Camera {
  Eigen::Matrix4d view = Eigen::Matrix4d::Identity();        ///< world -> camera.
  Eigen::Matrix4d projection = Eigen::Matrix4d::Identity();  ///< camera -> clip.
};

/// View matrix of a camera at `eye` looking at `target` with `up` pointing up in the picture.
Eigen::Matrix4d lookAt(const Eigen::Vector3d& eye, const Eigen::Vector3d& target, const Eigen::Vector3d& up);
/// Perspective projection: vertical field of view (deg), width / height, near and far planes (m).
Eigen::Matrix4d perspective(double fov_y_deg, double aspect, double near_m, double far_m);
/// Orthographic projection of the box [left, right] x [bottom, top] x [-near, -far] of camera space.
Eigen::Matrix4d orthographic(double left, double right, double bottom, double top, double near_m, double far_m);

/// Pixel of a world point in a width x height picture (u right, v down, pixel centres at +0.5);
/// false when the point is behind the camera or outside the clip volume.
bool projectToPixel(const Camera& camera, const Eigen::Vector3d& world, int width, int height,
                    Eigen::Vector2d& pixel);

/// Where the robot is (world frame, base_link): the cameras follow it.
struct FollowTarget {
  Eigen::Vector3d position = Eigen::Vector3d::Zero();
  double yaw_rad = 0.0;
};

struct ChaseCameraConfig {
  double distance_m = 9.0;     ///< Behind the robot, horizontally: the robot and ~30 m ahead fit.
  double height_m = 4.5;       ///< Above base_link: looks down ~20 deg onto the path.
  double look_ahead_m = 4.0;   ///< The camera aims at this point ahead of the robot...
  double look_height_m = 0.5;  ///< ...and this high above base_link.
  double fov_y_deg = 50.0;     ///< A normal lens on 16:9.
  /// Time constant (s) of the exponential smoothing of the camera heading and height: long enough
  /// to hide the 10 Hz pose steps and the skid-steer wiggle, short enough to follow a turn.
  double smoothing_s = 1.0;
  double near_m = 0.5, far_m = 600.0;
  void validate() const;
};

/// A camera behind and above the robot whose heading and height lag the robot's (first-order
/// filter of time constant smoothing_s); the position follows the robot exactly.
class ChaseCamera {
 public:
  explicit ChaseCamera(const ChaseCameraConfig& config);
  /// Advances the filter by dt_s (the first call, or dt_s <= 0, snaps to the target) and returns
  /// the camera for a picture of the given aspect ratio.
  Camera update(const FollowTarget& robot, double dt_s, double aspect);

 private:
  ChaseCameraConfig config_;
  bool initialised_ = false;
  double yaw_ = 0.0, z_ = 0.0;
};

struct BevCameraConfig {
  double view_height_m = 40.0;  ///< Ground extent from the bottom to the top of the picture (m).
  double eye_height_m = 200.0;  ///< Camera height above the robot; everything below is in view.
  void validate() const;
};

/// North-up orthographic bird's-eye view centred on the robot: x east to the right, y north up.
Camera bevCamera(const BevCameraConfig& config, const FollowTarget& robot, double aspect);

}  // namespace rtr::render
