#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>
#include <numbers>
#include <vector>

#include "autonomy/common/config_error.hpp"
#include "sensors/gyro/allan_deviation.hpp"
#include "sensors/gyro/gyro_model.hpp"

namespace rtr::sensors {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

// One simulated hour at rest, 100 Hz, the three axes (three independent records of one part).
std::array<std::vector<double>, 3> simulateHourAtRest(const GyroConfig& config,
                                                      std::uint64_t seed) {
  GyroModel gyro(config, seed);
  const int n = static_cast<int>(3600 * config.rate_hz);
  std::array<std::vector<double>, 3> out;
  for (auto& axis : out) axis.reserve(n);
  const Time period = Time::fromSeconds(1.0 / config.rate_hz);
  for (int k = 0; k < n; ++k) {
    const GyroSample s = gyro.sample(Time{k * period.ns}, Eigen::Vector3d::Zero());
    for (int i = 0; i < 3; ++i) out[i].push_back(s.rate_radps[i]);
  }
  return out;
}

struct AllanFit {
  double n_radps_rthz, floor_radps, k_radps_rts;
};

// Least-squares fit of sigma^2(tau) = N^2 / tau + F^2 + K^2 tau / 3 (IEEE Std 952 Annex C) with
// relative weights (each point's own variance), over the Allan variance averaged over axes.
AllanFit fitAllanVariance(const std::vector<double>& tau, const std::vector<double>& avar) {
  Eigen::MatrixXd A(tau.size(), 3);
  Eigen::VectorXd b(tau.size());
  for (std::size_t i = 0; i < tau.size(); ++i) {
    const double w = 1.0 / avar[i];
    A(i, 0) = w / tau[i];
    A(i, 1) = w;
    A(i, 2) = w * tau[i] / 3.0;
    b(i) = 1.0;
  }
  const Eigen::Vector3d x = A.colPivHouseholderQr().solve(b);
  return {std::sqrt(std::max(0.0, x(0))), std::sqrt(std::max(0.0, x(1))),
          std::sqrt(std::max(0.0, x(2)))};
}

TEST(GyroModel, AllanDeviationOfAnHourAtRestMatchesConfiguredNoise) {
  const GyroConfig config;  // ICM-20948 class defaults
  const auto axes = simulateHourAtRest(config, 2026);
  std::vector<std::vector<AllanPoint>> curves;
  for (const auto& axis : axes) curves.push_back(overlappingAllanDeviation(axis, 0.01, 8, 9));
  std::vector<double> tau, avar;
  for (std::size_t p = 0; p < curves[0].size(); ++p) {
    double mean = 0.0;
    for (const auto& c : curves) mean += c[p].deviation * c[p].deviation / 3.0;
    tau.push_back(curves[0][p].tau_s);
    avar.push_back(mean);
    // Every point on the curve follows the model (the same process definitions, analytic).
    const double model = modelAllanDeviation(config, tau.back());
    const double tolerance = curves[0][p].clusters >= 30 ? 0.10 : 0.20;
    EXPECT_NEAR(std::sqrt(mean) / model, 1.0, tolerance) << "tau = " << tau.back() << " s";
  }
  for (std::size_t p = 0; p < tau.size(); p += 8) {
    std::printf("tau %9.2f s  ADEV %.5f deg/s  model %.5f deg/s\n", tau[p],
                std::sqrt(avar[p]) / kDeg, modelAllanDeviation(config, tau[p]) / kDeg);
  }
  const AllanFit fit = fitAllanVariance(tau, avar);
  const double n_config = config.noise_density_dps_rthz * kDeg;
  const double b_config = config.bias_instability_dph / 3600.0 * kDeg;
  const double b_fit = fit.floor_radps / std::sqrt(2.0 * std::numbers::ln2 / std::numbers::pi);
  RecordProperty("fitted_noise_density_dps_rthz", std::to_string(fit.n_radps_rthz / kDeg));
  RecordProperty("fitted_bias_instability_dph", std::to_string(b_fit / kDeg * 3600.0));
  std::printf(
      "Allan fit over one hour (3 axes): N = %.5f dps/rtHz (config %.5f), "
      "B = %.2f deg/h (config %.2f), K = %.2e dps/rts (config %.2e)\n",
      fit.n_radps_rthz / kDeg, config.noise_density_dps_rthz, b_fit / kDeg * 3600.0,
      config.bias_instability_dph, fit.k_radps_rts / kDeg, config.rate_random_walk_dps_rts);
  EXPECT_NEAR(fit.n_radps_rthz / n_config, 1.0, 0.15);
  EXPECT_NEAR(b_fit / b_config, 1.0, 0.15);
  // The white-noise read-out the usual way, sigma(1 s) = N: flicker adds 3 % at 1 s.
  const double adev_1s = modelAllanDeviation(config, 1.0);
  EXPECT_NEAR(adev_1s / n_config, 1.0, 0.05);
}

TEST(GyroModel, FlickerBankIsFlatAtTheBiasInstabilityFloor) {
  GyroConfig config;
  config.enable_noise = false;
  config.enable_quantisation = false;
  config.rate_random_walk_dps_rts = 0.0;
  const double floor = std::sqrt(2.0 * std::numbers::ln2 / std::numbers::pi) *
                       config.bias_instability_dph / 3600.0 * kDeg;
  for (double tau : {1.0, 10.0, 100.0, 1000.0, 5000.0}) {
    EXPECT_NEAR(modelAllanDeviation(config, tau) / floor, 1.0, 0.01) << "tau = " << tau;
  }
}

TEST(GyroModel, OutputIsQuantisedToOneLsb) {
  GyroConfig config;
  config.enable_bias = false;
  config.enable_scale_errors = false;
  const double lsb = kDeg / 131.0;
  GyroModel gyro(config, 5);
  for (int k = 0; k < 2000; ++k) {
    const double w = (k - 1000) * 0.0123 * kDeg;
    const GyroSample s = gyro.sample(Time::fromMillis(10 * k), Eigen::Vector3d(w, -w, 0.5 * w));
    for (int i = 0; i < 3; ++i) {
      const double code = s.rate_radps[i] / lsb;
      ASSERT_NEAR(code, std::round(code), 1e-6) << "not a multiple of 1/131 deg/s";
    }
  }
  // Without noise the output is the nearest code: 0.0101 deg/s -> 1 LSB, 0.0038 -> 0, -0.0115 ->
  // -2.
  config.enable_noise = false;
  GyroModel quiet(config, 5);
  const GyroSample s = quiet.sample(Time{}, Eigen::Vector3d(0.0101, 0.0038, -0.0115) * kDeg);
  EXPECT_DOUBLE_EQ(s.rate_radps[0], 1 * lsb);
  EXPECT_DOUBLE_EQ(s.rate_radps[1], 0.0);
  EXPECT_DOUBLE_EQ(s.rate_radps[2], -2 * lsb);
}

TEST(GyroModel, OutputSaturatesAtFullScale) {
  GyroConfig config;
  config.enable_bias = false;
  config.enable_scale_errors = false;
  config.enable_noise = false;
  GyroModel gyro(config, 6);
  const GyroSample s = gyro.sample(Time{}, Eigen::Vector3d(300.0, -1000.0, 249.0) * kDeg);
  EXPECT_NEAR(s.rate_radps[0], 250.0 * kDeg, 1e-12);
  EXPECT_NEAR(s.rate_radps[1], -250.0 * kDeg, 1e-12);
  EXPECT_NEAR(s.rate_radps[2], 249.0 * kDeg, 0.5 * kDeg / 131.0);
  // With noise and bias on, a saturated axis still never exceeds full scale.
  GyroModel noisy(GyroConfig{}, 6);
  for (int k = 0; k < 1000; ++k) {
    const GyroSample n = noisy.sample(Time::fromMillis(10 * k), Eigen::Vector3d(5.0, -5.0, 4.36));
    EXPECT_LE(std::abs(n.rate_radps[0]), 250.0 * kDeg + 1e-12);
    EXPECT_LE(std::abs(n.rate_radps[1]), 250.0 * kDeg + 1e-12);
  }
}

TEST(GyroModel, ScaleFactorAndCrossAxisMultiplyTheTrueRate) {
  GyroConfig config;
  config.enable_bias = false;
  config.enable_noise = false;
  config.enable_quantisation = false;
  GyroModel gyro(config, 8);
  const Eigen::Vector3d w(0.1, -0.2, 0.3);
  const GyroSample s = gyro.sample(Time{}, w);
  EXPECT_TRUE(s.rate_radps.isApprox(gyro.scaleMatrix() * w, 1e-12));
  EXPECT_GT((gyro.scaleMatrix() - Eigen::Matrix3d::Identity()).norm(), 1e-4);
}

TEST(GyroModel, PerPartDrawsHaveTheConfiguredSpread) {
  // Over many parts, the turn-on bias and the scale-factor errors have the configured sigmas.
  GyroConfig config;
  config.bias_instability_dph = 0.0;
  config.rate_random_walk_dps_rts = 0.0;
  constexpr int kParts = 4000;
  double s_bias = 0.0, s_scale = 0.0, s_cross = 0.0;
  for (int p = 0; p < kParts; ++p) {
    GyroModel gyro(config, 1000 + p);
    gyro.sample(Time{}, Eigen::Vector3d::Zero());
    s_bias += gyro.bias().squaredNorm() / 3.0;
    s_scale += (gyro.scaleMatrix().diagonal().array() - 1.0).square().sum() / 3.0;
    s_cross +=
        (gyro.scaleMatrix().squaredNorm() - gyro.scaleMatrix().diagonal().squaredNorm()) / 6.0;
  }
  // 3 * kParts samples each: the standard deviation is known to about 1 %; allow 5 %.
  EXPECT_NEAR(std::sqrt(s_bias / kParts) / (config.turn_on_bias_sigma_dps * kDeg), 1.0, 0.05);
  EXPECT_NEAR(std::sqrt(s_scale / kParts) / config.scale_factor_sigma, 1.0, 0.05);
  EXPECT_NEAR(std::sqrt(s_cross / kParts) / config.cross_axis_sigma, 1.0, 0.05);
}

TEST(GyroModel, SameSeedGivesIdenticalSamplesOtherSeedDiffers) {
  GyroModel a(GyroConfig{}, 11), b(GyroConfig{}, 11), c(GyroConfig{}, 12);
  int differ = 0;
  for (int k = 0; k < 5000; ++k) {
    const Time t = Time::fromMillis(10 * k);
    const Eigen::Vector3d w(0.01 * k, 0.0, -0.3);
    const GyroSample sa = a.sample(t, w), sb = b.sample(t, w), sc = c.sample(t, w);
    ASSERT_EQ(sa.stamp, t);
    for (int i = 0; i < 3; ++i) {
      ASSERT_EQ(sa.rate_radps[i], sb.rate_radps[i]);  // bit-identical
      differ += sa.rate_radps[i] != sc.rate_radps[i];
    }
  }
  EXPECT_GT(differ, 9000);  // axis 0 saturates after k = 437
}

TEST(GyroModel, ImpossibleConfigsNameTheKey) {
  auto expectKey = [](GyroConfig c, const std::string& key) {
    try {
      GyroModel gyro(c, 1);
      FAIL() << "no error for " << key;
    } catch (const ConfigError& e) {
      EXPECT_EQ(e.key(), key);
    }
  };
  GyroConfig c;
  c.rate_hz = 0.0;
  expectKey(c, "rate_hz");
  c.rate_hz = 1e300;  // a period of 1e-300 s: a run that never ends
  expectKey(c, "rate_hz");
  c = {};
  c.noise_density_dps_rthz = -1.0;
  expectKey(c, "noise_density_dps_rthz");
  c = {};
  c.full_scale_dps = 0.0;
  expectKey(c, "full_scale_dps");
  c = {};
  c.scale_factor_sigma = 1.5;  // percent given as a fraction
  expectKey(c, "scale_factor_sigma");
  c = {};
  c.sensitivity_lsb_per_dps = std::nan("");
  expectKey(c, "sensitivity_lsb_per_dps");
}

}  // namespace
}  // namespace rtr::sensors
