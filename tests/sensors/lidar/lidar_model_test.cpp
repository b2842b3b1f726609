// Physics of the LiDAR model on analytic scenes: each effect against its equation
// (docs/method.md §11), with its switch.
#include "sensors/lidar/lidar_model.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "autonomy/common/config_error.hpp"
#include "sensors/constant_twist_trajectory.hpp"
#include "sensors/raycast/analytic_scene.hpp"

namespace rtr::sensors {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

enum : worlds::MaterialId { kWall = 0, kDark = 1, kBright = 2, kGrass = 3, kScreen = 4 };

worlds::WorldDescription materials() {
  worlds::WorldDescription w;
  w.materials = {
      {.name = "wall", .nir_reflectivity = 0.5},
      {.name = "dark", .nir_reflectivity = 0.1},
      {.name = "bright", .nir_reflectivity = 0.8},
      // Radar-transparent grass without gaps for the LiDAR: opaque to it.
      {.name = "grass", .transmission = 0.8, .vegetation = true, .nir_reflectivity = 0.45},
      {.name = "screen", .nir_reflectivity = 0.4, .nir_gap_fraction = 0.5},
  };
  return w;
}

// A plane through `centre` with unit normal n, large enough to have no edge in view.
void addPlane(AnalyticScene& s, const Eigen::Vector3d& centre, const Eigen::Vector3d& n,
              worlds::MaterialId m, double half = 500.0) {
  Eigen::Vector3d u = n.cross(Eigen::Vector3d::UnitZ());
  if (u.norm() < 1e-9) u = Eigen::Vector3d::UnitX();
  u.normalize();
  const Eigen::Vector3d v = n.cross(u).normalized();
  s.addRectangle(centre, half * u, half * v, m);
}

LidarConfig quiet() {
  LidarConfig c;
  c.T_robot_lidar = SE3();
  c.range_noise = false;
  c.threads = 1;
  return c;
}

const ConstantTwistTrajectory kStill(SE3(), Vec6::Zero());

double azimuthOf(const LidarPoint& p) { return std::atan2(p.xyz.y(), p.xyz.x()); }
double elevationOf(const LidarPoint& p) { return std::atan2(p.xyz.z(), p.xyz.head<2>().norm()); }

TEST(LidarModel, WallRangeAndIntensityFollowTheGeometry) {
  // A wall 10 m ahead turned 30 deg: every return lies on it, at the range along its beam, with
  // intensity 100 rho cos(incidence) (Lambertian); without the incidence switch 100 rho.
  const auto world = materials();
  const Eigen::Vector3d n(std::cos(30 * kDeg), std::sin(30 * kDeg), 0.0);
  AnalyticScene scene;
  addPlane(scene, 10.0 * n, n, kWall);
  for (const bool incidence : {true, false}) {
    LidarConfig c = quiet();
    c.incidence_dependence = incidence;
    LidarModel model(c, scene, world, 1);
    const LidarScan scan = model.scan(kStill, Time{}, 0);
    int checked = 0;
    for (const LidarPoint& p : scan.points) {
      const Eigen::Vector3d d = p.xyz.normalized();
      const double cos_inc = n.dot(d);
      ASSERT_GT(cos_inc, 0.0);
      // Beyond about 75 deg the ranges bend across a beam: it is resolved into sub-rays whose
      // ranges spread (the grazing footprint), tested elsewhere.
      if (cos_inc < 0.25) continue;
      // Rays are cast along float directions: micrometres at tens of metres.
      EXPECT_NEAR(p.xyz.norm(), 10.0 / cos_inc, 2e-5);
      EXPECT_NEAR(p.intensity, 100.0 * 0.5 * (incidence ? cos_inc : 1.0), 1e-5);
      ++checked;
    }
    // The beams that reach the wall within the floor: a few thousand of 64k.
    EXPECT_GT(checked, 5000);
  }
}

TEST(LidarModel, RangeNoiseHasTheDatasheetRepeatability) {
  const auto world = materials();
  LidarConfig c = quiet();
  c.range_noise = true;
  // The datasheet's points (1 sigma): SNR > 250: 1.5 cm, SNR 100: 3 cm, SNR 12: 10 cm.
  const AnalyticScene empty;
  const LidarModel probe(c, empty, world, 1);
  EXPECT_NEAR(probe.rangeSigma(1000.0), 0.015, 1e-12);
  EXPECT_NEAR(probe.rangeSigma(250.0), 0.015, 1e-12);
  EXPECT_NEAR(probe.rangeSigma(100.0), 0.03, 1e-12);
  EXPECT_NEAR(probe.rangeSigma(12.0), 0.10, 1e-12);
  EXPECT_GT(probe.rangeSigma(4.0), 0.10);
  // Normalised residuals on a wall of two reflectivities at 30 deg are standard normal.
  for (const worlds::MaterialId m : {kWall, kDark}) {
    const Eigen::Vector3d n(std::cos(30 * kDeg), std::sin(30 * kDeg), 0.0);
    AnalyticScene scene;
    addPlane(scene, 15.0 * n, n, m);
    LidarModel model(c, scene, world, 7);
    const LidarScan scan = model.scan(kStill, Time{}, 3);
    const double rho = world.materials[m].nir_reflectivity;
    const double p_floor = c.floor_reflectivity / (c.floor_range_m * c.floor_range_m);
    double sum = 0.0, sum2 = 0.0;
    int k = 0;
    for (const LidarPoint& p : scan.points) {
      const Eigen::Vector3d d = p.xyz.normalized();
      const double cos_inc = n.dot(d);
      const double r = 15.0 / cos_inc;
      const double snr = c.snr_at_floor * rho * cos_inc / (r * r) / p_floor;
      const double z = (p.xyz.norm() - r) / model.rangeSigma(snr);
      sum += z;
      sum2 += z * z;
      ++k;
    }
    ASSERT_GT(k, 3000);
    const double mean = sum / k, sd = std::sqrt(sum2 / k - mean * mean);
    EXPECT_NEAR(mean, 0.0, 5.0 / std::sqrt(k)) << world.materials[m].name;
    EXPECT_NEAR(sd, 1.0, 0.05) << world.materials[m].name;
  }
}

// Returns of the beams within 1 deg of the wall's normal (straight ahead).
int pointsAhead(const LidarScan& scan) {
  int k = 0;
  for (const LidarPoint& p : scan.points) {
    if (std::abs(azimuthOf(p)) < 1 * kDeg && std::abs(elevationOf(p)) < 1 * kDeg) ++k;
  }
  return k;
}

TEST(LidarModel, DetectionFloorGivesTheDatasheetRanges) {
  // rho / r^2 against 0.8 / 120^2: an 80% target up to 120 m, a 10% one up to
  // 120 sqrt(0.1 / 0.8) = 42.4 m (datasheet: "about 40 m").
  const auto world = materials();
  auto ahead = [&](worlds::MaterialId m, double range, bool floor) {
    AnalyticScene scene;
    addPlane(scene, Eigen::Vector3d(range, 0, 0), Eigen::Vector3d::UnitX(), m, 50.0);
    LidarConfig c = quiet();
    c.max_range_m = 200.0;
    c.detection_floor = floor;
    LidarModel model(c, scene, world, 1);
    return pointsAhead(model.scan(kStill, Time{}, 0));
  };
  EXPECT_GT(ahead(kDark, 41.0, true), 0);
  EXPECT_EQ(ahead(kDark, 44.0, true), 0);
  EXPECT_GT(ahead(kDark, 44.0, false), 0);
  EXPECT_GT(ahead(kBright, 119.0, true), 0);
  EXPECT_EQ(ahead(kBright, 122.0, true), 0);
}

TEST(LidarModel, ReturnsInsideTheMinimumRangeAreDropped) {
  const auto world = materials();
  for (const double range : {0.5, 1.0}) {
    AnalyticScene scene;
    addPlane(scene, Eigen::Vector3d(range, 0, 0), Eigen::Vector3d::UnitX(), kWall, 50.0);
    LidarModel model(quiet(), scene, world, 1);
    const int n = pointsAhead(model.scan(kStill, Time{}, 0));
    if (range < 0.8) {
      EXPECT_EQ(n, 0) << range;
    } else {
      EXPECT_GT(n, 0) << range;
    }
  }
}

TEST(LidarModel, ThinPoleIsHitByTheFractionOfTheBeamItCovers) {
  // A vertical pole of half the footprint's width straight ahead (column 256), 20 m away: its
  // central rays hit it, the neighbouring columns' miss, so its beams are resolved into
  // sub-rays and each return carries the covered fraction of the Gaussian beam,
  // f = erf(w / 2 / (sqrt(2) sigma_y)), sigma_y = sigma_angle * D / cos(elevation) on its face;
  // intensity = 100 rho f cos(elevation).
  const auto world = materials();
  LidarConfig c = quiet();
  const double D = 20.0;
  const double sigma = c.beam_divergence_deg * kDeg / (2.0 * std::sqrt(2.0 * std::log(2.0)));
  const double w = 0.5 * c.beam_divergence_deg * kDeg * D;
  AnalyticScene scene;
  scene.addBox(Eigen::Vector3d(D, -w / 2, -50), Eigen::Vector3d(D + 0.1, w / 2, 50), kBright);
  double fraction_sum = 0.0, expected_sum = 0.0;
  int n = 0;
  {
    LidarModel model(c, scene, world, 3);
    const LidarScan scan = model.scan(kStill, Time{}, 0);
    for (const LidarPoint& p : scan.points) {
      ASSERT_EQ(p.column, 256);
      const double el = elevationOf(p);
      // The sub-ray's horizontal offset a (rad) meets the face at y = a D / cos(el).
      const double sigma_y = sigma * D / std::cos(el);
      expected_sum += std::erf(w / 2 / (std::sqrt(2.0) * sigma_y));
      fraction_sum += p.intensity / (100.0 * 0.8 * std::cos(el));
      ++n;
    }
    EXPECT_GT(n, 100);
    EXPECT_NEAR(fraction_sum / n, expected_sum / n, 0.05);
    EXPECT_LT(fraction_sum / n, 0.6);
    EXPECT_GE(model.lastStats().resolved_beams, 3u * n);  // the pole's column and both neighbours
  }
  {
    // Without divergence every central ray on the pole returns the full beam.
    c.beam_divergence = false;
    LidarModel model(c, scene, world, 3);
    const LidarScan scan = model.scan(kStill, Time{}, 0);
    ASSERT_GE(static_cast<int>(scan.points.size()), n);
    for (const LidarPoint& p : scan.points) {
      EXPECT_NEAR(p.intensity, 80.0 * std::cos(elevationOf(p)), 1e-4);
    }
  }
}

TEST(LidarModel, PartialHitsFallBelowTheFloorBeforeFullOnes) {
  // The same pole 100 m away: a full beam on it is above the floor (0.8 / 100^2 > 0.8 / 120^2),
  // the fraction it covers is not, so with divergence only the luckiest beams return.
  const auto world = materials();
  LidarConfig c = quiet();
  const double D = 100.0;
  const double w = 0.5 * c.beam_divergence_deg * kDeg * D;
  AnalyticScene scene;
  scene.addBox(Eigen::Vector3d(D, -w / 2, -100), Eigen::Vector3d(D + 0.1, w / 2, 100), kBright);
  LidarModel full(
      [&] {
        LidarConfig f = c;
        f.beam_divergence = false;
        return f;
      }(),
      scene, world, 3);
  LidarModel partial(c, scene, world, 3);
  const auto n_full = full.scan(kStill, Time{}, 0).points.size();
  const auto n_partial = partial.scan(kStill, Time{}, 0).points.size();
  EXPECT_GT(n_full, 100u);
  EXPECT_LT(n_partial, n_full / 5);
}

// A closed room of four walls 20 m from the start, tall enough for every beam.
AnalyticScene room() {
  AnalyticScene s;
  for (const auto& n : {Eigen::Vector3d(1, 0, 0), Eigen::Vector3d(-1, 0, 0),
                        Eigen::Vector3d(0, 1, 0), Eigen::Vector3d(0, -1, 0)}) {
    s.addRectangle(20.0 * n, 20.0 * n.cross(Eigen::Vector3d::UnitZ()),
                   100.0 * Eigen::Vector3d::UnitZ(), kWall);
  }
  return s;
}

double distanceToRoom(const Eigen::Vector3d& p) {
  return std::min({std::abs(std::abs(p.x()) - 20.0), std::abs(std::abs(p.y()) - 20.0)});
}

TEST(LidarModel, MovingSensorCastsEachColumnFromItsOwnPose) {
  // Driving at 10 m/s and turning at 1 rad/s: with the pose of each column's time every point
  // lands back on the room's walls; with the scan's middle pose for all columns (distortion off)
  // the points are consistent with that one pose instead.
  const auto world = materials();
  const AnalyticScene scene = room();
  Vec6 twist = Vec6::Zero();
  twist(0) = 10.0;
  twist(5) = 1.0;
  const ConstantTwistTrajectory moving(SE3(), twist);
  LidarConfig c = quiet();
  c.beam_divergence = false;  // corners would mix ranges
  const Time start = Time::fromMillis(30);
  for (const bool distortion : {true, false}) {
    c.motion_distortion = distortion;
    LidarModel model(c, scene, world, 1);
    const LidarScan scan = model.scan(moving, start, 0);
    ASSERT_GT(scan.points.size(), 30000u);
    EXPECT_EQ(scan.stamp, start + model.columnTime(256));
    double worst_own = 0.0, worst_middle = 0.0;
    for (const LidarPoint& p : scan.points) {
      EXPECT_EQ(p.stamp, start + model.columnTime(p.column));
      const SE3 T_own = moving.poseAt(p.stamp), T_mid = moving.poseAt(scan.stamp);
      worst_own = std::max(worst_own, distanceToRoom(T_own * p.xyz));
      worst_middle = std::max(worst_middle, distanceToRoom(T_mid * p.xyz));
    }
    if (distortion) {
      EXPECT_LT(worst_own, 1e-6);
      EXPECT_GT(worst_middle, 0.3);  // 10 m/s over 50 ms, and the turn
    } else {
      EXPECT_LT(worst_middle, 1e-6);
    }
  }
}

TEST(LidarModel, ColumnsFollowTheOusterOrder) {
  // Column 0 looks backwards, columns turn clockwise seen from above, column 256 looks ahead;
  // beam 0 is the highest.
  LidarConfig c;
  EXPECT_NEAR(c.columnAzimuthRad(0), std::numbers::pi, 1e-12);
  EXPECT_NEAR(c.columnAzimuthRad(128), std::numbers::pi / 2, 1e-12);  // left, then ahead
  EXPECT_NEAR(c.columnAzimuthRad(256), 0.0, 1e-12);
  EXPECT_NEAR(c.beamElevationRad(0), 22.5 * kDeg, 1e-12);
  EXPECT_NEAR(c.beamElevationRad(127), -22.5 * kDeg, 1e-12);
}

TEST(LidarModel, RadarTransparentGrassIsOpaqueToTheLidar) {
  // Tall grass with radar transmission 0.8 but no NIR gaps hides the wall behind it; a screen
  // with a 50% gap fraction lets half of the central rays through (divergence off: no sub-rays).
  const auto world = materials();
  for (const worlds::MaterialId m : {kGrass, kScreen}) {
    AnalyticScene scene;
    addPlane(scene, Eigen::Vector3d(5, 0, 0), Eigen::Vector3d::UnitX(), m, 50.0);
    addPlane(scene, Eigen::Vector3d(8, 0, 0), Eigen::Vector3d::UnitX(), kWall, 50.0);
    LidarConfig c = quiet();
    c.beam_divergence = false;
    LidarModel model(c, scene, world, 5);
    const LidarScan scan = model.scan(kStill, Time{}, 0);
    int front = 0, behind = 0;
    for (const LidarPoint& p : scan.points) (p.xyz.x() < 6.5 ? front : behind)++;
    ASSERT_GT(front + behind, 5000);
    if (m == kGrass) {
      EXPECT_EQ(behind, 0);
    } else {
      const double f = static_cast<double>(behind) / (front + behind);
      EXPECT_NEAR(f, 0.5, 0.03);
    }
  }
}

TEST(LidarModel, FoliageIsWhatTheLidarSees) {
  // A screen with gaps resolved into sub-rays: the first return is the screen on nearly every
  // beam (half of eight sub-rays still carry enough power), not the wall behind it.
  const auto world = materials();
  AnalyticScene scene;
  addPlane(scene, Eigen::Vector3d(5, 0, 0), Eigen::Vector3d::UnitX(), kScreen, 50.0);
  addPlane(scene, Eigen::Vector3d(8, 0, 0), Eigen::Vector3d::UnitX(), kWall, 50.0);
  LidarModel model(quiet(), scene, world, 5);
  const LidarScan scan = model.scan(kStill, Time{}, 0);
  int front = 0, behind = 0;
  for (const LidarPoint& p : scan.points) (p.xyz.x() < 6.5 ? front : behind)++;
  ASSERT_GT(front + behind, 5000);
  EXPECT_GT(front, 0.98 * (front + behind));
}

AnalyticScene busyScene() {
  AnalyticScene s = room();
  s.addGround(-1.4, kDark);
  s.addSphere(Eigen::Vector3d(6, 2, 0), 1.5, kScreen);
  s.addBox(Eigen::Vector3d(-4, -3, -2), Eigen::Vector3d(-3.9, -2.97, 3), kBright);  // a pole
  return s;
}

TEST(LidarModel, ScansAreTheSameOnAnyNumberOfThreadsAndAnyNiceLevel) {
  const auto world = materials();
  const AnalyticScene scene = busyScene();
  Vec6 twist = Vec6::Zero();
  twist(0) = 2.0;
  twist(5) = 0.3;
  const ConstantTwistTrajectory moving(SE3(), twist);
  auto run = [&](int threads, std::int64_t index, int nice = 0) {
    LidarConfig c;
    c.T_robot_lidar = SE3();
    c.threads = threads;
    c.thread_nice = nice;
    LidarModel model(c, scene, world, 11);
    return model.scan(moving, Time::fromMillis(100 * index), index);
  };
  const LidarScan a = run(1, 4), b = run(3, 4, 19), other = run(2, 5);
  ASSERT_EQ(a.points.size(), b.points.size());
  ASSERT_GT(a.points.size(), 30000u);
  for (std::size_t k = 0; k < a.points.size(); ++k) {
    ASSERT_EQ(a.points[k].xyz, b.points[k].xyz) << k;
    ASSERT_EQ(a.points[k].intensity, b.points[k].intensity) << k;
    ASSERT_EQ(a.points[k].beam, b.points[k].beam) << k;
    ASSERT_EQ(a.points[k].column, b.points[k].column) << k;
    ASSERT_EQ(a.points[k].stamp, b.points[k].stamp) << k;
  }
  EXPECT_NE(a.points[0].xyz, other.points[0].xyz);  // another scan index: other noise
}

TEST(LidarModel, AdaptiveDivergenceMatchesResolvingEveryBeam) {
  // Resolving beams only at gaps and edges gives the returns of resolving every beam, up to the
  // noise of the sub-ray draws, on a scene of walls, ground, a bush and a pole.
  const auto world = materials();
  const AnalyticScene scene = busyScene();
  LidarConfig c = quiet();
  LidarModel adaptive(c, scene, world, 2);
  c.divergence_everywhere = true;
  LidarModel everywhere(c, scene, world, 2);
  const LidarScan a = adaptive.scan(kStill, Time{}, 0);
  const LidarScan e = everywhere.scan(kStill, Time{}, 0);
  // Off the ground within 0.5%; on grazing ground near the floor the resolved footprint spreads
  // over more than return_merge_m and splits into weaker returns, which the adaptive model
  // (which assumes a beam on one surface is one return) keeps: about 3% more ground points.
  auto count = [](const LidarScan& s, bool ground) {
    int k = 0;
    for (const auto& p : s.points) k += (p.xyz.z() < -1.3) == ground;
    return static_cast<double>(k);
  };
  EXPECT_NEAR(count(a, false), count(e, false), 0.005 * count(e, false));
  EXPECT_GE(count(a, true), count(e, true));
  EXPECT_LT(count(a, true), 1.04 * count(e, true));
  EXPECT_LT(adaptive.lastStats().rays, everywhere.lastStats().rays / 3);
}

TEST(LidarModel, BadSettingsNameTheirKey) {
  const auto world = materials();
  const AnalyticScene scene;
  auto key = [&](auto edit) {
    LidarConfig c;
    edit(c);
    try {
      LidarModel m(c, scene, world, 1);
    } catch (const ConfigError& e) {
      return e.key();
    }
    return std::string("(none)");
  };
  EXPECT_EQ(key([](LidarConfig& c) { c.columns = 700; }), "columns");
  EXPECT_EQ(key([](LidarConfig& c) {
              c.columns = 2048;
              c.rotation_hz = 20.0;
            }),
            "columns");
  EXPECT_EQ(key([](LidarConfig& c) { c.rotation_hz = 15.0; }), "rotation_hz");
  EXPECT_EQ(key([](LidarConfig& c) { c.min_range_m = 200.0; }), "min_range_m");
  EXPECT_EQ(key([](LidarConfig& c) { c.divergence_rays = 1; }), "divergence_rays");
  EXPECT_EQ(key([](LidarConfig&) {}), "(none)");
}

}  // namespace
}  // namespace rtr::sensors
