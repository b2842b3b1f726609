#pragma once
// Shared pieces of the libFuzzer targets (fuzz/fuzz_*.cpp):
// - a private scratch folder in /dev/shm (RAM, so writing each input is cheap) for loaders that
//   take a path, removed when the process exits;
// - expectOnly<Errors...>(f): runs one loader call and accepts a normal return or one of the
//   loader's documented error types with a non-empty message; any other exception (a
//   std::out_of_range from std::stoi, a YAML::Exception or cv::Exception that escaped, a
//   std::bad_alloc) aborts, so libFuzzer records the input as a crasher;
// - repairPngCrcs(): recomputes the CRC of every complete PNG chunk, so that mutated pixel data
//   reaches the decoder instead of stopping at the (already tested) CRC check.
#include <unistd.h>
#include <zlib.h>

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <filesystem>
#include <fstream>
#include <string>
#include <string_view>
#include <typeinfo>
#include <vector>

namespace rtr::fuzz {

namespace fs = std::filesystem;

/// "/dev/shm/rtr-fuzz-<name>-<pid>" (or under the system temp folder), created on first use and
/// removed at exit.
inline const fs::path& scratchDir(const std::string& name = "target") {
  static const fs::path dir = [&] {
    std::error_code ec;
    const fs::path base = fs::is_directory("/dev/shm", ec) ? fs::path("/dev/shm") : fs::temp_directory_path();
    fs::path d = base / ("rtr-fuzz-" + name + "-" + std::to_string(::getpid()));
    fs::remove_all(d, ec);
    fs::create_directories(d);
    return d;
  }();
  static const bool registered = [] {
    std::atexit([] {
      std::error_code ec;
      fs::remove_all(dir, ec);
    });
    return true;
  }();
  (void)registered;
  return dir;
}

inline void writeFile(const fs::path& path, const std::uint8_t* data, std::size_t size) {
  fs::create_directories(path.parent_path());
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
  if (!out) {
    std::fprintf(stderr, "fuzz: cannot write %s\n", path.c_str());
    std::abort();
  }
}

inline void writeFile(const fs::path& path, std::string_view text) {
  writeFile(path, reinterpret_cast<const std::uint8_t*>(text.data()), text.size());
}

inline void writeFile(const fs::path& path, const std::vector<std::uint8_t>& bytes) {
  writeFile(path, bytes.data(), bytes.size());
}

template <class... Errors>
bool isOneOf(const std::exception& e) {
  return ((dynamic_cast<const Errors*>(&e) != nullptr) || ...);
}

/// Runs `f`; returns true when it returned normally, false for an accepted error, aborts otherwise.
template <class... Errors, class F>
bool expectOnly(F&& f) {
  try {
    f();
    return true;
  } catch (const std::exception& e) {
    if (isOneOf<Errors...>(e) && std::string_view(e.what()).size() > 0) return false;
    std::fprintf(stderr, "fuzz: the loader threw %s, not one of its documented errors: %s\n",
                 typeid(e).name(), e.what());
    std::abort();
  } catch (...) {
    std::fprintf(stderr, "fuzz: the loader threw something that is not a std::exception\n");
    std::abort();
  }
}

/// CRC-32 of the PNG specification (ISO/IEC 15948 Annex D): zlib's.
inline std::uint32_t pngCrc(const std::uint8_t* p, std::size_t n) {
  return static_cast<std::uint32_t>(::crc32(::crc32(0L, Z_NULL, 0), p, static_cast<uInt>(n)));
}

/// Rewrites the CRC of every chunk that fits in `png` (after the 8-byte signature); true when any
/// byte changed.
inline bool repairPngCrcs(std::vector<std::uint8_t>& png) {
  bool changed = false;
  std::size_t pos = 8;
  while (pos + 12 <= png.size()) {
    const std::uint32_t length = (std::uint32_t{png[pos]} << 24) | (std::uint32_t{png[pos + 1]} << 16) |
                                 (std::uint32_t{png[pos + 2]} << 8) | std::uint32_t{png[pos + 3]};
    if (length > png.size() - pos - 12) break;
    const std::uint32_t crc = pngCrc(&png[pos + 4], std::size_t{length} + 4);
    std::uint8_t* out = &png[pos + 8 + length];
    for (int k = 0; k < 4; ++k) {
      const auto b = static_cast<std::uint8_t>(crc >> (24 - 8 * k));
      changed = changed || out[k] != b;
      out[k] = b;
    }
    pos += 12 + std::size_t{length};
  }
  return changed;
}

}  // namespace rtr::fuzz
