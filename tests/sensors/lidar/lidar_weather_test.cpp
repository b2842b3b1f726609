// The LiDAR in weather on analytic scenes, each effect against its equation (docs/method.md
// "LiDAR in weather"): a wall behind fog against exp(-2 alpha R), fog returns against the
// backscatter integral, snow particles per beam against density x detectable cone volume, dust
// only inside its drifting cloud, determinism, and clear weather bit for bit.
#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <numbers>

#include "autonomy/common/config_error.hpp"
#include "sensors/constant_twist_trajectory.hpp"
#include "sensors/lidar/lidar_model.hpp"
#include "sensors/raycast/analytic_scene.hpp"

namespace rtr::sensors {
namespace {

constexpr double kPi = std::numbers::pi;
constexpr double kDeg = kPi / 180.0;
enum : worlds::MaterialId { kWall = 0, kDark = 1 };

worlds::WorldDescription materials() {
  worlds::WorldDescription w;
  w.materials = {{.name = "wall", .nir_reflectivity = 0.5},
                 {.name = "dark", .nir_reflectivity = 0.1}};
  return w;
}

LidarConfig quiet() {
  LidarConfig c;
  c.T_robot_lidar = SE3();
  c.range_noise = false;
  c.threads = 1;
  return c;
}

const ConstantTwistTrajectory kStill(SE3(), Vec6::Zero());

double floorPower(const LidarConfig& c) {
  return c.floor_reflectivity / (c.floor_range_m * c.floor_range_m);
}
double beamSigma(const LidarConfig& c) {
  return c.beam_divergence_deg * kDeg / (2.0 * std::sqrt(2.0 * std::log(2.0)));
}

worlds::Weather fog(double mor) {
  worlds::Weather w;
  w.fog.visibility_m = mor;
  return w;
}

worlds::Weather snow(double rate) {
  worlds::Weather w;
  w.precipitation.kind = worlds::PrecipitationKind::kSnow;
  w.precipitation.rate_mmph = rate;
  return w;
}

// A wall through (x, 0, 0) facing the sensor, turned by `yaw` about z.
AnalyticScene wall(double x, double yaw, worlds::MaterialId m) {
  AnalyticScene s;
  const Eigen::Vector3d n(std::cos(yaw), std::sin(yaw), 0.0);
  const Eigen::Vector3d u = n.cross(Eigen::Vector3d::UnitZ()).normalized();
  s.addRectangle(Eigen::Vector3d(x, 0, 0), 500.0 * u, 500.0 * Eigen::Vector3d::UnitZ(), m);
  return s;
}

std::map<int, LidarPoint> byBeam(const LidarScan& scan) {
  std::map<int, LidarPoint> m;
  for (const LidarPoint& p : scan.points) m[p.column * scan.num_beams + p.beam] = p;
  return m;
}

void expectIdentical(const LidarScan& a, const LidarScan& b) {
  ASSERT_EQ(a.points.size(), b.points.size());
  for (std::size_t k = 0; k < a.points.size(); ++k) {
    ASSERT_EQ(a.points[k].xyz, b.points[k].xyz) << k;
    ASSERT_EQ(a.points[k].intensity, b.points[k].intensity) << k;
    ASSERT_EQ(a.points[k].beam, b.points[k].beam) << k;
    ASSERT_EQ(a.points[k].column, b.points[k].column) << k;
    ASSERT_EQ(a.points[k].stamp, b.points[k].stamp) << k;
  }
}

// The fog's soft return by direct quadrature of Hahner et al. (2021) eq. 11 in the model's units:
// P(R) = pi beta int_0^{c tau} sin^2(pi u / c tau) xi(R - u) exp(-2 alpha (R - u)) / (R - u)^2 du.
double fogSoftPower(const LidarWeatherConfig& c, double alpha, double beta, double R) {
  const double L = 299792458.0 * c.pulse_half_power_width_ns * 1e-9;
  const int n = 4000;
  double sum = 0.0;
  for (int i = 0; i < n; ++i) {
    const double u = (i + 0.5) * L / n, r = R - u;
    if (r <= c.overlap_zero_m) break;
    const double xi = std::min(1.0, (r - c.overlap_zero_m) / (c.overlap_full_m - c.overlap_zero_m));
    sum += std::pow(std::sin(kPi * u / L), 2) * xi * std::exp(-2.0 * alpha * r) / (r * r);
  }
  return kPi * beta * sum * L / n;
}

TEST(LidarWeather, ClearWeatherLeavesEveryScanBitIdentical) {
  // Default weather, or only a wet ground, is no medium: the model keeps no weather and its scans
  // (noise on, a moving sensor) are those of a model never given weather.
  const auto world = materials();
  AnalyticScene scene = wall(15.0, 20 * kDeg, kWall);
  scene.addGround(-1.0, kDark);
  Vec6 twist = Vec6::Zero();
  twist(0) = 2.0;
  twist(5) = 0.3;
  const ConstantTwistTrajectory moving(SE3(), twist);
  LidarConfig c = quiet();
  c.range_noise = true;
  LidarModel plain(c, scene, world, 5);
  for (const worlds::GroundState ground : {worlds::GroundState::kDry, worlds::GroundState::kWet}) {
    LidarModel model(c, scene, world, 5);
    worlds::Weather w;
    w.ground = ground;
    model.setWeather(w, 99, Time{});
    EXPECT_EQ(model.weather(), nullptr);
    const LidarScan a = plain.scan(moving, Time::fromMillis(300), 3);
    const LidarScan b = model.scan(moving, Time::fromMillis(300), 3);
    ASSERT_GT(a.points.size(), 20000u);
    expectIdentical(a, b);
    EXPECT_EQ(model.lastStats().weather_particles, 0u);
  }
}

TEST(LidarWeather, WallBehindFogKeepsTheReturnsAboveTheFloorAfterTwoWayExtinction) {
  // A dark wall 25 m ahead turned 50 deg (ranges 25-60 m) in fog of 150 m visibility, its soft
  // return switched off: each beam's power is its clear power times exp(-2 alpha r); a beam
  // returns exactly when that is above the floor, at the same range, with its intensity scaled by
  // the same factor.
  const auto world = materials();
  const AnalyticScene scene = wall(25.0, 50 * kDeg, kDark);
  LidarConfig c = quiet();
  c.weather_effects.backscatter = false;
  LidarModel clear(c, scene, world, 1);
  LidarModel foggy(c, scene, world, 1);
  foggy.setWeather(fog(150.0), 1, Time{});
  const double alpha = std::log(20.0) / 150.0;
  ASSERT_NE(foggy.weather(), nullptr);
  EXPECT_DOUBLE_EQ(foggy.weather()->fogExtinction_per_m(), alpha);
  const auto before = byBeam(clear.scan(kStill, Time{}, 0));
  const auto after = byBeam(foggy.scan(kStill, Time{}, 0));
  const double p_floor = floorPower(c);
  int expected = 0, survived = 0, checked = 0;
  for (const auto& [key, p] : before) {
    const double r = p.xyz.norm();
    const double t2 = std::exp(-2.0 * alpha * r);
    const double power = p.intensity / 100.0 / (r * r) * t2;  // intensity = 100 rho cos
    if (std::abs(power / p_floor - 1.0) < 1e-3) continue;     // on the floor: either way
    const bool kept = power >= p_floor;
    const auto it = after.find(key);
    ASSERT_EQ(it != after.end(), kept) << r;
    expected += kept;
    if (it == after.end()) continue;
    ++survived;
    EXPECT_NEAR(it->second.xyz.norm(), r, 1e-9);
    EXPECT_NEAR(it->second.intensity, p.intensity * t2, 1e-9 * p.intensity);
    ++checked;
  }
  EXPECT_EQ(survived, expected);
  EXPECT_GT(checked, 300);
  // Fog removes a good part of the wall (the fraction the floor gives).
  EXPECT_LT(static_cast<double>(after.size()), 0.8 * static_cast<double>(before.size()));
}

TEST(LidarWeather, FogSoftReturnFollowsTheBackscatterIntegral) {
  // The model's soft return (maximum of P(R) in front of the target) against a direct quadrature
  // of the integral, for two visibilities and targets in front of and beyond the peak.
  const auto world = materials();
  const AnalyticScene empty;
  for (const double mor : {30.0, 60.0, 200.0}) {
    LidarModel model(quiet(), empty, world, 1);
    model.setWeather(fog(mor), 1, Time{});
    const LidarWeather& w = *model.weather();
    const double alpha = std::log(20.0) / mor, beta = 0.046 / mor;
    EXPECT_DOUBLE_EQ(w.fogBackscatter_per_m_sr(), beta);
    double best = 0.0, best_r = 0.0;
    for (double R = 0.8; R < 20.0; R += 0.005) {
      const double p = fogSoftPower(quiet().weather_effects, alpha, beta, R);
      if (p > best) best = p, best_r = R;
    }
    const BeamMedium none;
    const SoftReturn far = w.softReturn(none, 100.0);
    EXPECT_NEAR(far.power, best, 0.01 * best) << mor;
    EXPECT_NEAR(far.range_m, best_r, 0.1) << mor;
    // A target in front of the peak: the soft return is P at (about) the target's range.
    const SoftReturn near = w.softReturn(none, 2.0);
    EXPECT_NEAR(near.power, fogSoftPower(quiet().weather_effects, alpha, beta, 2.0),
                0.02 * near.power);
    EXPECT_LE(near.range_m, 2.0);
  }
}

TEST(LidarWeather, DenseFogTurnsLostTargetsIntoFogReturnsAtTheBackscatterPeak) {
  // Fog of 30 m visibility and a wall 60 m ahead (attenuated by exp(-2 alpha 60) = 1.6e-5): every
  // beam's return is the fog's, at the peak of P(R) with range noise of the datasheet's
  // repeatability at its SNR, widened by the soft pulse's width; intensity 100 P R^2.
  const auto world = materials();
  const AnalyticScene scene = wall(60.0, 0.0, kWall);
  LidarConfig c = quiet();
  c.range_noise = true;
  LidarModel model(c, scene, world, 4);
  model.setWeather(fog(30.0), 1, Time{});
  const LidarScan scan = model.scan(kStill, Time{}, 0);
  const SoftReturn soft = model.weather()->softReturn(BeamMedium{}, 1000.0);
  ASSERT_GT(soft.power, floorPower(c));
  EXPECT_GT(soft.width_ratio, 1.0);
  EXPECT_EQ(scan.points.size(), static_cast<std::size_t>(c.num_beams * c.columns));
  EXPECT_EQ(model.lastStats().soft_returns, scan.points.size());
  const double sigma =
      soft.width_ratio * model.rangeSigma(c.snr_at_floor * soft.power / floorPower(c));
  double sum = 0.0, sum2 = 0.0;
  for (const LidarPoint& p : scan.points) {
    const double z = (p.xyz.norm() - soft.range_m) / sigma;
    sum += z;
    sum2 += z * z;
    EXPECT_NEAR(p.intensity, 100.0 * soft.power * soft.range_m * soft.range_m, 1e-9);
  }
  const double n = static_cast<double>(scan.points.size());
  const double mean = sum / n, sd = std::sqrt(sum2 / n - mean * mean);
  EXPECT_NEAR(mean, 0.0, 5.0 / std::sqrt(n));
  EXPECT_NEAR(sd, 1.0, 0.02);
  // The same fog without its backscatter: the wall is lost and nothing returns.
  c.weather_effects.backscatter = false;
  LidarModel no_soft(c, scene, world, 4);
  no_soft.setWeather(fog(30.0), 1, Time{});
  EXPECT_TRUE(no_soft.scan(kStill, Time{}, 0).points.empty());
}

TEST(LidarWeather, ASurfaceKeepsItsReturnWhereItOutshinesTheFog) {
  // Fog of 80 m visibility, a wall 8 m ahead turned 55 deg (ranges 8-40 m): a beam returns the
  // wall where its attenuated power exceeds the fog's soft return, else the fog's peak.
  const auto world = materials();
  const AnalyticScene scene = wall(8.0, 55 * kDeg, kWall);
  const LidarConfig c = quiet();
  LidarModel clear(c, scene, world, 1);
  LidarModel foggy(c, scene, world, 1);
  foggy.setWeather(fog(80.0), 1, Time{});
  const double alpha = std::log(20.0) / 80.0;
  const SoftReturn soft = foggy.weather()->softReturn(BeamMedium{}, 1000.0);
  const auto before = byBeam(clear.scan(kStill, Time{}, 0));
  const auto after = byBeam(foggy.scan(kStill, Time{}, 0));
  int wall_kept = 0, to_fog = 0;
  for (const auto& [key, p] : before) {
    const double r = p.xyz.norm();
    const double power = p.intensity / 100.0 / (r * r) * std::exp(-2.0 * alpha * r);
    if (std::abs(power / soft.power - 1.0) < 1e-3) continue;
    const auto it = after.find(key);
    ASSERT_NE(it, after.end());
    if (power > soft.power) {
      EXPECT_NEAR(it->second.xyz.norm(), r, 1e-9);
      ++wall_kept;
    } else {
      EXPECT_NEAR(it->second.xyz.norm(), soft.range_m, 1e-9);
      ++to_fog;
    }
  }
  EXPECT_GT(wall_kept, 200);
  EXPECT_GT(to_fog, 200);
}

// Expected particles per beam by direct integration: the density N(D) times the volume of the
// beam where a particle of diameter D would be above the floor, optionally with the overlap and
// the extinction in front of it, from min_range_m on. The beam's width at r: its exit width and
// its divergence, s^2 = s_0^2 + (sigma_theta r)^2.
double particlesPerBeam(const LidarConfig& c, const LidarWeather& w, bool with_losses) {
  const double s_theta = beamSigma(c), p_floor = floorPower(c);
  const double alpha = w.precipitationExtinction_per_m();
  const LidarWeatherConfig& wc = c.weather_effects;
  double total = 0.0;
  const double dd = 0.002;  // mm
  for (double d_mm = 0.5 * dd; d_mm < 30.0 / w.sizeLambda_per_mm(); d_mm += dd) {
    const double n = w.sizeN0() * std::exp(-w.sizeLambda_per_mm() * d_mm) * dd;  // 1/m^3
    const double sigma = 0.25 * kPi * std::pow(1e-3 * d_mm, 2);
    const double dr = 0.01;
    for (double r = c.min_range_m + 0.5 * dr; r < 40.0; r += dr) {
      const double s0 = c.beam_exit_diameter_m / 2.3548200450309493;  // FWHM / (2 sqrt(2 ln 2))
      const double s = std::hypot(s0, s_theta * r);
      double p_centre = w.particleReflectivity() * sigma / (2.0 * kPi * s * s) / (r * r);
      if (with_losses) {
        const double xi =
            std::clamp((r - wc.overlap_zero_m) / (wc.overlap_full_m - wc.overlap_zero_m), 0.0, 1.0);
        p_centre *= xi * std::exp(-2.0 * alpha * r);
      }
      if (p_centre <= p_floor) continue;
      // The disc where exp(-x^2 / 2 s^2) p_centre > p_floor.
      total += n * 2.0 * kPi * s * s * std::log(p_centre / p_floor) * dr;
    }
  }
  return total;
}

TEST(LidarWeather, SnowParticlesPerBeamFollowTheDensityInTheDetectableCone) {
  // Heavy snow (2.5 mm/h) and nothing else in view: the flakes drawn per beam against the
  // Gunn-Marshall density times the volume of the cone where a flake could be detected; the
  // fraction of beams that return a flake against 1 - exp(-lambda) with lambda the expected number
  // above the floor; every return is a flake within its size's reach.
  const auto world = materials();
  const AnalyticScene empty;
  const LidarConfig c = quiet();
  LidarModel model(c, empty, world, 1);
  model.setWeather(snow(2.5), 8, Time{});
  const LidarWeather& w = *model.weather();
  EXPECT_NEAR(w.sizeN0(), 7.6e3 * std::pow(2.5, -0.87), 1e-9);
  EXPECT_NEAR(w.sizeLambda_per_mm(), 2.55 * std::pow(2.5, -0.48), 1e-12);
  // Extinction = Q_ext (pi / 4) integral N(D) D^2 dD, numerically.
  double d2 = 0.0;
  for (double d = 0.0005; d < 30.0; d += 0.001) {
    d2 += w.sizeN0() * std::exp(-w.sizeLambda_per_mm() * d) * d * d * 0.001;
  }
  EXPECT_NEAR(w.precipitationExtinction_per_m(), 2.0 * 0.25 * kPi * d2 * 1e-6, 1e-3 * d2 * 1e-6);

  const double beams = static_cast<double>(c.num_beams * c.columns);
  double drawn = 0.0, returns = 0.0;
  const int scans = 3;
  for (int k = 0; k < scans; ++k) {
    const LidarScan scan = model.scan(kStill, Time::fromMillis(100 * k), k);
    drawn += static_cast<double>(model.lastStats().weather_particles);
    returns += static_cast<double>(scan.points.size());
    EXPECT_EQ(model.lastStats().particle_returns, scan.points.size());
    for (const LidarPoint& p : scan.points) ASSERT_LT(p.xyz.norm(), 25.0);
  }
  const double per_beam = drawn / (scans * beams);
  EXPECT_GT(per_beam, 0.3);
  EXPECT_NEAR(per_beam, particlesPerBeam(c, w, false), 0.02 * per_beam);
  const double lambda = particlesPerBeam(c, w, true);
  EXPECT_NEAR(returns / (scans * beams), 1.0 - std::exp(-lambda), 0.02);
}

TEST(LidarWeather, SnowDimsAWallByItsExtinctionAndHidesItBehindDetectedFlakes) {
  // A wall 30 m ahead in snow. Without drawn particles its returns carry exactly
  // exp(-2 alpha r) of their clear intensity. With them, a beam returns a flake where one above
  // the floor lies in front (a fraction 1 - exp(-lambda) of the beams), else the wall, dimmed by
  // the rest of the extinction and by the shadows of the flakes it passed.
  const auto world = materials();
  const AnalyticScene scene = wall(30.0, 0.0, kWall);
  LidarConfig c = quiet();
  c.weather_effects.strongest_return = false;  // First-return mode: a detected flake wins.
  LidarModel clear(c, scene, world, 1);
  const auto before = byBeam(clear.scan(kStill, Time{}, 0));
  ASSERT_GT(before.size(), 5000u);
  c.weather_effects.particles = false;
  LidarModel smooth(c, scene, world, 1);
  smooth.setWeather(snow(2.5), 3, Time{});
  const double alpha = smooth.weather()->precipitationExtinction_per_m();
  EXPECT_GT(alpha, 1e-3);
  const auto after_smooth = byBeam(smooth.scan(kStill, Time{}, 0));
  // Beams far off the wall's normal, which the extinction takes to the floor.
  auto faint = [&](const LidarPoint& p) {
    const double r = p.xyz.norm();
    return p.intensity / 100.0 / (r * r) * std::exp(-2.0 * alpha * r) < 1.01 * floorPower(c);
  };
  for (const auto& [key, p] : before) {
    if (faint(p)) continue;
    EXPECT_NEAR(after_smooth.at(key).intensity, p.intensity * std::exp(-2.0 * alpha * p.xyz.norm()),
                1e-9 * p.intensity);
  }

  c.weather_effects.particles = true;
  LidarModel snowy(c, scene, world, 1);
  snowy.setWeather(snow(2.5), 3, Time{});
  const auto after = byBeam(snowy.scan(kStill, Time{}, 0));
  int flakes = 0, walls = 0, beams = 0, shadowed = 0;
  double ratio_sum = 0.0;
  for (const auto& [key, p] : before) {
    if (faint(p)) continue;
    ++beams;
    const LidarPoint& q = after.at(key);
    if (std::abs(q.xyz.norm() - p.xyz.norm()) > 1e-6) {
      ASSERT_LT(q.xyz.norm(), 25.0);
      ++flakes;
      continue;
    }
    const double t = q.intensity / p.intensity, t_all = std::exp(-2.0 * alpha * p.xyz.norm());
    // The wall's beams are those without a detected flake in front, so their mean transmission
    // lies a little above exp(-2 alpha r) (the drawn flakes' expected shadow is in alpha); the
    // undetected flakes they pass (in the overlap zone, or dimmed) shadow some of them.
    ratio_sum += t / t_all;
    shadowed += t < t_all;
    EXPECT_GT(t, 0.9 * t_all);
    ++walls;
  }
  EXPECT_GT(ratio_sum / walls, 1.0);
  EXPECT_LT(ratio_sum / walls, 1.03);
  EXPECT_GT(shadowed, 0);
  EXPECT_LE(flakes, static_cast<int>(snowy.lastStats().particle_returns));
  const double lambda = particlesPerBeam(c, *snowy.weather(), true);
  const double n = beams;
  EXPECT_NEAR(flakes / n, 1.0 - std::exp(-lambda), 4.0 * std::sqrt(0.25 / n));
  EXPECT_EQ(walls + flakes, beams);
}

TEST(LidarWeather, StrongestReturnKeepsASurfaceThatOutshinesTheFlakes) {
  // A wall 10 m ahead in heavy snow, the beams within 60 deg of its normal (ranges up to 20 m):
  // reporting the first return, flakes in front take a good part of them; reporting the
  // strongest (the OS1's single-return mode), a flake wins only where it returns more power than
  // the attenuated wall.
  const auto world = materials();
  const AnalyticScene scene = wall(10.0, 0.0, kWall);
  double alpha = 0.0;
  auto run = [&](bool strongest) {
    LidarConfig c = quiet();
    c.weather_effects.strongest_return = strongest;
    LidarModel model(c, scene, world, 1);
    model.setWeather(snow(2.5), 5, Time{});
    alpha = model.weather()->precipitationExtinction_per_m();
    int flakes = 0, walls = 0;
    for (const LidarPoint& p : model.scan(kStill, Time{}, 0).points) {
      const Eigen::Vector3d d = p.xyz.normalized();
      if (d.x() < 0.5) continue;
      const double wall_range = 10.0 / d.x(), r = p.xyz.norm();
      if (std::abs(r - wall_range) < 1e-6) {
        ++walls;
        continue;
      }
      ++flakes;
      if (strongest) {  // a flake's intensity is 100 P r^2
        const double wall_power =
            0.5 * d.x() / (wall_range * wall_range) * std::exp(-2.0 * alpha * wall_range);
        EXPECT_GT(p.intensity / 100.0 / (r * r), 0.9 * wall_power);
      }
    }
    return std::make_pair(flakes, walls);
  };
  const auto [first_flakes, first_walls] = run(false);
  const auto [strongest_flakes, strongest_walls] = run(true);
  EXPECT_GT(first_flakes, 2000);
  EXPECT_LT(strongest_flakes, first_flakes / 5);  // most flakes are fainter than the wall
  EXPECT_EQ(first_flakes + first_walls, strongest_flakes + strongest_walls);
}

TEST(LidarWeather, DustAttenuatesOnlyInsideItsDriftingCloud) {
  // A dust cloud (0.3 g/m^3 of 10 um particles, radius 4 m) centred 15 m ahead, a wall at 30 m:
  // beams through the cloud lose exp(-2 alpha L) over their chord L, the others are untouched, bit
  // for bit. Two seconds later the cloud has drifted 10 m to the left (5 m/s): so have the beams
  // it dims.
  const auto world = materials();
  const AnalyticScene scene = wall(30.0, 0.0, kWall);
  const LidarConfig c = quiet();
  worlds::Weather w;
  worlds::DustCloud cloud;
  cloud.center = Eigen::Vector2d(15.0, 0.0);
  cloud.radius_m = 4.0;
  cloud.top_m = 20.0;
  cloud.ground_z_m = -10.0;
  cloud.mass_concentration_gpm3 = 0.3;
  cloud.particle_diameter_um = 10.0;
  cloud.drift_mps = Eigen::Vector2d(0.0, 5.0);
  w.dust.push_back(cloud);
  LidarModel clear(c, scene, world, 1);
  LidarModel dusty(c, scene, world, 1);
  dusty.setWeather(w, 2, Time{});
  // alpha = 3 Q C / (2 rho d) = 3 * 2 * 3e-4 / (2 * 2600 * 1e-5) = 0.0346 /m.
  const double alpha = 3.0 * 2.0 * 0.3e-3 / (2.0 * 2600.0 * 10e-6);
  EXPECT_NEAR(dusty.weather()->dustExtinction_per_m(cloud), alpha, 1e-12);
  for (const double t : {0.0, 2.0}) {
    const Time start = Time::fromNanos(static_cast<std::int64_t>(t * 1e9));
    const LidarScan scan_clear = clear.scan(kStill, start, 0);
    const auto before = byBeam(scan_clear);
    const auto after = byBeam(dusty.scan(kStill, start, 0));
    ASSERT_EQ(before.size(), after.size());
    int inside = 0, outside = 0;
    double azimuth_sum = 0.0;
    for (const auto& [key, p] : before) {
      const LidarPoint& q = after.at(key);
      const double col_t = t + dusty.columnTime(p.column).seconds();
      const Eigen::Vector3d d = p.xyz.normalized();
      const auto in = cloud.rayInterval(Eigen::Vector3d::Zero(), d, p.xyz.norm(), col_t);
      if (!in) {
        ASSERT_EQ(q.intensity, p.intensity);
        ASSERT_EQ(q.xyz, p.xyz);
        ++outside;
        continue;
      }
      const double chord = (*in)[1] - (*in)[0];
      EXPECT_NEAR(q.intensity, p.intensity * std::exp(-2.0 * alpha * chord), 1e-9 * p.intensity);
      azimuth_sum += std::atan2(p.xyz.y(), p.xyz.x());
      ++inside;
    }
    EXPECT_GT(inside, 300) << t;
    EXPECT_GT(outside, 3000) << t;
    // The dimmed beams look at the cloud's centre: ahead, then atan(10 / 15) to the left.
    const double expected_azimuth = std::atan2(5.0 * t, 15.0);
    EXPECT_NEAR(azimuth_sum / inside, expected_azimuth, 2 * kDeg) << t;
    EXPECT_EQ(dusty.lastStats().soft_returns, 0u);  // this thin a cloud is below the floor
  }
}

TEST(LidarWeather, DustSoftReturnFollowsTheBackscatterIntegral) {
  // A dense dust cloud (1 g/m^3 of 10 um particles, beta = alpha / 55 sr), seen from inside and
  // from 6 m outside its edge: the soft return against a direct quadrature of the integral over
  // the part of the ray inside the cloud.
  const auto world = materials();
  const AnalyticScene empty;
  worlds::Weather w;
  worlds::DustCloud cloud;
  cloud.radius_m = 10.0;
  cloud.top_m = 50.0;
  cloud.ground_z_m = -20.0;
  cloud.mass_concentration_gpm3 = 1.0;
  w.dust.push_back(cloud);
  LidarModel model(quiet(), empty, world, 1);
  model.setWeather(w, 1, Time{});
  const LidarWeather& weather = *model.weather();
  const double alpha = weather.dustExtinction_per_m(cloud), beta = alpha / 55.0;
  const LidarWeatherConfig& wc = quiet().weather_effects;
  const double L = 299792458.0 * wc.pulse_half_power_width_ns * 1e-9;
  for (const double x0 : {0.0, -16.0}) {
    const Eigen::Vector3d origin(x0, 0.0, 0.0);
    BeamMedium medium;
    weather.beamMedium(origin, Eigen::Vector3d::UnitX(), 0.0, medium);
    ASSERT_EQ(medium.dust.size(), 1u);
    const double enter = medium.dust[0].enter_m, exit = medium.dust[0].exit_m;
    double best = 0.0, best_r = 0.0;
    for (double R = 0.8; R < 40.0; R += 0.01) {
      double sum = 0.0;
      const int n = 1000;
      for (int i = 0; i < n; ++i) {
        const double u = (i + 0.5) * L / n, r = R - u;
        if (r < enter || r > exit || r <= wc.overlap_zero_m) continue;
        const double xi =
            std::min(1.0, (r - wc.overlap_zero_m) / (wc.overlap_full_m - wc.overlap_zero_m));
        sum += std::pow(std::sin(kPi * u / L), 2) * xi * std::exp(-2.0 * alpha * (r - enter)) /
               (r * r);
      }
      const double p = kPi * beta * sum * L / n;
      if (p > best) best = p, best_r = R;
    }
    const SoftReturn soft = weather.softReturn(medium, 100.0);
    EXPECT_NEAR(soft.power, best, 0.03 * best) << x0;
    EXPECT_NEAR(soft.range_m, best_r, 0.4) << x0;
  }
}

TEST(LidarWeather, WeatherScansAreTheSameOnAnyNumberOfThreads) {
  const auto world = materials();
  AnalyticScene scene = wall(20.0, 10 * kDeg, kWall);
  scene.addGround(-1.0, kDark);
  worlds::Weather w = snow(1.0);
  w.fog.visibility_m = 120.0;
  worlds::DustCloud cloud;
  cloud.center = Eigen::Vector2d(5.0, 5.0);
  cloud.radius_m = 6.0;
  cloud.mass_concentration_gpm3 = 1.0;
  w.dust.push_back(cloud);
  Vec6 twist = Vec6::Zero();
  twist(0) = 2.0;
  const ConstantTwistTrajectory moving(SE3(), twist);
  auto run = [&](int threads, std::uint64_t weather_seed, std::int64_t index) {
    LidarConfig c;
    c.T_robot_lidar = SE3();
    c.threads = threads;
    LidarModel model(c, scene, world, 11);
    model.setWeather(w, weather_seed, Time{});
    return model.scan(moving, Time::fromMillis(100 * index), index);
  };
  const LidarScan a = run(1, 7, 2), b = run(2, 7, 2);
  ASSERT_GT(a.points.size(), 10000u);
  expectIdentical(a, b);
  const LidarScan other = run(2, 8, 2);
  ASSERT_FALSE(other.points.empty());
  bool differs = other.points.size() != a.points.size();
  for (std::size_t k = 0; !differs && k < a.points.size(); ++k) {
    differs = a.points[k].xyz != other.points[k].xyz;
  }
  EXPECT_TRUE(differs);  // another weather seed: other flakes
}

TEST(LidarWeather, BadSettingsNameTheirKey) {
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
  EXPECT_EQ(key([](LidarConfig& c) { c.weather_effects.pulse_half_power_width_ns = 0.5; }),
            "pulse_half_power_width_ns");
  EXPECT_EQ(key([](LidarConfig& c) { c.weather_effects.overlap_full_m = 0.5; }), "overlap_full_m");
  EXPECT_EQ(key([](LidarConfig& c) { c.weather_effects.snow_reflectivity = 1.5; }),
            "snow_reflectivity");
  LidarModel model(LidarConfig{}, scene, world, 1);
  worlds::Weather bad;
  bad.fog.visibility_m = 1.0;
  EXPECT_THROW(model.setWeather(bad, 1, Time{}), ConfigError);
}

}  // namespace
}  // namespace rtr::sensors
