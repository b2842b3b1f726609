// The SQLite teach-map store (mapping::loadMap): any bytes give a TeachMap or a
// mapping::MapStoreError naming the file. loadMap opens read-write (it recovers a crash log), so
// each input is written afresh and any -wal / -shm files left by the previous input are removed.
#include "autonomy/mapping/map_store.hpp"
#include "fuzz/fuzz_support.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const auto file = rtr::fuzz::scratchDir("map_store") / "map.sqlite";
  std::error_code ec;
  for (const char* suffix : {"-wal", "-shm", "-journal"}) {
    rtr::fuzz::fs::remove(rtr::fuzz::fs::path(file.string() + suffix), ec);
  }
  rtr::fuzz::writeFile(file, data, size);
  rtr::fuzz::expectOnly<rtr::mapping::MapStoreError>([&] {
    const rtr::mapping::TeachMap map = rtr::mapping::loadMap(file);
    (void)map.teachLengthM();
  });
  return 0;
}
