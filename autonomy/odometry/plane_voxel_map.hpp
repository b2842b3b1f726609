#pragma once
// PlaneVoxelMap: the LiDAR odometry's sliding map (docs/method.md §12), VoxelMap's point-to-plane
// counterpart, kept ready for registration across scans. Cubic voxels in the world (odometry)
// frame hold one point each (the first one seen) with its unit normal; a voxel not re-observed
// for `lifetime_scans` scans is dropped, exactly as in VoxelMap. The voxels live in slots (a
// slot's index is the point's index for the ICP) and in a SlidingGrid that insert() and prune()
// update in place, so the map is the ICP's point-to-plane map (IcpMap's pairing interface, P_m =
// n n^T of eq. (9)) at all times: nothing is copied or rebuilt per scan. Pairings are those of an
// IcpMap built from points() and normals() (the same points, the same exact distances; of
// equally distant points the lower slot).
#include <cstdint>
#include <optional>
#include <vector>

#include "autonomy/common/kdtree.hpp"
#include "autonomy/common/lie_types.hpp"
#include "autonomy/common/sliding_grid.hpp"
#include "autonomy/odometry/voxel_map.hpp"

namespace rtr::odometry {

class PlaneVoxelMap {
 public:
  PlaneVoxelMap(double voxel_size_m, int lifetime_scans);

  /// Adds the points of scan `scan_index` (world frame) with one normal each (world frame; a
  /// size mismatch gives zero normals, which pair but weigh nothing): new voxels take the point
  /// and its normal, occupied ones keep theirs and are marked as seen by this scan.
  void insert(const std::vector<Vec3>& points_world, const std::vector<Vec3>& normals_world,
              std::int64_t scan_index);
  /// Drops voxels last seen more than lifetime_scans - 1 scans before `scan_index`.
  void prune(std::int64_t scan_index);
  /// The voxels' points and normals, by increasing slot.
  std::vector<Vec3> points() const;
  std::vector<Vec3> normals() const;
  std::size_t size() const { return grid_.size(); }
  bool empty() const { return size() == 0; }
  void clear();

  // The pairing interface of the ICP (the same members as IcpMap's; indices are slots).
  bool pointToPlane() const { return true; }
  std::optional<KdTree<3>::Neighbour> nearest(const Vec3& p, double max_distance,
                                              double* others_m = nullptr) const {
    return grid_.nearest(p, max_distance, others_m);
  }
  const Vec3& point(int slot) const { return point_[static_cast<std::size_t>(slot)]; }
  /// P_m = n n^T (eq. (9)).
  const Mat3& projection(int slot) const { return projection_[static_cast<std::size_t>(slot)]; }
  double weight(int) const { return 1.0; }
  /// The same pairing grid cell as IcpMap's point-to-plane maps (one 0.3 m voxel).
  static constexpr double kGridCellM = 0.3;
  /// 512 cells of 0.3 m: 154 m, wider than the map (the 40 m crop on each side of the robot).
  static constexpr int kGridCellsPerSide = 512;

 private:
  // Open addressing (linear probing, backward-shift erase) from voxel key to slot.
  struct Bucket {
    VoxelKey key{0, 0, 0};
    int slot = -1;  // -1: empty
  };
  std::size_t home(const VoxelKey& key) const;
  std::size_t find(const VoxelKey& key) const;  // its bucket, or the empty bucket ending its probe
  void eraseBucket(std::size_t bucket);
  void grow();
  int newSlot();

  double voxel_size_m_;
  int lifetime_scans_;
  std::vector<Bucket> table_;
  int table_shift_ = 0;  // 64 - log2(table size)
  std::vector<Vec3> point_, normal_;
  std::vector<Mat3> projection_;
  std::vector<VoxelKey> key_;
  std::vector<std::int64_t> last_seen_;  // -1: a free slot
  std::vector<int> free_;
  SlidingGrid grid_;
};

}  // namespace rtr::odometry
