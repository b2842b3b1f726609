// The submap point blob of the map store (mapping::decodeSubmapPoints): any bytes give points or a
// std::runtime_error (loadMap turns it into a MapStoreError naming the file and the submap). The
// blob's CRC is made valid for inputs long enough to hold a header, so mutations reach the varint
// decoder; a decoded blob re-encodes to the same bytes (the format is canonical) or to a
// canonicalised form that decodes to the same points.
#include <stdexcept>

#include "autonomy/mapping/submap.hpp"
#include "fuzz/fuzz_support.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  std::vector<std::uint8_t> blob(data, data + size);
  constexpr std::size_t kHeader = 16;
  if (blob.size() >= kHeader) {
    const std::uint32_t crc = rtr::mapping::crc32(std::span(blob).subspan(kHeader));
    for (int k = 0; k < 4; ++k) blob[12 + k] = static_cast<std::uint8_t>(crc >> (8 * k));
  }
  std::vector<rtr::Vec2> points;
  if (!rtr::fuzz::expectOnly<std::runtime_error>([&] { points = rtr::mapping::decodeSubmapPoints(blob); })) {
    return 0;
  }
  const auto again = rtr::mapping::decodeSubmapPoints(rtr::mapping::encodeSubmapPoints(points));
  const auto canonical = rtr::mapping::Submap::fromPoints(0, 0, points).points;
  if (again != canonical) {
    std::fprintf(stderr, "fuzz: re-encoding a decoded blob changed its points\n");
    std::abort();
  }
  return 0;
}
