// NearestGrid2 against brute force and against KdTree<2>::nearest: clustered submap-like points,
// queries inside, at the edge of and beyond the grid, pairing distances around the cell size,
// exact ties, and degenerate sets (one point, a line of points, empty); radius() against
// KdTree<Dim>::radius.
#include <gtest/gtest.h>

#include <climits>
#include <cmath>
#include <stdexcept>

#include "autonomy/common/kdtree.hpp"
#include "autonomy/common/nearest_grid.hpp"
#include "autonomy/common/random.hpp"

namespace rtr {
namespace {

using Vec2 = Eigen::Vector2d;

// Clusters of points (walls, trees) in a 120 m square plus a sparse background.
std::vector<Vec2> clusteredPoints(Rng& rng, int clusters, int per_cluster) {
  std::vector<Vec2> pts;
  for (int c = 0; c < clusters; ++c) {
    const Vec2 centre(rng.uniform(-60, 60), rng.uniform(-60, 60));
    const double spread = rng.uniform(0.2, 3.0);
    for (int i = 0; i < per_cluster; ++i) {
      pts.push_back(centre + Vec2(rng.normal(0.0, spread), rng.normal(0.0, spread)));
    }
  }
  for (int i = 0; i < clusters; ++i)
    pts.push_back(Vec2(rng.uniform(-60, 60), rng.uniform(-60, 60)));
  return pts;
}

// The closest point within max_distance, lowest index on exact ties.
std::optional<KdTree<2>::Neighbour> bruteForce(const std::vector<Vec2>& pts, const Vec2& q,
                                               double max_distance) {
  int best = INT_MAX;
  double bd = max_distance * max_distance;
  for (int i = 0; i < static_cast<int>(pts.size()); ++i) {
    const double d = (pts[i] - q).squaredNorm();
    if (d < bd || (d == bd && i < best)) bd = d, best = i;
  }
  if (best == INT_MAX) return std::nullopt;
  return KdTree<2>::Neighbour{best, bd};
}

TEST(NearestGrid2, MatchesBruteForceAndTheKdTreeOnClusteredPoints) {
  Rng rng = makeRng(3, "test/nearest_grid");
  const std::vector<Vec2> pts = clusteredPoints(rng, 60, 30);
  const KdTree<2> tree(pts);
  int found = 0, missed = 0;
  for (const double cell : {0.25, 1.0, 3.0}) {
    const NearestGrid2 grid(pts, cell);
    ASSERT_EQ(grid.size(), pts.size());
    for (int n = 0; n < 3000; ++n) {
      // Near the points (matched), anywhere (often unmatched), and beyond the grid's box.
      const Vec2 q =
          n % 3 == 0 ? pts[rng.below(pts.size())] + Vec2(rng.normal(0.0, 0.5), rng.normal(0.0, 0.5))
          : n % 3 == 1 ? Vec2(rng.uniform(-65, 65), rng.uniform(-65, 65))
                       : Vec2(rng.uniform(-75, 75), rng.uniform(-75, 75));
      const double max_distance = rng.uniform(0.1, 4.0);
      const auto expected = bruteForce(pts, q, max_distance);
      const auto got = grid.nearest(q, max_distance);
      const auto from_tree = tree.nearest(q, max_distance);
      ASSERT_EQ(got.has_value(), expected.has_value()) << "cell " << cell << " query " << n;
      ASSERT_EQ(from_tree.has_value(), expected.has_value());
      if (!expected) {
        ++missed;
        continue;
      }
      ++found;
      EXPECT_EQ(got->index, expected->index) << "cell " << cell << " query " << n;
      EXPECT_EQ(got->squared_distance, expected->squared_distance);
      EXPECT_EQ(from_tree->index, got->index);
    }
  }
  // Both outcomes were exercised.
  EXPECT_GT(found, 2000);
  EXPECT_GT(missed, 2000);
}

// 3-D points thin in z (the odometry's sliding map): the plane grid bounds the distance from
// below, so the 3-D nearest point is still found exactly; others_m is a true lower bound.
TEST(NearestGrid3, MatchesBruteForceAndTheKdTreeOnPointsSpreadInHeight) {
  Rng rng = makeRng(4, "test/nearest_grid3");
  std::vector<Eigen::Vector3d> pts;
  for (const Vec2& p : clusteredPoints(rng, 50, 25))
    pts.emplace_back(p.x(), p.y(), rng.uniform(-2.0, 2.0));
  const KdTree<3> tree(pts);
  const NearestGrid3 grid(pts, 1.0);
  int found = 0;
  for (int n = 0; n < 4000; ++n) {
    const Eigen::Vector3d q =
        n % 2 == 0
            ? Eigen::Vector3d(pts[rng.below(pts.size())] + Eigen::Vector3d(rng.normal(0.0, 0.5),
                                                                           rng.normal(0.0, 0.5),
                                                                           rng.normal(0.0, 1.0)))
            : Eigen::Vector3d(rng.uniform(-65, 65), rng.uniform(-65, 65), rng.uniform(-3, 3));
    const double max_distance = rng.uniform(0.2, 5.0);
    double others = -1.0;
    const auto got = grid.nearest(q, max_distance, &others);
    const auto expected = tree.nearest(q, max_distance);
    ASSERT_EQ(got.has_value(), expected.has_value()) << n;
    // others_m bounds the distance to every point but the one returned.
    for (int i = 0; i < static_cast<int>(pts.size()); ++i) {
      if (got && i == got->index) continue;
      ASSERT_GE((pts[i] - q).norm(), others - 1e-9) << "query " << n << " point " << i;
    }
    if (got) {
      EXPECT_GT(others, std::sqrt(got->squared_distance) - 1e-9);
    }
    if (!got) continue;
    ++found;
    EXPECT_EQ(got->index, expected->index) << n;
    EXPECT_EQ(got->squared_distance, expected->squared_distance);
  }
  EXPECT_GT(found, 1500);
  EXPECT_LT(found, 3900);
}

TEST(NearestGrid2, AcceptsAPointExactlyAtTheMaximumDistanceLikeTheKdTree) {
  const std::vector<Vec2> pts{{0.0, 0.0}, {10.0, 0.0}};
  const NearestGrid2 grid(pts, 1.0);
  const KdTree<2> tree(pts);
  for (const auto& [q, max] : {std::pair{Vec2(3.0, 0.0), 3.0}, std::pair{Vec2(3.0, 0.0), 2.999}}) {
    const auto g = grid.nearest(q, max), t = tree.nearest(q, max);
    ASSERT_EQ(g.has_value(), t.has_value()) << max;
    if (g) {
      EXPECT_EQ(g->index, t->index);
    }
  }
  EXPECT_TRUE(grid.nearest(Vec2(3.0, 0.0), 3.0));
  EXPECT_FALSE(grid.nearest(Vec2(3.0, 0.0), 2.999));
}

TEST(NearestGrid2, ExactTiesGoToTheLowestIndex) {
  // Duplicates and mirror images of the query, filed in different cells.
  const std::vector<Vec2> pts{{2.0, 0.5}, {1.0, 1.0}, {-1.0, 1.0}, {1.0, 1.0}, {5.0, 5.0}};
  const NearestGrid2 grid(pts, 0.7);
  const auto n = grid.nearest(Vec2(0.0, 1.0), 2.0);
  ASSERT_TRUE(n);
  EXPECT_EQ(n->index, 1);
  EXPECT_EQ(n->squared_distance, 1.0);
}

TEST(NearestGrid2, DegenerateSets) {
  EXPECT_FALSE(NearestGrid2({}, 1.0).nearest(Vec2(0.0, 0.0), 100.0));
  const NearestGrid2 one({Vec2(4.0, -2.0)}, 0.5);
  ASSERT_TRUE(one.nearest(Vec2(4.5, -2.0), 1.0));
  EXPECT_EQ(one.nearest(Vec2(4.5, -2.0), 1.0)->index, 0);
  EXPECT_FALSE(one.nearest(Vec2(40.0, -2.0), 1.0));
  // A line (zero extent across it) and a far-off point: a 1-row grid.
  std::vector<Vec2> line;
  for (int i = 0; i < 50; ++i) line.push_back(Vec2(0.3 * i, 7.0));
  const NearestGrid2 row(line, 1.0);
  const auto n = row.nearest(Vec2(3.05, 7.4), 1.0);
  ASSERT_TRUE(n);
  EXPECT_EQ(n->index, 10);
  EXPECT_FALSE(row.nearest(Vec2(3.05, 9.0), 1.0));
}

TEST(NearestGrid2, HugeExtentsGetCoarserCellsNotAHugeGrid) {
  // 20 km apart at 1 cm cells would be 4e12 cells; the grid coarsens and stays exact.
  const std::vector<Vec2> pts{{0.0, 0.0}, {20000.0, 20000.0}, {1.0, 0.0}};
  const NearestGrid2 grid(pts, 0.01);
  const auto n = grid.nearest(Vec2(0.8, 0.1), 0.5);
  ASSERT_TRUE(n);
  EXPECT_EQ(n->index, 2);
}

// radius(): the kd-tree's neighbours, in its order and with its distances, for the line and
// surface models (map points querying their own neighbourhood, as both ICPs do) and for queries
// off the points, at the grid's border and beyond it.
template <int Dim>
void expectRadiusLikeTheTree(const std::vector<Eigen::Matrix<double, Dim, 1>>& pts, Rng& rng,
                             double cell, int* nonempty) {
  using Point = Eigen::Matrix<double, Dim, 1>;
  const KdTree<Dim> tree(pts);
  const NearestGrid<Dim> grid(pts, cell);
  for (int n = 0; n < 3000; ++n) {
    Point q = pts[rng.below(pts.size())];
    if (n % 3 == 1) {
      for (int d = 0; d < Dim; ++d) q[d] += rng.normal(0.0, 0.7);
    } else if (n % 3 == 2) {
      for (int d = 0; d < 2; ++d) q[d] = rng.uniform(-70, 70);
    }
    const double r = n % 5 == 0 ? rng.uniform(2.0, 5.0) : rng.uniform(0.2, 1.5);
    const auto got = grid.radius(q, r);
    const auto expected = tree.radius(q, r);
    ASSERT_EQ(got.size(), expected.size()) << "cell " << cell << " query " << n;
    for (std::size_t i = 0; i < got.size(); ++i) {
      EXPECT_EQ(got[i].index, expected[i].index) << "query " << n << " neighbour " << i;
      EXPECT_EQ(got[i].squared_distance, expected[i].squared_distance);
      EXPECT_LT(got[i].squared_distance, r * r);
    }
    *nonempty += got.empty() ? 0 : 1;
  }
}

TEST(NearestGrid2, RadiusGivesTheKdTreesNeighboursInItsOrder) {
  Rng rng = makeRng(5, "test/nearest_grid_radius2");
  const std::vector<Vec2> pts = clusteredPoints(rng, 60, 30);
  int nonempty = 0;
  for (const double cell : {0.3, 1.0, 2.5}) expectRadiusLikeTheTree<2>(pts, rng, cell, &nonempty);
  EXPECT_GT(nonempty, 5000);
  EXPECT_LT(nonempty, 9000);  // empty neighbourhoods were asked for too
}

TEST(NearestGrid3, RadiusGivesTheKdTreesNeighboursInItsOrder) {
  Rng rng = makeRng(6, "test/nearest_grid_radius3");
  std::vector<Eigen::Vector3d> pts;
  for (const Vec2& p : clusteredPoints(rng, 50, 25))
    pts.emplace_back(p.x(), p.y(), rng.uniform(-2.0, 2.0));
  int nonempty = 0;
  expectRadiusLikeTheTree<3>(pts, rng, 1.0, &nonempty);
  EXPECT_GT(nonempty, 1500);
}

TEST(NearestGrid2, RadiusIsStrictAndBreaksTiesByIndex) {
  // (3, 0) is exactly 3 m from the query: outside radius 3, as nanoflann's `dist < radius`.
  const std::vector<Vec2> pts{{3.0, 0.0}, {0.0, 1.0}, {1.0, 0.0}, {0.0, -1.0}, {-1.0, 0.0}};
  const NearestGrid2 grid(pts, 0.7);
  const auto n = grid.radius(Vec2(0.0, 0.0), 3.0);
  ASSERT_EQ(n.size(), 4u);
  for (std::size_t i = 0; i < n.size(); ++i) {
    EXPECT_EQ(n[i].index, static_cast<int>(i) + 1);  // all at 1 m: by index
    EXPECT_EQ(n[i].squared_distance, 1.0);
  }
  EXPECT_EQ(grid.radius(Vec2(0.0, 0.0), 3.0001).size(), 5u);
  EXPECT_TRUE(grid.radius(Vec2(0.0, 0.0), 0.0).empty());
  EXPECT_TRUE(NearestGrid2({}, 1.0).radius(Vec2(0.0, 0.0), 10.0).empty());
  EXPECT_TRUE(grid.radius(Vec2(1e300, -1e300), 1.0).empty());  // far off: no overflow
}

TEST(NearestGrid2, RejectsANonPositiveCell) {
  EXPECT_THROW(NearestGrid2({Vec2(0.0, 0.0)}, 0.0), std::invalid_argument);
}

}  // namespace
}  // namespace rtr
