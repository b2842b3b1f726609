#include "sensors/radar/png_file.hpp"

#include <zlib.h>
#include <algorithm>
#include <array>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <functional>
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

// CRC-32 of the PNG specification (ISO/IEC 15948 Annex D), over chunk type and data: zlib's.
std::uint32_t pngCrc(const std::uint8_t* data, std::size_t n) {
  return static_cast<std::uint32_t>(::crc32(::crc32(0L, Z_NULL, 0), data, static_cast<uInt>(n)));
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
    if (pngCrc(&bytes[pos + 4], length + 4) != stored_crc) {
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

namespace {

// Writes `bytes` to path.part and renames it into place.
void writeFileAtomically(const std::filesystem::path& path, const std::uint8_t* bytes,
                         std::size_t size) {
  std::filesystem::path tmp = path;
  tmp += ".part";
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    if (!out) fail(path, "cannot open for writing (does the folder exist?)");
    out.write(reinterpret_cast<const char*>(bytes), static_cast<std::streamsize>(size));
    if (!out) fail(path, "write failed (disk full?)");
  }
  std::error_code ec;
  std::filesystem::rename(tmp, path, ec);
  if (ec) {
    std::filesystem::remove(tmp, ec);
    fail(path, "cannot move the finished file into place");
  }
}

void putBigEndian32(std::vector<std::uint8_t>& out, std::uint32_t v) {
  out.push_back(static_cast<std::uint8_t>(v >> 24));
  out.push_back(static_cast<std::uint8_t>(v >> 16));
  out.push_back(static_cast<std::uint8_t>(v >> 8));
  out.push_back(static_cast<std::uint8_t>(v));
}

// Appends a chunk whose data already sits at out[start + 8 ..] (length and type are filled in).
void closeChunk(std::vector<std::uint8_t>& out, std::size_t start, const char* type) {
  const std::size_t length = out.size() - start - 8;
  for (int i = 0; i < 4; ++i) {
    out[start + i] = static_cast<std::uint8_t>(length >> (24 - 8 * i));
    out[start + 4 + i] = static_cast<std::uint8_t>(type[i]);
  }
  putBigEndian32(out, pngCrc(out.data() + start + 4, length + 4));
}

// zlib's Huffman-only deflate (level 1, Z_HUFFMAN_ONLY: speckle has no repeats worth searching
// for), one stream per thread, reset for each image: a dataset writes thousands of scans, and
// deflateInit2 allocates and clears its window and hash tables every time.
struct ZlibHuffmanStream {
  z_stream stream{};
  bool ok = false;
  ZlibHuffmanStream() {
    ok = deflateInit2(&stream, Z_BEST_SPEED, Z_DEFLATED, 15, 8, Z_HUFFMAN_ONLY) == Z_OK;
  }
  ~ZlibHuffmanStream() {
    if (ok) deflateEnd(&stream);
  }
  ZlibHuffmanStream(const ZlibHuffmanStream&) = delete;
  ZlibHuffmanStream& operator=(const ZlibHuffmanStream&) = delete;
  static ZlibHuffmanStream& forThisThread() {
    thread_local ZlibHuffmanStream zs;
    return zs;
  }
};

}  // namespace

void writePngAtomically(const std::filesystem::path& path, const cv::Mat& image) {
  std::vector<std::uint8_t> encoded;
  bool ok = false;
  try {
    ok = cv::imencode(".png", image, encoded, {cv::IMWRITE_PNG_COMPRESSION, 1});
  } catch (const cv::Exception& e) {
    fail(path, std::string("cannot encode PNG: ") + e.what());
  }
  if (!ok) fail(path, "cannot encode PNG");
  writeFileAtomically(path, encoded.data(), encoded.size());
}

void writeNoisyGray8PngAtomically(const std::filesystem::path& path, int rows, int width,
                                  const std::function<void(int, std::uint8_t*)>& fill_row) {
  if (rows <= 0 || width <= 0) fail(path, "cannot encode PNG: empty image");
  const std::size_t w = static_cast<std::size_t>(width), h = static_cast<std::size_t>(rows);
  // Buffers kept per thread: a dataset writes thousands of scans, and fresh megabytes for each
  // one cost page faults and zeroing.
  thread_local std::vector<std::uint8_t> row, filtered, out;
  row.resize(w);
  filtered.resize((w + 1) * h);
  // Filtered scanlines: filter type 1 (Sub) on every row, the byte minus its left neighbour.
  for (std::size_t r = 0; r < h; ++r) {
    fill_row(static_cast<int>(r), row.data());
    const std::uint8_t* __restrict in = row.data();
    std::uint8_t* __restrict o = filtered.data() + r * (w + 1);
    o[0] = 1;
    o[1] = in[0];
    for (std::size_t c = 1; c < w; ++c) o[c + 1] = static_cast<std::uint8_t>(in[c] - in[c - 1]);
  }
  out.resize(kPngSignature.size());
  std::copy(kPngSignature.begin(), kPngSignature.end(), out.begin());
  std::size_t start = out.size();
  out.resize(start + 8);
  putBigEndian32(out, static_cast<std::uint32_t>(w));
  putBigEndian32(out, static_cast<std::uint32_t>(h));
  for (const std::uint8_t v : {8, 0, 0, 0, 0}) {
    out.push_back(v);  // depth 8, grey, deflate, no interlace
  }
  closeChunk(out, start, "IHDR");
  start = out.size();
  ZlibHuffmanStream& zs = ZlibHuffmanStream::forThisThread();
  if (!zs.ok) fail(path, "cannot encode PNG: zlib initialisation failed");
  if (deflateReset(&zs.stream) != Z_OK) fail(path, "cannot encode PNG: zlib reset failed");
  const uLong bound = deflateBound(&zs.stream, static_cast<uLong>(filtered.size()));
  out.resize(start + 8 + bound);
  zs.stream.next_in = filtered.data();
  zs.stream.avail_in = static_cast<uInt>(filtered.size());
  zs.stream.next_out = out.data() + start + 8;
  zs.stream.avail_out = static_cast<uInt>(bound);
  if (deflate(&zs.stream, Z_FINISH) != Z_STREAM_END)
    fail(path, "cannot encode PNG: zlib deflate failed");
  out.resize(start + 8 + zs.stream.total_out);
  closeChunk(out, start, "IDAT");
  start = out.size();
  out.resize(start + 8);
  closeChunk(out, start, "IEND");
  writeFileAtomically(path, out.data(), out.size());
}

void writeNoisyGray8PngAtomically(const std::filesystem::path& path, const cv::Mat& image) {
  if (image.type() != CV_8UC1 || image.rows <= 0 || image.cols <= 0) {
    fail(path, "cannot encode PNG: not a non-empty 8-bit single-channel image");
  }
  writeNoisyGray8PngAtomically(path, image.rows, image.cols, [&](int r, std::uint8_t* out) {
    std::memcpy(out, image.ptr<std::uint8_t>(r), static_cast<std::size_t>(image.cols));
  });
}

}  // namespace rtr::sensors
