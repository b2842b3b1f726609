// Boreas polar radar PNGs (sensors::readBoreasPng): any bytes give a RadarScan or a
// rtr::ConfigError naming the file. Each input is read as it is and, when that changes it, with its
// PNG chunk CRCs repaired, so mutated image data reaches the decoder.
#include "autonomy/common/config_error.hpp"
#include "fuzz/fuzz_support.hpp"
#include "sensors/radar/boreas_png.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  // A Boreas-style name: the scan stamp comes from it.
  static const auto file = rtr::fuzz::scratchDir("boreas_png") / "1606417230036848.png";
  std::vector<std::uint8_t> bytes(data, data + size);
  const rtr::sensors::BoreasFormat format;
  for (int pass = 0; pass < 2; ++pass) {
    if (pass == 1 && !rtr::fuzz::repairPngCrcs(bytes)) break;
    rtr::fuzz::writeFile(file, bytes);
    rtr::fuzz::expectOnly<rtr::ConfigError>([&] {
      const rtr::RadarScan scan = rtr::sensors::readBoreasPng(file, format);
      if (scan.power.size() != static_cast<std::size_t>(scan.numAzimuths()) * scan.num_bins) std::abort();
    });
  }
  return 0;
}
