// The readers of OUT/result/ (what `stripeslam export` reads): the binary
// scan and graph blocks and the exact trajectory CSV. The first byte picks
// the reader.
#include "backend/output/saved_result.h"
#include "backend/output/trajectory_files.h"
#include "frontend/io/input_error.h"

#include <cstdint>
#include <string>

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace stripeslam;
  if (size == 0) return 0;
  const std::string bytes(reinterpret_cast<const char*>(data) + 1, size - 1);
  try {
    switch (data[0] % 3) {
      case 0:
        DecodeScans(bytes, "scans.bin");
        break;
      case 1:
        DecodePoseGraph(bytes, "graph.bin");
        break;
      default:
        ParseTrajectoryCsv(bytes, "trajectory.csv");
        break;
    }
  } catch (const InputError&) {
  }
  return 0;
}
