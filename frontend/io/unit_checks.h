#pragma once

#include "frontend/io/recorded_run.h"

#include <limits>
#include <string>

namespace stripeslam {

// Bounds that catch a recorded run written in the wrong units (millimetres
// for metres, degrees for radians, microseconds for nanoseconds). The
// contract fixes the units; without these checks such a run would be
// smoothed into nonsense without a word.

// The largest magnitude a value can plausibly have in its contract unit,
// and what the writer probably did instead.
struct ValueLimit {
  double max_abs = std::numeric_limits<double>::infinity();
  const char* likely_mistake = "";  // e.g. "degrees instead of radians?"
};

// Throws InputError naming `path`, `line` and `what` when |value| exceeds
// the limit.
void CheckValueLimit(const std::string& path,
                     int line,
                     const std::string& what,
                     double value,
                     const ValueLimit& limit);

// Checks across files: the camera frames' spacing against
// cam0/sensor.yaml's rate_hz, each sampled series (joints0, ground0,
// odom0) covering the frames on the one nanosecond clock, cmd0 starting
// before the last frame, and odom0 moving at a speed a robot can have.
// Throws InputError naming the file.
void CheckRunTiming(const RecordedRun& run);

}  // namespace stripeslam
