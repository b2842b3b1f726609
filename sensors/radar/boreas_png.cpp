#include "sensors/radar/boreas_png.hpp"

#include <cmath>
#include <cstring>
#include <limits>
#include <opencv2/core.hpp>

#include "autonomy/common/config_error.hpp"
#include "sensors/radar/png_file.hpp"

namespace rtr::sensors {
namespace {

[[noreturn]] void fail(const std::filesystem::path& path, const std::string& message) {
  throw ConfigError(path.string(), message);
}

void putLittleEndian(std::uint8_t* p, std::uint64_t value, int bytes) {
  for (int i = 0; i < bytes; ++i) p[i] = static_cast<std::uint8_t>(value >> (8 * i));
}

std::uint64_t getLittleEndian(const std::uint8_t* p, int bytes) {
  std::uint64_t v = 0;
  for (int i = 0; i < bytes; ++i) v |= std::uint64_t{p[i]} << (8 * i);
  return v;
}

// Microseconds that still fit rtr::Time (int64 nanoseconds): the years 1678-2262.
constexpr std::int64_t kMaxMicros = std::numeric_limits<std::int64_t>::max() / 1000;

// The stamp encoded in a Boreas file name ("1606417230036848.png"), if it is one.
bool stampFromFileName(const std::filesystem::path& path, Time& stamp) {
  const std::string stem = path.stem().string();
  if (stem.empty() || stem.size() > 18) return false;
  for (const char c : stem) {
    if (c < '0' || c > '9') return false;
  }
  const long long us = std::stoll(stem);  // at most 18 digits: fits
  if (us > kMaxMicros) return false;
  stamp = Time::fromMicros(us);
  return true;
}

}  // namespace

void BoreasFormat::validate() const {
  checkConfig(std::isfinite(range_resolution_m) && range_resolution_m > 0.0, "range_resolution_m",
              "must be positive (metres per bin)");
  checkConfig(std::isfinite(range_offset_m), "range_offset_m", "must be finite");
  checkConfig(encoder_counts_per_rev > 0 && encoder_counts_per_rev <= 65536,
              "encoder_counts_per_rev", "must be in 1..65536 (a uint16 encoder)");
}

std::string boreasFileName(const RadarScan& scan) {
  return std::to_string(scan.stamp.micros()) + ".png";
}

void writeBoreasPng(const std::filesystem::path& path, const RadarScan& scan) {
  const int rows = scan.numAzimuths();
  if (rows <= 0 || scan.num_bins <= 0) fail(path, "cannot write an empty radar scan");
  if (scan.encoder_counts.size() != static_cast<std::size_t>(rows) ||
      scan.valid.size() != static_cast<std::size_t>(rows) ||
      scan.power.size() != static_cast<std::size_t>(rows) * scan.num_bins) {
    fail(path,
         "inconsistent radar scan: azimuth stamps, encoder counts, valid flags and power "
         "sizes do not agree");
  }
  writeNoisyGray8PngAtomically(
      path, rows, kBoreasHeaderBytes + scan.num_bins, [&scan](int a, std::uint8_t* row) {
        putLittleEndian(row, static_cast<std::uint64_t>(scan.azimuth_stamps[a].micros()), 8);
        putLittleEndian(row + 8, scan.encoder_counts[a], 2);
        row[10] = scan.valid[a];
        std::memcpy(row + kBoreasHeaderBytes, scan.row(a), static_cast<std::size_t>(scan.num_bins));
      });
}

RadarScan readBoreasPng(const std::filesystem::path& path, const BoreasFormat& format) {
  format.validate();
  const cv::Mat image = readGray8Png(path);
  if (image.cols <= kBoreasHeaderBytes) {
    fail(path, "not a Boreas radar PNG: rows are " + std::to_string(image.cols) +
                   " bytes wide, need the 11-byte azimuth header and at least one range bin");
  }
  RadarScan scan;
  scan.range_resolution_m = format.range_resolution_m;
  scan.range_offset_m = format.range_offset_m;
  scan.encoder_counts_per_rev = format.encoder_counts_per_rev;
  scan.resize(image.rows, image.cols - kBoreasHeaderBytes);
  bool encoder_moves = image.rows == 1;
  for (int a = 0; a < image.rows; ++a) {
    const std::uint8_t* row = image.ptr<std::uint8_t>(a);
    const auto count = static_cast<std::uint16_t>(getLittleEndian(row + 8, 2));
    if (count >= format.encoder_counts_per_rev) {
      fail(path, "not a Boreas radar PNG (or wrong encoder_counts_per_rev): row " +
                     std::to_string(a) + " has encoder count " + std::to_string(count) +
                     ", outside 0.." + std::to_string(format.encoder_counts_per_rev - 1));
    }
    // Range-checked before the conversion to nanoseconds, which would overflow (UB) otherwise.
    const auto us = static_cast<std::int64_t>(getLittleEndian(row, 8));
    if (us > kMaxMicros || us < -kMaxMicros) {
      fail(path, "not a Boreas radar PNG: row " + std::to_string(a) + " has the timestamp " +
                     std::to_string(us) + " us, outside the years 1678-2262");
    }
    scan.azimuth_stamps[a] = Time::fromMicros(us);
    if (a > 0 && scan.azimuth_stamps[a] < scan.azimuth_stamps[a - 1]) {
      fail(path,
           "not a Boreas radar PNG: azimuth timestamps run backwards at row " + std::to_string(a));
    }
    scan.encoder_counts[a] = count;
    encoder_moves |= a > 0 && count != scan.encoder_counts[0];
    scan.valid[a] = row[10];
    std::memcpy(scan.row(a), row + kBoreasHeaderBytes, static_cast<std::size_t>(scan.num_bins));
  }
  if (!encoder_moves) {
    fail(path, "not a Boreas radar PNG: every row has the same encoder count (" +
                   std::to_string(scan.encoder_counts[0]) + ")");
  }
  if (!stampFromFileName(path, scan.stamp)) scan.stamp = scan.azimuth_stamps[image.rows / 2];
  return scan;
}

}  // namespace rtr::sensors
