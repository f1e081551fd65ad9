// The YAML readers of a recorded run (run.yaml, cam0/sensor.yaml,
// laser0/sensor.yaml) and calibration.yaml on arbitrary bytes.
#include "frontend/io/calibration_file.h"
#include "frontend/io/input_error.h"
#include "frontend/io/recorded_run.h"
#include "tests/fuzz/fuzz_input_file.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace stripeslam;
  const std::string path = fuzz::WriteInputFile(data, size, ".yaml");
  try {
    ReadRunConfig(path);
  } catch (const InputError&) {
  }
  try {
    ReadCameraSensor(path);
  } catch (const InputError&) {
  }
  try {
    ReadLaserSensor(path);
  } catch (const InputError&) {
  }
  try {
    ReadCalibrationFile(path);
  } catch (const InputError&) {
  }
  return 0;
}
