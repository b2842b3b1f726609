#pragma once
// RoutePath: a route polyline parametrised by arclength s (m), for the scripted pilot. On a closed
// route s is unwrapped: s and s + length() are the same place, so a lap is s in [0, length()) and
// the next lap continues at larger s. On an open route s is clamped to [0, length()].
// curvature(s) is the signed curvature (1/m, positive turning left) smoothed over a window.
#include <Eigen/Core>
#include <vector>

#include "worlds/world_description.hpp"

namespace rtr::sim {

class RoutePath {
 public:
  /// `smoothing_m`: half-width of the window over which the curvature is averaged.
  explicit RoutePath(const worlds::Route& route, double smoothing_m = 1.0);

  double length() const { return length_; }
  bool closed() const { return closed_; }
  Eigen::Vector2d point(double s) const;
  /// Unit tangent (direction of travel) at s.
  Eigen::Vector2d tangent(double s) const;
  /// Unit normal, to the left of the direction of travel.
  Eigen::Vector2d normal(double s) const { const auto t = tangent(s); return {-t.y(), t.x()}; }
  double curvature(double s) const;
  /// Largest |curvature| over [s, s + ahead_m].
  double maxCurvatureAhead(double s, double ahead_m) const;
  /// Arclength of the closest point to p among the segments within [s_hint - back_m, s_hint +
  /// ahead_m] (unwrapped like s_hint).
  double project(const Eigen::Vector2d& p, double s_hint, double back_m, double ahead_m) const;
  /// Arclength of the closest point over the whole route (in [0, length())).
  double projectGlobal(const Eigen::Vector2d& p) const;
  /// Signed lateral offset of p from the route at arclength s (left positive).
  double lateralOffset(const Eigen::Vector2d& p, double s) const;
  /// The route's clearance at s (worlds::Route::clearance_m: free space beyond the robot's half
  /// width, m), linear between route points; +infinity when the route carries none.
  double clearance(double s) const;
  /// Least clearance over [from_s, to_s]: every route point inside and both ends.
  double minClearance(double from_s, double to_s) const;

 private:
  /// Segment index and the local parameter for unwrapped s.
  std::size_t segment(double s, double& s_local) const;
  double wrap(double s) const;

  std::vector<Eigen::Vector2d> pts_;   // vertices; closed routes repeat the first at the end
  std::vector<double> s_;              // cumulative arclength at each vertex
  std::vector<double> kappa_;          // smoothed curvature at each vertex
  std::vector<double> clearance_;      // clearance at each vertex (empty: none given)
  double length_ = 0.0;
  bool closed_ = true;
};

}  // namespace rtr::sim
