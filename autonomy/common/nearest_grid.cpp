#include "autonomy/common/nearest_grid.hpp"

#include <algorithm>
#include <climits>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace rtr {
namespace {

// Grids above this many cells get coarser cells instead (4 MB of cell offsets at most).
constexpr double kMaxCells = 1 << 20;
// A point is filed by floor((x - origin) / cell): rounding can put one a hair on the other side
// of a cell border, so the distance to unvisited cells is trusted only up to this margin (m).
constexpr double kBorderMargin = 1e-9;

}  // namespace

template <int Dim>
NearestGrid<Dim>::NearestGrid(const std::vector<Point>& points, double cell_m) {
  if (!(cell_m > 0.0)) throw std::invalid_argument("NearestGrid: cell_m must be > 0");
  if (points.empty()) return;
  Eigen::Vector2d lo = points.front().template head<2>(), hi = lo;
  for (const Point& p : points) {
    lo = lo.cwiseMin(p.template head<2>());
    hi = hi.cwiseMax(p.template head<2>());
  }
  const Eigen::Vector2d extent = hi - lo;
  const double cells = (extent.x() / cell_m + 1.0) * (extent.y() / cell_m + 1.0);
  if (cells > kMaxCells) cell_m *= std::sqrt(cells / kMaxCells);
  cell_m_ = cell_m;
  inv_cell_ = 1.0 / cell_m;
  origin_ = lo;
  nx_ = static_cast<int>(std::floor(extent.x() * inv_cell_)) + 1;
  ny_ = static_cast<int>(std::floor(extent.y() * inv_cell_)) + 1;
  // Counting sort by cell, stable: within a cell the points keep their input order.
  std::vector<int> cell_of(points.size());
  start_.assign(static_cast<std::size_t>(nx_) * ny_ + 1, 0);
  for (std::size_t i = 0; i < points.size(); ++i) {
    const Eigen::Vector2d rel = (points[i].template head<2>() - origin_) * inv_cell_;
    const int ix = std::min(nx_ - 1, static_cast<int>(rel.x()));  // rel >= 0: truncation = floor
    const int iy = std::min(ny_ - 1, static_cast<int>(rel.y()));
    cell_of[i] = iy * nx_ + ix;
    ++start_[static_cast<std::size_t>(cell_of[i]) + 1];
  }
  for (std::size_t c = 1; c < start_.size(); ++c) start_[c] += start_[c - 1];
  points_.resize(points.size());
  index_.resize(points.size());
  std::vector<std::uint32_t> fill(start_.begin(), start_.end() - 1);
  for (std::size_t i = 0; i < points.size(); ++i) {
    const std::uint32_t slot = fill[static_cast<std::size_t>(cell_of[i])]++;
    points_[slot] = points[i];
    index_[slot] = static_cast<int>(i);
  }
}

template <int Dim>
void NearestGrid<Dim>::visitCell(int ix, int iy, const Point& q, double& best_d2, int& best,
                                 double& second_d2) const {
  const std::size_t c = static_cast<std::size_t>(iy) * nx_ + ix;
  for (std::uint32_t i = start_[c]; i < start_[c + 1]; ++i) {
    const double d2 = (points_[i] - q).squaredNorm();
    if (d2 < best_d2 || (d2 == best_d2 && index_[i] < best)) {
      if (best != INT_MAX) second_d2 = std::min(second_d2, best_d2);
      best_d2 = d2;
      best = index_[i];
    } else {
      second_d2 = std::min(second_d2, d2);
    }
  }
}

