#pragma once
// Helpers for the radar file tests: a per-test scratch folder and small synthetic scans.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "autonomy/common/config_error.hpp"
#include "autonomy/common/messages.hpp"
#include "autonomy/common/random.hpp"
#include "tests/scratch_dir.hpp"

namespace rtr::sensors::test {

inline std::filesystem::path scratchDir(const std::string& name) {
  return rtr::test::freshScratchDir("radar_io_" + name);
}

/// The shared data folder: ../shared beside the repository, or $RTR_SHARED_DIR when the
/// repository is checked out elsewhere (a git worktree).
inline std::filesystem::path sharedDir() {
  if (const char* env = std::getenv("RTR_SHARED_DIR"); env != nullptr && *env != '\0') return env;
  return RTR_SHARED_DIR;
}

inline std::filesystem::path radiateDir() {
  return sharedDir() / "data/real_radar/radiate_tiny_foggy";
}

/// A scan with whole-microsecond stamps, encoder counts over one revolution, random power.
inline RadarScan syntheticScan(int azimuths, int bins, std::uint64_t seed) {
  RadarScan scan;
  scan.resize(azimuths, bins);
  Rng rng = makeRng(seed, "test/radar/synthetic_scan");
  const std::int64_t start_us = 1606417230036848LL;
  for (int a = 0; a < azimuths; ++a) {
    scan.azimuth_stamps[a] = Time::fromMicros(start_us + 625 * a + static_cast<int>(rng.below(3)));
    scan.encoder_counts[a] = static_cast<std::uint16_t>((a * 5600) / azimuths);
    scan.valid[a] = (a % 97 == 5) ? 0 : 255;
    for (int b = 0; b < bins; ++b) scan.row(a)[b] = static_cast<std::uint8_t>(rng.below(256));
  }
  scan.stamp = scan.azimuth_stamps[azimuths / 2];
  return scan;
}

inline void writeBytes(const std::filesystem::path& path, const std::vector<char>& bytes) {
  std::ofstream out(path, std::ios::binary);
  out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
}

inline std::vector<char> readBytes(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

/// Runs `f`, expects a ConfigError whose message names `path` and contains `fragment`.
template <class F>
void expectFileError(F&& f, const std::filesystem::path& path, const std::string& fragment) {
  try {
    f();
    ADD_FAILURE() << "no error for " << path;
  } catch (const ConfigError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find(path.string()), std::string::npos) << what;
    EXPECT_NE(what.find(fragment), std::string::npos) << "'" << fragment << "' not in: " << what;
  }
}

}  // namespace rtr::sensors::test
