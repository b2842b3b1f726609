#pragma once
// NearestGrid<Dim>: exact nearest-neighbour queries within a maximum distance over a fixed set of
// 2-D or 3-D points, by a uniform grid of square cells over (x, y) (points sorted by cell,
// compressed-row layout). Distances are Dim-dimensional; the grid only bounds them from below
// (a point's distance is at least its distance in the plane), so 3-D sets that are thin in z,
// like the radar odometry's sliding map, are served as well as planar ones.
//
// Why not only KdTree<Dim>: the ICPs pair every scan point with its closest map point within a
// pairing distance of 1-5 m, several passes of 1000-2000 points per scan. The tree descends to
// the true nearest point first and backtracks; the grid looks at the query's cell and then at
// rings of cells around it, and stops as soon as no unvisited cell can hold a closer point, or
// none within the distance.
//
// The line and surface models of both ICPs also ask for all points within 1 m of each map point:
// radius() serves those from the same cells, so neither ICP needs a kd-tree at all.
//
// Result: the closest point within max_distance (squared distance <= max_distance^2), the same
// as KdTree<Dim>::nearest. Of points at exactly the same squared distance the lowest index is
// returned (the tree returns the first one its traversal meets: they differ only on exact ties).
// Queries are const and thread-safe.
#include <Eigen/Core>
#include <cstdint>
#include <optional>
#include <vector>

#include "autonomy/common/kdtree.hpp"

namespace rtr {

template <int Dim>
class NearestGrid {
 public:
  using Point = Eigen::Matrix<double, Dim, 1>;
  using Neighbour = typename KdTree<Dim>::Neighbour;

  /// `cell_m`: cell side (m, > 0). About the typical pairing distance: smaller cells mean more
  /// empty cells to step over for a query with no point near it, larger ones more points per cell.
  NearestGrid(const std::vector<Point>& points, double cell_m);

  std::size_t size() const { return points_.size(); }
  /// The closest point within `max_distance` (m), if any. With `others_m`: a lower bound (m) on
  /// the distance from the query to every point but the one returned (to every point when none
  /// is), from what the search saw: the second closest point it visited and the cells it did not
  /// visit. An ICP keeps a pairing while its point moves less than the gap between the two.
  std::optional<Neighbour> nearest(const Point& query, double max_distance,
                                   double* others_m = nullptr) const;
  /// All points closer than `radius` (m; strictly, as KdTree<Dim>::radius), closest first, the
  /// lower index first among equally distant ones. Distances are summed over the coordinates in
  /// order, as nanoflann does, so the set and its order are the tree's but for exact ties.
  std::vector<Neighbour> radius(const Point& query, double radius) const;

 private:
  // Visits the points of cell (ix, iy) (inside the grid), keeping the closest in (best_d2, best)
  // and the least squared distance of any other in second_d2.
  void visitCell(int ix, int iy, const Point& q, double& best_d2, int& best,
                 double& second_d2) const;

  double cell_m_ = 1.0, inv_cell_ = 1.0;
  Eigen::Vector2d origin_ = Eigen::Vector2d::Zero();  // (x, y) of the lower corner of cell (0, 0)
  int nx_ = 0, ny_ = 0;
  std::vector<std::uint32_t> start_;  // nx * ny + 1: points of cell c are [start_[c], start_[c+1])
  std::vector<Point> points_;         // in cell order
  std::vector<int> index_;            // index_[i]: the input index of points_[i]
};

using NearestGrid2 = NearestGrid<2>;
using NearestGrid3 = NearestGrid<3>;

}  // namespace rtr
