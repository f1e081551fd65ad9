#include "frontend/util/significant_digits.h"

#include <cstdio>
#include <cstdlib>

namespace stripeslam {

std::string SignificantText(double value, int digits) {
  char buffer[40];
  std::snprintf(buffer, sizeof(buffer), "%.*g", digits, value);
  return buffer;
}

double RoundToSignificant(double value, int digits) {
  return std::strtod(SignificantText(value, digits).c_str(), nullptr);
}

}  // namespace stripeslam
