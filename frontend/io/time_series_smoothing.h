#pragma once

#include "frontend/io/time_series.h"

#include <vector>

namespace stripeslam {

// The series with every sample replaced by a local quadratic fitted (least
// squares, all columns at once) to the samples within `half_window_seconds`
// of it: a Savitzky-Golay filter on uneven timestamps. Encoder noise is
// white from sample to sample while the head moves smoothly, so the fit
// averages the noise and keeps sweeps and their turnarounds (a quadratic
// follows a turn; a moving average would cut it short). Samples with fewer
// than five neighbours in the window, and a half window <= 0, are kept as
// they are.
TimeSeries SmoothTimeSeries(const TimeSeries& series,
                            double half_window_seconds);

// Each column smoothed with its own half window: the one of
// `candidate_half_windows` (or none) with the least estimated error,
// noise left (sigma^2 times the fit's leverage, ~2.25 / samples in the
// window) plus motion cut (what the residual reading - fit holds beyond
// the noise). The noise sigma comes from fourth differences (white noise
// gives them a variance of 70 sigma^2; smooth motion next to nothing at
// tens of Hz, even a head nodding twice a second). A column without noise
// keeps its readings. `chosen_half_windows` (optional) receives each
// column's window (0: none).
TimeSeries SmoothTimeSeriesAdaptively(
    const TimeSeries& series,
    const std::vector<double>& candidate_half_windows,
    std::vector<double>* chosen_half_windows = nullptr);

// The half windows [s] "auto" smoothing of robot readings chooses among:
// from a couple of samples at tens of Hz to most of a head sweep.
inline const std::vector<double> kAutoSmoothingHalfWindows = {
    0.05, 0.1, 0.2, 0.4, 0.8};

}  // namespace stripeslam
