// The generator: determinism (same seed, same hash; different seed, different world), independent
// streams per object group, drivability by construction, and spec errors naming their key.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "autonomy/common/config_error.hpp"
#include "worlds/clearance.hpp"
#include "worlds/generator.hpp"
#include "worlds/geometry_2d.hpp"

namespace rtr::worlds {
namespace {

WorldSpec smallWood(std::uint64_t seed) {
  WorldSpec w;
  w.seed = seed;
  w.route.points = {{-20, -15}, {20, -15}, {25, 0}, {20, 15}, {-20, 15}, {-25, 0}};
  w.terrain.margin_m = 15;
  w.terrain.potholes.density_per_100m2 = 1.0;
  ObjectGroupSpec trees = defaultObjectGroup(ObjectKind::kTree);
  trees.offset_m = {1.0, 12.0};
  trees.density_per_100m2 = 6.0;
  trees.keep_out_m = 0.2;
  w.objects.push_back(trees);
  ObjectGroupSpec grass = defaultObjectGroup(ObjectKind::kGrass);
  grass.offset_m = {0.5, 10.0};
  w.objects.push_back(grass);
  FenceSpec fence;
  fence.from_m = 5;
  fence.to_m = 30;
  fence.offset_m = -4;
  w.fences.push_back(fence);
  return w;
}

TEST(Generator, SameSeedSameWorldDifferentSeedDifferentWorld) {
  const WorldDescription a = generateWorld(smallWood(7));
  const WorldDescription b = generateWorld(smallWood(7));
  const WorldDescription c = generateWorld(smallWood(8));
  EXPECT_EQ(a.content_hash, b.content_hash);
  EXPECT_EQ(a.terrain.heights, b.terrain.heights);
  ASSERT_EQ(a.meshes.size(), b.meshes.size());
  for (std::size_t k = 0; k < a.meshes.size(); ++k) EXPECT_EQ(a.meshes[k].vertices, b.meshes[k].vertices);
  EXPECT_NE(a.content_hash, c.content_hash);
  EXPECT_NE(a.terrain.heights, c.terrain.heights);
  EXPECT_NE(a.meshes[0].vertices, c.meshes[0].vertices);
}

TEST(Generator, AddingAGroupLeavesTheOthersAlone) {
  WorldSpec spec = smallWood(3);
  const WorldDescription a = generateWorld(spec);
  ObjectGroupSpec far_bushes = defaultObjectGroup(ObjectKind::kBush);
  far_bushes.offset_m = {13.0, 14.0};
  spec.objects.push_back(far_bushes);
  const WorldDescription b = generateWorld(spec);
  EXPECT_EQ(a.terrain.heights, b.terrain.heights);
  EXPECT_NE(a.content_hash, b.content_hash);
  // Trees come first and keep their exact geometry.
  EXPECT_EQ(a.meshes[a.meshes.size() - 3].vertices.size() > 0, true);
  for (const auto& m : a.meshes) {
    if (m.name.rfind("trees/", 0) != 0) continue;
    const auto it = std::find_if(b.meshes.begin(), b.meshes.end(), [&](const Mesh& x) { return x.name == m.name; });
    ASSERT_NE(it, b.meshes.end());
    EXPECT_EQ(it->vertices, m.vertices) << m.name;
  }
}

TEST(Generator, RouteIsDrivableAndClearanceIsTheTrueFreeSpace) {
  const WorldDescription w = generateWorld(smallWood(11));
  ASSERT_EQ(w.route.points.size(), w.route.clearance_m.size());
  const double half = 0.69;
  // Brute force over every colliding triangle in the robot's height band.
  for (std::size_t k = 0; k < w.route.points.size(); k += 7) {
    const Eigen::Vector2d p = w.route.points[k];
    double d = 1e9;
    for (const auto& m : w.meshes) {
      if (!w.materials[m.material].collides) continue;
      for (const auto& t : m.triangles) {
        const auto a = m.vertices[t[0]].cast<double>(), b = m.vertices[t[1]].cast<double>(),
                   c = m.vertices[t[2]].cast<double>();
        const double g = w.terrain.height((a.x() + b.x() + c.x()) / 3, (a.y() + b.y() + c.y()) / 3);
        if (std::max({a.z(), b.z(), c.z()}) < g + kClearanceBandBottomM) continue;
        if (std::min({a.z(), b.z(), c.z()}) > g + kClearanceBandTopM) continue;
        d = std::min(d, distanceToTriangle(p, a.head<2>(), b.head<2>(), c.head<2>()));
      }
    }
    const double expected = std::min(5.0, d - half);
    EXPECT_GT(w.route.clearance_m[k], 0.0) << k;
    EXPECT_NEAR(w.route.clearance_m[k], expected, 0.02) << k;
  }
}

TEST(Generator, StartPoseIsOnTheRouteAlongItsTangent) {
  WorldSpec spec = smallWood(1);
  spec.route.start_at_m = 10.0;
  const WorldDescription w = generateWorld(spec);
  EXPECT_NEAR((w.start_pose.translation() - w.route.points[40]).norm(), 0.0, 0.05);
  const Eigen::Vector2d d = w.route.points[41] - w.route.points[39];
  EXPECT_NEAR(w.start_pose.theta(), std::atan2(d.y(), d.x()), 0.02);
  EXPECT_TRUE(w.bounds.contains(w.route.points[0]));
}

TEST(Generator, BadSpecNamesTheKey) {
  WorldSpec spec = smallWood(1);
  BuildingSpec b;
  b.size_m = {-3.0, 4.0};
  spec.buildings.push_back(b);
  try {
    generateWorld(spec);
    FAIL() << "no error";
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.key(), "buildings[0].size_m");
  }
  spec.buildings[0].size_m = {3, 4};
  spec.buildings[0].material = "adamantium";
  try {
    generateWorld(spec);
    FAIL() << "no error";
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.key(), "buildings[0].material");
    EXPECT_NE(std::string(e.what()).find("unknown material 'adamantium'"), std::string::npos) << e.what();
  }
}

