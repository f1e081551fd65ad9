#pragma once

#include <string>

namespace stripeslam {

// The shortest decimal that reads back to the same double ("0.05", not
// "0.050000000000000003"), so text outputs round-trip exactly.
std::string FormatDouble(double value);

}  // namespace stripeslam
