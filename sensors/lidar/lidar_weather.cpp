#include "sensors/lidar/lidar_weather.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "autonomy/common/config_error.hpp"

namespace rtr::sensors {
namespace {

constexpr double kSpeedOfLight = 299792458.0;  // m/s
constexpr double kPi = std::numbers::pi;
// Steps of the soft-return integral: the fog's profile is tabulated once (fine), a dust cloud's is
// integrated per beam (a sixteenth of the pulse: the peak within about 1%).
constexpr double kFogStepM = 0.05;
constexpr int kDustStepsPerPulse = 16;
constexpr int kMaxProfile = 256;

// Gunn and Marshall (1958) as tabulated by Rasshofer et al. (Adv. Radio Sci. 9, 2011, Table 3)
// and used by Hahner et al. (CVPR 2022), R in mm/h: N0 in 1/(m^3 mm),
// Lambda in 1/mm.
double snowN0(double rate) { return 7.6e3 * std::pow(rate, -0.87); }
double snowLambda(double rate) { return 2.55 * std::pow(rate, -0.48); }
// Marshall and Palmer (1948), J. Meteor. 5, 165-166.
constexpr double kRainN0 = 8.0e3;
double rainLambda(double rate) { return 4.1 * std::pow(rate, -0.21); }

// Poisson count: multiplication of uniforms (Knuth) for the small means of a beam, given
// exp(-mean); the normal approximation above 30, where it is within a fraction of a percent.
int poisson(Rng& rng, double mean, double exp_minus_mean) {
  if (mean <= 0.0) return 0;
  if (mean > 30.0) {
    return std::max(0, static_cast<int>(std::lround(mean + std::sqrt(mean) * rng.normal())));
  }
  int k = 0;
  for (double p = rng.uniform(); p > exp_minus_mean; p *= rng.uniform()) ++k;
  return k;
}

// Vose's alias method (Vose 1991, IEEE Trans. Softw. Eng. 17(9)): cells scaled to a mean of 1;
// each cell below 1 keeps its share and lends the rest to one above.
void makeAliasTable(const std::vector<double>& weight, double total, std::vector<float>& keep,
                    std::vector<std::int32_t>& alias) {
  const std::size_t n = weight.size();
  std::vector<double> scaled(n);
  std::vector<std::int32_t> small, large;
  for (std::size_t k = 0; k < n; ++k) {
    scaled[k] = weight[k] * static_cast<double>(n) / total;
    (scaled[k] < 1.0 ? small : large).push_back(static_cast<std::int32_t>(k));
  }
  keep.assign(n, 1.0f);
  alias.resize(n);
  for (std::size_t k = 0; k < n; ++k) alias[k] = static_cast<std::int32_t>(k);
  while (!small.empty() && !large.empty()) {
    const std::int32_t s = small.back(), l = large.back();
    small.pop_back();
    keep[s] = static_cast<float>(scaled[s]);
    alias[s] = l;
    scaled[l] -= 1.0 - scaled[s];
    if (scaled[l] < 1.0) {
      large.pop_back();
      small.push_back(l);
    }
  }
}

}  // namespace

void LidarWeatherConfig::validate() const {
  checkConfig(pulse_half_power_width_ns >= 2.0 && pulse_half_power_width_ns <= 100.0,
              "pulse_half_power_width_ns", "must be in [2, 100] ns");
  checkConfig(overlap_zero_m >= 0.0 && overlap_zero_m < overlap_full_m && overlap_full_m <= 5.0,
              "overlap_full_m", "must be above overlap_zero_m (>= 0) and at most 5 m");
  checkConfig(fog_backscatter_times_mor > 0.0 && fog_backscatter_times_mor <= 1.0,
              "fog_backscatter_times_mor", "must be in (0, 1] 1/sr");
  checkConfig(dust_extinction_efficiency > 0.0 && dust_extinction_efficiency <= 4.0,
              "dust_extinction_efficiency", "must be in (0, 4]");
  checkConfig(dust_particle_density_kgpm3 >= 100.0 && dust_particle_density_kgpm3 <= 20000.0,
              "dust_particle_density_kgpm3", "must be in [100, 20000] kg/m^3");
  checkConfig(dust_lidar_ratio_sr >= 1.0 && dust_lidar_ratio_sr <= 500.0, "dust_lidar_ratio_sr",
              "must be in [1, 500] sr");
  checkConfig(
      precipitation_extinction_efficiency > 0.0 && precipitation_extinction_efficiency <= 4.0,
      "precipitation_extinction_efficiency", "must be in (0, 4]");
  checkConfig(snow_reflectivity >= 0.0 && snow_reflectivity <= 1.0, "snow_reflectivity",
              "must be in [0, 1]");
  checkConfig(rain_reflectivity >= 0.0 && rain_reflectivity <= 1.0, "rain_reflectivity",
              "must be in [0, 1]");
}

LidarWeather::LidarWeather(const worlds::Weather& weather, const LidarWeatherConfig& config,
                           const LidarWeatherOptics& optics)
    : config_(config), optics_(optics), dust_(weather.dust) {
  config_.validate();
  pulse_length_m_ = kSpeedOfLight * config_.pulse_half_power_width_ns * 1e-9;
  active_ = weather.fog.present() || weather.precipitation.present() || !weather.dust.empty();
  if (weather.fog.present()) {
    alpha_fog_ = weather.fog.extinction_per_m();
    beta_fog_ = config_.fog_backscatter_times_mor / weather.fog.visibility_m;
  }
  if (weather.precipitation.present()) {
    const double rate = weather.precipitation.rate_mmph;
    const bool snow = weather.precipitation.kind == worlds::PrecipitationKind::kSnow;
    n0_ = snow ? snowN0(rate) : kRainN0;
    lambda_mm_ = snow ? snowLambda(rate) : rainLambda(rate);
    rho_particle_ = snow ? config_.snow_reflectivity : config_.rain_reflectivity;
    // alpha = Q_ext (pi / 4) integral N0 exp(-Lambda D) D^2 dD = Q_ext (pi / 4) 2 N0 / Lambda^3,
    // D in mm (1e-6 m^2 per mm^2).
    alpha_precip_ = config_.precipitation_extinction_efficiency * 0.25 * kPi * 2.0 * n0_ /
                    std::pow(lambda_mm_, 3) * 1e-6;
    makeParticleTables();
  }

  fog_kernel_ = makeKernel(kFogStepM);
  dust_kernel_ = makeKernel(pulse_length_m_ / kDustStepsPerPulse);
  const double alpha_bg = config_.attenuation ? alpha_fog_ + alpha_precip_ : 0.0;
  if (beta_fog_ > 0.0) fog_table_ = makeSoftTable(alpha_bg, beta_fog_);
  for (const worlds::DustCloud& cloud : dust_) {
    const double alpha = dustExtinction_per_m(cloud);
    dust_tables_.push_back(makeSoftTable(alpha_bg + (config_.attenuation ? alpha : 0.0),
                                         alpha / config_.dust_lidar_ratio_sr));
  }
}

double LidarWeather::beamVariance(double r) const {
  const double spread = optics_.beam_sigma_rad * r;
  return optics_.beam_waist_sigma_m * optics_.beam_waist_sigma_m + spread * spread;
}

double LidarWeather::detectableDisc2(double d_m, double r) const {
  // At the beam's centre P = rho_p (pi D^2 / 4) / (2 pi s^2) / r^2 = A P_f / s^2; off it by
  // exp(-x^2 / 2 s^2), so P > P_f on x^2 < 2 s^2 ln(A / s^2).
  const double a = rho_particle_ * d_m * d_m / (8.0 * r * r * optics_.floor_power);
  const double s2 = beamVariance(r);
  return a > s2 ? 2.0 * s2 * std::log(a / s2) : 0.0;
}

void LidarWeather::makeParticleTables() {
  // Diameters up to 20 / Lambda (the rest of N(D) D^2 is below 1e-5); ranges up to where the
  // largest is detectable at the beam's centre with no spread: s^2 >= (sigma_theta r)^2, so
  // A > s^2 needs r^4 < rho_p D^2 / (8 sigma_theta^2 P_f).
  constexpr int kDiameterCells = 256, kRangeCells = 256;
  const double d_hi = 20e-3 / lambda_mm_;
  const double s_theta2 = optics_.beam_sigma_rad * optics_.beam_sigma_rad;
  const double r_hi =
      std::sqrt(std::sqrt(rho_particle_ / (8.0 * s_theta2 * optics_.floor_power)) * d_hi);
  const double r0 = optics_.min_range_m;
  d_step_m_ = d_hi / kDiameterCells;
  r_cells_ = kRangeCells;
  r_step_m_ = std::max(r_hi - r0, 1e-3) / kRangeCells;
  std::vector<double> weight(static_cast<std::size_t>(kDiameterCells) * kRangeCells, 0.0);
  shadow_depth_.assign(kRangeCells + 1, 0.0);
  double total = 0.0;
  for (int i = 0; i < kDiameterCells; ++i) {
    const double d_m = (i + 0.5) * d_step_m_;
    // N(D) dD in 1/m^3 (N0 per mm of diameter).
    const double n = n0_ * std::exp(-lambda_mm_ * 1e3 * d_m) * 1e3 * d_step_m_;
    const double sigma = 0.25 * kPi * d_m * d_m;
    double shadow = 0.0;
    for (int j = 0; j < kRangeCells; ++j) {
      const double r = r0 + (j + 0.5) * r_step_m_;
      const double x2 = detectableDisc2(d_m, r);
      const double w = n * kPi * x2 * r_step_m_;
      weight[static_cast<std::size_t>(i) * kRangeCells + j] = w;
      total += w;
      // The Gaussian beam's power inside the drawn disc: 1 - exp(-x^2 / 2 s^2).
      shadow += n * sigma * (1.0 - std::exp(-x2 / (2.0 * beamVariance(r)))) * r_step_m_;
      shadow_depth_[j + 1] += shadow;
    }
  }
  lambda_draw_ = total;
  exp_minus_lambda_ = std::exp(-lambda_draw_);
  if (total > 0.0) makeAliasTable(weight, total, keep_, alias_);
}

double LidarWeather::overlap(double r) const {
  if (r <= config_.overlap_zero_m) return 0.0;
  if (r >= config_.overlap_full_m) return 1.0;
  return (r - config_.overlap_zero_m) / (config_.overlap_full_m - config_.overlap_zero_m);
}

LidarWeather::SoftTable LidarWeather::makeSoftTable(double alpha, double beta) const {
  // P(R) on the grid R_k = k h from nodes r_j = (j + 1/2) h, then its running maximum.
  const double end = config_.overlap_full_m + 2.0 * pulse_length_m_;
  const int K = static_cast<int>(end / kFogStepM);
  const Kernel& ker = fog_kernel_;
  const int L = static_cast<int>(ker.w.size());
  std::vector<double> g(K), F(K + 1, 0.0);
  for (int j = 0; j < K; ++j) {
    const double r = (j + 0.5) * kFogStepM;
    g[j] = overlap(r) * std::exp(-2.0 * alpha * r) / (r * r);
  }
  for (int k = 1; k <= K; ++k) {
    double sum = 0.0;
    for (int m = 1; m <= std::min(k, L); ++m) sum += ker.w[m - 1] * g[k - m];
    F[k] = kPi * beta * kFogStepM * sum;
  }
  SoftTable t;
  t.max_power.assign(K + 1, 0.0);
  t.max_range.assign(K + 1, 0.0);
  int peak = 0;
  for (int k = 1; k <= K; ++k) {
    if (F[k] > F[peak]) peak = k;
    t.max_power[k] = F[peak];
    t.max_range[k] = peak * kFogStepM;
  }
  int above = 0;
  for (int k = 1; k <= K; ++k) above += F[k] >= 0.5 * F[peak];
  t.peak_range_m = peak * kFogStepM;
  t.width_ratio = std::max(1.0, above * kFogStepM / (0.5 * pulse_length_m_));
  return t;
}

SoftReturn LidarWeather::lookUp(const SoftTable& t, double limit) const {
  const int k =
      std::min(static_cast<int>(t.max_power.size()) - 1, static_cast<int>(limit / kFogStepM));
  if (k < 1 || t.max_power[k] <= 0.0) return {};
  return {t.max_power[k], t.max_range[k], t.width_ratio};
}

LidarWeather::Kernel LidarWeather::makeKernel(double step_m) const {
  Kernel k;
  k.step_m = step_m;
  const int L = static_cast<int>(std::lround(pulse_length_m_ / step_m));
  for (int m = 1; m <= L; ++m) {
    const double s = std::sin(kPi * (m - 0.5) * step_m / pulse_length_m_);
    k.w.push_back(s * s);
  }
  return k;
}

double LidarWeather::dustExtinction_per_m(const worlds::DustCloud& cloud) const {
  // Spheres of diameter d and density rho: n = C / (rho pi d^3 / 6) per volume, each removing
  // Q_ext pi d^2 / 4: alpha = 3 Q_ext C / (2 rho d).
  const double c_kgpm3 = 1e-3 * cloud.mass_concentration_gpm3;
  const double d_m = 1e-6 * cloud.particle_diameter_um;
  return 1.5 * config_.dust_extinction_efficiency * c_kgpm3 /
         (config_.dust_particle_density_kgpm3 * d_m);
}

void LidarWeather::beamMedium(const Eigen::Vector3d& origin, const Eigen::Vector3d& direction,
                              double t_s, BeamMedium& out) const {
  out.dust.clear();
  for (std::size_t i = 0; i < dust_.size(); ++i) {
    const auto in = dust_[i].rayInterval(origin, direction, optics_.max_range_m, t_s);
    if (!in) continue;
    const double alpha = dustExtinction_per_m(dust_[i]);
    out.dust.push_back(
        {(*in)[0], (*in)[1], alpha, alpha / config_.dust_lidar_ratio_sr, static_cast<int>(i)});
  }
}

double LidarWeather::dustDepth(const BeamMedium& medium, double r) const {
  double tau = 0.0;
  for (const auto& s : medium.dust) {
    tau += s.alpha_per_m * std::max(0.0, std::min(r, s.exit_m) - s.enter_m);
  }
  return tau;
}

double LidarWeather::drawnShadowDepth(double r) const {
  if (!hasParticles() || shadow_depth_.empty()) return 0.0;
  const double x = (r - optics_.min_range_m) / r_step_m_;
  if (x <= 0.0) return 0.0;
  const int j = static_cast<int>(x);
  if (j >= static_cast<int>(shadow_depth_.size()) - 1) return shadow_depth_.back();
  return shadow_depth_[j] + (x - j) * (shadow_depth_[j + 1] - shadow_depth_[j]);
}

double LidarWeather::twoWayTransmission(const BeamMedium& medium, double r) const {
  if (!config_.attenuation) return 1.0;
  const double tau = (alpha_fog_ + alpha_precip_) * r - drawnShadowDepth(r) + dustDepth(medium, r);
  return std::exp(-2.0 * std::max(0.0, tau));
}

SoftReturn LidarWeather::segmentSoftReturn(const Kernel& ker, double enter, double exit,
                                           double beta, double tau_enter, double alpha,
                                           double limit) const {
  // Nodes r_j = enter + (j + 1/2) h inside the segment and in front of the target; P at
  // R_k = enter + k h up to where it can still rise (the integrand falls beyond the overlap, so
  // the maximum lies within a pulse length of max(enter, overlap_full_m)).
  const double h = ker.step_m;
  const double eval_end = std::min(
      {limit, std::max(enter, config_.overlap_full_m) + pulse_length_m_, exit + pulse_length_m_});
  const int K = std::min(kMaxProfile, static_cast<int>((eval_end - enter) / h));
  const int M = std::min(K, static_cast<int>(std::ceil((std::min(exit, limit) - enter) / h)));
  if (K < 1 || M < 1) return {};
  std::array<double, kMaxProfile> g{}, F{};
  const double q = std::exp(-2.0 * alpha * h);
  double t2 = std::exp(-2.0 * (tau_enter + alpha * 0.5 * h));
  for (int j = 0; j < M; ++j, t2 *= q) {
    const double r = enter + (j + 0.5) * h;
    g[j] = overlap(r) * t2 / (r * r);
  }
  const int L = static_cast<int>(ker.w.size());
  SoftReturn best;
  int peak = -1;
  for (int k = 1; k <= K; ++k) {
    double sum = 0.0;
    for (int m = std::max(1, k - M + 1); m <= std::min(k, L); ++m) sum += ker.w[m - 1] * g[k - m];
    F[k - 1] = kPi * beta * h * sum;
    if (F[k - 1] > best.power) {
      best.power = F[k - 1];
      best.range_m = enter + k * h;
      peak = k - 1;
    }
  }
  if (peak < 0) return {};
  int above = 0;
  for (int k = 0; k < K; ++k) above += F[k] >= 0.5 * best.power;
  best.width_ratio = std::max(1.0, above * h / (0.5 * pulse_length_m_));
  return best;
}

SoftReturn LidarWeather::softReturn(const BeamMedium& medium, double limit) const {
  SoftReturn best;
  if (!config_.backscatter) return best;
  if (!fog_table_.empty()) {
    best = lookUp(fog_table_, limit);
    if (config_.attenuation && best.power > 0.0) {
      best.power *= std::exp(-2.0 * dustDepth(medium, best.range_m));
    }
  }
  const double alpha_bg = config_.attenuation ? alpha_fog_ + alpha_precip_ : 0.0;
  for (const auto& s : medium.dust) {
    if (s.enter_m >= limit) continue;
    // A beam starting inside the cloud (the sensor in it) whose peak lies before the cloud's
    // edge and the target: the cloud's table is exact (other clouds in front are ignored).
    const SoftTable& table = dust_tables_[s.cloud];
    if (s.enter_m <= 0.0 && table.peak_range_m < std::min(s.exit_m, limit)) {
      const SoftReturn d = lookUp(table, std::min(s.exit_m, limit));
      if (d.power > best.power) best = d;
      continue;
    }
    const double tau_enter =
        config_.attenuation ? alpha_bg * s.enter_m + dustDepth(medium, s.enter_m) : 0.0;
    const double alpha = config_.attenuation ? alpha_bg + s.alpha_per_m : 0.0;
    const SoftReturn d = segmentSoftReturn(dust_kernel_, s.enter_m, s.exit_m, s.beta_per_m_sr,
                                           tau_enter, alpha, limit);
    if (d.power > best.power) best = d;
  }
  return best;
}

void LidarWeather::drawParticles(Rng& rng, const BeamMedium& medium, double limit,
                                 std::vector<WeatherParticle>& out) const {
  if (!hasParticles()) return;
  const std::size_t first = out.size();
  const int n = poisson(rng, lambda_draw_, exp_minus_lambda_);
  for (int k = 0; k < n; ++k) {
    // A cell by its expected count (the alias table), a point uniform in it, x^2 uniform on its
    // disc.
    const double u = rng.uniform() * static_cast<double>(keep_.size());
    const auto cell = std::min(static_cast<std::size_t>(u), keep_.size() - 1);
    const std::ptrdiff_t index = u - static_cast<double>(cell) < keep_[cell]
                                     ? static_cast<std::ptrdiff_t>(cell)
                                     : alias_[cell];
    const double d_m = (static_cast<double>(index / r_cells_) + rng.uniform()) * d_step_m_;
    const double r =
        optics_.min_range_m + (static_cast<double>(index % r_cells_) + rng.uniform()) * r_step_m_;
    const double x2 = rng.uniform() * detectableDisc2(d_m, r);
    if (r >= limit) continue;
    // A flake intercepts at most the whole beam (a large one close to the sensor).
    const double s2 = beamVariance(r);
    const double fraction =
        std::min(1.0, 0.25 * kPi * d_m * d_m * std::exp(-x2 / (2.0 * s2)) / (2.0 * kPi * s2));
    const double power =
        rho_particle_ * fraction * overlap(r) / (r * r) * twoWayTransmission(medium, r);
    out.push_back({r, power, fraction});
  }
  std::sort(
      out.begin() + static_cast<std::ptrdiff_t>(first), out.end(),
      [](const WeatherParticle& a, const WeatherParticle& b) { return a.range_m < b.range_m; });
}

}  // namespace rtr::sensors
