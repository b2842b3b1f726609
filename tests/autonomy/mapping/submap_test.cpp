#include <gtest/gtest.h>

#include <cstring>

#include "autonomy/common/random.hpp"
#include "autonomy/mapping/submap.hpp"

namespace rtr::mapping {
namespace {

std::vector<Vec2> randomPoints(std::size_t n, std::uint64_t seed) {
  Rng rng = makeRng(seed, "test/submap/points");
  std::vector<Vec2> pts(n);
  for (auto& p : pts) p = Vec2(rng.uniform(-80, 80), rng.uniform(-80, 80));
  return pts;
}

TEST(Submap, FromPointsQuantisesSortsAndDeduplicates) {
  const std::vector<Vec2> pts = {{1.004, 2.0}, {-3.0, 0.5}, {1.0, 2.0041}, {400.0, 0.0}, {0.0, std::nan("")}};
  const Submap s = Submap::fromPoints(3, 7, pts);
  EXPECT_EQ(s.id, 3);
  EXPECT_EQ(s.vertex_id, 7);
  ASSERT_EQ(s.points.size(), 2u);  // the two 1 cm neighbours merge; out-of-range and NaN dropped
  EXPECT_DOUBLE_EQ(s.points[0].x(), -300 * 0.01);
  EXPECT_DOUBLE_EQ(s.points[1].x(), 100 * 0.01);
  EXPECT_DOUBLE_EQ(s.points[1].y(), 200 * 0.01);
}

TEST(Submap, CodecRoundTripIsBitExact) {
  const Submap s = Submap::fromPoints(0, 0, randomPoints(3000, 1));
  const auto blob = encodeSubmapPoints(s.points);
  const auto back = decodeSubmapPoints(blob);
  ASSERT_EQ(back.size(), s.points.size());
  EXPECT_EQ(std::memcmp(back.data(), s.points.data(), back.size() * sizeof(Vec2)), 0);
  // Compact: well under the 4 bytes per point of raw int16 pairs.
  EXPECT_LT(static_cast<double>(blob.size()) / s.points.size(), 3.5);
}

TEST(Submap, CodecHandlesEmptyAndExtremeCoordinates) {
  EXPECT_TRUE(decodeSubmapPoints(encodeSubmapPoints({})).empty());
  const Submap s = Submap::fromPoints(0, 0, std::vector<Vec2>{{-327.67, 327.67}, {327.67, -327.67}, {0, 0}});
  const auto back = decodeSubmapPoints(encodeSubmapPoints(s.points));
  ASSERT_EQ(back.size(), 3u);
  EXPECT_EQ(std::memcmp(back.data(), s.points.data(), back.size() * sizeof(Vec2)), 0);
}

TEST(Submap, CorruptBlobsAreRejectedWithAReason) {
  const Submap s = Submap::fromPoints(0, 0, randomPoints(100, 2));
  auto blob = encodeSubmapPoints(s.points);
  auto flipped = blob;
  flipped[blob.size() / 2] ^= 0x10;
  EXPECT_THROW(
      {
        try {
          decodeSubmapPoints(flipped);
        } catch (const std::runtime_error& e) {
          EXPECT_STREQ(e.what(), "submap blob checksum mismatch");
          throw;
        }
      },
      std::runtime_error);
  auto bad_magic = blob;
  bad_magic[0] = 'X';
  EXPECT_THROW(decodeSubmapPoints(bad_magic), std::runtime_error);
  auto newer = blob;
  newer[4] = 2;
  try {
    decodeSubmapPoints(newer);
    FAIL();
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("format version 2 is not supported"), std::string::npos) << e.what();
  }
  EXPECT_THROW(decodeSubmapPoints(std::span(blob).first(10)), std::runtime_error);
}

/// A blob of raw (x increment, zigzag y) varint pairs with a valid header and checksum.
std::vector<std::uint8_t> rawBlob(const std::vector<std::pair<std::uint32_t, std::uint32_t>>& cells) {
  std::vector<std::uint8_t> payload;
  auto put = [&](std::uint32_t v) {
    while (v >= 0x80) {
      payload.push_back(static_cast<std::uint8_t>(v | 0x80));
      v >>= 7;
    }
    payload.push_back(static_cast<std::uint8_t>(v));
  };
  for (const auto& [dx, zy] : cells) {
    put(dx);
    put(zy);
  }
  std::vector<std::uint8_t> blob{'R', 'S', 'M', '1', 1, 0, 0, 0};
  const auto n = static_cast<std::uint32_t>(cells.size());
  const std::uint32_t crc = crc32(payload);
  for (int k = 0; k < 4; ++k) blob.push_back(static_cast<std::uint8_t>(n >> (8 * k)));
  for (int k = 0; k < 4; ++k) blob.push_back(static_cast<std::uint8_t>(crc >> (8 * k)));
  blob.insert(blob.end(), payload.begin(), payload.end());
  return blob;
}

std::string decodeError(const std::vector<std::uint8_t>& blob) {
  try {
    decodeSubmapPoints(blob);
  } catch (const std::runtime_error& e) {
    return e.what();
  }
  return "(no error)";
}

TEST(Submap, NonCanonicalBlobsWithAValidChecksumAreRejected) {
  // x starts at -32768 cm: an increment of 32768 is x = 0; zigzag 2 is y = 1, 1 is y = -1.
  EXPECT_EQ(decodeSubmapPoints(rawBlob({{32768, 2}, {0, 4}})).size(), 2u);
  EXPECT_EQ(decodeError(rawBlob({{32768, 4}, {0, 2}})), "submap blob points are not sorted (point 1)");
  EXPECT_EQ(decodeError(rawBlob({{32768, 2}, {0, 2}})), "submap blob points are not sorted (point 1)");
  EXPECT_EQ(decodeError(rawBlob({{0, 0}})), "submap blob point 0 lies beyond +/-327.67 m");
  EXPECT_EQ(decodeError(rawBlob({{32768, 2 * 40000}})), "submap blob point 0 lies beyond +/-327.67 m");
  // Increments that overflowed a 32-bit x (undefined behaviour) before x was 64-bit.
  EXPECT_EQ(decodeError(rawBlob({{0xFFFFFFFFu, 0}, {0xFFFFFFFFu, 0}})), "submap blob point 0 lies beyond +/-327.67 m");
}

TEST(Submap, Crc32MatchesTheStandardCheckValue) {
  const std::string s = "123456789";
  EXPECT_EQ(crc32(std::span(reinterpret_cast<const std::uint8_t*>(s.data()), s.size())), 0xCBF43926u);
}

}  // namespace
}  // namespace rtr::mapping
