#include "sensors/gyro/gyro_model.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "autonomy/common/config_error.hpp"

namespace rtr::sensors {
namespace {

constexpr double kDegToRad = std::numbers::pi / 180.0;
// Allan deviation floor of flicker noise of bias instability B: sqrt(2 ln 2 / pi) B (IEEE 952).
const double kFlickerFloorFactor = std::sqrt(2.0 * std::numbers::ln2 / std::numbers::pi);
// Flicker bank: time constants 0.02 s * 10^(j/2), j = 0..14 (0.02 s to 2e5 s).
constexpr double kFlickerShortestTau = 0.02;
constexpr int kFlickerProcesses = 15;
// The bank is normalised at this averaging time, in the middle of its flat band.
constexpr double kFlickerReferenceTau = 100.0;

// f(a) = 2a - 3 + 4 e^-a - e^-2a: the Allan variance of a Gauss-Markov process of variance q^2
// and time constant T is q^2 (T/tau)^2 f(tau/T) (continuous averaging). Small a by its series
// (coefficients (4 (-1)^n - (-2)^n) / n!, n >= 3) to avoid cancellation.
double gaussMarkovShape(double a) {
  if (a > 0.1) return 2.0 * a - 3.0 + 4.0 * std::exp(-a) - std::exp(-2.0 * a);
  double sum = 0.0, factorial = 2.0, a_pow = a * a;
  for (int n = 3; n <= 12; ++n) {
    factorial *= n;
    a_pow *= a;
    const double sign = (n % 2 == 0) ? 1.0 : -1.0;
    sum += (4.0 * sign - sign * std::pow(2.0, n)) / factorial * a_pow;
  }
  return sum;
}

double flickerBankAllanVariance(double q2, double tau_s) {
  double sum = 0.0;
  for (const double T : GyroModel::flickerTimeConstants()) {
    sum += q2 * (T / tau_s) * (T / tau_s) * gaussMarkovShape(tau_s / T);
  }
  return sum;
}

}  // namespace

void GyroConfig::validate() const {
  // MEMS gyros sample at up to a few kHz (the ICM-20948 at 9 kHz); beyond 10 kHz a run would
  // spend its time on gyro samples.
  checkConfig(std::isfinite(rate_hz) && rate_hz >= 1.0 && rate_hz <= 10000.0, "rate_hz",
              "must be in [1, 10000] Hz");
  checkConfig(std::isfinite(noise_density_dps_rthz) && noise_density_dps_rthz >= 0.0,
              "noise_density_dps_rthz", "must be non-negative");
  checkConfig(std::isfinite(bias_instability_dph) && bias_instability_dph >= 0.0,
              "bias_instability_dph", "must be non-negative");
  checkConfig(std::isfinite(rate_random_walk_dps_rts) && rate_random_walk_dps_rts >= 0.0,
              "rate_random_walk_dps_rts", "must be non-negative");
  checkConfig(std::isfinite(turn_on_bias_sigma_dps) && turn_on_bias_sigma_dps >= 0.0,
              "turn_on_bias_sigma_dps", "must be non-negative");
  checkConfig(
      std::isfinite(scale_factor_sigma) && scale_factor_sigma >= 0.0 && scale_factor_sigma < 0.2,
      "scale_factor_sigma", "must be in [0, 0.2) (a fraction, not percent)");
  checkConfig(std::isfinite(cross_axis_sigma) && cross_axis_sigma >= 0.0 && cross_axis_sigma < 0.2,
              "cross_axis_sigma", "must be in [0, 0.2) (a fraction, not percent)");
  checkConfig(std::isfinite(sensitivity_lsb_per_dps) && sensitivity_lsb_per_dps > 0.0,
              "sensitivity_lsb_per_dps", "must be positive");
  checkConfig(std::isfinite(full_scale_dps) && full_scale_dps > 0.0, "full_scale_dps",
              "must be positive");
}

std::vector<double> GyroModel::flickerTimeConstants() {
  std::vector<double> taus(kFlickerProcesses);
  for (int j = 0; j < kFlickerProcesses; ++j) {
    taus[j] = kFlickerShortestTau * std::pow(10.0, 0.5 * j);
  }
  return taus;
}

double GyroModel::flickerSigma(const GyroConfig& config) {
  const double floor_radps = kFlickerFloorFactor * config.bias_instability_dph / 3600.0 * kDegToRad;
  return floor_radps / std::sqrt(flickerBankAllanVariance(1.0, kFlickerReferenceTau));
}

double modelAllanDeviation(const GyroConfig& config, double tau_s) {
  double var = 0.0;
  if (config.enable_noise) {
    const double n = config.noise_density_dps_rthz * kDegToRad;
    var += n * n / tau_s;
  }
  if (config.enable_bias) {
    const double q = GyroModel::flickerSigma(config);
    var += flickerBankAllanVariance(q * q, tau_s);
    const double k = config.rate_random_walk_dps_rts * kDegToRad;
    var += k * k * tau_s / 3.0;
  }
  if (config.enable_quantisation) {
    // Rounding error, uniform over one LSB and white when the noise dithers it: variance
    // lsb^2 / 12 per sample, averaged over tau * rate samples.
    const double lsb = kDegToRad / config.sensitivity_lsb_per_dps;
    var += lsb * lsb / 12.0 / std::max(1.0, tau_s * config.rate_hz);
  }
  return std::sqrt(var);
}

GyroModel::GyroModel(const GyroConfig& config, std::uint64_t seed)
    : config_(config), rng_(makeRng(seed, "sensors/gyro")) {
  config_.validate();
  time_constants_s_ = flickerTimeConstants();
  flicker_sigma_radps_ = flickerSigma(config_);
  white_sigma_radps_ = config_.noise_density_dps_rthz * kDegToRad * std::sqrt(config_.rate_hz);
  // Per-part draws in a fixed order (the stream must not depend on the switches' settings, so
  // every draw happens; the switches only decide what is used).
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) {
      const double sigma = (i == j) ? config_.scale_factor_sigma : config_.cross_axis_sigma;
      scale_(i, j) = (i == j ? 1.0 : 0.0) + sigma * rng_.normal();
    }
  }
  if (!config_.enable_scale_errors) scale_.setIdentity();
  for (int i = 0; i < 3; ++i) {
    turn_on_bias_radps_[i] = config_.turn_on_bias_sigma_dps * kDegToRad * rng_.normal();
  }
  // The flicker bank starts in its stationary distribution (a part that has been powered for a
  // while has no special bias state).
  flicker_states_radps_.assign(time_constants_s_.size(), Eigen::Vector3d::Zero());
  for (auto& state : flicker_states_radps_) {
    for (int i = 0; i < 3; ++i) state[i] = flicker_sigma_radps_ * rng_.normal();
  }
}

