#include "autonomy/radar/detector.hpp"

#include <algorithm>
#include <cmath>

#include "autonomy/common/config_error.hpp"

namespace rtr::radar {

std::string_view toString(DetectorMethod method) {
  switch (method) {
    case DetectorMethod::kBfar:
      return "bfar";
    case DetectorMethod::kCaCfar:
      return "cacfar";
    case DetectorMethod::kGoCfar:
      return "gocfar";
    case DetectorMethod::kKStrongest:
      return "kstrongest";
  }
  return "unknown";
}

std::optional<DetectorMethod> parseDetectorMethod(std::string_view name) {
  for (auto m : {DetectorMethod::kBfar, DetectorMethod::kCaCfar, DetectorMethod::kGoCfar,
                 DetectorMethod::kKStrongest}) {
    if (name == toString(m)) return m;
  }
  return std::nullopt;
}

void DetectorConfig::validate() const {
  checkConfig(training_cells >= 1, "training_cells", "must be at least 1");
  checkConfig(guard_cells >= 0, "guard_cells", "must be non-negative");
  checkConfig(std::isfinite(bfar_a) && bfar_a >= 0.0, "bfar_a", "must be finite and >= 0");
  checkConfig(std::isfinite(bfar_b) && bfar_b >= 0.0, "bfar_b", "must be finite and >= 0");
  checkConfig(cacfar_pfa > 0.0 && cacfar_pfa < 1.0, "cacfar_pfa", "must be in (0, 1)");
  checkConfig(std::isfinite(gocfar_a) && gocfar_a >= 0.0, "gocfar_a", "must be finite and >= 0");
  checkConfig(std::isfinite(gocfar_b) && gocfar_b >= 0.0, "gocfar_b", "must be finite and >= 0");
  checkConfig(kstrongest_k >= 1, "kstrongest_k", "must be at least 1");
  checkConfig(kstrongest_min_byte >= 0 && kstrongest_min_byte <= 255, "kstrongest_min_byte",
              "must be in [0, 255]");
}

double powerOfByte(std::uint8_t byte) { return std::pow(10.0, byte / 20.0); }

Detector::Detector(const DetectorConfig& config) : config_(config) {
  config_.validate();
  for (int b = 0; b < 256; ++b) power_[b] = powerOfByte(static_cast<std::uint8_t>(b));
  cacfar_scale_.resize(2 * config_.training_cells + 1, 0.0);
  inverse_count_.resize(2 * config_.training_cells + 1, 0.0);  // 1/0 -> 0: an empty side adds 0
  for (int n = 1; n <= 2 * config_.training_cells; ++n) inverse_count_[n] = 1.0 / n;
  for (int n = 1; n <= 2 * config_.training_cells; ++n) {
    cacfar_scale_[n] = n * (std::pow(config_.cacfar_pfa, -1.0 / n) - 1.0);
  }
  // The largest byte whose power is at or below the method's offset: thresholds a * Z + offset
  // with a, Z >= 0 are at least the offset in floating point too (rounding is monotonic).
  // CA-CFAR has no offset (and k-strongest no threshold): -1, no byte is settled early.
  const double offset = config_.method == DetectorMethod::kBfar    ? config_.bfar_b
                        : config_.method == DetectorMethod::kGoCfar ? config_.gocfar_b
                                                                    : -1.0;
  while (floor_byte_ < 255 && power_[floor_byte_ + 1] <= offset) ++floor_byte_;
}

double Detector::caCfarScale(int training_cells_used) const {
  return cacfar_scale_.at(training_cells_used);
}

void Detector::detect(const std::uint8_t* row, int num_bins, int first_bin, int last_bin,
                      Workspace& ws, std::vector<std::uint8_t>& mask) const {
  mask.assign(num_bins, 0);
  first_bin = std::max(first_bin, 0);
  last_bin = std::min(last_bin, num_bins - 1);
  if (first_bin > last_bin) return;

  if (config_.method == DetectorMethod::kKStrongest) {
    // Candidates at or above min_byte, then the k largest (ties broken by lower bin first).
    ws.candidates.clear();
    for (int b = first_bin; b <= last_bin; ++b) {
      if (row[b] >= config_.kstrongest_min_byte) ws.candidates.push_back(b);
    }
    const auto k = static_cast<std::size_t>(config_.kstrongest_k);
    auto stronger = [row](int i, int j) { return row[i] != row[j] ? row[i] > row[j] : i < j; };
    if (ws.candidates.size() > k) {
      std::nth_element(ws.candidates.begin(), ws.candidates.begin() + (k - 1), ws.candidates.end(),
                       stronger);
      ws.candidates.resize(k);
    }
    for (int b : ws.candidates) mask[b] = 1;
    return;
  }

  // The shared core: prefix sums of linear power give each window's mean in O(1).
  ws.prefix.resize(num_bins + 1);
  ws.prefix[0] = 0.0;
  for (int i = 0; i < num_bins; ++i) ws.prefix[i + 1] = ws.prefix[i] + power_[row[i]];
  const int g = config_.guard_cells, n = config_.training_cells;
  // Per bin: the two window sums, then the method's threshold. Divisions come from tables of
  // 1/count (a division per bin would cost more than the rest of the loop).
  const double* P = ws.prefix.data();
  auto scan = [&](auto&& threshold) {
    auto clipped = [&](int b) {  // windows cut by the row ends
      const int l0 = std::max(0, b - g - n), l1 = std::max(0, b - g);  // left [l0, l1)
      const int r0 = std::min(num_bins, b + g + 1), r1 = std::min(num_bins, b + g + 1 + n);
      const int nl = l1 - l0, nr = r1 - r0;
      if (nl + nr == 0) return;
      mask[b] = power_[row[b]] > threshold(P[l1] - P[l0], nl, P[r1] - P[r0], nr) ? 1 : 0;
    };
    // Full windows in [lo, hi]: the same arithmetic without the clipping. A byte at or below
    // `floor_byte_` cannot exceed a threshold that is never below the method's offset, so most
    // bins (the noise) are settled by one byte compare.
    const int lo = std::max(first_bin, g + n), hi = std::min(last_bin, num_bins - 1 - g - n);
    for (int b = first_bin; b <= std::min(last_bin, lo - 1); ++b) clipped(b);
    for (int b = lo; b <= hi; ++b) {
      if (row[b] <= floor_byte_) continue;
      mask[b] =
          power_[row[b]] > threshold(P[b - g] - P[b - g - n], n, P[b + g + 1 + n] - P[b + g + 1], n)
              ? 1
              : 0;
    }
    for (int b = std::max(first_bin, std::max(lo, hi + 1)); b <= last_bin; ++b) clipped(b);
  };
  const auto& inv = inverse_count_;
  switch (config_.method) {
    case DetectorMethod::kBfar:
      scan([&](double sl, int nl, double sr, int nr) {
        return config_.bfar_a * (sl + sr) * inv[nl + nr] + config_.bfar_b;
      });
      break;
    case DetectorMethod::kCaCfar:
      scan([&](double sl, int nl, double sr, int nr) {
        return cacfar_scale_[nl + nr] * (sl + sr) * inv[nl + nr];
      });
      break;
    case DetectorMethod::kGoCfar:
      scan([&](double sl, int nl, double sr, int nr) {
        return config_.gocfar_a * std::max(sl * inv[nl], sr * inv[nr]) + config_.gocfar_b;
      });
      break;
    case DetectorMethod::kKStrongest:
      break;
  }
}

}  // namespace rtr::radar
