#pragma once
// SlidingGrid: NearestGrid<3>'s exact nearest-neighbour queries over a set of 3-D points that
// changes by insertions and erasures, for a map that slides with the robot (the LiDAR odometry's
// voxel map, which changes by a few percent per scan). Square cells over (x, y) as in
// NearestGrid; the cells form a torus of cells_per_side^2 cells (cell (ix, iy) is stored at
// (ix mod n, iy mod n)), so the grid needs no bounds and never moves. Points of cells that share
// a slot (more than n cells apart) are only extra candidates of a query: every candidate's
// distance is exact, so the torus changes the speed of a query, never its result.
//
// Result: the closest point within max_distance (squared distance <= max_distance^2), of equally
// distant ones the lowest id: the result of NearestGrid<3>::nearest over the same points listed by
// increasing id (the grid's tie rule), whatever the order of insertions and erasures.
// Queries are const and thread-safe; insert() and erase() are not.
#include <Eigen/Core>
#include <cmath>
#include <cstdint>
#include <optional>
#include <vector>

#include "autonomy/common/kdtree.hpp"

namespace rtr {

class SlidingGrid {
 public:
  using Point = Eigen::Vector3d;
  using Neighbour = KdTree<3>::Neighbour;

  /// `cell_m`: cell side (m, > 0), as NearestGrid's. `cells_per_side`: a power of two; the map's
  /// extent in x and y should stay below cells_per_side * cell_m for the torus to be free of
  /// shared slots.
  SlidingGrid(double cell_m, int cells_per_side);

  /// Adds point `p` under `id` (>= 0, not present).
  void insert(int id, const Point& p);
  /// Removes the point `id`, which was inserted at `p`; false if it was not there.
  bool erase(int id, const Point& p);
  void clear();
  std::size_t size() const { return size_; }

  /// The closest point within `max_distance` (m), if any; `others_m` as NearestGrid's.
  std::optional<Neighbour> nearest(const Point& query, double max_distance,
                                   double* others_m = nullptr) const;

 private:
  struct Entry {
    Point p;
    int id;
  };
  std::size_t slotOf(std::int64_t ix, std::int64_t iy) const {
    return static_cast<std::size_t>(iy & mask_) * side_ + static_cast<std::size_t>(ix & mask_);
  }
  std::int64_t cellIndex(double v) const {
    return static_cast<std::int64_t>(std::floor(v * inv_cell_));
  }
  // Visits the entries of cell (ix, iy), keeping the closest in (best_d2, best) and the least
  // squared distance of any other in second_d2.
  void visitCell(std::int64_t ix, std::int64_t iy, const Point& q, double& best_d2, int& best,
                 double& second_d2) const;

  double cell_m_, inv_cell_;
  std::int64_t side_, mask_;
  std::vector<std::vector<Entry>> cells_;  // side_ * side_ slots
  std::size_t size_ = 0;
};

}  // namespace rtr
