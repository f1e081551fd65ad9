// ReadPoseGraphFile (g2o, TORO, iSAM) on arbitrary bytes, in every format
// mode.
#include "frontend/io/input_error.h"
#include "frontend/io/pose_graph_file.h"
#include "tests/fuzz/fuzz_input_file.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace stripeslam;
  const std::string path = fuzz::WriteInputFile(data, size, ".g2o");
  for (const PoseGraphFileFormat format : {PoseGraphFileFormat::kAuto,
                                           PoseGraphFileFormat::kG2oOrToro,
                                           PoseGraphFileFormat::kIsam}) {
    try {
      PoseGraphReadStats stats;
      const PoseGraph2D graph = ReadPoseGraphFile(path, &stats, format);
      graph.AllIds();
    } catch (const InputError&) {
    }
  }
  return 0;
}
