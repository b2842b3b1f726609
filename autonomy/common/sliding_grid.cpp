#include "autonomy/common/sliding_grid.hpp"

#include <algorithm>
#include <climits>
#include <limits>
#include <stdexcept>

namespace rtr {
namespace {

// A point is filed by floor(x / cell): rounding can put one a hair on the other side of a cell
// border, so the distance to unvisited cells is trusted only up to this margin (m), as in
// NearestGrid.
constexpr double kBorderMargin = 1e-9;

}  // namespace

SlidingGrid::SlidingGrid(double cell_m, int cells_per_side)
    : cell_m_(cell_m), inv_cell_(1.0 / cell_m), side_(cells_per_side), mask_(cells_per_side - 1) {
  if (!(cell_m > 0.0)) throw std::invalid_argument("SlidingGrid: cell_m must be > 0");
  if (cells_per_side < 1 || (cells_per_side & (cells_per_side - 1)) != 0) {
    throw std::invalid_argument("SlidingGrid: cells_per_side must be a power of two");
  }
  cells_.resize(static_cast<std::size_t>(side_ * side_));
}

void SlidingGrid::insert(int id, const Point& p) {
  cells_[slotOf(cellIndex(p.x()), cellIndex(p.y()))].push_back({p, id});
  ++size_;
}

bool SlidingGrid::erase(int id, const Point& p) {
  std::vector<Entry>& cell = cells_[slotOf(cellIndex(p.x()), cellIndex(p.y()))];
  const auto it =
      std::find_if(cell.begin(), cell.end(), [id](const Entry& e) { return e.id == id; });
  if (it == cell.end()) return false;
  *it = cell.back();  // the order within a cell does not matter: ties go by id
  cell.pop_back();
  --size_;
  return true;
}

void SlidingGrid::clear() {
  for (std::vector<Entry>& cell : cells_) cell.clear();
  size_ = 0;
}

void SlidingGrid::visitCell(std::int64_t ix, std::int64_t iy, const Point& q, double& best_d2,
                            int& best, double& second_d2) const {
  for (const Entry& e : cells_[slotOf(ix, iy)]) {
    const double d2 = (e.p - q).squaredNorm();  // NearestGrid's arithmetic: the same d2
    if (d2 < best_d2 || (d2 == best_d2 && e.id < best)) {
      if (best != INT_MAX) second_d2 = std::min(second_d2, best_d2);
      best_d2 = d2;
      best = e.id;
    } else {
      second_d2 = std::min(second_d2, d2);
    }
  }
}

std::optional<SlidingGrid::Neighbour> SlidingGrid::nearest(const Point& q, double max_distance,
                                                           double* others_m) const {
  double others_unused = 0.0;
  double& others = others_m != nullptr ? *others_m : others_unused;
  others = std::numeric_limits<double>::infinity();
  if (size_ == 0) return std::nullopt;
  const std::int64_t cx = cellIndex(q.x()), cy = cellIndex(q.y());
  // A candidate must be within max_distance (<= max_d2 accepted, as NearestGrid::nearest).
  double best_d2 = max_distance * max_distance, second_d2 = std::numeric_limits<double>::infinity();
  int best = INT_MAX;
  double unvisited = std::numeric_limits<double>::infinity();  // bound on the unvisited points
  for (std::int64_t k = 0;; ++k) {
    // Ring k: the cells at Chebyshev distance k from the query's cell.
    if (k == 0) {
      visitCell(cx, cy, q, best_d2, best, second_d2);
    } else {
      for (std::int64_t ix = cx - k; ix <= cx + k; ++ix) {
        visitCell(ix, cy - k, q, best_d2, best, second_d2);
        visitCell(ix, cy + k, q, best_d2, best, second_d2);
      }
      for (std::int64_t iy = cy - k + 1; iy <= cy + k - 1; ++iy) {
        visitCell(cx - k, iy, q, best_d2, best, second_d2);
        visitCell(cx + k, iy, q, best_d2, best, second_d2);
      }
    }
    if (2 * k + 1 >= side_) break;  // the rings cover the whole torus
    // Every unvisited point lies outside the block of rings 0..k: at least `inner` away. Stop
    // once that is farther than the best (strictly: an equally distant point of lower id would
    // win) or than max_distance (best_d2 starts there).
    const double inner = std::min({q.x() - static_cast<double>(cx - k) * cell_m_,
                                   static_cast<double>(cx + k + 1) * cell_m_ - q.x(),
                                   q.y() - static_cast<double>(cy - k) * cell_m_,
                                   static_cast<double>(cy + k + 1) * cell_m_ - q.y()}) -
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

}  // namespace rtr
