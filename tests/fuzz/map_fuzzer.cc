// The PGM + YAML map reader (map_server's rules) on arbitrary bytes. The
// first byte picks the part: even, the map YAML; odd, the PGM image, then
// map_server's rules in every mode on what was read.
#include "backend/map/map_reader.h"
#include "frontend/io/input_error.h"

#include <cstdint>
#include <string>

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace stripeslam;
  if (size == 0) return 0;
  const std::string bytes(reinterpret_cast<const char*>(data) + 1, size - 1);
  try {
    if (data[0] % 2 == 0) {
      const RosMap map = ParseRosMapYaml(bytes, "maps/map.yaml");
      if (map.image_path.empty() || !(map.resolution_meters > 0)) {
        __builtin_trap();  // the parser let a bad map through
      }
    } else {
      const PgmImage image = ParsePgm(bytes, "map.pgm");
      for (const RosMapMode mode :
           {RosMapMode::kTrinary, RosMapMode::kScale, RosMapMode::kRaw}) {
        RosMap map;
        map.mode = mode;
        map.negate = (data[0] & 2) != 0;
        map.occupied_thresh = 0.65;
        map.free_thresh = 0.196;
        map.resolution_meters = 0.05;
        ApplyMapServerRules(image, &map);
        if (map.values.size() !=
            static_cast<size_t>(map.width) * static_cast<size_t>(map.height)) {
          __builtin_trap();
        }
        map.StateAt(map.width - 1, map.height - 1);
      }
    }
  } catch (const InputError&) {
  }
  return 0;
}
