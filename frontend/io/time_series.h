#pragma once

#include <Eigen/Core>

#include <cstdint>
#include <string>
#include <vector>

namespace stripeslam {

// Samples of a vector-valued signal at strictly increasing timestamps,
// interpolated linearly in between and held constant beyond the ends.
// Angle columns must be unwrapped (continuous) for interpolation to be
// right; readers unwrap them.
struct TimeSeries {
  std::vector<std::string> columns;  // names, without the timestamp column
  std::vector<int64_t> timestamps_ns;
  Eigen::MatrixXd values;  // one row per sample, one column per name

  size_t size() const { return timestamps_ns.size(); }
  bool empty() const { return timestamps_ns.empty(); }
  int num_columns() const { return static_cast<int>(columns.size()); }

  // The value at `timestamp_ns` (requires a non-empty series).
  Eigen::VectorXd At(int64_t timestamp_ns) const;
  // Index of the last sample at or before the time (0 if before all).
  size_t IndexAtOrBefore(int64_t timestamp_ns) const;
};

// Makes an angle column continuous by adding multiples of 2 pi.
void UnwrapColumn(int column, Eigen::MatrixXd* values);

}  // namespace stripeslam