GyroSample GyroModel::sample(Time t, const Eigen::Vector3d& true_rate_gyro_radps) {
  const double dt_s = started_ ? std::max(0.0, (t - last_stamp_).seconds()) : 0.0;
  started_ = true;
  last_stamp_ = t;

  Eigen::Vector3d flicker = Eigen::Vector3d::Zero();
  for (std::size_t j = 0; j < time_constants_s_.size(); ++j) {
    // Exact discretisation of a first-order Gauss-Markov process over dt.
    const double phi = std::exp(-dt_s / time_constants_s_[j]);
    const double drive = flicker_sigma_radps_ * std::sqrt(std::max(0.0, 1.0 - phi * phi));
    Eigen::Vector3d& state = flicker_states_radps_[j];
    for (int i = 0; i < 3; ++i) state[i] = phi * state[i] + drive * rng_.normal();
    flicker += state;
  }
  const double rrw_step = config_.rate_random_walk_dps_rts * kDegToRad * std::sqrt(dt_s);
  for (int i = 0; i < 3; ++i) rrw_bias_radps_[i] += rrw_step * rng_.normal();
  Eigen::Vector3d white;
  for (int i = 0; i < 3; ++i) white[i] = white_sigma_radps_ * rng_.normal();

  bias_radps_ = config_.enable_bias
                    ? Eigen::Vector3d(turn_on_bias_radps_ + flicker + rrw_bias_radps_)
                    : Eigen::Vector3d::Zero();
  Eigen::Vector3d rate = scale_ * true_rate_gyro_radps + bias_radps_;
  if (config_.enable_noise) rate += white;

  GyroSample out;
  out.stamp = t;
  // The output register saturates at the full-scale code; +/-250 dps is +/-32750 of +/-32767.
  const double max_code = std::floor(config_.full_scale_dps * config_.sensitivity_lsb_per_dps);
  for (int i = 0; i < 3; ++i) {
    double code = rate[i] / kDegToRad * config_.sensitivity_lsb_per_dps;
    if (config_.enable_quantisation) code = std::nearbyint(code);
    code = std::clamp(code, -max_code, max_code);
    out.rate_radps[i] = code / config_.sensitivity_lsb_per_dps * kDegToRad;
  }
  return out;
}

}  // namespace rtr::sensors
