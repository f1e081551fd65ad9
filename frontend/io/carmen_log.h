#pragma once

#include "frontend/geometry/se2.h"

#include <cstdint>
#include <limits>
#include <string>
#include <vector>

namespace stripeslam {

// One laser message of a CARMEN log (FLASER, RLASER or ROBOTLASER1).
struct CarmenLaserScan {
  int64_t timestamp_ns = 0;  // ipc_timestamp [s] * 1e9, rounded
  // The trailing logger_timestamp [s since logging started]; NaN when the
  // line has none. Some relation files count time on this clock.
  double logger_seconds = std::numeric_limits<double>::quiet_NaN();
  double start_angle_radians =
      -kPi / 2;  // angle of ranges[0] in the laser frame
  double angular_resolution_radians = kPi / 180;
  double max_range_meters = 81.9;  // readings >= this are "no return"
  std::vector<float> ranges_meters;
  SE2d laser_pose;     // pose of the laser in the log's world (odometry frame)
  SE2d odometry_pose;  // robot odometry pose at the scan
  // Laser frame in the robot frame: odometry_pose^-1 * laser_pose (the
  // front laser sits a few cm ahead of the robot centre).
  SE2d robot_from_laser;
  std::string kind;  // "FLASER", "RLASER", "ROBOTLASER1"
  int line = 0;
};

struct CarmenOdometry {
  int64_t timestamp_ns = 0;
  SE2d pose;
  double translational_velocity = 0, rotational_velocity = 0;
  int line = 0;
};

struct CarmenLog {
  std::string path;
  std::vector<CarmenLaserScan> scans;  // in file order
  std::vector<CarmenOdometry> odometry;
  int skipped_lines = 0;  // unknown message types (PARAM, NEFF, ...)
  int total_lines = 0;
};

// Reads a CARMEN log, plain or compressed (.gz, .bz2: detected from the
// file's magic bytes). Unknown messages are skipped and counted; a malformed
// known message throws InputError with the line number.
CarmenLog ReadCarmenLog(const std::string& path);

// Reads a whole file, decompressing gzip or bzip2 by magic bytes. Throws
// InputError when missing or corrupt.
std::string ReadMaybeCompressedFile(const std::string& path);

}  // namespace stripeslam
