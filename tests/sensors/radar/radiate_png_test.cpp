#include <gtest/gtest.h>

#include <algorithm>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>

#include "sensors/radar/boreas_png.hpp"
#include "sensors/radar/radiate_png.hpp"
#include "tests/sensors/radar/radar_test_files.hpp"

namespace rtr::sensors {
namespace {

using test::expectFileError;

TEST(RadiatePng, TimestampFileIsParsedToTheNanosecond) {
  const auto stamps = readRadiateTimestamps(test::radiateDir() / "Navtech_Polar.txt");
  ASSERT_EQ(stamps.size(), 18u);
  EXPECT_EQ(stamps.at(1).ns, 1574859771744660272LL);
  EXPECT_EQ(stamps.at(5).ns, 1574859772696168000LL);
  EXPECT_EQ(stamps.at(18).ns, 1574859775933347134LL);
}

TEST(RadiatePng, RealSampleReadsAsARadarScan) {
  const RadarScan scan = readRadiateScan(test::radiateDir() / "000001.png");
  ASSERT_EQ(scan.numAzimuths(), 400);
  ASSERT_EQ(scan.num_bins, 576);
  EXPECT_DOUBLE_EQ(scan.range_resolution_m, 0.1736);
  EXPECT_EQ(scan.stamp.ns, 1574859771744660272LL);
  EXPECT_EQ(scan.azimuth_stamps[200], scan.stamp);  // the frame time is the middle azimuth
  EXPECT_EQ((scan.azimuth_stamps[1] - scan.azimuth_stamps[0]).ns, 625000);
  // Clockwise columns: column 0 forward (count 0), column 100 is 90 degrees to the right.
  EXPECT_EQ(scan.encoder_counts[0], 0);
  EXPECT_EQ(scan.encoder_counts[100], 4200);
  EXPECT_NEAR(scan.azimuthRad(100), 1.5 * 3.14159265358979, 1e-9);
  EXPECT_TRUE(std::all_of(scan.valid.begin(), scan.valid.end(), [](auto v) { return v == 255; }));
  // Pixel (row = bin, column = azimuth) lands in row(azimuth)[bin].
  const cv::Mat image =
      cv::imread((test::radiateDir() / "000001.png").string(), cv::IMREAD_UNCHANGED);
  for (int a : {0, 17, 399}) {
    for (int b : {0, 100, 575}) EXPECT_EQ(scan.row(a)[b], image.at<std::uint8_t>(b, a));
  }
  // The dataset README's figures for frame 1: maximum 163 (no saturation).
  EXPECT_EQ(*std::max_element(scan.power.begin(), scan.power.end()), 163);
}

TEST(RadiatePng, AllFourSamplesReadAndConvertToBoreas) {
  const auto dir = test::scratchDir("radiate_to_boreas");
  for (const char* name : {"000001.png", "000006.png", "000012.png", "000018.png"}) {
    const RadarScan scan = readRadiateScan(test::radiateDir() / name);
    // Whole microseconds survive the Boreas file; the RADIATE stamps have nanoseconds.
    const auto path = dir / boreasFileName(scan);
    writeBoreasPng(path, scan);
    const RadarScan back = readBoreasPng(path, {0.1736, 0.0, 5600});
    EXPECT_EQ(back.power, scan.power) << name;
    EXPECT_EQ(back.encoder_counts, scan.encoder_counts) << name;
    EXPECT_EQ(back.stamp.micros(), scan.stamp.micros()) << name;
  }
}

TEST(RadiatePng, BadFilesGiveClearErrors) {
  const auto dir = test::scratchDir("radiate_bad");
  const auto bytes = test::readBytes(test::radiateDir() / "000001.png");
  ASSERT_GT(bytes.size(), 5000u) << "the RADIATE sample is missing";
  const Time t0{};

  const auto truncated = dir / "000001.png";
  test::writeBytes(truncated, {bytes.begin(), bytes.begin() + 5000});
  expectFileError([&] { readRadiatePng(truncated, {}, t0); }, truncated, "truncated PNG");

  const auto empty = dir / "empty.png";
  test::writeBytes(empty, {});
  expectFileError([&] { readRadiatePng(empty, {}, t0); }, empty, "empty file");

  const auto wrong_size = dir / "wrong_size.png";
  cv::imwrite(wrong_size.string(), cv::Mat(400, 576, CV_8UC1, cv::Scalar(7)));  // transposed
  expectFileError([&] { readRadiatePng(wrong_size, {}, t0); }, wrong_size,
                  "is 576 x 400 pixels; a RADIATE polar scan is 400 x 576");

  const auto boreas = dir / "boreas.png";
  writeBoreasPng(boreas, test::syntheticScan(400, 1712, 7));
  expectFileError([&] { readRadiatePng(boreas, {}, t0); }, boreas, "is 1723 x 400 pixels");

  const auto colour = dir / "colour.png";
  cv::imwrite(colour.string(), cv::Mat(576, 400, CV_8UC3, cv::Scalar(0, 0, 0)));
  expectFileError([&] { readRadiatePng(colour, {}, t0); }, colour, "not an 8-bit grayscale PNG");

  // No timestamp file beside it, or a frame that is not in it, or not a frame number.
  const auto lonely = dir / "000003.png";
  test::writeBytes(lonely, bytes);
  expectFileError([&] { readRadiateScan(lonely); }, lonely, "no Navtech_Polar.txt");
  const auto stamps = dir / "Navtech_Polar.txt";
  const std::string two = "Frame: 000001 Time: 1574859771.744660272\nFrame: 000002 Time: 12.5\n";
  test::writeBytes(stamps, {two.begin(), two.end()});
  expectFileError([&] { readRadiateScan(lonely); }, lonely, "frame 3 is not in");
  const auto named = dir / "scan.png";
  test::writeBytes(named, bytes);
  expectFileError([&] { readRadiateScan(named); }, named, "named by its frame number");

  const std::string bad = "Frame: 000001 Time: 1574859771.744660272\nFrame 2 at noon\n";
  test::writeBytes(stamps, {bad.begin(), bad.end()});
  expectFileError([&] { readRadiateTimestamps(stamps); }, stamps.string() + ":2",
                  "expected 'Frame: N Time");
}

TEST(RadiatePng, OutOfRangeNumbersAndLongLinesGiveClearErrors) {
  // These threw std::out_of_range (std::stoll / std::stoi), or overflowed the nanosecond time
  // (undefined behaviour), instead of a ConfigError naming the line.
  const auto dir = test::scratchDir("radiate_range");
  const auto stamps = dir / "Navtech_Polar.txt";
  auto expectLineError = [&](const std::string& text, const std::string& fragment) {
    test::writeBytes(stamps, {text.begin(), text.end()});
    expectFileError([&] { readRadiateTimestamps(stamps); }, stamps.string() + ":1", fragment);
  };
  expectLineError("Frame: 1 Time: 99999999999999999999999\n", "is out of range (after the year 2255)");
  expectLineError("Frame: 1 Time: 9223372037.5\n", "is out of range");
  expectLineError("Frame: 12345678901 Time: 1574859771.5\n", "frame number 12345678901 is out of range");
  expectLineError("Frame: 1 Time: " + std::string(100000, '7') + "\n", "line of 100015 characters");
  // Leading zeros are not significant; the largest accepted values read exactly.
  const std::string edge = "Frame: 000000000999999999 Time: 0009000000000.999999999\n";
  test::writeBytes(stamps, {edge.begin(), edge.end()});
  const auto read = readRadiateTimestamps(stamps);
  ASSERT_EQ(read.size(), 1u);
  EXPECT_EQ(read.at(999999999).ns, 9000000000999999999LL);

  const auto bytes = test::readBytes(test::radiateDir() / "000001.png");
  const auto long_name = dir / "123456789012.png";
  test::writeBytes(long_name, bytes);
  expectFileError([&] { readRadiateScan(long_name); }, long_name, "frame number 123456789012 is out of range");
}

}  // namespace
}  // namespace rtr::sensors
