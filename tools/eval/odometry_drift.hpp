#pragma once
// KITTI-style odometry drift (Geiger et al. 2012, the KITTI odometry devkit; used by the Boreas
// benchmark): for start frames every `step_frames`, and each segment length L (default 100..800 m
// by 100 m), take the first frame at least L metres of ground-truth path further on, compare the
// relative motions E = (T_est_a^-1 T_est_b)^-1 (T_gt_a^-1 T_gt_b), and average
// |translation(E)| / L (reported in %) and angle(E) / L (deg/m) over all segments.
#include <vector>

#include "autonomy/common/se3.hpp"

namespace rtr::eval {

struct DriftOptions {
  std::vector<double> lengths_m = {100, 200, 300, 400, 500, 600, 700, 800};
  int step_frames = 10;  ///< the devkit's start-frame step
};

struct DriftResult {
  int segments = 0;  ///< 0: the trajectory is shorter than the shortest length
  double translational_drift_pct = 0.0;
  double rotational_drift_deg_per_m = 0.0;
};

/// `gt` and `est` are poses T_world_frame of the same frames (same size, at least 2).
DriftResult kittiDrift(const std::vector<SE3>& gt, const std::vector<SE3>& est,
                       const DriftOptions& options = {});

/// The SE(2) part of each pose (x, y and the heading of its x axis, z = 0): the Boreas 2-D radar
/// benchmark (pyboreas `eval/odometry.py --radar`) takes the drift of planar poses, since a 2-D
/// scanning radar does not observe height, roll or pitch. kittiDrift(planar(gt), planar(est)).
std::vector<SE3> planarPoses(const std::vector<SE3>& poses);

}  // namespace rtr::eval
