// ReadCsvFile and the typed field parsers on arbitrary bytes. InputError is
// the expected answer to bad input; anything else escaping is a bug.
#include "frontend/io/csv_reader.h"
#include "frontend/io/input_error.h"
#include "tests/fuzz/fuzz_input_file.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace stripeslam;
  const std::string path = fuzz::WriteInputFile(data, size, ".csv");
  try {
    const CsvFile csv = ReadCsvFile(path);
    for (const CsvRow& row : csv.rows) {
      for (size_t column = 0; column < row.fields.size(); ++column) {
        try {
          ParseInt64Field(csv, row, static_cast<int>(column));
        } catch (const InputError&) {
        }
        try {
          ParseDoubleField(csv, row, static_cast<int>(column));
        } catch (const InputError&) {
        }
      }
    }
    ExpectHeader(csv, {"timestamp [ns]", "x [m]"});
  } catch (const InputError&) {
  }
  return 0;
}
