// ReadCarmenLog on arbitrary bytes (plain, or gzip / bzip2 by magic bytes).
#include "frontend/io/carmen_log.h"
#include "frontend/io/input_error.h"
#include "tests/fuzz/fuzz_input_file.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace stripeslam;
  const std::string path = fuzz::WriteInputFile(data, size, ".log");
  try {
    ReadCarmenLog(path);
  } catch (const InputError&) {
  }
  return 0;
}
