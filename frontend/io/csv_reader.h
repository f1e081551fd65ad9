#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace stripeslam {

// One data row of a CSV file, split on commas, with its 1-based line number.
struct CsvRow {
  int line = 0;
  std::vector<std::string> fields;
};

// A CSV file in the recorded-run convention: one header line starting with
// '#', then rows; blank lines and later '#' lines are ignored.
struct CsvFile {
  std::string path;
  std::vector<std::string> header;  // column names, '#' and spaces trimmed
  std::vector<CsvRow> rows;
};

// Reads a CSV file. Throws InputError when it is missing or has no header,
// or when a row's field count differs from the header's.
CsvFile ReadCsvFile(const std::string& path);

// Throws InputError unless the header starts with `expected` (names and
// units); later columns are optional extensions and are left to the caller.
void ExpectHeader(const CsvFile& csv, const std::vector<std::string>& expected);

// Typed field parsers; throw InputError naming the file, line and column.
int64_t ParseInt64Field(const CsvFile& csv, const CsvRow& row, int column);
double ParseDoubleField(const CsvFile& csv, const CsvRow& row, int column);

// Parses a whole number or a finite decimal; false on anything else
// (trailing junk, empty, NaN, inf).
bool ParseInt64(const std::string& text, int64_t* value);
bool ParseFiniteDouble(const std::string& text, double* value);

// Trims ASCII whitespace from both ends.
std::string Trim(const std::string& text);

}  // namespace stripeslam
