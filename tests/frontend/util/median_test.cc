#include "frontend/util/median.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdint>
#include <vector>

namespace stripeslam {
namespace {

TEST(Median, UpperMedianIsTheMiddleOfTheSortedValues) {
  EXPECT_EQ(UpperMedian(std::vector<double>{5, 1, 3}), 3);
  // Even count: the upper of the two middle values.
  EXPECT_EQ(UpperMedian(std::vector<double>{4, 1, 3, 2}), 3);
  EXPECT_EQ(UpperMedian(std::vector<int64_t>{7}), 7);
  EXPECT_EQ(UpperMedian(std::vector<int64_t>{9, 9, 1, 9, 1}), 9);
}

TEST(Median, InPlaceLeavesTheSameValues) {
  std::vector<double> values{8, 2, 6, 4, 0};
  EXPECT_EQ(UpperMedianInPlace(&values), 4);
  std::vector<double> sorted = values;
  std::sort(sorted.begin(), sorted.end());
  EXPECT_EQ(sorted, (std::vector<double>{0, 2, 4, 6, 8}));
}

TEST(Median, TextbookMedianAveragesTheTwoMiddleValues) {
  EXPECT_DOUBLE_EQ(Median({4, 1, 3, 2}), 2.5);
  EXPECT_DOUBLE_EQ(Median({10, -2, 7, 7, 3, 100}), 7);
  EXPECT_DOUBLE_EQ(Median({-1, 5, 2}), 2);
  EXPECT_DOUBLE_EQ(Median({6, 2}), 4);
}

}  // namespace
}  // namespace stripeslam
