#pragma once
// LidarPreprocessor: one LiDAR scan (lidar frame, per-column stamps) to the points the odometry
// registers, with their surface normals (docs/method.md §12). The published stack's steps and
// defaults (vtr3 config/ouster_warthog_default.yaml, preprocessing):
//   1. drop self-returns: points within self_radius_m of the sensor (filter_radius 0.8 m: the
//      Warthog's own body);
//   2. crop: keep points nearer than crop_range_m (crop_range 40 m);
//   3. voxel-downsample the cropped points at voxel_m (frame_voxel_size 0.3 m), the first point
//      of each voxel in scan order;
//   4. normals by PCA: the neighbours of a kept point are the returns (all of them, after step 1)
//      within polar_r_scale * vertical_angle_res in the scaled polar coordinates
//      (ln(rho) / r_scale, elevation, azimuth / h_scale) (polar_r_scale 2, vertical_angle_res
//      0.0061365 rad, r_scale 4, h_scale 2), found in the range image (beam x column) around it;
//      at least 4 points make a normal: the eigenvector of the smallest eigenvalue of their
//      covariance, turned towards the sensor; the score is 1 - lambda_min / lambda_max
//      (planarity plus linearity, 1 for a plane);
//   5. keep points whose score is at least min_planarity (min_norm_score1 0.95), at most
//      max_samples of them (num_sample1 20000: the threshold rises to the max_samples-th best
//      score when more qualify).
// The angular part of the neighbour distance comes from the image offsets (the nominal beam and
// column spacings), so no trigonometry runs per point; the range part compares range ratios.
// Output order is scan order (column, then beam), which the odometry's per-column poses rely on.
// Deterministic; after the first scan no allocation beyond the output (the range image, the
// voxel table and the buffers are reused: not thread-safe, one preprocessor per thread); nothing
// throws per scan.
#include <cstdint>
#include <vector>

#include "autonomy/common/lie_types.hpp"
#include "autonomy/common/messages.hpp"
#include "autonomy/common/serialize.hpp"

namespace rtr::lidar {

struct PreprocessingConfig {
  double self_radius_m = 0.8;
  double crop_range_m = 40.0;
  double voxel_m = 0.3;
  double vertical_angle_res_rad = 0.0061365;
  double polar_r_scale = 2.0;
  double r_scale = 4.0;
  double h_scale = 2.0;
  double min_planarity = 0.95;
  int max_samples = 20000;

  template <class Archive>
  void serialize(Archive& a) {
    RTR_FIELD(a, self_radius_m, "returns nearer than this are the robot itself");
    RTR_FIELD(a, crop_range_m, "returns at this range or farther are dropped");
    RTR_FIELD(a, voxel_m, "voxel of the downsampling (first point per voxel)");
    RTR_FIELD(a, vertical_angle_res_rad, "nominal angle between beams");
    RTR_FIELD(a, polar_r_scale, "normal neighbourhood radius in beam spacings");
    RTR_FIELD(a, r_scale, "ln(range) is divided by this in the neighbour distance");
    RTR_FIELD(a, h_scale, "azimuth is divided by this in the neighbour distance");
    RTR_FIELD(a, min_planarity, "points with a lower normal score are dropped");
    RTR_FIELD(a, max_samples, "points kept at most (the best scores)");
  }
  void validate() const;
};

/// The preprocessed scan: points in the lidar frame with their column stamps and intensities, a
/// unit normal (lidar frame, towards the sensor) and normal score per point, and the counts after
/// each step.
struct PreprocessedScan {
  PointCloud cloud;
  std::vector<Vec3> normals;
  std::vector<double> scores;
  int input_points = 0;
  int after_self_filter = 0;
  int after_crop = 0;
  int after_voxel = 0;
  int with_normal = 0;  ///< voxel points with enough neighbours for a normal
};

class LidarPreprocessor {
 public:
  explicit LidarPreprocessor(const PreprocessingConfig& config);
  PreprocessedScan process(const LidarScan& scan);
  const PreprocessingConfig& config() const { return config_; }

 private:
  /// Indices of the first point (of `candidates`, in order) in each voxel.
  void voxelFirst(const LidarScan& scan, const std::vector<int>& candidates, std::vector<int>& out);

  PreprocessingConfig config_;
  // Reused per scan (their memory stays mapped: fresh buffers of this size cost page faults).
  std::vector<int> image_;           // column * beams + beam -> point index, -1 for none
  std::vector<Vec3> pixel_xyz_;      // per pixel of image_: its point
  std::vector<double> pixel_range_;  // and its range
  std::vector<double> range_;        // per scan point
  std::vector<int> valid_, cropped_, voxel_;
  std::vector<std::uint64_t> voxel_table_;  // open addressing of packed voxel keys
  std::size_t voxel_count_hint_ = 0;        // voxels of the last scan
  std::vector<int> candidates_;
  std::vector<Vec3> normals_;
  std::vector<double> scores_;
};

}  // namespace rtr::lidar
