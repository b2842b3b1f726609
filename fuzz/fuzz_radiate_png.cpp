// RADIATE polar radar PNGs with their Navtech_Polar.txt timestamps (sensors::readRadiateScan and
// readRadiateTimestamps): any bytes give a RadarScan or a rtr::ConfigError.
// Input layout: a 2-byte little-endian length L, L bytes of Navtech_Polar.txt, then the PNG of frame
// 000001 (read as it is and, when that changes it, with its chunk CRCs repaired).
#include "autonomy/common/config_error.hpp"
#include "fuzz/fuzz_support.hpp"
#include "sensors/radar/radiate_png.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const auto dir = rtr::fuzz::scratchDir("radiate_png") / "radar";
  if (size < 2) return -1;
  const std::size_t text_size = std::min<std::size_t>(size - 2, data[0] | (std::size_t{data[1]} << 8));
  const std::uint8_t* text = data + 2;
  std::vector<std::uint8_t> png(text + text_size, data + size);
  rtr::fuzz::writeFile(dir / "Navtech_Polar.txt", text, text_size);
  rtr::fuzz::expectOnly<rtr::ConfigError>([&] { (void)rtr::sensors::readRadiateTimestamps(dir / "Navtech_Polar.txt"); });
  for (int pass = 0; pass < 2; ++pass) {
    if (pass == 1 && !rtr::fuzz::repairPngCrcs(png)) break;
    rtr::fuzz::writeFile(dir / "000001.png", png);
    rtr::fuzz::expectOnly<rtr::ConfigError>([&] { (void)rtr::sensors::readRadiateScan(dir / "000001.png"); });
  }
  return 0;
}
