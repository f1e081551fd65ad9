#include "backend/output/text_format.h"

#include <charconv>
#include <cmath>

namespace stripeslam {

std::string FormatDouble(double value) {
  if (value == 0.0) return "0";  // also turns -0 into 0
  if (!std::isfinite(value))
    return std::isnan(value) ? "nan" : (value > 0 ? "inf" : "-inf");
  char buffer[32];
  const auto result = std::to_chars(buffer, buffer + sizeof(buffer), value);
  return std::string(buffer, result.ptr);
}

}  // namespace stripeslam
