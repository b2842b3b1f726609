// The literal-only deflate encoder behind the radar PNG writer: every stream must inflate (zlib)
// back to its input, whatever the statistics, and the code lengths must form valid prefix codes.
#include <gtest/gtest.h>
#include <zlib.h>

#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>

#include "autonomy/common/random.hpp"
#include "sensors/radar/huffman_deflate.hpp"
#include "sensors/radar/png_file.hpp"
#include "tests/sensors/radar/radar_test_files.hpp"

namespace rtr::sensors {
namespace {

std::vector<std::uint8_t> inflateAll(const std::vector<std::uint8_t>& stream, std::size_t n) {
  std::vector<std::uint8_t> out(n + 16);
  uLongf size = static_cast<uLongf>(out.size());
  const int z = uncompress(out.data(), &size, stream.data(), static_cast<uLong>(stream.size()));
  EXPECT_EQ(z, Z_OK) << "inflate failed";
  out.resize(size);
  return out;
}

void expectRoundTrip(const std::vector<std::uint8_t>& data, std::size_t block_bytes,
                     const char* what) {
  std::vector<std::uint8_t> stream = {0xAB};  // appended after what is there
  appendHuffmanOnlyZlib(data.data(), data.size(), stream, block_bytes);
  ASSERT_EQ(stream[0], 0xAB) << what;
  stream.erase(stream.begin());
  EXPECT_EQ(inflateAll(stream, data.size()), data) << what;
}

TEST(HuffmanDeflate, InflatesBackToTheInputWhateverTheStatistics) {
  Rng rng = makeRng(7, "tests/huffman_deflate");
  std::vector<std::uint8_t> uniform(100000), skewed(100000), two(5000), ramp(70000);
  for (auto& v : uniform) v = static_cast<std::uint8_t>(rng() & 0xFF);
  // Geometric: codes up to the 15-bit limit (and beyond before flattening).
  for (auto& v : skewed) {
    int k = 0;
    while (k < 255 && rng.uniform() < 0.55) ++k;
    v = static_cast<std::uint8_t>(k);
  }
  for (std::size_t i = 0; i < two.size(); ++i) two[i] = i % 7 == 0 ? 200 : 3;
  for (std::size_t i = 0; i < ramp.size(); ++i) ramp[i] = static_cast<std::uint8_t>(i / 273);
  for (const std::size_t block : {std::size_t{1} << 16, std::size_t{1000}, std::size_t{1} << 30}) {
    expectRoundTrip(uniform, block, "uniform bytes");
    expectRoundTrip(skewed, block, "geometric bytes");
    expectRoundTrip(two, block, "two values");
    expectRoundTrip(ramp, block, "every value in runs");
  }
  expectRoundTrip({}, 1 << 16, "empty input");
  expectRoundTrip({42}, 1 << 16, "one byte");
  expectRoundTrip(std::vector<std::uint8_t>(3000, 9), 1 << 16, "one value only");
}

TEST(HuffmanDeflate, CodeLengthsAreCompletePrefixCodesWithinTheLimit) {
  // Fibonacci frequencies force the deepest unrestricted tree (depth n - 1).
  std::vector<std::uint64_t> fib(30);
  fib[0] = fib[1] = 1;
  for (std::size_t i = 2; i < fib.size(); ++i) fib[i] = fib[i - 1] + fib[i - 2];
  fib.push_back(0);  // an unused symbol
  for (const int max_bits : {7, 15}) {
    const std::vector<std::uint8_t> len = huffmanCodeLengths(fib, max_bits);
    double kraft = 0.0;
    for (std::size_t s = 0; s < len.size(); ++s) {
      if (fib[s] == 0) {
        EXPECT_EQ(len[s], 0) << "unused symbol " << s;
        continue;
      }
      EXPECT_GE(len[s], 1);
      EXPECT_LE(len[s], max_bits);
      kraft += std::ldexp(1.0, -len[s]);
    }
    EXPECT_DOUBLE_EQ(kraft, 1.0) << "max_bits " << max_bits;
  }
  const std::vector<std::uint8_t> single = huffmanCodeLengths({0, 5, 0}, 15);
  EXPECT_EQ(single, (std::vector<std::uint8_t>{0, 1, 0}));
}

TEST(HuffmanDeflate, RadarPngDecodesToTheSamePixelsAndIsNoLargerThanOpenCvs) {
  const auto dir = test::scratchDir("huffman_png");
  Rng rng = makeRng(3, "tests/huffman_png");
  cv::Mat image(400, 1723, CV_8UC1);
  for (int r = 0; r < image.rows; ++r) {
    for (int c = 0; c < image.cols; ++c) {
      // Speckle-like: exponential power in 0.5 dB counts around a level falling with range.
      const double p = -std::log(1.0 - rng.uniform());
      const double counts = 60.0 - 0.02 * c + 20.0 * std::log10(std::max(p, 1e-6));
      image.at<std::uint8_t>(r, c) = static_cast<std::uint8_t>(std::clamp(counts, 0.0, 255.0));
    }
  }
  const auto path = dir / "speckle.png";
  writeNoisyGray8PngAtomically(path, image);
  const cv::Mat back = readGray8Png(path);
  ASSERT_EQ(back.size(), image.size());
  EXPECT_EQ(cv::countNonZero(back != image), 0);
  const auto reference = dir / "speckle_opencv.png";
  writePngAtomically(reference, image);  // OpenCV / libpng, adaptive filters, zlib level 1
  EXPECT_LE(std::filesystem::file_size(path), std::filesystem::file_size(reference));
}

}  // namespace
}  // namespace rtr::sensors
