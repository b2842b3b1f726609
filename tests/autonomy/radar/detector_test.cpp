// Detection and false-alarm rates of each detector on seeded synthetic azimuths against the
// closed forms for exponential (square-law, Swerling-1) power, quantised to 0.5 dB bytes.
// For a cell of mean power m and a threshold T = a Z + b, Z the mean of N exponential cells of
// mean mu: P(x > T) = exp(-b/m) (1 + a mu / (N m))^-N. Greatest-of: with s = a mu / (n m) and n
// cells per side, E[exp(-s max(S_l, S_r))] = 2 (1+s)^-n - 2 sum_k C(n-1+k, k) (2+s)^-(n+k).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "autonomy/common/config_error.hpp"
#include "autonomy/common/random.hpp"
#include "autonomy/radar/detector.hpp"
#include "tools/eval/synthetic_scene.hpp"

namespace rtr::radar {
namespace {

constexpr int kBins = 2000;
constexpr int kRows = 400;
constexpr double kNoiseMean = 100.0;  // linear power: byte 40
constexpr int kTargetSpacing = 200;   // targets never share a training window
constexpr double kSnr = 10.0;         // 10 dB

struct Rates {
  double pfa = 0.0, pd = 0.0;
  int noise_cells = 0, targets = 0;
};

// Noise-only rows give the false-alarm rate; rows with isolated Swerling-1 targets give Pd.
Rates measure(const DetectorConfig& cfg, std::uint64_t seed) {
  const Detector det(cfg);
  Detector::Workspace ws;
  std::vector<std::uint8_t> mask, row(kBins);
  Rng rng = makeRng(seed, "test/detector_rates");
  const int margin = cfg.training_cells + cfg.guard_cells;
  long fa = 0, hits = 0;
  Rates r;
  for (int k = 0; k < kRows; ++k) {
    for (auto& b : row) b = eval::byteOfPower(kNoiseMean * rng.exponential());
    det.detect(row.data(), kBins, 0, kBins - 1, ws, mask);
    for (int b = margin; b < kBins - margin; ++b) fa += mask[b];
    r.noise_cells += kBins - 2 * margin;
    for (auto& b : row) b = eval::byteOfPower(kNoiseMean * rng.exponential());
    for (int b = margin; b < kBins - margin; b += kTargetSpacing) {
      row[b] = eval::byteOfPower(kNoiseMean * (1.0 + kSnr) * rng.exponential());
    }
    det.detect(row.data(), kBins, 0, kBins - 1, ws, mask);
    for (int b = margin; b < kBins - margin; b += kTargetSpacing) {
      hits += mask[b];
      ++r.targets;
    }
  }
  r.pfa = static_cast<double>(fa) / r.noise_cells;
  r.pd = static_cast<double>(hits) / r.targets;
  return r;
}

// P(x > a Z + b) for cell mean m, Z a mean of N cells of mean mu.
double caProbability(double a, double b, int N, double m) {
  return std::exp(-b / m) * std::pow(1.0 + a * kNoiseMean / (N * m), -N);
}

double goProbability(double a, double b, int n, double m) {
  const double s = a * kNoiseMean / (n * m);
  double min_term = 0.0, c = 1.0;  // c = C(n-1+k, k)
  for (int k = 0; k < n; ++k) {
    min_term += c * std::pow(2.0 + s, -(n + k));
    c *= static_cast<double>(n + k) / (k + 1);
  }
  return std::exp(-b / m) * (2.0 * std::pow(1.0 + s, -n) - 2.0 * min_term);
}

// Binomial tolerance (4 sigma) plus 8% of p for the 0.5 dB quantisation of the bytes.
void expectRate(double measured, double predicted, int n, const char* what) {
  const double tol = 4.0 * std::sqrt(predicted * (1.0 - predicted) / n) + 0.08 * predicted;
  EXPECT_NEAR(measured, predicted, tol) << what;
  std::printf("%-28s measured %.5f predicted %.5f (n = %d)\n", what, measured, predicted, n);
}

TEST(Detector, BfarRatesMatchFormula) {
  DetectorConfig cfg;
  cfg.method = DetectorMethod::kBfar;
  cfg.bfar_a = 2.0;
  cfg.bfar_b = 150.0;
  const Rates r = measure(cfg, 1);
  const int N = 2 * cfg.training_cells;
  expectRate(r.pfa, caProbability(cfg.bfar_a, cfg.bfar_b, N, kNoiseMean), r.noise_cells,
             "bfar pfa");
  expectRate(r.pd, caProbability(cfg.bfar_a, cfg.bfar_b, N, kNoiseMean * (1 + kSnr)), r.targets,
             "bfar pd");
}

TEST(Detector, CaCfarRatesMatchDesignPfa) {
  DetectorConfig cfg;
  cfg.method = DetectorMethod::kCaCfar;
  cfg.cacfar_pfa = 1e-3;
  const Detector det(cfg);
  const int N = 2 * cfg.training_cells;
  const double alpha = det.caCfarScale(N);
  EXPECT_NEAR(alpha, N * (std::pow(1e-3, -1.0 / N) - 1.0), 1e-12);
  const Rates r = measure(cfg, 2);
  expectRate(r.pfa, cfg.cacfar_pfa, r.noise_cells, "cacfar pfa");
  expectRate(r.pd, caProbability(alpha, 0.0, N, kNoiseMean * (1 + kSnr)), r.targets, "cacfar pd");
}

TEST(Detector, GreatestOfRatesMatchFormula) {
  DetectorConfig cfg;
  cfg.method = DetectorMethod::kGoCfar;
  cfg.gocfar_a = 5.0;
  cfg.gocfar_b = 50.0;
  const Rates r = measure(cfg, 3);
  const int n = cfg.training_cells;
  expectRate(r.pfa, goProbability(cfg.gocfar_a, cfg.gocfar_b, n, kNoiseMean), r.noise_cells,
             "gocfar pfa");
  expectRate(r.pd, goProbability(cfg.gocfar_a, cfg.gocfar_b, n, kNoiseMean * (1 + kSnr)), r.targets,
             "gocfar pd");
}

// k-strongest: a noise bin exceeds min_byte with p = exp(-P_min / mu), P_min the power where the
// byte rounds up to min_byte; the detections per row are min(k, Binomial(bins, p)).
double expectedKept(int k, int n, double p) {
  double e = 0.0, pmf = std::pow(1.0 - p, n);  // P(X = 0)
  for (int x = 0; x <= n; ++x) {
    e += std::min(x, k) * pmf;
    pmf *= static_cast<double>(n - x) / (x + 1) * p / (1.0 - p);
  }
  return e;
}

TEST(Detector, KStrongestRatesMatchFormula) {
  for (const auto& [k, min_byte] : {std::pair{40, 55}, std::pair{5, 52}}) {
    DetectorConfig cfg;
    cfg.method = DetectorMethod::kKStrongest;
    cfg.kstrongest_k = k;
    cfg.kstrongest_min_byte = min_byte;
    const Detector det(cfg);
    Detector::Workspace ws;
    std::vector<std::uint8_t> mask, row(kBins);
    Rng rng = makeRng(4, "test/kstrongest");
    long kept = 0;
    for (int i = 0; i < kRows; ++i) {
      for (auto& b : row) b = eval::byteOfPower(kNoiseMean * rng.exponential());
      det.detect(row.data(), kBins, 0, kBins - 1, ws, mask);
      for (auto m : mask) kept += m;
      EXPECT_LE(std::count(mask.begin(), mask.end(), 1), k);
    }
    const double p = std::exp(-std::pow(10.0, (min_byte - 0.5) / 20.0) / kNoiseMean);
    const double predicted = expectedKept(k, kBins, p) / kBins;
    expectRate(static_cast<double>(kept) / (kRows * kBins), predicted, kRows * kBins,
               k == 40 ? "kstrongest pfa (unsaturated)" : "kstrongest pfa (saturated)");
    if (k == 40) {
      // Unsaturated (about 10 noise bins of 40 kept): a target is kept when its byte reaches
      // min_byte.
      const Rates r = measure(cfg, 5);
      const double pd =
          std::exp(-std::pow(10.0, (min_byte - 0.5) / 20.0) / (kNoiseMean * (1 + kSnr)));
      expectRate(r.pd, pd, r.targets, "kstrongest pd");
    }
  }
}

TEST(Detector, KStrongestKeepsTheStrongest) {
  DetectorConfig cfg;
  cfg.method = DetectorMethod::kKStrongest;
  cfg.kstrongest_k = 3;
  cfg.kstrongest_min_byte = 10;
  const Detector det(cfg);
  std::vector<std::uint8_t> row(100, 20), mask;
  row[10] = 90;
  row[20] = 80;
  row[30] = 70;
  row[40] = 60;
  row[95] = 100;  // outside the gate below
  Detector::Workspace ws;
  det.detect(row.data(), 100, 0, 90, ws, mask);
  EXPECT_EQ(std::count(mask.begin(), mask.end(), 1), 3);
  EXPECT_TRUE(mask[10] && mask[20] && mask[30]);
  EXPECT_FALSE(mask[95]);
}

// The detector's shortcuts (prefix sums, clipped windows, bytes at or below the offset settled
// without a threshold) against the definition: for each bin, both windows summed directly.
std::vector<std::uint8_t> referenceMask(const DetectorConfig& cfg, const std::vector<std::uint8_t>& row,
                                        int first, int last) {
  const int n_bins = static_cast<int>(row.size()), g = cfg.guard_cells, n = cfg.training_cells;
  std::vector<std::uint8_t> mask(row.size(), 0);
  const Detector det(cfg);
  for (int b = first; b <= last; ++b) {
    double sl = 0.0, sr = 0.0;
    int nl = 0, nr = 0;
    for (int i = std::max(0, b - g - n); i < std::max(0, b - g); ++i) sl += powerOfByte(row[i]), ++nl;
    for (int i = b + g + 1; i < std::min(n_bins, b + g + 1 + n); ++i) sr += powerOfByte(row[i]), ++nr;
    if (nl + nr == 0) continue;
    double t = 0.0;
    if (cfg.method == DetectorMethod::kBfar) t = cfg.bfar_a * (sl + sr) / (nl + nr) + cfg.bfar_b;
    if (cfg.method == DetectorMethod::kCaCfar) t = det.caCfarScale(nl + nr) * (sl + sr) / (nl + nr);
    if (cfg.method == DetectorMethod::kGoCfar) {
      t = cfg.gocfar_a * std::max(nl ? sl / nl : 0.0, nr ? sr / nr : 0.0) + cfg.gocfar_b;
    }
    mask[b] = powerOfByte(row[b]) > t ? 1 : 0;
  }
  return mask;
}

TEST(Detector, MatchesTheDirectWindowSumsForEveryCfar) {
  Rng rng = makeRng(7, "test/detector_reference");
  std::vector<std::uint8_t> row(700), mask;
  Detector::Workspace ws;
  for (DetectorMethod method : {DetectorMethod::kBfar, DetectorMethod::kCaCfar, DetectorMethod::kGoCfar}) {
    DetectorConfig cfg;
    cfg.method = method;
    cfg.training_cells = 20;
    cfg.guard_cells = 3;
    // Offsets at a table entry (byte 50 exactly) and between two entries.
    for (double offset : {powerOfByte(50), 400.0}) {
      cfg.bfar_b = cfg.gocfar_b = offset;
      const Detector det(cfg);
      int floor_byte = 0;  // the largest byte whose power is at or below the offset
      while (powerOfByte(static_cast<std::uint8_t>(floor_byte + 1)) <= offset) ++floor_byte;
      int detections = 0, near_offset = 0;
      for (int k = 0; k < 40; ++k) {
        // Strong noise, and weak noise under which the offset alone decides near byte 50.
        const double noise = k % 2 == 0 ? kNoiseMean : 2.0;
        for (auto& b : row) b = eval::byteOfPower(noise * rng.exponential());
        // Targets, some right at the offset's byte and just above it.
        for (int b = 10 + k; b < 690; b += 37) row[b] = static_cast<std::uint8_t>(45 + (b % 12));
        const int first = k % 3 == 0 ? 0 : 15, last = k % 3 == 1 ? 699 : 650;
        det.detect(row.data(), 700, first, last, ws, mask);
        ASSERT_EQ(mask, referenceMask(cfg, row, first, last)) << toString(method) << " row " << k;
        for (int b = first; b <= last; ++b) {
          detections += mask[b];
          near_offset += mask[b] && row[b] == floor_byte + 1;
        }
      }
      EXPECT_GT(detections, 100) << toString(method);  // the comparison is not trivially empty
      if (method != DetectorMethod::kCaCfar) {
        EXPECT_GT(near_offset, 0) << toString(method);
      }
    }
  }
}

TEST(Detector, PowerTableIsHalfDecibelPerCount) {
  const Detector det(DetectorConfig{});
  EXPECT_DOUBLE_EQ(det.powerTable()[0], 1.0);
  EXPECT_NEAR(det.powerTable()[20], 10.0, 1e-12);  // 10 dB
  EXPECT_NEAR(det.powerTable()[200], 1e10, 1e-2);  // 100 dB
}

TEST(Detector, ParsesMethodNames) {
  EXPECT_EQ(parseDetectorMethod("gocfar"), DetectorMethod::kGoCfar);
  EXPECT_EQ(parseDetectorMethod("kstrongest"), DetectorMethod::kKStrongest);
  EXPECT_FALSE(parseDetectorMethod("ca-cfar").has_value());
  for (auto m : {DetectorMethod::kBfar, DetectorMethod::kCaCfar, DetectorMethod::kGoCfar,
                 DetectorMethod::kKStrongest}) {
    EXPECT_EQ(parseDetectorMethod(toString(m)), m);
  }
}

TEST(Detector, BadConfigNamesTheKey) {
  DetectorConfig cfg;
  cfg.cacfar_pfa = 1.5;
  try {
    Detector det(cfg);
    FAIL() << "expected ConfigError";
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.key(), "cacfar_pfa");
    EXPECT_STREQ(e.what(), "cacfar_pfa: must be in (0, 1)");
  }
  cfg = {};
  cfg.training_cells = 0;
  EXPECT_THROW(Detector{cfg}, ConfigError);
}

}  // namespace
}  // namespace rtr::radar
