#pragma once

#include <algorithm>
#include <cassert>
#include <vector>

namespace stripeslam {

// The element at index n / 2 of the sorted values (for an even count the
// upper of the two middle ones), found by partial sorting in O(n): the
// median the robust scales and typical spacings here are taken with.
// Reorders `values`, which must not be empty.
template <typename T>
T UpperMedianInPlace(std::vector<T>* values) {
  assert(!values->empty());
  const auto middle = values->begin() + static_cast<long>(values->size() / 2);
  std::nth_element(values->begin(), middle, values->end());
  return *middle;
}

template <typename T>
T UpperMedian(std::vector<T> values) {
  return UpperMedianInPlace(&values);
}

// The textbook median: the mean of the two middle values for an even
// count. `values` must not be empty.
inline double Median(std::vector<double> values) {
  const double upper = UpperMedianInPlace(&values);
  if (values.size() % 2) return upper;
  // After nth_element the lower middle is the largest of the first half.
  const auto lower_half_end =
      values.begin() + static_cast<long>(values.size() / 2);
  return 0.5 * (*std::max_element(values.begin(), lower_half_end) + upper);
}

}  // namespace stripeslam
