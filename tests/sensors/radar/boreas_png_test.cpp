#include <gtest/gtest.h>

#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>

#include "sensors/radar/boreas_png.hpp"
#include "tests/sensors/radar/radar_test_files.hpp"

namespace rtr::sensors {
namespace {

using test::expectFileError;

TEST(BoreasPng, RoundTripIsExact) {
  const auto dir = test::scratchDir("roundtrip");
  const RadarScan scan = test::syntheticScan(400, 1712, 1);
  const auto path = dir / boreasFileName(scan);
  writeBoreasPng(path, scan);
  const BoreasFormat format;  // the defaults are the scan's metadata
  const RadarScan back = readBoreasPng(path, format);
  EXPECT_EQ(back.stamp, scan.stamp);
  EXPECT_EQ(back.num_bins, scan.num_bins);
  EXPECT_EQ(back.azimuth_stamps, scan.azimuth_stamps);
  EXPECT_EQ(back.encoder_counts, scan.encoder_counts);
  EXPECT_EQ(back.valid, scan.valid);
  EXPECT_EQ(back.power, scan.power);
  EXPECT_EQ(back.range_resolution_m, scan.range_resolution_m);
  EXPECT_EQ(back.encoder_counts_per_rev, scan.encoder_counts_per_rev);
  EXPECT_FALSE(std::filesystem::exists(path.string() + ".part"));
}

TEST(BoreasPng, RowLayoutFollowsTheFormat) {
  // Bytes 0-7 int64 LE microseconds, 8-9 uint16 LE encoder count, 10 valid, 11.. power.
  const auto dir = test::scratchDir("layout");
  RadarScan scan = test::syntheticScan(3, 4, 2);
  scan.azimuth_stamps = {Time::fromMicros(0x0001020304050607LL),
                         Time::fromMicros(0x0001020304050608LL),
                         Time::fromMicros(0x0001020304050609LL)};
  scan.encoder_counts = {0x1234 % 5600, 2, 3};
  const auto path = dir / "layout.png";
  writeBoreasPng(path, scan);
  const cv::Mat image = cv::imread(path.string(), cv::IMREAD_UNCHANGED);
  ASSERT_EQ(image.type(), CV_8UC1);
  ASSERT_EQ(image.cols, 11 + 4);
  ASSERT_EQ(image.rows, 3);
  const std::uint8_t* row = image.ptr<std::uint8_t>(0);
  for (int i = 0; i < 8; ++i) EXPECT_EQ(row[i], 7 - i) << "timestamp byte " << i;
  EXPECT_EQ(row[8] | (row[9] << 8), 0x1234 % 5600);
  EXPECT_EQ(row[10], scan.valid[0]);
  for (int b = 0; b < 4; ++b) EXPECT_EQ(row[11 + b], scan.row(0)[b]);
  // Not a number: the stamp comes from the middle azimuth.
  EXPECT_EQ(readBoreasPng(path, {}).stamp, scan.azimuth_stamps[1]);
}

TEST(BoreasPng, BadFilesGiveClearErrors) {
  const auto dir = test::scratchDir("bad");
  const RadarScan scan = test::syntheticScan(40, 100, 3);
  const auto good = dir / "good.png";
  writeBoreasPng(good, scan);
  const auto bytes = test::readBytes(good);

  const auto truncated = dir / "truncated.png";
  test::writeBytes(truncated, {bytes.begin(), bytes.begin() + bytes.size() / 2});
  expectFileError([&] { readBoreasPng(truncated, {}); }, truncated, "truncated PNG");

  auto corrupt_bytes = bytes;
  corrupt_bytes[bytes.size() / 2] ^= 0x5a;
  const auto corrupt = dir / "corrupt.png";
  test::writeBytes(corrupt, corrupt_bytes);
  expectFileError([&] { readBoreasPng(corrupt, {}); }, corrupt, "CRC mismatch");

  const auto empty = dir / "empty.png";
  test::writeBytes(empty, {});
  expectFileError([&] { readBoreasPng(empty, {}); }, empty, "empty file");

  const auto text = dir / "text.png";
  const std::string words = "this is not an image\n";
  test::writeBytes(text, {words.begin(), words.end()});
  expectFileError([&] { readBoreasPng(text, {}); }, text, "not a PNG file");

  const auto missing = dir / "missing.png";
  expectFileError([&] { readBoreasPng(missing, {}); }, missing, "no such file");

  const auto rgb = dir / "rgb.png";
  cv::imwrite(rgb.string(), cv::Mat(20, 30, CV_8UC3, cv::Scalar(1, 2, 3)));
  expectFileError([&] { readBoreasPng(rgb, {}); }, rgb, "not an 8-bit grayscale PNG (8-bit RGB)");

  const auto deep = dir / "deep.png";
  cv::imwrite(deep.string(), cv::Mat(20, 30, CV_16UC1, cv::Scalar(1000)));
  expectFileError([&] { readBoreasPng(deep, {}); }, deep, "16-bit grayscale");

  const auto narrow = dir / "narrow.png";
  cv::imwrite(narrow.string(), cv::Mat(20, 11, CV_8UC1, cv::Scalar(0)));
  expectFileError([&] { readBoreasPng(narrow, {}); }, narrow, "11-byte azimuth header");

  const auto gray = dir / "gray.png";  // a uniform picture: encoder count 0x8080
  cv::imwrite(gray.string(), cv::Mat(64, 64, CV_8UC1, cv::Scalar(128)));
  expectFileError([&] { readBoreasPng(gray, {}); }, gray, "encoder count 32896");

  const auto black = dir / "black.png";
  cv::imwrite(black.string(), cv::Mat(64, 64, CV_8UC1, cv::Scalar(0)));
  expectFileError([&] { readBoreasPng(black, {}); }, black, "same encoder count");

  // The real RADIATE scan has no header: its first bytes are power, not a timestamp.
  const auto radiate = test::radiateDir() / "000001.png";
  expectFileError([&] { readBoreasPng(radiate, {}); }, radiate, "not a Boreas radar PNG");

  // A scan read with too small an encoder scale says so.
  expectFileError([&] { readBoreasPng(good, {0.0438, 0.0, 400}); }, good, "encoder_counts_per_rev");
}

// A PNG chunk with its CRC-32 (ISO/IEC 15948 Annex D).
void appendChunk(std::vector<char>& png, const std::string& type, const std::vector<std::uint8_t>& data) {
  auto be32 = [&](std::uint32_t v) {
    for (int k = 3; k >= 0; --k) png.push_back(static_cast<char>(v >> (8 * k)));
  };
  be32(static_cast<std::uint32_t>(data.size()));
  std::vector<std::uint8_t> crc_input(type.begin(), type.end());
  crc_input.insert(crc_input.end(), data.begin(), data.end());
  std::uint32_t c = 0xffffffffu;
  for (const std::uint8_t b : crc_input) {
    c ^= b;
    for (int k = 0; k < 8; ++k) c = (c & 1u) ? 0xedb88320u ^ (c >> 1) : c >> 1;
  }
  png.insert(png.end(), crc_input.begin(), crc_input.end());
  be32(c ^ 0xffffffffu);
}

TEST(BoreasPng, HugeHeaderSizesAndOutOfRangeTimesGiveClearErrors) {
  const auto dir = test::scratchDir("limits");
  // A well-formed 57-byte PNG whose header claims 30000 x 30000 pixels: OpenCV allocated the
  // 900 MB image before finding that the pixel data is missing.
  std::vector<char> png = {'\x89', 'P', 'N', 'G', '\r', '\n', '\x1a', '\n'};
  appendChunk(png, "IHDR", {0, 0, 0x75, 0x30, 0, 0, 0x75, 0x30, 8, 0, 0, 0, 0});
  appendChunk(png, "IDAT", {0x78, 0x01, 0x01, 0x00, 0x00, 0xff, 0xff, 0x00, 0x00, 0x00, 0x01});
  appendChunk(png, "IEND", {});
  const auto huge = dir / "huge.png";
  test::writeBytes(huge, png);
  expectFileError([&] { readBoreasPng(huge, {}); }, huge,
                  "PNG of 30000 x 30000 pixels is too large for a radar scan");

  // A timestamp of 2^63 - 1 us: its conversion to nanoseconds overflowed (undefined behaviour).
  cv::Mat image(2, 11 + 4, CV_8UC1, cv::Scalar(0));
  for (int i = 0; i < 7; ++i) image.at<std::uint8_t>(1, i) = 0xff;
  image.at<std::uint8_t>(1, 7) = 0x7f;
  image.at<std::uint8_t>(1, 8) = 1;  // encoder counts 0 and 1
  const auto late = dir / "late.png";
  cv::imwrite(late.string(), image);
  expectFileError([&] { readBoreasPng(late, {}); }, late,
                  "row 1 has the timestamp 9223372036854775807 us, outside the years 1678-2262");
  // A numeric file name beyond the range of rtr::Time is not taken as the stamp.
  for (int i = 0; i < 8; ++i) image.at<std::uint8_t>(1, i) = i == 0 ? 0x10 : 0;  // 16 us
  const auto named = dir / "999999999999999999.png";
  cv::imwrite(named.string(), image);
  const RadarScan scan = readBoreasPng(named, {});
  EXPECT_EQ(scan.stamp, scan.azimuth_stamps[1]);
}

TEST(BoreasPng, WriterRejectsInconsistentScans) {
  const auto dir = test::scratchDir("writer");
  RadarScan scan = test::syntheticScan(10, 20, 4);
  scan.valid.pop_back();
  const auto path = dir / "x.png";
  expectFileError([&] { writeBoreasPng(path, scan); }, path, "inconsistent radar scan");
  EXPECT_FALSE(std::filesystem::exists(path));
  RadarScan empty;
  expectFileError([&] { writeBoreasPng(path, empty); }, path, "empty radar scan");
  const auto no_dir = dir / "no/such/folder/x.png";
  expectFileError([&] { writeBoreasPng(no_dir, test::syntheticScan(4, 4, 5)); }, no_dir,
                  "cannot open for writing");
}

TEST(BoreasPng, FormatValidationNamesTheKey) {
  BoreasFormat f;
  f.range_resolution_m = -0.04;
  try {
    f.validate();
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.key(), "range_resolution_m");
  }
}

}  // namespace
}  // namespace rtr::sensors
