#include "frontend/io/time_series_smoothing.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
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

// A window per column from the readings themselves: wide for the slow
// sweep, none for the noise-free constant column.
TEST(TimeSeriesSmoothing, AdaptiveWindowsFollowTheNoiseAndTheMotion) {
  const std::vector<double> ladder = {0.05, 0.1, 0.2, 0.4, 0.8};
  const double noise = 0.0035;
  std::vector<double> chosen;
  const TimeSeries raw = PanSeries(noise, 5);
  const TimeSeries smoothed = SmoothTimeSeriesAdaptively(raw, ladder, &chosen);
  ASSERT_EQ(chosen.size(), 2u);
  std::printf("chosen %.2f s, error %.5f\n", chosen[0], RmsError(smoothed));
  EXPECT_GE(chosen[0], 0.2);
  EXPECT_LT(RmsError(smoothed), 0.5 * noise);
  EXPECT_EQ(chosen[1], 0.0);
  EXPECT_EQ(smoothed.values.col(1), raw.values.col(1));
}

// A head that nods four times a second: a wide window would cut the nods,
// so the choice stays narrow and the result is never worse than the
// readings.
TEST(TimeSeriesSmoothing, AdaptiveWindowsKeepFastMotion) {
  std::mt19937 rng(9);
  std::normal_distribution<double> noise(0.0, 0.0035);
  TimeSeries raw;
  raw.columns = {"head_tilt"};
  const int n = 600;
  raw.values.resize(n, 1);
  const auto tilt = [](double t) { return 0.4 * std::sin(2 * kPi * 4 * t); };
  for (int i = 0; i < n; ++i) {
    raw.timestamps_ns.push_back(static_cast<int64_t>(i * 1e9 / 100));
    raw.values(i, 0) = tilt(i / 100.0) + noise(rng);
  }
  std::vector<double> chosen;
  const TimeSeries smoothed =
      SmoothTimeSeriesAdaptively(raw, {0.05, 0.1, 0.2, 0.4}, &chosen);
  std::printf("chosen %.2f s\n", chosen[0]);
  EXPECT_LE(chosen[0], 0.05);
  double raw_error = 0, smoothed_error = 0;
  for (int i = 0; i < n; ++i) {
    raw_error += std::pow(raw.values(i, 0) - tilt(i / 100.0), 2);
    smoothed_error += std::pow(smoothed.values(i, 0) - tilt(i / 100.0), 2);
  }
  EXPECT_LE(smoothed_error, raw_error);
  // The 0.2 s window this test's slow twin takes would have cut the nods.
  const TimeSeries wide = SmoothTimeSeries(raw, 0.2);
  double wide_error = 0;
  for (int i = 0; i < n; ++i) {
    wide_error += std::pow(wide.values(i, 0) - tilt(i / 100.0), 2);
  }
  EXPECT_GT(wide_error, 10 * raw_error);
}

}  // namespace
}  // namespace stripeslam
