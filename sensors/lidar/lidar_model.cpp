#include "sensors/lidar/lidar_model.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "autonomy/common/config_error.hpp"
#include "autonomy/common/random.hpp"
#include "sensors/radar/worker_pool.hpp"

namespace rtr::sensors {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;
// Restart offset behind a surface a ray passes through a gap (m): above Embree's float
// precision at 120 m.
constexpr double kRestartOffsetM = 1e-3;

std::uint64_t splitMix(std::uint64_t x) {
  x += 0x9e3779b97f4a7c15ULL;
  x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ULL;
  x = (x ^ (x >> 27)) * 0x94d049bb133111ebULL;
  return x ^ (x >> 31);
}

}  // namespace

/// What one worker needs to resolve a column: the column's rays (central or sub-rays, grouped by
/// beam), their hits, and the candidate returns of one beam.
struct LidarColumnScratch {
  std::vector<Eigen::Vector3f> dirs;  // world directions of a fan being cast
  std::vector<RayHit> fan_hits;
  std::vector<int> ray_beam;
  std::vector<float> ray_weight;
  std::vector<Eigen::Vector3f> ray_dir;
  std::vector<RayHit> ray_hit;
  std::vector<std::uint8_t> ray_settled;
  std::vector<int> pending;  // indices of rays to cast
  std::vector<Ray> cont_rays;
  std::vector<RayHit> cont_hits;
  struct Echo {
    double range_m, power, signal;
  };
  std::vector<Echo> echoes;
  BeamMedium medium;
  std::vector<WeatherParticle> particles;
  std::uint64_t rays = 0, central_rays = 0, resolved_beams = 0;
  std::uint64_t weather_particles = 0, particle_returns = 0, soft_returns = 0;
};

/// The return of one beam: a surface (hard), a particle or the medium (soft).
struct LidarModel::BeamReturn {
  enum class Kind { kNone, kHard, kParticle, kSoft };
  Kind kind = Kind::kNone;
  double range_m = 0.0, power = 0.0, intensity = 0.0;
  double sigma_scale = 1.0;  // range noise relative to a pulse's (wider soft returns)
};

void LidarConfig::validate() const {
  checkConfig(num_beams >= 2 && num_beams <= 1024, "num_beams", "must be in [2, 1024]");
  checkConfig(elevation_top_deg <= 90.0 && elevation_bottom_deg >= -90.0 &&
                  elevation_top_deg > elevation_bottom_deg,
              "elevation_top_deg", "must be above elevation_bottom_deg, both within +/-90 deg");
  checkConfig(columns == 512 || columns == 1024 || columns == 2048, "columns",
              "must be 512, 1024 or 2048 (the OS1 modes)");
  checkConfig(rotation_hz == 10.0 || rotation_hz == 20.0, "rotation_hz", "must be 10 or 20");
  checkConfig(!(columns == 2048 && rotation_hz == 20.0), "columns",
              "2048 columns only at 10 Hz (the OS1 has no 2048 x 20 mode)");
  checkConfig(min_range_m >= 0.0 && min_range_m < max_range_m, "min_range_m",
              "must be in [0, max_range_m)");
  checkConfig(max_range_m > 0.0 && max_range_m <= 1000.0, "max_range_m", "must be in (0, 1000] m");
  checkConfig(floor_reflectivity > 0.0 && floor_reflectivity <= 1.0, "floor_reflectivity",
              "must be in (0, 1]");
  checkConfig(floor_range_m > 0.0 && floor_range_m <= 1000.0, "floor_range_m",
              "must be in (0, 1000] m");
  checkConfig(snr_at_floor > 0.0 && snr_at_floor <= 1e4, "snr_at_floor", "must be in (0, 1e4]");
  checkConfig(repeatability_snr250_m > 0.0 && repeatability_snr250_m <= repeatability_snr100_m,
              "repeatability_snr250_m", "must be > 0 and at most repeatability_snr100_m");
  checkConfig(repeatability_snr100_m <= repeatability_snr12_m && repeatability_snr12_m <= 10.0,
              "repeatability_snr12_m", "must be at least repeatability_snr100_m and <= 10 m");
  checkConfig(beam_exit_diameter_m >= 0.0 && beam_exit_diameter_m <= 0.1, "beam_exit_diameter_m",
              "must be in [0, 0.1] m");
  checkConfig(beam_divergence_deg > 0.0 && beam_divergence_deg <= 10.0, "beam_divergence_deg",
              "must be in (0, 10] deg");
  checkConfig(divergence_rays >= 2 && divergence_rays <= 256, "divergence_rays",
              "must be in [2, 256]");
  checkConfig(edge_range_jump_m > 0.0, "edge_range_jump_m", "must be > 0");
  checkConfig(return_merge_m >= 0.0 && return_merge_m <= 10.0, "return_merge_m",
              "must be in [0, 10] m");
  checkConfig(max_gap_crossings >= 0 && max_gap_crossings <= 64, "max_gap_crossings",
              "must be in [0, 64]");
  checkConfig(threads >= 0 && threads <= 256, "threads", "must be in [0, 256] (0: 2)");
  checkConfig(thread_nice >= 0 && thread_nice <= 19, "thread_nice", "must be in [0, 19]");
  weather_effects.validate();
}

