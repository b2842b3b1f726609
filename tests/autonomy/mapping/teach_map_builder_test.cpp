#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <set>
#include <span>

#include "autonomy/mapping/teach_map_builder.hpp"
#include "autonomy/odometry/voxel_map.hpp"
#include "sim/planar_teach.hpp"

namespace rtr::mapping {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

const sim::PlanarDrive& loopDrive() {
  static const sim::PlanarDrive d = [] {
    const auto scene = sim::makeParkingLotScene(60.0, 40.0, 5);
    return sim::drive(scene, sim::loopPoses(60.0, 40.0, 8.0, 0.25), 5, 0.01, 0.002);
  }();
  return d;
}

TEST(TeachMapBuilder, ChainingTheEdgesReproducesTheOdometry) {
  const auto& d = loopDrive();
  const TeachMap map = sim::teach(d);
  const PoseGraph& g = map.graph;
  ASSERT_GT(g.numVertices(), 100u);
  ASSERT_EQ(g.edges().size(), g.numVertices() - 1);
  SE3 T_world_k = g.vertex(0).T_world_vertex;
  EXPECT_LT((T_world_k.matrix() - d.odometry[0].toSE3().matrix()).norm(), 1e-12);
  for (VertexId k = 1; k < static_cast<VertexId>(g.numVertices()); ++k) {
    T_world_k = T_world_k * g.edgeFrom(k - 1)->T_from_to;
    // Each vertex is the odometry estimate of the scan it was made at (stamps are 250 ms apart).
    const auto scan = static_cast<std::size_t>(g.vertex(k).stamp.ns / 250'000'000);
    EXPECT_LT((T_world_k.matrix() - d.odometry[scan].toSE3().matrix()).norm(), 1e-9) << "vertex " << k;
  }
  const auto chained = g.chain(0, static_cast<VertexId>(g.numVertices()) - 1);
  ASSERT_TRUE(chained);
  EXPECT_LT((chained->matrix() - (g.vertex(0).T_world_vertex.inverse() * T_world_k).matrix()).norm(), 1e-9);
  EXPECT_LT(((*g.chain(40, 10)) * (*g.chain(10, 40))).log().norm(), 1e-12);
}

TEST(TeachMapBuilder, VertexAndSubmapSpacingFollowTheThresholds) {
  const auto& d = loopDrive();
  const TeachMapConfig cfg;
  const TeachMap map = sim::teach(d, cfg);
  const PoseGraph& g = map.graph;
  std::size_t scan = 0;
  for (VertexId k = 1; k < static_cast<VertexId>(g.numVertices()); ++k) {
    const SE3 T = g.edgeFrom(k - 1)->T_from_to;
    EXPECT_TRUE(T.translation().norm() >= cfg.vertex_translation_m ||
                T.rotation().log().norm() >= cfg.vertex_rotation_deg * kDeg);
    // Every scan between two vertices was below both thresholds.
    const auto next = static_cast<std::size_t>(g.vertex(k).stamp.ns / 250'000'000);
    for (++scan; scan < next; ++scan) {
      const SE3 T_s = g.vertex(k - 1).T_world_vertex.inverse() * d.odometry[scan].toSE3();
      EXPECT_LT(T_s.translation().norm(), cfg.vertex_translation_m);
    }
  }
  // Submaps: owned by the vertex that made them; every vertex points to the last submap made at or
  // before it, with a consistent relative transform.
  ASSERT_GT(map.submaps.size(), 20u);
  SubmapId current = -1;
  for (const Vertex& v : g.vertices()) {
    const Submap& s = map.submap(v.submap_id);
    if (s.vertex_id == v.id) {
      if (current >= 0) {
        const SE3 T = g.vertex(map.submap(current).vertex_id).T_world_vertex.inverse() * v.T_world_vertex;
        EXPECT_TRUE(T.translation().norm() > cfg.submap_translation_m ||
                    T.rotation().log().norm() > cfg.submap_rotation_deg * kDeg);
      }
      current = s.id;
      EXPECT_LT((v.T_vertex_submap.matrix() - Mat4::Identity()).norm(), 1e-15);
    }
    EXPECT_EQ(v.submap_id, current);
    const SE3 expected = v.T_world_vertex.inverse() * g.vertex(s.vertex_id).T_world_vertex;
    EXPECT_LT((v.T_vertex_submap.matrix() - expected.matrix()).norm(), 1e-12);
    EXPECT_GT(s.points.size(), 100u);
  }
}

TEST(TeachMapBuilder, SubmapIsTheSlidingMapInTheVertexFrame) {
  TeachMapConfig cfg;
  cfg.submap_source = TeachMapConfig::SubmapSource::kSlidingMap;
  TeachMapBuilder b(cfg);
  const std::vector<Vec3> world = {{10.0, 2.0, 0.0}, {-5.0, 1.0, 0.3}, {200.0, 0.0, 0.0}};
  OdometryFrame f;
  f.T_world_robot = SE3::fromXyYaw(3.0, 1.0, std::numbers::pi / 2);
  f.map_points_world = world;
  const auto u = b.add(f);
  EXPECT_TRUE(u.vertex_added && u.submap_added);
  const Submap& s = b.map().submaps.at(0);
  ASSERT_EQ(s.points.size(), 2u);  // 200 m is beyond submap_max_range_m
  // (10, 2) in world is (1, -7) in the vertex frame; (-5, 1) is (0, 8).
  EXPECT_NEAR(s.points[0].x(), 0.0, 1e-12);
  EXPECT_NEAR(s.points[0].y(), 8.0, 1e-12);
  EXPECT_NEAR(s.points[1].x(), 1.0, 1e-12);
  EXPECT_NEAR(s.points[1].y(), -7.0, 1e-12);
}

TEST(TeachMapBuilder, SubmapIsTheLastScansInTheVertexFrame) {
  TeachMapConfig cfg;
  cfg.submap_scans = 2;
  TeachMapBuilder b(cfg);
  // Four frames 5 cm apart (vertex 0 at the first), then one 2 m on that makes vertex 1 and a
  // submap: it holds the last two scans only, each placed with its own pose. Scan k sees one point
  // 5 m ahead and one at (1, 10 + k).
  const std::vector<Vec3> sliding = {{100.0, 0.0, 0.0}};  // not used by kRecentScans
  for (int k = 0; k < 5; ++k) {
    const std::vector<Vec3> scan = {{5.0, 0.0, 0.0}, {1.0, 10.0 + k, 0.0}};
    OdometryFrame f;
    f.stamp = Time::fromMillis(250 * k);
    f.T_world_robot = SE3::fromXyYaw(k < 4 ? 0.05 * k : 2.0, 0.0, 0.0);
    f.scan_points_robot = scan;
    f.map_points_world = sliding;
    b.add(f);
  }
  const TeachMap& map = b.map();
  ASSERT_EQ(map.graph.numVertices(), 2u);
  ASSERT_EQ(map.submaps.size(), 2u);
  ASSERT_EQ(map.submaps[0].points.size(), 2u);  // vertex 0: its own scan
  // Vertex 1 at x = 2: scan 4 gives (5, 0) and (1, 14); scan 3 (at x = 0.15) gives (3.15, 0) and
  // (-0.85, 13). No two share a 0.5 m cell. Sorted by (x, y).
  const std::vector<Vec2> expected = {{-0.85, 13.0}, {1.0, 14.0}, {3.15, 0.0}, {5.0, 0.0}};
  ASSERT_EQ(map.submaps[1].points.size(), expected.size());
  for (std::size_t i = 0; i < expected.size(); ++i) {
    EXPECT_LT((map.submaps[1].points[i] - expected[i]).norm(), 1e-9) << i;
  }

  // A cell keeps the newest scan's point: one post seen by three scans, placed 2 cm apart by
  // their poses, is kept once, where the newest scan put it.
  TeachMapBuilder c(TeachMapConfig{});
  const double xs[3] = {0.0, 0.1, 2.0};
  for (int k = 0; k < 3; ++k) {
    const std::vector<Vec3> scan = {{7.0 + 0.02 * k - xs[k], 0.0, 0.0}};
    OdometryFrame f;
    f.stamp = Time::fromMillis(250 * k);
    f.T_world_robot = SE3::fromXyYaw(xs[k], 0.0, 0.0);
    f.scan_points_robot = scan;
    c.add(f);
  }
  ASSERT_EQ(c.map().submaps.size(), 2u);
  ASSERT_EQ(c.map().submaps[1].points.size(), 1u);
  EXPECT_NEAR(c.map().submaps[1].points[0].x(), 5.04, 1e-9);
}

// Straight along +x past a wall 6 m to the left and posts to the right, 0.25 m per scan; the teach
// odometry believes every step also moved sideways by `drift` of its length (the simulated
// Parking Loop odometry drifts 1.5-2 % sideways), and its sliding map is the real VoxelMap (first
// point per 0.5 m voxel, kept while re-observed within 3 scans).
struct DriftingTeach {
  sim::PlanarScene scene;
  std::vector<SE2> truth, odometry;
  std::vector<std::vector<Vec2>> scans;
  explicit DriftingTeach(double drift) {
    scene.segments.push_back({{-20.0, 6.0}, {80.0, 6.0}});
    for (int k = 0; k < 25; ++k) scene.circles.push_back({{-10.0 + 4.0 * k, -5.0 - (k % 3)}, 0.3});
    for (int k = 0; k < 6; ++k) scene.addBox({5.0 + 10.0 * k, 10.0}, 4.5, 1.8, 0.3 * k);
    Rng rng = makeRng(3, "test/mapping/drifting_teach");
    sim::PlanarScanConfig sc;
    sc.range_sigma_m = 0.0;  // the scans are exact: only the odometry errs
    for (int k = 0; k < 160; ++k) {
      truth.emplace_back(0.25 * k, 0.0, 0.0);
      odometry.emplace_back(0.25 * k, -drift * 0.25 * k, 0.0);
      scans.push_back(scene.scan(truth.back(), sc, rng));
    }
  }
  /// Distance of a world point from the nearest scene surface (m).
  double surfaceDistance(const Vec2& p) const {
    double best = 1e9;
    for (const auto& s : scene.segments) {
      const Vec2 ab = s.b - s.a;
      const double t = std::clamp((p - s.a).dot(ab) / ab.squaredNorm(), 0.0, 1.0);
      best = std::min(best, (s.a + t * ab - p).norm());
    }
    for (const auto& c : scene.circles) best = std::min(best, std::abs((p - c.centre).norm() - c.radius_m));
    return best;
  }
  TeachMap teach(const TeachMapConfig& cfg) const {
    TeachMapBuilder b(cfg);
    odometry::VoxelMap sliding(0.5, 3);
    for (std::size_t k = 0; k < scans.size(); ++k) {
      const std::vector<Vec3> scan = sim::toVec3(scans[k]);
      std::vector<Vec3> world;
      for (const Vec3& p : scan) world.push_back(odometry[k].toSE3() * p);
      sliding.insert(world, static_cast<std::int64_t>(k));
      sliding.prune(static_cast<std::int64_t>(k));
      const std::vector<Vec3> map_points = sliding.points();
      OdometryFrame f;
      f.stamp = Time::fromMillis(250 * static_cast<std::int64_t>(k));
      f.T_world_robot = odometry[k].toSE3();
      f.scan_points_robot = scan;
      f.map_points_world = map_points;
      b.add(f);
    }
    return b.release();
  }
  /// RMS distance of the submaps' points from the true surfaces, each submap placed at the true
  /// pose of its vertex: how wrong a repeat that matches it perfectly would be.
  double submapRmsError(const TeachMap& map) const {
    double se = 0.0;
    std::size_t n = 0;
    for (const Submap& s : map.submaps) {
      const auto scan = static_cast<std::size_t>(map.graph.vertex(s.vertex_id).stamp.ns / 250'000'000);
      for (const Vec2& p : s.points) {
        se += std::pow(surfaceDistance(truth[scan] * p), 2);
        ++n;
      }
    }
    return std::sqrt(se / static_cast<double>(n));
  }
};

TEST(TeachMapBuilder, SubmapsStayTrueToTheirVertexWhileTheOdometryDrifts) {
  // A submap is matched against scans taken at (or near) its vertex, so its points must sit where
  // the vertex saw them. Copying the sliding map fails that: the voxels along the wall keep the
  // point the odometry placed when it first saw them, up to the whole drive earlier, with that
  // stretch's drift. The last three scans are placed with nearly the vertex's own pose.
  const DriftingTeach d(0.02);
  const double recent = d.submapRmsError(d.teach(TeachMapConfig{}));
  TeachMapConfig old_cfg;
  old_cfg.submap_source = TeachMapConfig::SubmapSource::kSlidingMap;
  const double sliding = d.submapRmsError(d.teach(old_cfg));
  std::printf("submap points vs the true surfaces (2%% sideways odometry drift): recent scans %.4f m "
              "RMS, sliding-map copy %.4f m RMS\n", recent, sliding);
  // Three scans span 0.5 m of travel: 1 cm of drift at most, plus the 1 cm storage grid.
  EXPECT_LT(recent, 0.012);
  EXPECT_GT(sliding, 3.0 * recent);
  // Without drift both are exact up to the storage grid.
  const DriftingTeach exact(0.0);
  EXPECT_LT(exact.submapRmsError(exact.teach(TeachMapConfig{})), 0.006);
  EXPECT_LT(exact.submapRmsError(exact.teach(old_cfg)), 0.006);
}

TEST(TeachMapBuilder, RotationAloneMakesVerticesAndCovariancesCompound) {
  TeachMapBuilder b;
  OdometryFrame f;
  Mat6 inc = Mat6::Identity() * 1e-4;
  f.increment_covariance = inc;
  int vertices = 0;
  for (int k = 0; k <= 36; ++k) {  // turn on the spot in 2.6 deg steps: a vertex every 4 steps
    f.stamp = Time::fromMillis(250 * k);
    f.T_world_robot = SE3::fromXyYaw(0, 0, k * 2.6 * kDeg);
    vertices += b.add(f).vertex_added;
  }
  EXPECT_EQ(vertices, 10);
  const auto& edges = b.map().graph.edges();
  ASSERT_EQ(edges.size(), 9u);
  // Four increments of the same covariance, compounded through pure rotations about z: the yaw
  // variance adds up exactly.
  EXPECT_NEAR(edges[0].covariance(5, 5), 4e-4, 1e-15);
  EXPECT_NEAR(edges[0].covariance(0, 0) + edges[0].covariance(1, 1), 8e-4, 1e-12);
  // Vertices every 10.4 deg; a submap at the first vertex > 30 deg past the last submap: at 0,
  // 31.2, 62.4 and 93.6 deg.
  EXPECT_EQ(b.map().submaps.size(), 4u);
}

// The point cap (submap_max_points): three scans over distinct 0.5 m cells of the new vertex's
// frame: 60 cells returned by all three scans (posts), 500 by two, 3000 by one (speckle). Under a
// cap of 2000 the submap keeps every three- and two-scan cell and, of the one-scan cells, exactly
// the 1440 nearest; without a cap it keeps every cell; the result does not depend on anything but
// the input.
struct CappedTeach {
  std::vector<Vec2> cells_vertex[4];  // by the number of scans that return them (1..3)
  TeachMap teach(int cap) const {
    TeachMapConfig cfg;
    cfg.submap_max_points = cap;
    TeachMapBuilder b(cfg);
    // Frames 0..2 at x = 0 (vertex 0 at frame 0), frame 3 at x = 2: vertex 1 and its submap from
    // scans 1..3. Scan 1 sees the one-scan cells, scans 1 and 3 the two-scan cells.
    for (int k = 0; k < 4; ++k) {
      const double x = k < 3 ? 0.0 : 2.0;
      std::vector<Vec3> scan;
      auto see = [&](const Vec2& q_vertex) { scan.emplace_back(q_vertex.x() + 2.0 - x, q_vertex.y(), 0.0); };
      if (k >= 1) for (const Vec2& q : cells_vertex[3]) see(q);
      if (k == 1 || k == 3) for (const Vec2& q : cells_vertex[2]) see(q);
      if (k == 1) for (const Vec2& q : cells_vertex[1]) see(q);
      OdometryFrame f;
      f.stamp = Time::fromMillis(250 * k);
      f.T_world_robot = SE3::fromXyYaw(x, 0.0, 0.0);
      f.scan_points_robot = scan;
      b.add(f);
    }
    return b.release();
  }
  CappedTeach() {
    Rng rng = makeRng(8, "test/mapping/capped_teach");
    std::vector<std::pair<int, int>> grid;
    for (int i = -100; i < 100; ++i)
      for (int j = -100; j < 100; ++j) grid.emplace_back(i, j);
    for (std::size_t i = grid.size() - 1; i > 0; --i) std::swap(grid[i], grid[rng.below(i + 1)]);
    std::size_t next = 0;
    for (const auto& [level, n] : {std::pair{3, 60}, {2, 500}, {1, 3000}}) {
      for (int m = 0; m < n; ++m, ++next) {
        // Within 0.2 m of the cell centre: the 1 cm quantisation cannot move it to another cell.
        const auto [i, j] = grid[next];
        cells_vertex[level].emplace_back(0.5 * i + 0.25 + rng.uniform(-0.2, 0.2), 0.5 * j + 0.25 + rng.uniform(-0.2, 0.2));
      }
    }
  }
};

std::set<std::pair<long, long>> cellsOf(std::span<const Vec2> points) {
  std::set<std::pair<long, long>> out;
  for (const Vec2& p : points) out.emplace(std::lround(std::floor(p.x() / 0.5)), std::lround(std::floor(p.y() / 0.5)));
  return out;
}

TEST(TeachMapBuilder, PointCapKeepsTheCellsMoreScansReturnedThenTheNearest) {
  const CappedTeach t;
  const TeachMap capped = t.teach(2000);
  ASSERT_EQ(capped.submaps.size(), 2u);
  const Submap& s = capped.submaps[1];
  ASSERT_EQ(s.points.size(), 2000u);
  const auto kept = cellsOf(s.points);
  ASSERT_EQ(kept.size(), 2000u);  // one point per cell
  for (int level : {3, 2}) {
    for (const auto& c : cellsOf(t.cells_vertex[level])) EXPECT_TRUE(kept.count(c)) << level;
  }
  std::vector<Vec2> singles = t.cells_vertex[1];
  std::sort(singles.begin(), singles.end(), [](const Vec2& a, const Vec2& b) { return a.norm() < b.norm(); });
  const auto nearest = cellsOf(std::span(singles).first(2000 - 560));
  const auto farther = cellsOf(std::span(singles).subspan(2000 - 560));
  for (const auto& c : nearest) EXPECT_TRUE(kept.count(c));
  for (const auto& c : farther) EXPECT_FALSE(kept.count(c));

  const TeachMap uncapped = t.teach(0);
  EXPECT_EQ(uncapped.submaps[1].points.size(), 3560u);
  const TeachMap again = t.teach(2000);
  EXPECT_TRUE(again.submaps[1].points == s.points);
}

TEST(TeachMapBuilder, ConfigValidationNamesTheKey) {
  TeachMapConfig c;
  c.submap_translation_m = 0.1;
  try {
    c.validate();
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_STREQ(e.what(), "submap_translation_m: must be >= vertex_translation_m");
  }
  TeachMapConfig d;
  d.submap_scans = 0;
  try {
    d.validate();
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_STREQ(e.what(), "submap_scans: must be >= 1");
  }
  TeachMapConfig e;
  e.submap_max_points = -1;
  try {
    e.validate();
    FAIL();
  } catch (const ConfigError& err) {
    EXPECT_STREQ(err.what(), "submap_max_points: must be >= 0 (0 keeps every cell)");
  }
}

}  // namespace
}  // namespace rtr::mapping
