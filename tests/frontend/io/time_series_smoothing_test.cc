#include "frontend/io/time_series_smoothing.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

namespace stripeslam {
namespace {

constexpr double kPi = 3.14159265358979323846;

// A head pan like the simulator's: 50 degrees, 6 s period.
double Pan(double t) { return 0.87 * std::sin(2 * kPi * t / 6.0); }

// 30 Hz samples with up to 3 ms of jitter, optionally noisy.
TimeSeries PanSeries(double noise_radians, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> jitter(-0.003, 0.003);
  std::normal_distribution<double> noise(0.0, noise_radians);
  TimeSeries series;
  series.columns = {"head_pan", "constant"};
  const int n = 300;
  series.values.resize(n, 2);
  for (int i = 0; i < n; ++i) {
    const double t = i / 30.0 + jitter(rng);
    series.timestamps_ns.push_back(static_cast<int64_t>(std::llround(t * 1e9)));
    series.values(i, 0) = Pan(t) + (noise_radians > 0 ? noise(rng) : 0.0);
    series.values(i, 1) = 0.5;
  }
  return series;
}

double RmsError(const TimeSeries& series) {
  double sum = 0;
  for (size_t i = 0; i < series.size(); ++i) {
    const double e = series.values(static_cast<Eigen::Index>(i), 0) -
                     Pan(series.timestamps_ns[i] * 1e-9);
    sum += e * e;
  }
  return std::sqrt(sum / series.size());
}

TEST(TimeSeriesSmoothing, AveragesEncoderNoise) {
  const double noise = 0.0035;  // 0.2 degrees
  const TimeSeries raw = PanSeries(noise, 7);
  const TimeSeries smoothed = SmoothTimeSeries(raw, 0.2);
  EXPECT_NEAR(RmsError(raw), noise, 0.15 * noise);
  // 13 samples per quadratic: the noise falls to about half.
  EXPECT_LT(RmsError(smoothed), 0.6 * noise);
}

TEST(TimeSeriesSmoothing, KeepsSweepsAndTurnarounds) {
  const TimeSeries smoothed = SmoothTimeSeries(PanSeries(0.0, 3), 0.2);
  double worst = 0;
  for (size_t i = 0; i < smoothed.size(); ++i) {
    const double e = smoothed.values(static_cast<Eigen::Index>(i), 0) -
                     Pan(smoothed.timestamps_ns[i] * 1e-9);
    worst = std::max(worst, std::abs(e));
    EXPECT_NEAR(smoothed.values(static_cast<Eigen::Index>(i), 1), 0.5, 1e-12);
  }
  // The series ends mid-sweep, where the window is one-sided: still a
  // fraction of the encoder noise.
  EXPECT_LT(worst, 5e-4);
}

TEST(TimeSeriesSmoothing, ZeroWindowOrTooFewSamplesKeepTheReadings) {
  const TimeSeries raw = PanSeries(0.0035, 11);
  const TimeSeries same = SmoothTimeSeries(raw, 0.0);
  EXPECT_EQ(same.values, raw.values);
  // A 20 ms half window holds at most two 30 Hz samples.
  const TimeSeries narrow = SmoothTimeSeries(raw, 0.02);
  EXPECT_EQ(narrow.values, raw.values);
}

}  // namespace
}  // namespace stripeslam