double LidarConfig::columnAzimuthRad(int column) const {
  return std::numbers::pi - 2.0 * std::numbers::pi * column / columns;
}

double LidarConfig::beamElevationRad(int beam) const {
  return kDeg *
         (elevation_top_deg - (elevation_top_deg - elevation_bottom_deg) * beam / (num_beams - 1));
}

LidarModel::LidarModel(const LidarConfig& config, const RayCaster& caster,
                       const worlds::WorldDescription& world, std::uint64_t seed)
    : config_(config), caster_(caster), materials_(world.materials) {
  config_.validate();
  seed_ = makeRng(seed, "sensors/lidar")();
  const int B = config_.num_beams, C = config_.columns;
  beam_dir_lidar_.resize(static_cast<std::size_t>(B) * C);
  for (int c = 0; c < C; ++c) {
    const double az = config_.columnAzimuthRad(c);
    for (int b = 0; b < B; ++b) {
      const double el = config_.beamElevationRad(b);
      beam_dir_lidar_[static_cast<std::size_t>(c) * B + b] =
          Eigen::Vector3d(std::cos(el) * std::cos(az), std::cos(el) * std::sin(az), std::sin(el));
    }
  }
  T_world_lidar_.resize(C);
  central_.resize(static_cast<std::size_t>(B) * C);
  column_points_.resize(C);
  const int threads = config_.threads == 0 ? 2 : config_.threads;
  pool_ = std::make_unique<WorkerPool>(threads, config_.thread_nice);
  for (int w = 0; w < threads; ++w) scratch_.push_back(std::make_unique<LidarColumnScratch>());
}

LidarModel::~LidarModel() = default;

void LidarModel::setWeather(const worlds::Weather& weather, std::uint64_t seed, Time drive_start) {
  weather.validate();
  LidarWeatherOptics optics;
  optics.beam_sigma_rad =
      config_.beam_divergence_deg * kDeg / (2.0 * std::sqrt(2.0 * std::log(2.0)));
  optics.beam_waist_sigma_m = config_.beam_exit_diameter_m / (2.0 * std::sqrt(2.0 * std::log(2.0)));
  optics.floor_power = config_.floor_reflectivity / (config_.floor_range_m * config_.floor_range_m);
  optics.min_range_m = config_.min_range_m;
  optics.max_range_m = config_.max_range_m;
  auto physics = std::make_unique<LidarWeather>(weather, config_.weather_effects, optics);
  weather_ = physics->active() ? std::move(physics) : nullptr;
  weather_seed_ = makeRng(seed, "weather/lidar")();
  drive_start_ = drive_start;
}

