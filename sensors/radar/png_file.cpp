#include "sensors/radar/png_file.hpp"

#include <array>
#include <cstdint>
#include <fstream>
#include <iterator>
#include <opencv2/imgcodecs.hpp>
#include <string>
#include <vector>

#include "autonomy/common/config_error.hpp"

namespace rtr::sensors {
namespace {

constexpr std::array<std::uint8_t, 8> kPngSignature = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};

// Limits checked before anything is decoded, so that a header claiming 10^5 x 10^5 pixels (a few
// bytes of file) is refused instead of allocating gigabytes. A Boreas scan is 400 x ~3400-6900
// bytes, a RADIATE scan 400 x 576: the limits leave 10x room.
constexpr std::uint32_t kMaxSide = 65535;
constexpr std::uint64_t kMaxPixels = std::uint64_t{1} << 26;  // 64 M (64 MB of 8-bit pixels)
constexpr std::uintmax_t kMaxFileBytes = std::uintmax_t{256} << 20;

[[noreturn]] void fail(const std::filesystem::path& path, const std::string& message) {
  throw ConfigError(path.string(), message);
}

std::uint32_t readBigEndian32(const std::uint8_t* p) {
  return (std::uint32_t{p[0]} << 24) | (std::uint32_t{p[1]} << 16) | (std::uint32_t{p[2]} << 8) |
         std::uint32_t{p[3]};
}

// CRC-32 of the PNG specification (ISO/IEC 15948 Annex D), over chunk type and data.
std::uint32_t crc32(const std::uint8_t* data, std::size_t n) {
  static const auto table = [] {
    std::array<std::uint32_t, 256> t{};
    for (std::uint32_t i = 0; i < 256; ++i) {
      std::uint32_t c = i;
      for (int k = 0; k < 8; ++k) c = (c & 1u) ? 0xedb88320u ^ (c >> 1) : c >> 1;
      t[i] = c;
    }
    return t;
  }();
  std::uint32_t c = 0xffffffffu;
  for (std::size_t i = 0; i < n; ++i) c = table[(c ^ data[i]) & 0xffu] ^ (c >> 8);
  return c ^ 0xffffffffu;
}

const char* colourTypeName(int colour_type) {
  switch (colour_type) {
    case 0:
      return "grayscale";
    case 2:
      return "RGB";
    case 3:
      return "palette";
    case 4:
      return "grayscale with alpha";
    case 6:
      return "RGBA";
  }
  return "unknown colour type";
}

// Walks the chunks; throws unless the file is a complete, uncorrupted 8-bit grayscale PNG.
void checkPngStructure(const std::filesystem::path& path, const std::vector<std::uint8_t>& bytes) {
  if (bytes.empty()) fail(path, "empty file (0 bytes), not a PNG image");
  if (bytes.size() < kPngSignature.size() ||
      !std::equal(kPngSignature.begin(), kPngSignature.end(), bytes.begin())) {
    fail(path, "not a PNG file (the PNG signature is missing)");
  }
  std::size_t pos = kPngSignature.size();
  bool seen_header = false;
  while (true) {
    if (pos + 8 > bytes.size()) {
      fail(path, "truncated PNG: the file ends at byte " + std::to_string(bytes.size()) +
                     " before the IEND chunk");
    }
    const std::uint32_t length = readBigEndian32(&bytes[pos]);
    const std::string type(reinterpret_cast<const char*>(&bytes[pos + 4]), 4);
    if (static_cast<std::uint64_t>(pos) + 12 + length > bytes.size()) {
      fail(path, "truncated PNG: chunk " + type + " at byte " + std::to_string(pos) + " needs " +
                     std::to_string(length) + " data bytes but the file ends at byte " +
                     std::to_string(bytes.size()));
    }
    const std::uint32_t stored_crc = readBigEndian32(&bytes[pos + 8 + length]);
    if (crc32(&bytes[pos + 4], length + 4) != stored_crc) {
      fail(path, "corrupt PNG: CRC mismatch in chunk " + type + " at byte " + std::to_string(pos));
    }
    if (!seen_header) {
      if (type != "IHDR" || length != 13) fail(path, "corrupt PNG: the first chunk is not IHDR");
      const std::uint32_t width = readBigEndian32(&bytes[pos + 8]);
      const std::uint32_t height = readBigEndian32(&bytes[pos + 12]);
      if (width == 0 || height == 0) fail(path, "corrupt PNG: the image is 0 pixels wide or high");
      if (width > kMaxSide || height > kMaxSide || std::uint64_t{width} * height > kMaxPixels) {
        fail(path, "PNG of " + std::to_string(width) + " x " + std::to_string(height) +
                       " pixels is too large for a radar scan (at most " + std::to_string(kMaxSide) +
                       " per side and " + std::to_string(kMaxPixels) + " pixels)");
      }
      const int bit_depth = bytes[pos + 8 + 8];
      const int colour_type = bytes[pos + 8 + 9];
      if (bit_depth != 8 || colour_type != 0) {
        fail(path, "not an 8-bit grayscale PNG (" + std::to_string(bit_depth) + "-bit " +
                       colourTypeName(colour_type) + "): radar scans are one byte per bin");
      }
      seen_header = true;
    }
    pos += 12 + length;
    if (type == "IEND") return;
  }
}

}  // namespace

cv::Mat readGray8Png(const std::filesystem::path& path) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) fail(path, "no such file");
  const std::uintmax_t size = std::filesystem::file_size(path, ec);
  if (ec || size > kMaxFileBytes) fail(path, "larger than 256 MB: not a radar scan");
  std::ifstream in(path, std::ios::binary);
  if (!in) fail(path, "cannot open the file for reading");
  std::vector<std::uint8_t> bytes((std::istreambuf_iterator<char>(in)),
                                  std::istreambuf_iterator<char>());
  checkPngStructure(path, bytes);
  cv::Mat image;
  try {
    image = cv::imdecode(bytes, cv::IMREAD_UNCHANGED);
  } catch (const cv::Exception& e) {
    fail(path, std::string("PNG could not be decoded: ") + e.what());
  }
  if (image.empty()) fail(path, "PNG could not be decoded (corrupt image data)");
  if (image.type() != CV_8UC1) fail(path, "decoded image is not 8-bit single-channel");
  return image;
}

void writePngAtomically(const std::filesystem::path& path, const cv::Mat& image) {
  std::vector<std::uint8_t> encoded;
  bool ok = false;
  try {
    // zlib level 1: on a 400 x 1723 radar scan level 6 took ~4x longer (106 ms vs 28 ms) for files
    // only ~4% smaller, and PNG writing dominated the dataset runs.
    ok = cv::imencode(".png", image, encoded, {cv::IMWRITE_PNG_COMPRESSION, 1});
  } catch (const cv::Exception& e) {
    fail(path, std::string("cannot encode PNG: ") + e.what());
  }
  if (!ok) fail(path, "cannot encode PNG");
  std::filesystem::path tmp = path;
  tmp += ".part";
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    if (!out) fail(path, "cannot open for writing (does the folder exist?)");
    out.write(reinterpret_cast<const char*>(encoded.data()),
              static_cast<std::streamsize>(encoded.size()));
    if (!out) fail(path, "write failed (disk full?)");
  }
  std::error_code ec;
  std::filesystem::rename(tmp, path, ec);
  if (ec) {
    std::filesystem::remove(tmp, ec);
    fail(path, "cannot move the finished file into place");
  }
}

}  // namespace rtr::sensors
