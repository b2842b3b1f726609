// PlaneVoxelMap against VoxelMap (the same voxels, points and normals after the same inserts and
// prunes) and against an IcpMap rebuilt from its points and normals (the same pairings: solveIcp
// gives bit-identical results).
#include <gtest/gtest.h>

#include <algorithm>

#include "autonomy/common/random.hpp"
#include "autonomy/odometry/continuous_icp.hpp"
#include "autonomy/odometry/plane_voxel_map.hpp"
#include "autonomy/odometry/voxel_map.hpp"

namespace rtr::odometry {
namespace {

// A scan-sized batch: points on a few planes near `centre` with their normals.
void batch(Rng& rng, const Vec3& centre, int n, std::vector<Vec3>& pts, std::vector<Vec3>& nrm) {
  pts.clear();
  nrm.clear();
  for (int i = 0; i < n; ++i) {
    const int plane = static_cast<int>(rng.below(3));
    Vec3 p = centre + Vec3(rng.uniform(-8, 8), rng.uniform(-8, 8), rng.uniform(0, 3));
    Vec3 normal = Vec3::UnitZ();
    if (plane == 0) p.z() = 0.0;
    if (plane == 1) p.x() = centre.x() + 5.0, normal = -Vec3::UnitX();
    if (plane == 2) p.y() = centre.y() - 4.0, normal = Vec3::UnitY();
    pts.push_back(p);
    nrm.push_back(normal);
  }
}

// (point, normal) pairs sorted, for comparing two maps' contents in any order.
std::vector<std::pair<std::array<double, 3>, std::array<double, 3>>> contents(
    const std::vector<Vec3>& pts, const std::vector<Vec3>& nrm) {
  std::vector<std::pair<std::array<double, 3>, std::array<double, 3>>> out;
  for (std::size_t i = 0; i < pts.size(); ++i) {
    out.push_back({{pts[i].x(), pts[i].y(), pts[i].z()}, {nrm[i].x(), nrm[i].y(), nrm[i].z()}});
  }
  std::sort(out.begin(), out.end());
  return out;
}

TEST(PlaneVoxelMap, HoldsTheVoxelsOfVoxelMapThroughInsertsAndPrunes) {
  Rng rng = makeRng(31, "test/plane_voxel_map");
  VoxelMap reference(0.3, 4);
  PlaneVoxelMap map(0.3, 4);
  std::vector<Vec3> pts, nrm;
  for (int scan = 0; scan < 15; ++scan) {
    // The robot drives 1 m per scan: voxels behind it expire.
    batch(rng, Vec3(scan, 0.2 * scan, 0.0), 1500, pts, nrm);
    reference.insert(pts, scan, &nrm);
    map.insert(pts, nrm, scan);
    reference.prune(scan);
    map.prune(scan);
    ASSERT_EQ(map.size(), reference.size()) << scan;
    EXPECT_EQ(contents(map.points(), map.normals()),
              contents(reference.points(), reference.normals()))
        << scan;
  }
  map.clear();
  EXPECT_TRUE(map.empty());
  EXPECT_FALSE(map.nearest(Vec3::Zero(), 10.0));
}

TEST(PlaneVoxelMap, RegistersLikeAnIcpMapRebuiltFromIt) {
  Rng rng = makeRng(32, "test/plane_voxel_map_icp");
  PlaneVoxelMap map(0.3, 3);
  std::vector<Vec3> pts, nrm;
  for (int scan = 0; scan < 6; ++scan) {
    batch(rng, Vec3(0.5 * scan, 0.0, 0.0), 3000, pts, nrm);
    map.insert(pts, nrm, scan);
    map.prune(scan);
  }
  const IcpMap rebuilt(map.points(), map.normals());
  ASSERT_EQ(rebuilt.size(), map.size());
  // A scan of the same planes seen from an offset pose.
  batch(rng, Vec3(2.5, 0.0, 0.0), 2000, pts, nrm);
  const SE3 T_world_robot = SE3::exp((Vec6() << 2.5, 0.1, 0.0, 0.0, 0.0, 0.02).finished());
  std::vector<IcpPoint> scan;
  for (const Vec3& p : pts) scan.push_back({T_world_robot.inverse() * p, Time{}});
  IcpConfig cfg;
  cfg.initial_iterations = 4;
  cfg.unfiltered_iterations = 2;
  cfg.pairing =
      PairingSchedule{.initial_m = 1.5, .final_m = 1.0, .shrink = 1.0, .step_margin = 0.0};
  cfg.planar_m = 0.3;
  const TrajectoryState guess{
      Time{}, SE3::exp((Vec6() << 2.45, 0.14, 0.02, 0.0, 0.0, 0.0).finished()), Vec6::Zero()};
  const IcpResult a = solveIcp(scan, map, guess, IcpPriors{}, cfg);
  const IcpResult b = solveIcp(scan, rebuilt, guess, IcpPriors{}, cfg);
  EXPECT_EQ(a.status, b.status);
  EXPECT_EQ(a.iterations, b.iterations);
  EXPECT_EQ(a.matched, b.matched);
  EXPECT_EQ(a.cost, b.cost);
  EXPECT_EQ(a.state.T_world_robot.matrix(), b.state.T_world_robot.matrix());
  EXPECT_GT(a.matched, 1000);
  EXPECT_LT((a.state.T_world_robot.translation() - T_world_robot.translation()).norm(), 0.05);
}

}  // namespace
}  // namespace rtr::odometry