Time LidarModel::scanPeriod() const {
  return Time::fromNanos(static_cast<std::int64_t>(std::llround(1e9 / config_.rotation_hz)));
}

Time LidarModel::columnTime(int column) const {
  return Time::fromNanos(scanPeriod().ns * column / config_.columns);
}

double LidarModel::rangeSigma(double snr) const {
  // Log-log interpolation through the datasheet's repeatability points.
  const double s250 = config_.repeatability_snr250_m, s100 = config_.repeatability_snr100_m,
               s12 = config_.repeatability_snr12_m;
  if (snr >= 250.0) return s250;
  const double l = std::log(std::max(snr, 1e-6));
  if (snr >= 100.0) {
    const double a = (l - std::log(100.0)) / (std::log(250.0) - std::log(100.0));
    return std::exp(std::log(s100) + a * (std::log(s250) - std::log(s100)));
  }
  const double slope = (std::log(s100) - std::log(s12)) / (std::log(100.0) - std::log(12.0));
  return std::exp(std::log(s100) + slope * (l - std::log(100.0)));
}

LidarScan LidarModel::scan(const Trajectory& truth, Time start, std::int64_t scan_index) {
  const int B = config_.num_beams, C = config_.columns;
  // Poses first, in time order on this thread (a Trajectory may block until t is simulated).
  const SE3 T_middle = truth.poseAt(start + columnTime(C / 2)) * config_.T_robot_lidar;
  for (int c = 0; c < C; ++c) {
    T_world_lidar_[c] = config_.motion_distortion
                            ? truth.poseAt(start + columnTime(c)) * config_.T_robot_lidar
                            : T_middle;
  }
  scan_start_ = start;
  for (auto& s : scratch_) {
    s->rays = s->central_rays = s->resolved_beams = 0;
    s->weather_particles = s->particle_returns = s->soft_returns = 0;
  }
  constexpr int kChunk = 8;
  pool_->run(C, kChunk, [&](int worker, int c) { castCentral(c, worker); });
  pool_->run(C, kChunk,
             [&](int worker, int c) { resolveColumn(c, worker, scan_index, column_points_[c]); });

  LidarScan out;
  out.stamp = start + columnTime(C / 2);
  out.num_beams = B;
  out.num_columns = C;
  std::size_t n = 0;
  for (const auto& p : column_points_) n += p.size();
  out.points.reserve(n);
  for (int c = 0; c < C; ++c) {
    const Time t = start + columnTime(c);
    for (LidarPoint p : column_points_[c]) {
      p.stamp = t;
      out.points.push_back(p);
    }
  }
  stats_ = {};
  for (const auto& s : scratch_) {
    stats_.rays += s->rays;
    stats_.central_rays += s->central_rays;
    stats_.resolved_beams += s->resolved_beams;
    stats_.weather_particles += s->weather_particles;
    stats_.particle_returns += s->particle_returns;
    stats_.soft_returns += s->soft_returns;
  }
  return out;
}

void LidarModel::castCentral(int c, int worker) {
  LidarColumnScratch& s = *scratch_[worker];
  const int B = config_.num_beams;
  const SE3& T = T_world_lidar_[c];
  s.dirs.resize(B);
  for (int b = 0; b < B; ++b) {
    s.dirs[b] = (T.rotation() * beam_dir_lidar_[static_cast<std::size_t>(c) * B + b]).cast<float>();
  }
  caster_.intersectFan(T.translation(), s.dirs.data(), B, 0.0, config_.max_range_m,
                       &central_[static_cast<std::size_t>(c) * B]);
  s.rays += B;
  s.central_rays += B;
}

