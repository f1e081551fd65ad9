#include "frontend/io/time_series_smoothing.h"

#include <Eigen/Cholesky>

namespace stripeslam {

TimeSeries SmoothTimeSeries(const TimeSeries& series,
                            double half_window_seconds) {
  TimeSeries smoothed = series;
  if (!(half_window_seconds > 0) || series.size() < 5) return smoothed;
  const auto half_window_ns = static_cast<int64_t>(half_window_seconds * 1e9);
  const size_t n = series.size();
  size_t first = 0;  // first sample inside the window of sample i
  size_t last = 0;   // one past the last sample inside it
  for (size_t i = 0; i < n; ++i) {
    const int64_t t = series.timestamps_ns[i];
    while (series.timestamps_ns[first] < t - half_window_ns) ++first;
    while (last < n && series.timestamps_ns[last] <= t + half_window_ns) {
      ++last;
    }
    if (last - first < 5) continue;
    // Normal equations in tau = (t_j - t_i) / half window, which keeps the
    // 3x3 system well conditioned at any sample rate.
    Eigen::Matrix3d ata = Eigen::Matrix3d::Zero();
    Eigen::MatrixXd aty = Eigen::MatrixXd::Zero(3, series.values.cols());
    for (size_t j = first; j < last; ++j) {
      const double tau = static_cast<double>(series.timestamps_ns[j] - t) /
                         static_cast<double>(half_window_ns);
      const Eigen::Vector3d a(1.0, tau, tau * tau);
      ata += a * a.transpose();
      aty += a * series.values.row(static_cast<Eigen::Index>(j));
    }
    const Eigen::MatrixXd coefficients = ata.ldlt().solve(aty);
    smoothed.values.row(static_cast<Eigen::Index>(i)) = coefficients.row(0);
  }
  return smoothed;
}

}  // namespace stripeslam
