#include "frontend/io/time_series.h"

#include "frontend/geometry/angle.h"

#include <algorithm>
#include <cmath>

namespace stripeslam {

size_t TimeSeries::IndexAtOrBefore(int64_t timestamp_ns) const {
  auto it = std::upper_bound(
      timestamps_ns.begin(), timestamps_ns.end(), timestamp_ns);
  if (it == timestamps_ns.begin()) return 0;
  return static_cast<size_t>(it - timestamps_ns.begin()) - 1;
}

Eigen::VectorXd TimeSeries::At(int64_t timestamp_ns) const {
  if (timestamp_ns <= timestamps_ns.front()) return values.row(0).transpose();
  if (timestamp_ns >= timestamps_ns.back()) {
    return values.row(values.rows() - 1).transpose();
  }
  const size_t i = IndexAtOrBefore(timestamp_ns);
  const double t0 = static_cast<double>(timestamps_ns[i]);
  const double t1 = static_cast<double>(timestamps_ns[i + 1]);
  const double w = (static_cast<double>(timestamp_ns) - t0) / (t1 - t0);
  return ((1.0 - w) * values.row(i) + w * values.row(i + 1)).transpose();
}

void UnwrapColumn(int column, Eigen::MatrixXd* values) {
  for (Eigen::Index i = 1; i < values->rows(); ++i) {
    const double previous = (*values)(i - 1, column);
    const double step = NormalizeAngle((*values)(i, column) - previous);
    (*values)(i, column) = previous + step;
  }
}

}  // namespace stripeslam