void LidarModel::resolveColumn(int c, int worker, std::int64_t scan_index,
                               std::vector<LidarPoint>& out) {
  LidarColumnScratch& s = *scratch_[worker];
  const int B = config_.num_beams, C = config_.columns;
  const SE3& T = T_world_lidar_[c];
  const Eigen::Vector3d origin = T.translation();
  Rng rng(splitMix(splitMix(seed_ ^ static_cast<std::uint64_t>(scan_index)) ^
                   static_cast<std::uint64_t>(c)));
  auto gap = [&](const RayHit& h) {
    return h.hit && h.material < materials_.size() ? materials_[h.material].nir_gap_fraction : 0.0;
  };
  auto central = [&](int cc, int b) -> const RayHit& {
    return central_[static_cast<std::size_t>((cc + C) % C) * B + b];
  };
  // An edge: a neighbour (in the column or the row) misses where this beam hits or the other
  // way round, or the range bends by more than edge_range_jump_m across the beam (second
  // difference: a plane seen at any incidence bends by centimetres, a step by the step).
  auto edge = [&](int b) {
    const RayHit& h = central(c, b);
    const RayHit* n[4] = {&central(c - 1, b), &central(c + 1, b), b > 0 ? &central(c, b - 1) : &h,
                          b + 1 < B ? &central(c, b + 1) : &h};
    for (const RayHit* o : n) {
      if (o->hit != h.hit) return true;
    }
    if (!h.hit) return false;
    const double jump = config_.edge_range_jump_m;
    return std::abs(n[0]->distance_m + n[1]->distance_m - 2.0 * h.distance_m) > jump ||
           std::abs(n[2]->distance_m + n[3]->distance_m - 2.0 * h.distance_m) > jump;
  };

  // 1. The column's rays, beam by beam: the central ray, or sub-rays over the footprint.
  s.ray_beam.clear();
  s.ray_weight.clear();
  s.ray_dir.clear();
  s.ray_hit.clear();
  s.pending.clear();
  const double sigma = config_.beam_divergence_deg * kDeg / (2.0 * std::sqrt(2.0 * std::log(2.0)));
  const int N = config_.divergence_rays;
  for (int b = 0; b < B; ++b) {
    const RayHit& h = central(c, b);
    const Eigen::Vector3d d_lidar = beam_dir_lidar_[static_cast<std::size_t>(c) * B + b];
    bool resolve = false;
    if (config_.beam_divergence) {
      resolve = config_.divergence_everywhere || gap(h) > 0.0 || edge(b);
    }
    if (!resolve) {
      s.ray_beam.push_back(b);
      s.ray_weight.push_back(1.0f);
      s.ray_dir.push_back((T.rotation() * d_lidar).cast<float>());
      s.ray_hit.push_back(h);
      continue;
    }
    ++s.resolved_beams;
    // A 2-D Gaussian footprint: the angle about the beam stratified over N sectors with one
    // random rotation per beam, the radial angle from the Rayleigh distribution.
    const Eigen::Vector3d u = Eigen::Vector3d(-d_lidar.y(), d_lidar.x(), 0.0).normalized();
    const Eigen::Vector3d v = d_lidar.cross(u);
    const double rot = rng.uniform();
    for (int k = 0; k < N; ++k) {
      const double phi = 2.0 * std::numbers::pi * (k + rot) / N;
      const double rad = sigma * std::sqrt(-2.0 * std::log(1.0 - rng.uniform()));
      const Eigen::Vector3d d =
          (d_lidar + rad * (std::cos(phi) * u + std::sin(phi) * v)).normalized();
      s.pending.push_back(static_cast<int>(s.ray_beam.size()));
      s.ray_beam.push_back(b);
      s.ray_weight.push_back(1.0f / N);
      s.ray_dir.push_back((T.rotation() * d).cast<float>());
      s.ray_hit.push_back(RayHit{});
    }
  }
  if (!s.pending.empty()) {
    s.dirs.resize(s.pending.size());
    for (std::size_t i = 0; i < s.pending.size(); ++i) s.dirs[i] = s.ray_dir[s.pending[i]];
    s.fan_hits.resize(s.pending.size());
    caster_.intersectFan(origin, s.dirs.data(), s.dirs.size(), 0.0, config_.max_range_m,
                         s.fan_hits.data());
    for (std::size_t i = 0; i < s.pending.size(); ++i) s.ray_hit[s.pending[i]] = s.fan_hits[i];
    s.rays += s.pending.size();
  }

  // 2. Rays pass surfaces with gaps (leaves, blades, wires) with their gap fraction.
  const std::size_t R = s.ray_hit.size();
  s.ray_settled.assign(R, 0);
  for (int round = 0; round < config_.max_gap_crossings; ++round) {
    s.pending.clear();
    s.cont_rays.clear();
    for (std::size_t i = 0; i < R; ++i) {
      if (s.ray_settled[i]) continue;
      const double g = gap(s.ray_hit[i]);
      if (g <= 0.0 || rng.uniform() >= g) {
        s.ray_settled[i] = 1;
        continue;
      }
      Ray r;
      r.origin = origin;
      r.direction = s.ray_dir[i].cast<double>();
      r.t_min = s.ray_hit[i].distance_m + kRestartOffsetM;
      r.t_max = config_.max_range_m;
      s.pending.push_back(static_cast<int>(i));
      s.cont_rays.push_back(r);
    }
    if (s.pending.empty()) break;
    s.cont_hits.resize(s.cont_rays.size());
    caster_.intersectMany(s.cont_rays.data(), s.cont_rays.size(), s.cont_hits.data());
    for (std::size_t k = 0; k < s.pending.size(); ++k) s.ray_hit[s.pending[k]] = s.cont_hits[k];
    s.rays += s.pending.size();
  }

  // 3. Per beam: echoes by range, the first group above the detection floor is the return; in
  // weather a particle or the medium may come first.
  out.clear();
  const double p_floor =
      config_.floor_reflectivity / (config_.floor_range_m * config_.floor_range_m);
  const bool weather = weather_ != nullptr;
  Rng weather_rng(weather
                      ? splitMix(splitMix(weather_seed_ ^ static_cast<std::uint64_t>(scan_index)) ^
                                 static_cast<std::uint64_t>(c))
                      : 0);
  const double t_s = weather ? (scan_start_ + columnTime(c) - drive_start_).seconds() : 0.0;
  std::size_t i = 0;
  while (i < R) {
    const int b = s.ray_beam[i];
    s.echoes.clear();
    for (; i < R && s.ray_beam[i] == b; ++i) {
      const RayHit& h = s.ray_hit[i];
      if (!h.hit || h.distance_m <= 0.0) continue;
      const double rho =
          h.material < materials_.size() ? materials_[h.material].nir_reflectivity : 0.0;
      const double cos_inc = config_.incidence_dependence
                                 ? std::abs(static_cast<double>(h.normal.dot(s.ray_dir[i])))
                                 : 1.0;
      const double signal = s.ray_weight[i] * rho * cos_inc;
      s.echoes.push_back({h.distance_m, signal / (h.distance_m * h.distance_m), signal});
    }
    if (s.echoes.empty() && !weather) continue;
    std::sort(s.echoes.begin(), s.echoes.end(),
              [](const auto& a, const auto& e) { return a.range_m < e.range_m; });
    const Eigen::Vector3d& d_lidar = beam_dir_lidar_[static_cast<std::size_t>(c) * B + b];
    if (weather) attenuateEchoes(origin, T.rotation() * d_lidar, t_s, weather_rng, s);
    BeamReturn ret;
    for (std::size_t g0 = 0; g0 < s.echoes.size();) {
      std::size_t g1 = g0;
      double power = 0.0, signal = 0.0, range_w = 0.0;
      for (; g1 < s.echoes.size() &&
             s.echoes[g1].range_m - s.echoes[g0].range_m <= config_.return_merge_m;
           ++g1) {
        power += s.echoes[g1].power;
        signal += s.echoes[g1].signal;
        range_w += s.echoes[g1].power * s.echoes[g1].range_m;
      }
      if (config_.detection_floor && power < p_floor) {
        g0 = g1;
        continue;
      }
      ret.kind = BeamReturn::Kind::kHard;
      ret.range_m = power > 0.0 ? range_w / power : s.echoes[g0].range_m;
      ret.power = power;
      ret.intensity = 100.0 * signal;
      break;
    }
    if (weather) {
      const double limit = ret.kind == BeamReturn::Kind::kHard ? ret.range_m
                           : s.echoes.empty()                  ? config_.max_range_m
                                                               : s.echoes.front().range_m;
      weatherReturn(s, limit, ret);
      s.particle_returns += ret.kind == BeamReturn::Kind::kParticle;
      s.soft_returns += ret.kind == BeamReturn::Kind::kSoft;
    }
    if (ret.kind == BeamReturn::Kind::kNone) continue;
    double range = ret.range_m;
    if (config_.range_noise) {
      const double snr = config_.snr_at_floor * ret.power / p_floor;
      range += ret.sigma_scale * rangeSigma(snr) * rng.normal();
    }
    if (range >= config_.min_range_m) {
      LidarPoint p;
      p.xyz = range * d_lidar;
      p.intensity = ret.intensity;
      p.beam = static_cast<std::uint16_t>(b);
      p.column = static_cast<std::uint16_t>(c);
      out.push_back(p);
    }
  }
}

