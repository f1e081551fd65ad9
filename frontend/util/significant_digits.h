#pragma once

#include <string>

namespace stripeslam {

// `value` written with `digits` significant decimal digits ("%.*g"): the
// form outputs use where a solver's last digits vary from run to run, or
// carry no information.
std::string SignificantText(double value, int digits);

// `value` rounded to `digits` significant decimal digits (the number that
// SignificantText writes), for outputs that store doubles (report.json).
double RoundToSignificant(double value, int digits);

}  // namespace stripeslam