std::string keyOfError(const WorldSpec& spec, std::string* what = nullptr) {
  try {
    (void)checkGenerationCost(spec);
  } catch (const ConfigError& e) {
    if (what) *what = e.what();
    return e.key();
  }
  return "(no error)";
}

TEST(Generator, RunawaySpecsAreRefusedBeforeAllocatingNamingTheKey) {
  // Each of these asked for gigabytes or hours before the limits (worlds::limits).
  std::string what;
  WorldSpec spec = smallWood(1);
  const GenerationCost cost = checkGenerationCost(spec);
  EXPECT_GT(cost.terrain_cells, 1e4);
  EXPECT_LT(cost.terrain_cells, 1e5);
  EXPECT_GT(cost.objects, 10.0);

  spec.terrain.margin_m = 5000;  // beyond the per-key limit
  EXPECT_EQ(keyOfError(spec, &what), "terrain.margin_m") << what;
  spec = smallWood(1);
  for (auto& p : spec.route.points) p *= 90.0;  // a 4.5 km wide world
  EXPECT_EQ(keyOfError(spec, &what), "terrain.margin_m") << what;
  EXPECT_NE(what.find("at most 4000 m along each axis"), std::string::npos) << what;
  spec = smallWood(1);
  spec.terrain.cell_m = 0.01;  // 80 x 60 m at 1 cm: 48 M cells
  EXPECT_EQ(keyOfError(spec, &what), "terrain.cell_m") << what;
  spec = smallWood(1);
  spec.objects[0].density_per_100m2 = 1e4;
  spec.objects[0].offset_m = {1.0, 100.0};
  EXPECT_EQ(keyOfError(spec, &what), "objects[0].density_per_100m2") << what;
  spec = smallWood(1);
  spec.objects[1].layout = ObjectGroupSpec::Layout::kRow;
  spec.objects[1].to_m = 20000;
  spec.objects[1].spacing_m = 0.01;
  EXPECT_EQ(keyOfError(spec, &what), "objects[1].spacing_m") << what;
  spec = smallWood(1);
  spec.objects[1].spacing_m = 1e-9;  // a row this dense never advanced along the route
  EXPECT_EQ(keyOfError(spec, &what), "objects[1].spacing_m") << what;
  spec = smallWood(1);
  spec.terrain.route_material = "gravel";
  spec.terrain.route_width_m = 100;
  spec.terrain.cell_m = 0.05;
  EXPECT_EQ(keyOfError(spec, &what), "terrain.route_width_m") << what;
  spec = smallWood(1);
  spec.fences[0].points = {{-5e4, 0}, {5e4, 0}};
  spec.fences[0].post_spacing_m = 0.11;
  EXPECT_EQ(keyOfError(spec, &what), "fences[0].post_spacing_m") << what;
  spec = smallWood(1);
  BuildingSpec b;
  b.yaw_deg = std::nan("");
  spec.buildings.push_back(b);
  EXPECT_EQ(keyOfError(spec, &what), "buildings[0].yaw_deg") << what;
  spec = smallWood(1);
  spec.terrain.elevation_m = 1e300;  // overflowed the float heights to inf
  EXPECT_EQ(keyOfError(spec, &what), "terrain.elevation_m") << what;
  spec = smallWood(1);
  spec.objects[0].radius_m = {0.1, std::numeric_limits<double>::infinity()};
  EXPECT_EQ(keyOfError(spec, &what), "objects[0].radius_m") << what;
  EXPECT_NE(what.find("must be finite"), std::string::npos) << what;
  // generateWorld applies the same limits.
  spec = smallWood(1);
  spec.terrain.cell_m = 0.01;
  EXPECT_THROW(generateWorld(spec), ConfigError);
}

TEST(Generator, ScatterPolygonFarBeyondTheWorldIsCheap) {
  // A polygon reaching 100 km away: its spacing grid once had 10^10 cells.
  WorldSpec spec = smallWood(1);
  ObjectGroupSpec far = defaultObjectGroup(ObjectKind::kBush);
  far.polygon = {{-1e5, -1e5}, {1e5, -1e5}, {1e5, 1e5}, {-1e5, 1e5}};
  far.density_per_100m2 = 1e-6;
  spec.objects.push_back(far);
  const WorldDescription w = generateWorld(spec);
  EXPECT_GT(w.meshes.size(), 0u);
}

}  // namespace
}  // namespace rtr::worlds
