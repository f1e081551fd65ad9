#include "frontend/io/csv_reader.h"

#include "frontend/io/input_error.h"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <sstream>

namespace stripeslam {
namespace {

std::vector<std::string> SplitComma(const std::string& line) {
  std::vector<std::string> fields;
  std::string field;
  std::istringstream stream(line);
  while (std::getline(stream, field, ',')) fields.push_back(Trim(field));
  if (!line.empty() && line.back() == ',') fields.push_back("");
  return fields;
}

std::string Joined(const std::vector<std::string>& names) {
  std::string text;
  for (size_t i = 0; i < names.size(); ++i) {
    if (i > 0) text += ",";
    text += names[i];
  }
  return text;
}

}  // namespace

std::string Trim(const std::string& text) {
  const char* space = " \t\r\n";
  const size_t begin = text.find_first_not_of(space);
  if (begin == std::string::npos) return "";
  const size_t end = text.find_last_not_of(space);
  return text.substr(begin, end - begin + 1);
}

bool ParseInt64(const std::string& text, int64_t* value) {
  if (text.empty()) return false;
  errno = 0;
  char* end = nullptr;
  const long long parsed = std::strtoll(text.c_str(), &end, 10);
  if (errno != 0 || end == text.c_str() || *end != '\0') return false;
  *value = parsed;
  return true;
}

bool ParseFiniteDouble(const std::string& text, double* value) {
  if (text.empty()) return false;
  char* end = nullptr;
  const double parsed = std::strtod(text.c_str(), &end);
  if (end == text.c_str() || *end != '\0' || !std::isfinite(parsed)) {
    return false;
  }
  *value = parsed;
  return true;
}

CsvFile ReadCsvFile(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw InputError(path, 0, "cannot open the file (missing?)");
  CsvFile csv;
  csv.path = path;
  std::string line;
  int line_number = 0;
  bool have_header = false;
  while (std::getline(in, line)) {
    ++line_number;
    const std::string trimmed = Trim(line);
    if (trimmed.empty()) continue;
    if (!have_header) {
      if (trimmed[0] != '#') {
        throw InputError(
            path, line_number, "expected a header line starting with '#'");
      }
      csv.header = SplitComma(Trim(trimmed.substr(1)));
      have_header = true;
      continue;
    }
    if (trimmed[0] == '#') continue;
    CsvRow row;
    row.line = line_number;
    row.fields = SplitComma(trimmed);
    if (row.fields.size() != csv.header.size()) {
      throw InputError(path,
                       line_number,
                       "expected " + std::to_string(csv.header.size()) +
                           " fields (" + Joined(csv.header) + "), found " +
                           std::to_string(row.fields.size()) +
                           " (truncated or malformed row?)");
    }
    csv.rows.push_back(std::move(row));
  }
  if (!have_header) throw InputError(path, 0, "empty file: no header line");
  return csv;
}

void ExpectHeader(const CsvFile& csv,
                  const std::vector<std::string>& expected) {
  // The contract lets writers append optional columns; the ones named here
  // must come first, with their units.
  if (csv.header.size() < expected.size() ||
      !std::equal(expected.begin(), expected.end(), csv.header.begin())) {
    throw InputError(csv.path,
                     1,
                     "wrong header '#" + Joined(csv.header) + "', expected '#" +
                         Joined(expected) + "' (names and units must match)");
  }
}

int64_t ParseInt64Field(const CsvFile& csv, const CsvRow& row, int column) {
  int64_t value = 0;
  if (!ParseInt64(row.fields[column], &value)) {
    throw InputError(csv.path,
                     row.line,
                     "column '" + csv.header[column] +
                         "' must be an integer, found '" + row.fields[column] +
                         "'");
  }
  return value;
}

double ParseDoubleField(const CsvFile& csv, const CsvRow& row, int column) {
  double value = 0;
  if (!ParseFiniteDouble(row.fields[column], &value)) {
    throw InputError(csv.path,
                     row.line,
                     "column '" + csv.header[column] +
                         "' must be a finite number, found '" +
                         row.fields[column] + "'");
  }
  return value;
}

}  // namespace stripeslam