template <int Dim>
std::optional<typename NearestGrid<Dim>::Neighbour> NearestGrid<Dim>::nearest(
    const Point& q, double max_distance, double* others_m) const {
  double others_unused = 0.0;
  double& others = others_m != nullptr ? *others_m : others_unused;
  others = std::numeric_limits<double>::infinity();
  if (points_.empty()) return std::nullopt;
  const double max_d2 = max_distance * max_distance;
  // Nothing within reach of the grid's box: no cell to visit.
  const Eigen::Vector2d q2 = q.template head<2>();
  const Eigen::Vector2d box_hi = origin_ + Eigen::Vector2d(nx_, ny_) * cell_m_;
  const Eigen::Vector2d outside = (origin_ - q2).cwiseMax(q2 - box_hi).cwiseMax(0.0);
  if (outside.squaredNorm() > max_d2) {
    others = std::max(0.0, outside.norm() - kBorderMargin);
    return std::nullopt;
  }
  const Eigen::Vector2d rel = (q2 - origin_) * inv_cell_;
  const int cx = static_cast<int>(std::floor(rel.x())), cy = static_cast<int>(std::floor(rel.y()));
  // A candidate must be within max_distance (<= max_d2 accepted, as KdTree<2>::nearest).
  double best_d2 = max_d2, second_d2 = std::numeric_limits<double>::infinity();
  int best = INT_MAX;
  double unvisited = std::numeric_limits<double>::infinity();  // bound on the unvisited points
  for (int k = 0;; ++k) {
    // Ring k: the cells at Chebyshev distance k from the query's cell, clipped to the grid.
    const int x_lo = cx - k, x_hi = cx + k, y_lo = cy - k, y_hi = cy + k;
    const int ix0 = std::max(x_lo, 0), ix1 = std::min(x_hi, nx_ - 1);
    for (int iy = std::max(y_lo, 0); iy <= std::min(y_hi, ny_ - 1); ++iy) {
      if (iy == y_lo || iy == y_hi) {
        for (int ix = ix0; ix <= ix1; ++ix) visitCell(ix, iy, q, best_d2, best, second_d2);
      } else {
        if (x_lo >= 0 && x_lo < nx_) visitCell(x_lo, iy, q, best_d2, best, second_d2);
        if (x_hi >= 0 && x_hi < nx_) visitCell(x_hi, iy, q, best_d2, best, second_d2);
      }
    }
    if (x_lo <= 0 && y_lo <= 0 && x_hi >= nx_ - 1 && y_hi >= ny_ - 1) break;  // all visited
    // Every unvisited point lies outside the block of rings 0..k: at least `inner` away. Stop
    // once that is farther than the best (strictly: an equally distant point of lower index
    // would win) or than max_distance (best_d2 starts there).
    const double inner =
        std::min(
            {q.x() - (origin_.x() + x_lo * cell_m_), origin_.x() + (x_hi + 1) * cell_m_ - q.x(),
             q.y() - (origin_.y() + y_lo * cell_m_), origin_.y() + (y_hi + 1) * cell_m_ - q.y()}) -
        kBorderMargin;
    if (inner > 0.0 && inner * inner > best_d2) {
      unvisited = inner;
      break;
    }
  }
  others = std::min(std::sqrt(second_d2), unvisited);
  if (best == INT_MAX) return std::nullopt;
  return Neighbour{best, best_d2};
}

template <int Dim>
std::vector<typename NearestGrid<Dim>::Neighbour> NearestGrid<Dim>::radius(const Point& q,
                                                                           double radius) const {
  std::vector<Neighbour> out;
  if (points_.empty() || !(radius > 0.0)) return out;
  const double r2 = radius * radius;
  // The cells that the square [q - r, q + r] overlaps, clipped to the grid; the margin covers
  // points filed a hair across a cell border.
  const double reach = radius + kBorderMargin;
  const auto cell = [&](double v, double origin, int n) {  // clamped before the cast: no overflow
    return static_cast<int>(std::clamp(std::floor((v - origin) * inv_cell_), 0.0, n - 1.0));
  };
  const int ix0 = cell(q.x() - reach, origin_.x(), nx_),
            ix1 = cell(q.x() + reach, origin_.x(), nx_);
  const int iy0 = cell(q.y() - reach, origin_.y(), ny_),
            iy1 = cell(q.y() + reach, origin_.y(), ny_);
  for (int iy = iy0; iy <= iy1; ++iy) {
    const std::size_t row = static_cast<std::size_t>(iy) * nx_;
    for (std::uint32_t i = start_[row + ix0]; i < start_[row + ix1 + 1]; ++i) {
      // nanoflann's L2_Simple_Adaptor::evalMetric: sum of squared differences, in dimension
      // order, so that distances (and the order below) are bit for bit the tree's.
      double d2 = 0.0;
      for (int d = 0; d < Dim; ++d) {
        const double diff = q[d] - points_[i][d];
        d2 += diff * diff;
      }
      if (d2 < r2) out.push_back({index_[i], d2});
    }
  }
  std::sort(out.begin(), out.end(), [](const Neighbour& a, const Neighbour& b) {
    return a.squared_distance < b.squared_distance ||
           (a.squared_distance == b.squared_distance && a.index < b.index);
  });
  return out;
}

template class NearestGrid<2>;
template class NearestGrid<3>;

}  // namespace rtr
