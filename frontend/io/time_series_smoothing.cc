#include "frontend/io/time_series_smoothing.h"

#include "frontend/util/median.h"

#include <Eigen/Cholesky>

#include <algorithm>
#include <cmath>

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

namespace {

// 1.4826 x the median absolute value: the RMS of Gaussian values, robust
// to a few outliers (a glitch in the readings).
double RobustRms(std::vector<double> values) {
  if (values.empty()) return 0;
  for (double& v : values) v = std::abs(v);
  return 1.4826 * UpperMedianInPlace(&values);
}

TimeSeries Column(const TimeSeries& series, Eigen::Index c) {
  TimeSeries column;
  column.columns = {series.columns[static_cast<size_t>(c)]};
  column.timestamps_ns = series.timestamps_ns;
  column.values = series.values.col(c);
  return column;
}

}  // namespace

TimeSeries SmoothTimeSeriesAdaptively(
    const TimeSeries& series,
    const std::vector<double>& candidate_half_windows,
    std::vector<double>* chosen_half_windows) {
  TimeSeries smoothed = series;
  const auto n = static_cast<Eigen::Index>(series.size());
  if (chosen_half_windows) {
    chosen_half_windows->assign(static_cast<size_t>(series.num_columns()), 0);
  }
  if (n < 5) return smoothed;
  std::vector<double> spacing;
  for (size_t i = 1; i < series.size(); ++i) {
    spacing.push_back(1e-9 * static_cast<double>(series.timestamps_ns[i] -
                                                 series.timestamps_ns[i - 1]));
  }
  const double rate_hz = 1.0 / UpperMedianInPlace(&spacing);
  for (Eigen::Index c = 0; c < series.values.cols(); ++c) {
    const Eigen::VectorXd x = series.values.col(c);
    std::vector<double> fourth_differences;
    for (Eigen::Index i = 2; i + 2 < n; ++i) {
      fourth_differences.push_back(x(i - 2) - 4 * x(i - 1) + 6 * x(i) -
                                   4 * x(i + 1) + x(i + 2));
    }
    const double noise = RobustRms(fourth_differences) / std::sqrt(70.0);
    if (!(noise > 0)) continue;
    const double variance = noise * noise;
    double best_error = variance;  // the readings as they are
    const TimeSeries column = Column(series, c);
    for (const double half_window : candidate_half_windows) {
      const double samples = 2 * half_window * rate_hz + 1;
      if (samples < 5) continue;
      const double leverage = std::min(1.0, 2.25 / samples);
      const TimeSeries fit = SmoothTimeSeries(column, half_window);
      std::vector<double> residuals(static_cast<size_t>(n));
      for (Eigen::Index i = 0; i < n; ++i) {
        residuals[static_cast<size_t>(i)] = x(i) - fit.values(i, 0);
      }
      const double residual = RobustRms(residuals);
      const double motion_cut =
          std::max(0.0, residual * residual - variance * (1 - leverage));
      const double error = motion_cut + variance * leverage;
      if (error >= best_error) continue;
      best_error = error;
      smoothed.values.col(c) = fit.values.col(0);
      if (chosen_half_windows) {
        (*chosen_half_windows)[static_cast<size_t>(c)] = half_window;
      }
    }
  }
  return smoothed;
}

}  // namespace stripeslam
