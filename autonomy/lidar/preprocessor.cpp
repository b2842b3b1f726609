#include "autonomy/lidar/preprocessor.hpp"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <numbers>

#include "autonomy/common/config_error.hpp"

namespace rtr::lidar {

void PreprocessingConfig::validate() const {
  checkConfig(std::isfinite(self_radius_m) && self_radius_m >= 0.0, "self_radius_m",
              "must be finite and >= 0");
  checkConfig(std::isfinite(crop_range_m) && crop_range_m > self_radius_m, "crop_range_m",
              "must be finite and larger than self_radius_m");
  checkConfig(std::isfinite(voxel_m) && voxel_m > 0.0, "voxel_m", "must be positive");
  checkConfig(vertical_angle_res_rad > 0.0 && vertical_angle_res_rad < 0.1,
              "vertical_angle_res_rad", "must be in (0, 0.1) rad");
  checkConfig(polar_r_scale > 0.0 && polar_r_scale <= 10.0, "polar_r_scale", "must be in (0, 10]");
  checkConfig(r_scale > 0.0, "r_scale", "must be positive");
  checkConfig(h_scale > 0.0, "h_scale", "must be positive");
  checkConfig(min_planarity >= 0.0 && min_planarity <= 1.0, "min_planarity", "must be in [0, 1]");
  checkConfig(max_samples >= 1, "max_samples", "must be at least 1");
}

LidarPreprocessor::LidarPreprocessor(const PreprocessingConfig& config)
    : config_((config.validate(), config)) {}

namespace {

// One image offset of the normal neighbourhood: the range ratios (lo, hi) a neighbour at that
// offset may have, from |ln(rho_n / rho_q)| / r_scale < sqrt(R^2 - angle^2).
struct Offset {
  int beam, column;
  double lo, hi;
};

std::vector<Offset> neighbourhood(const PreprocessingConfig& c, int num_columns) {
  const double R = c.polar_r_scale * c.vertical_angle_res_rad;
  const double column_step = 2.0 * std::numbers::pi / num_columns / c.h_scale;
  const int kb = static_cast<int>(std::ceil(c.polar_r_scale));
  const int kc = static_cast<int>(std::ceil(R / column_step));
  std::vector<Offset> out;
  for (int db = -kb; db <= kb; ++db) {
    for (int dc = -kc; dc <= kc; ++dc) {
      const double a_b = db * c.vertical_angle_res_rad, a_c = dc * column_step;
      const double slack2 = R * R - a_b * a_b - a_c * a_c;
      if (slack2 <= 0.0) continue;
      const double bound = c.r_scale * std::sqrt(slack2);
      out.push_back({db, dc, std::exp(-bound), std::exp(bound)});
    }
  }
  return out;
}

}  // namespace

void LidarPreprocessor::voxelFirst(const LidarScan& scan, const std::vector<int>& candidates,
                                   std::vector<int>& out) {
  // Open addressing over keys packed as 3 x 21 bits (+ 1 so that 0 marks an empty slot); the
  // crop keeps every coordinate far inside the packable range. The table is sized for four times
  // the last scan's voxels (a fifth of the candidates on the Ouster: a table for every candidate
  // would be 2 MB, and each lookup a cache miss) and doubles when it fills to a half.
  std::size_t capacity = 1024;
  while (capacity < 4 * voxel_count_hint_) capacity *= 2;
  voxel_table_.assign(capacity, 0);
  std::size_t mask = capacity - 1;
  const double inv = 1.0 / config_.voxel_m;
  constexpr std::int64_t kOffset = std::int64_t{1} << 20;
  const auto slotOf = [&](std::uint64_t key) {
    std::size_t slot = static_cast<std::size_t>((key * 0x9E3779B97F4A7C15ull) >> 20) & mask;
    while (voxel_table_[slot] != 0 && voxel_table_[slot] != key) slot = (slot + 1) & mask;
    return slot;
  };
  out.clear();
  for (int i : candidates) {
    const Vec3& p = scan.points[static_cast<std::size_t>(i)].xyz;
    const auto cell = [&](double v) {
      return static_cast<std::uint64_t>(
          std::clamp<std::int64_t>(static_cast<std::int64_t>(std::floor(v * inv)) + kOffset, 0,
                                   (std::int64_t{1} << 21) - 1));
    };
    const std::uint64_t key = ((cell(p.x()) << 42) | (cell(p.y()) << 21) | cell(p.z())) + 1;
    const std::size_t slot = slotOf(key);
    if (voxel_table_[slot] != 0) continue;  // not the first point of its voxel
    voxel_table_[slot] = key;
    out.push_back(i);
    if (2 * out.size() > capacity) {  // rehash into twice the slots
      std::vector<std::uint64_t> old(capacity * 2, 0);
      old.swap(voxel_table_);
      capacity *= 2;
      mask = capacity - 1;
      for (std::uint64_t k : old) {
        if (k != 0) voxel_table_[slotOf(k)] = k;
      }
    }
  }
  voxel_count_hint_ = out.size();
}

PreprocessedScan LidarPreprocessor::process(const LidarScan& scan) {
  PreprocessedScan out;
  out.cloud.stamp = scan.stamp;
  out.cloud.frame = "lidar";
  out.input_points = static_cast<int>(scan.points.size());
  const int nb = scan.num_beams, nc = scan.num_columns;
  if (nb <= 0 || nc <= 0) return out;

  // 1. Self-returns; the range image of what is left (index into scan.points, -1: no return),
  // column-major like the scan's points so that filling it and reading a neighbourhood stay in
  // cache; each pixel's point and range are copied beside it for the normals.
  const auto pixelOf = [nb](int beam, int column) {
    return static_cast<std::size_t>(column) * nb + beam;
  };
  std::vector<int>& image = image_;
  image.assign(static_cast<std::size_t>(nb) * nc, -1);
  pixel_xyz_.resize(image.size());
  pixel_range_.resize(image.size());
  std::vector<double>& range = range_;
  range.resize(scan.points.size());
  std::vector<int>& valid = valid_;
  valid.clear();
  for (int i = 0; i < static_cast<int>(scan.points.size()); ++i) {
    const LidarPoint& p = scan.points[i];
    const double rho = p.xyz.norm();
    if (!(rho >= config_.self_radius_m) || p.beam >= nb || p.column >= nc) continue;
    const std::size_t px = pixelOf(p.beam, p.column);
    if (image[px] >= 0) continue;  // one return per pixel (the first)
    image[px] = i;
    pixel_xyz_[px] = p.xyz;
    pixel_range_[px] = rho;
    range[i] = rho;
    valid.push_back(i);
  }
  out.after_self_filter = static_cast<int>(valid.size());

  // 2.-3. Crop, then the first point of each voxel in scan order.
  std::vector<int>& cropped = cropped_;
  cropped.clear();
  for (int i : valid) {
    if (range[i] < config_.crop_range_m) cropped.push_back(i);
  }
  out.after_crop = static_cast<int>(cropped.size());
  std::vector<int>& voxel = voxel_;
  voxelFirst(scan, cropped, voxel);
  out.after_voxel = static_cast<int>(voxel.size());

  // 4. Normals by PCA over the polar neighbourhood.
  const std::vector<Offset> offsets = neighbourhood(config_, nc);
  std::vector<int>& candidates = candidates_;
  std::vector<Vec3>& normals = normals_;
  std::vector<double>& scores = scores_;
  candidates.clear();
  normals.clear();
  scores.clear();
  for (int i : voxel) {
    const LidarPoint& q = scan.points[i];
    const double rq = range[i];
    Vec3 sum = Vec3::Zero();
    Mat3 outer = Mat3::Zero();
    int n = 0;
    for (const Offset& o : offsets) {
      const int b = q.beam + o.beam;
      if (b < 0 || b >= nb) continue;
      int c = q.column + o.column;
      c = c < 0 ? c + nc : (c >= nc ? c - nc : c);
      const std::size_t px = pixelOf(b, c);
      if (image[px] < 0) continue;
      const double r = pixel_range_[px];
      if (!(r > rq * o.lo && r < rq * o.hi)) continue;
      const Vec3 d = pixel_xyz_[px] - q.xyz;  // centred on the query: well conditioned
      sum += d;
      outer.noalias() += d * d.transpose();
      ++n;
    }
    if (n < 4) continue;
    const Vec3 mean = sum / n;
    const Mat3 cov = outer / n - mean * mean.transpose();
    Eigen::SelfAdjointEigenSolver<Mat3> eig;
    eig.computeDirect(cov);  // eigenvalues ascending
    const Vec3 ev = eig.eigenvalues();
    Vec3 normal = eig.eigenvectors().col(0);
    if (normal.dot(q.xyz) > 0.0) normal = -normal;  // towards the sensor
    candidates.push_back(i);
    normals.push_back(normal);
    scores.push_back(1.0 - std::max(ev(0), 0.0) / (ev(2) + 1e-9));
  }
  out.with_normal = static_cast<int>(candidates.size());

  // 5. The planarity threshold, raised to the max_samples-th best score when more qualify.
  double threshold = config_.min_planarity;
  const auto cap = static_cast<std::size_t>(config_.max_samples);
  if (scores.size() > cap) {
    std::vector<double> sorted = scores;
    std::nth_element(sorted.begin(), sorted.begin() + static_cast<std::ptrdiff_t>(cap - 1),
                     sorted.end(), std::greater<>());
    threshold = std::max(threshold, sorted[cap - 1]);
  }
  for (std::size_t k = 0; k < candidates.size() && out.cloud.points.size() < cap; ++k) {
    if (scores[k] < threshold) continue;
    const LidarPoint& p = scan.points[candidates[k]];
    out.cloud.points.push_back({p.xyz, p.intensity, p.stamp});
    out.normals.push_back(normals[k]);
    out.scores.push_back(scores[k]);
  }
  return out;
}

}  // namespace rtr::lidar
