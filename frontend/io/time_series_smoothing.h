#pragma once

#include "frontend/io/time_series.h"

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

}  // namespace stripeslam
