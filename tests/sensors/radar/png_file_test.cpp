// The radar PNG writer (Sub filter + zlib Huffman-only deflate): its files decode, with any PNG
// reader, to exactly the pixels written, are no larger than OpenCV's, and do not depend on the
// thread or on what the thread wrote before (the zlib stream is reused per thread).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <iterator>
#include <opencv2/core.hpp>
#include <thread>
#include <vector>

#include "autonomy/common/random.hpp"
#include "sensors/radar/png_file.hpp"
#include "tests/sensors/radar/radar_test_files.hpp"

namespace rtr::sensors {
namespace {

// Speckle-like: exponential power in 0.5 dB counts around a level falling with range.
cv::Mat speckleImage(int rows, int cols, std::uint64_t seed) {
  Rng rng = makeRng(seed, "tests/png_file");
  cv::Mat image(rows, cols, CV_8UC1);
  for (int r = 0; r < image.rows; ++r) {
    for (int c = 0; c < image.cols; ++c) {
      const double p = -std::log(1.0 - rng.uniform());
      const double counts = 60.0 - 0.02 * c + 20.0 * std::log10(std::max(p, 1e-6));
      image.at<std::uint8_t>(r, c) = static_cast<std::uint8_t>(std::clamp(counts, 0.0, 255.0));
    }
  }
  return image;
}

std::vector<char> fileBytes(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

TEST(RadarPngWriter, DecodesToTheSamePixelsAndIsNoLargerThanOpenCvs) {
  const auto dir = test::scratchDir("radar_png");
  const cv::Mat image = speckleImage(400, 1723, 3);
  const auto path = dir / "speckle.png";
  writeNoisyGray8PngAtomically(path, image);
  const cv::Mat back = readGray8Png(path);
  ASSERT_EQ(back.size(), image.size());
  EXPECT_EQ(cv::countNonZero(back != image), 0);
  const auto reference = dir / "speckle_opencv.png";
  writePngAtomically(reference, image);  // OpenCV / libpng, adaptive filters, zlib level 1
  EXPECT_LE(std::filesystem::file_size(path), std::filesystem::file_size(reference));
}

TEST(RadarPngWriter, BytesDoNotDependOnTheThreadOrOnEarlierImages) {
  const auto dir = test::scratchDir("radar_png_threads");
  const cv::Mat a = speckleImage(40, 300, 5), b = speckleImage(64, 1000, 6);
  writeNoisyGray8PngAtomically(dir / "a_first.png", a);
  writeNoisyGray8PngAtomically(dir / "b.png", b);
  writeNoisyGray8PngAtomically(dir / "a_again.png", a);
  std::thread other([&] { writeNoisyGray8PngAtomically(dir / "a_thread.png", a); });
  other.join();
  const std::vector<char> first = fileBytes(dir / "a_first.png");
  ASSERT_FALSE(first.empty());
  EXPECT_EQ(fileBytes(dir / "a_again.png"), first);
  EXPECT_EQ(fileBytes(dir / "a_thread.png"), first);
  const cv::Mat back = readGray8Png(dir / "b.png");
  ASSERT_EQ(back.size(), b.size());
  EXPECT_EQ(cv::countNonZero(back != b), 0);
}

}  // namespace
}  // namespace rtr::sensors
