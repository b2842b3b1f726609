// SlidingGrid against a NearestGrid3 rebuilt from the same points (listed by id) after random
// inserts and erasures: the same neighbours, distances and tie rule; the bound on the other
// points (others_m) against brute force; a torus smaller than the points' extent stays exact.
#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <stdexcept>

#include "autonomy/common/nearest_grid.hpp"
#include "autonomy/common/random.hpp"
#include "autonomy/common/sliding_grid.hpp"

namespace rtr {
namespace {

using Vec3 = Eigen::Vector3d;

// Walls and posts in a 60 m square, spread in height like a LiDAR map.
Vec3 randomPoint(Rng& rng) {
  const Vec3 centre(std::round(rng.uniform(-30, 30)), std::round(rng.uniform(-30, 30)), 0.0);
  return centre + Vec3(rng.normal(0.0, 0.8), rng.normal(0.0, 0.8), rng.uniform(-1.0, 3.0));
}

// Compares `grid` with a NearestGrid3 of the live points by increasing id, and checks that the
// bound of the other points holds, at `queries` queries near and away from the points.
void expectSameAsRebuilt(const SlidingGrid& grid, const std::map<int, Vec3>& live, Rng& rng,
                         int queries, int* found) {
  std::vector<Vec3> pts;
  std::vector<int> ids;
  for (const auto& [id, p] : live) {
    pts.push_back(p);
    ids.push_back(id);
  }
  ASSERT_EQ(grid.size(), pts.size());
  const NearestGrid3 rebuilt(pts, 0.3);
  for (int n = 0; n < queries; ++n) {
    const Vec3 q =
        n % 2 == 0 && !pts.empty()
            ? Vec3(pts[rng.below(pts.size())] +
                   Vec3(rng.normal(0.0, 0.3), rng.normal(0.0, 0.3), rng.normal(0.0, 0.3)))
            : randomPoint(rng) + Vec3(rng.normal(0.0, 3.0), rng.normal(0.0, 3.0), 0.0);
    const double max_distance = rng.uniform(0.05, 2.0);
    double others = -1.0;
    const auto got = grid.nearest(q, max_distance, &others);
    const auto expected = rebuilt.nearest(q, max_distance);
    ASSERT_EQ(got.has_value(), expected.has_value()) << n;
    if (got) {
      ++*found;
      EXPECT_EQ(got->index, ids[static_cast<std::size_t>(expected->index)]) << n;
      EXPECT_EQ(got->squared_distance, expected->squared_distance) << n;
    }
    for (const auto& [id, p] : live) {
      if (got && id == got->index) continue;
      ASSERT_GE((p - q).norm(), others - 1e-9) << "query " << n << " point " << id;
    }
  }
}

TEST(SlidingGrid, GivesTheNeighboursOfARebuiltGridAfterInsertsAndErasures) {
  Rng rng = makeRng(21, "test/sliding_grid");
  SlidingGrid grid(0.3, 256);
  std::map<int, Vec3> live;
  int next_id = 0, found = 0;
  for (int round = 0; round < 12; ++round) {
    // Insert a batch, erase a random part of what is there (as voxels expire), compare.
    for (int i = 0; i < 400; ++i) {
      const Vec3 p = randomPoint(rng);
      grid.insert(next_id, p);
      live[next_id++] = p;
    }
    for (auto it = live.begin(); it != live.end();) {
      if (rng.uniform() < 0.3) {
        ASSERT_TRUE(grid.erase(it->first, it->second));
        it = live.erase(it);
      } else {
        ++it;
      }
    }
    expectSameAsRebuilt(grid, live, rng, 300, &found);
  }
  EXPECT_GT(found, 1500);
  EXPECT_LT(found, 3600);  // queries without a neighbour were asked too
  EXPECT_FALSE(grid.erase(next_id + 5, Vec3::Zero()));
}

TEST(SlidingGrid, ExactTiesGoToTheLowestIdWhateverTheInsertionOrder) {
  SlidingGrid grid(0.3, 64);
  grid.insert(7, Vec3(1.0, 1.0, 0.0));
  grid.insert(3, Vec3(-1.0, 1.0, 0.0));
  grid.insert(5, Vec3(0.0, 1.0, 1.0));
  const auto n = grid.nearest(Vec3(0.0, 1.0, 0.0), 2.0);
  ASSERT_TRUE(n);
  EXPECT_EQ(n->index, 3);
  EXPECT_EQ(n->squared_distance, 1.0);
  ASSERT_TRUE(grid.erase(3, Vec3(-1.0, 1.0, 0.0)));
  EXPECT_EQ(grid.nearest(Vec3(0.0, 1.0, 0.0), 2.0)->index, 5);
  // A point exactly at the maximum distance is accepted, as NearestGrid does.
  EXPECT_TRUE(grid.nearest(Vec3(0.0, 1.0, 0.0), 1.0));
  EXPECT_FALSE(grid.nearest(Vec3(0.0, 1.0, 0.0), 0.999));
}

TEST(SlidingGrid, ASmallTorusSharesSlotsButStaysExact) {
  // 8 cells of 0.3 m: points 2.4 m apart share a slot.
  Rng rng = makeRng(22, "test/sliding_grid_torus");
  SlidingGrid grid(0.3, 8);
  std::map<int, Vec3> live;
  for (int i = 0; i < 600; ++i) {
    const Vec3 p = randomPoint(rng);
    grid.insert(i, p);
    live[i] = p;
  }
  int found = 0;
  expectSameAsRebuilt(grid, live, rng, 400, &found);
  EXPECT_GT(found, 150);
}

TEST(SlidingGrid, EmptyGridAndBadSettings) {
  SlidingGrid grid(0.3, 16);
  double others = 0.0;
  EXPECT_FALSE(grid.nearest(Vec3::Zero(), 10.0, &others));
  EXPECT_TRUE(std::isinf(others));
  EXPECT_THROW(SlidingGrid(0.0, 16), std::invalid_argument);
  EXPECT_THROW(SlidingGrid(0.3, 12), std::invalid_argument);
}

}  // namespace
}  // namespace rtr
