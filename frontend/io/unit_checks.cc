#include "frontend/io/unit_checks.h"

#include "frontend/io/input_error.h"
#include "frontend/util/median.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <sstream>
#include <vector>

namespace stripeslam {
namespace {

namespace fs = std::filesystem;

std::string Text(double value) {
  std::ostringstream s;
  s << value;
  return s.str();
}

// A sampled series must span at least half the frames: readers
// interpolate it to each frame and hold its ends beyond them.
void CheckCoversFrames(const RecordedRun& run,
                       const TimeSeries& series,
                       const std::string& file) {
  const int64_t first = series.timestamps_ns.front();
  const int64_t last = series.timestamps_ns.back();
  const auto inside =
      std::count_if(run.frames.begin(), run.frames.end(), [&](const auto& f) {
        return f.timestamp_ns >= first && f.timestamp_ns <= last;
      });
  if (series.size() >= 2 && 2 * inside < static_cast<long>(run.frames.size())) {
    throw InputError(
        (fs::path(run.path) / file).string(),
        0,
        "its timestamps (" + std::to_string(first) + " to " +
            std::to_string(last) + ") cover " + std::to_string(inside) +
            " of the " + std::to_string(run.frames.size()) +
            " camera frames (" +
            std::to_string(run.frames.front().timestamp_ns) + " to " +
            std::to_string(run.frames.back().timestamp_ns) +
            "); every file must use the one clock, in nanoseconds");
  }
}

}  // namespace

void CheckValueLimit(const std::string& path,
                     int line,
                     const std::string& what,
                     double value,
                     const ValueLimit& limit) {
  if (std::abs(value) <= limit.max_abs) return;
  throw InputError(path,
                   line,
                   what + " is " + Text(value) + ", beyond any plausible " +
                       Text(limit.max_abs) + " (" + limit.likely_mistake +
                       "); recorded runs are in metres, radians and seconds "
                       "(docs/formats.md)");
}

void CheckRunTiming(const RecordedRun& run) {
  const std::string cam0 = (fs::path(run.path) / "cam0" / "data.csv").string();
  if (run.camera.rate_hz > 0 && run.frames.size() >= 3) {
    std::vector<int64_t> gaps;
    for (size_t i = 1; i < run.frames.size(); ++i) {
      gaps.push_back(run.frames[i].timestamp_ns -
                     run.frames[i - 1].timestamp_ns);
    }
    const double median_s =
        1e-9 * static_cast<double>(UpperMedianInPlace(&gaps));
    const double ratio = median_s * run.camera.rate_hz;
    // Dropped frames double or triple the gap; a wrong unit is 1000x.
    if (ratio < 0.05 || ratio > 20) {
      throw InputError(cam0,
                       0,
                       "frames are a median " + Text(median_s * 1e3) +
                           " ms apart but cam0/sensor.yaml says rate_hz " +
                           Text(run.camera.rate_hz) +
                           " (timestamps in microseconds or seconds instead "
                           "of nanoseconds?)");
    }
  }
  CheckCoversFrames(run, run.joints, "joints0/data.csv");
  if (run.ground) CheckCoversFrames(run, *run.ground, "ground0/data.csv");
  if (run.odometry) CheckCoversFrames(run, *run.odometry, "odom0/data.csv");
  if (run.commands &&
      run.commands->timestamps_ns.front() > run.frames.back().timestamp_ns) {
    throw InputError(
        (fs::path(run.path) / "cmd0" / "data.csv").string(),
        0,
        "the first command (" +
            std::to_string(run.commands->timestamps_ns.front()) +
            ") comes after the last camera frame (" +
            std::to_string(run.frames.back().timestamp_ns) +
            "); every file must use the one clock, in nanoseconds");
  }
  if (run.odometry) {
    const TimeSeries& odometry = *run.odometry;
    for (size_t i = 1; i < odometry.size(); ++i) {
      const double dt =
          1e-9 * static_cast<double>(odometry.timestamps_ns[i] -
                                     odometry.timestamps_ns[i - 1]);
      const double step =
          std::hypot(odometry.values(static_cast<Eigen::Index>(i), 0) -
                         odometry.values(static_cast<Eigen::Index>(i - 1), 0),
                     odometry.values(static_cast<Eigen::Index>(i), 1) -
                         odometry.values(static_cast<Eigen::Index>(i - 1), 1));
      // 20 m/s over a sample gap: no robot that carries this sensor.
      if (step > 20 * dt + 0.5) {
        throw InputError((fs::path(run.path) / "odom0" / "data.csv").string(),
                         0,
                         "the odometry moves " + Text(step) + " m in " +
                             Text(dt) + " s at timestamp " +
                             std::to_string(odometry.timestamps_ns[i]) +
                             " (millimetres instead of metres?)");
      }
    }
  }
}

}  // namespace stripeslam