void LidarModel::attenuateEchoes(const Eigen::Vector3d& origin, const Eigen::Vector3d& direction,
                                 double t_s, Rng& rng, LidarColumnScratch& s) const {
  weather_->beamMedium(origin, direction, t_s, s.medium);
  s.particles.clear();
  const double nearest = s.echoes.empty() ? config_.max_range_m : s.echoes.front().range_m;
  weather_->drawParticles(rng, s.medium, nearest, s.particles);
  s.weather_particles += s.particles.size();
  // Echoes are sorted by range, so are the particles: the shadows accumulate along the beam,
  // two-way (the return passes the particle again).
  double shadow = 1.0;
  std::size_t k = 0;
  for (auto& e : s.echoes) {
    for (; k < s.particles.size() && s.particles[k].range_m < e.range_m; ++k) {
      const double pass = 1.0 - s.particles[k].fraction;
      shadow *= pass * pass;
    }
    const double t = weather_->twoWayTransmission(s.medium, e.range_m) * shadow;
    e.power *= t;
    e.signal *= t;
  }
}

void LidarModel::weatherReturn(const LidarColumnScratch& s, double limit, BeamReturn& ret) const {
  const double p_floor =
      config_.floor_reflectivity / (config_.floor_range_m * config_.floor_range_m);
  auto detected = [&](double power) {
    return power > 0.0 && (!config_.detection_floor || power >= p_floor);
  };
  // The medium's soft return replaces the hard return where it outshines it (Hahner et al.
  // 2021); then the first return above the floor wins (LISA): a particle in front of either (or,
  // with strongest_return, the strongest of them).
  const SoftReturn soft = weather_->softReturn(s.medium, limit);
  const double hard_power = ret.kind == BeamReturn::Kind::kHard ? ret.power : 0.0;
  if (detected(soft.power) && soft.power > hard_power && soft.range_m < limit) {
    ret.kind = BeamReturn::Kind::kSoft;
    ret.range_m = soft.range_m;
    ret.power = soft.power;
    ret.intensity = 100.0 * soft.power * soft.range_m * soft.range_m;
    ret.sigma_scale = soft.width_ratio;
  }
  const bool strongest = config_.weather_effects.strongest_return;
  for (const WeatherParticle& p : s.particles) {
    if (!strongest && ret.kind != BeamReturn::Kind::kNone && p.range_m >= ret.range_m) break;
    if (!detected(p.power) || (strongest && p.power <= ret.power)) continue;
    ret.kind = BeamReturn::Kind::kParticle;
    ret.range_m = p.range_m;
    ret.power = p.power;
    ret.intensity = 100.0 * p.power * p.range_m * p.range_m;
    ret.sigma_scale = 1.0;
    if (!strongest) break;
  }
}

}  // namespace rtr::sensors
