#include "sensors/radar/radiate_png.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <opencv2/core.hpp>
#include <regex>
#include <string>

#include "autonomy/common/config_error.hpp"
#include "sensors/radar/png_file.hpp"

namespace rtr::sensors {
namespace {

[[noreturn]] void fail(const std::filesystem::path& path, const std::string& message) {
  throw ConfigError(path.string(), message);
}

cv::Mat readRadiateImage(const std::filesystem::path& path, const RadiateFormat& format) {
  format.validate();
  cv::Mat image = readGray8Png(path);
  if (image.cols != format.num_azimuths || image.rows != format.num_bins) {
    fail(path, "is " + std::to_string(image.cols) + " x " + std::to_string(image.rows) +
                   " pixels; a RADIATE polar scan is " + std::to_string(format.num_azimuths) +
                   " x " + std::to_string(format.num_bins) +
                   " (azimuth columns x range rows, no header)");
  }
  return image;
}

RadarScan scanFromImage(const cv::Mat& image, const RadiateFormat& format, Time stamp) {
  RadarScan scan;
  scan.stamp = stamp;
  scan.range_resolution_m = format.range_resolution_m;
  scan.range_offset_m = format.range_offset_m;
  scan.encoder_counts_per_rev = format.encoder_counts_per_rev;
  scan.resize(format.num_azimuths, format.num_bins);
  const int half = format.num_azimuths / 2;
  const double azimuth_period_ns = format.scan_period_s * 1e9 / format.num_azimuths;
  for (int a = 0; a < format.num_azimuths; ++a) {
    scan.azimuth_stamps[a] = stamp + Time{std::llround((a - half) * azimuth_period_ns)};
    const long step =
        std::lround(static_cast<double>(a) * format.encoder_counts_per_rev / format.num_azimuths);
    const long count = format.clockwise ? (format.encoder_counts_per_rev - step) : step;
    scan.encoder_counts[a] = static_cast<std::uint16_t>(count % format.encoder_counts_per_rev);
    scan.valid[a] = 255;
    for (int b = 0; b < format.num_bins; ++b) scan.row(a)[b] = image.at<std::uint8_t>(b, a);
  }
  return scan;
}

}  // namespace

void RadiateFormat::validate() const {
  checkConfig(num_azimuths > 0, "num_azimuths", "must be positive");
  checkConfig(num_bins > 0, "num_bins", "must be positive");
  checkConfig(std::isfinite(range_resolution_m) && range_resolution_m > 0.0, "range_resolution_m",
              "must be positive (metres per bin)");
  checkConfig(std::isfinite(range_offset_m), "range_offset_m", "must be finite");
  checkConfig(encoder_counts_per_rev > 0 && encoder_counts_per_rev <= 65536,
              "encoder_counts_per_rev", "must be in 1..65536 (a uint16 encoder)");
  checkConfig(std::isfinite(scan_period_s) && scan_period_s > 0.0, "scan_period_s",
              "must be positive");
}

std::map<int, Time> readRadiateTimestamps(const std::filesystem::path& path) {
  std::ifstream in(path);
  if (!in) fail(path, "cannot open the RADIATE timestamp file");
  static const std::regex kLine(R"(^\s*Frame:\s*(\d+)\s+Time:\s*(\d+)(?:\.(\d{1,9})\d*)?\s*$)");
  // Real lines are ~40 characters. Longer ones are refused before the regex, whose backtracking
  // recursion grows with the line (a megabyte of digits overflowed the stack).
  constexpr std::size_t kMaxLine = 200;
  std::map<int, Time> stamps;
  std::string line;
  for (int n = 1; std::getline(in, line); ++n) {
    const std::string where = path.string() + ":" + std::to_string(n);
    if (line.size() > kMaxLine) {
      throw ConfigError("", "line of " + std::to_string(line.size()) + " characters; expected 'Frame: N Time: <unix seconds>'", where);
    }
    if (line.find_first_not_of(" \t\r") == std::string::npos) continue;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    std::smatch m;
    if (!std::regex_match(line, m, kLine)) {
      throw ConfigError("", "expected 'Frame: N Time: <unix seconds>', got '" + line + "'", where);
    }
    // Frame numbers up to 9 digits fit an int; whole seconds up to 9e9 (year 2255) fit rtr::Time.
    const std::string frame = m[1].str(), seconds = m[2].str();
    const auto significant = [](const std::string& digits) {
      const auto first = digits.find_first_not_of('0');
      return first == std::string::npos ? std::size_t{0} : digits.size() - first;
    };
    if (significant(frame) > 9) throw ConfigError("", "frame number " + frame + " is out of range", where);
    if (significant(seconds) > 10 || (significant(seconds) == 10 && seconds.substr(seconds.size() - 10) > "9000000000")) {
      throw ConfigError("", "time " + seconds + " s is out of range (after the year 2255)", where);
    }
    std::string fraction = m[3].str();
    fraction.resize(9, '0');
    const std::int64_t ns = std::stoll(seconds) * 1000000000LL + std::stoll(fraction);
    stamps[std::stoi(frame)] = Time{ns};
  }
  if (stamps.empty()) fail(path, "no 'Frame: N Time: s' lines in the RADIATE timestamp file");
  return stamps;
}

RadarScan readRadiatePng(const std::filesystem::path& path, const RadiateFormat& format,
                         Time stamp) {
  return scanFromImage(readRadiateImage(path, format), format, stamp);
}

RadarScan readRadiateScan(const std::filesystem::path& path, const RadiateFormat& format) {
  const std::string stem = path.stem().string();
  if (stem.empty() || stem.find_first_not_of("0123456789") != std::string::npos) {
    fail(path, "a RADIATE scan is named by its frame number (e.g. 000001.png)");
  }
  const std::size_t first_digit = std::min(stem.find_first_not_of('0'), stem.size());
  if (stem.size() - first_digit > 9) fail(path, "frame number " + stem + " is out of range");
  const int frame = std::stoi(stem);
  const cv::Mat image = readRadiateImage(path, format);  // the file's own problems first
  std::filesystem::path stamps_file;
  for (const auto& dir : {path.parent_path(), path.parent_path().parent_path()}) {
    const auto candidate = (dir.empty() ? std::filesystem::path(".") : dir) / "Navtech_Polar.txt";
    if (std::filesystem::exists(candidate)) {
      stamps_file = candidate;
      break;
    }
  }
  if (stamps_file.empty()) {
    fail(path, "no Navtech_Polar.txt (the RADIATE timestamps) beside the scan or in its parent");
  }
  const auto stamps = readRadiateTimestamps(stamps_file);
  const auto it = stamps.find(frame);
  if (it == stamps.end()) {
    fail(path, "frame " + std::to_string(frame) + " is not in " + stamps_file.string());
  }
  return scanFromImage(image, format, it->second);
}

}  // namespace rtr::sensors
