#include "frontend/util/significant_digits.h"

#include <gtest/gtest.h>

#include <cmath>

namespace stripeslam {
namespace {

TEST(SignificantDigits, WritesTheGivenNumberOfDigits) {
  EXPECT_EQ(SignificantText(0.0123456789, 3), "0.0123");
  EXPECT_EQ(SignificantText(-0.9716, 3), "-0.972");
  EXPECT_EQ(SignificantText(123456.0, 2), "1.2e+05");
  EXPECT_EQ(SignificantText(0.035, 12), "0.035");
}

TEST(SignificantDigits, RoundsToTheNumberItWrites) {
  EXPECT_DOUBLE_EQ(RoundToSignificant(0.00996231749, 6), 0.00996232);
  EXPECT_DOUBLE_EQ(RoundToSignificant(-0.94549, 3), -0.945);
  // Values that differ past the kept digits (a solver's last bits) round
  // to the same number.
  EXPECT_EQ(RoundToSignificant(0.1 + 0.2, 6), RoundToSignificant(0.3, 6));
  EXPECT_EQ(RoundToSignificant(0, 6), 0);
  EXPECT_TRUE(std::isnan(RoundToSignificant(std::nan(""), 6)));
}

}  // namespace
}  // namespace stripeslam
