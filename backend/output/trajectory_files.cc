#include "backend/output/trajectory_files.h"

#include "backend/output/text_format.h"
#include "frontend/io/input_error.h"

#include <cerrno>
#include <cinttypes>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <sstream>

namespace stripeslam {

std::string FormatSeconds(int64_t timestamp_ns) {
  // Split in unsigned arithmetic so INT64_MIN has no overflow.
  const bool negative = timestamp_ns < 0;
  const uint64_t magnitude = negative ? ~static_cast<uint64_t>(timestamp_ns) + 1
                                      : static_cast<uint64_t>(timestamp_ns);
  char buffer[48];
  std::snprintf(buffer,
                sizeof(buffer),
                "%s%" PRIu64 ".%09" PRIu64,
                negative ? "-" : "",
                magnitude / 1000000000u,
                magnitude % 1000000000u);
  return buffer;
}

std::string FormatTrajectoryCsv(const std::vector<StampedPose>& trajectory) {
  std::string out = "#timestamp [ns],x [m],y [m],theta [rad]\n";
  out.reserve(out.size() + trajectory.size() * 64);
  for (const StampedPose& pose : trajectory) {
    out += std::to_string(pose.timestamp_ns);
    out += ',';
    out += FormatDouble(pose.world_from_base.x);
    out += ',';
    out += FormatDouble(pose.world_from_base.y);
    out += ',';
    out += FormatDouble(pose.world_from_base.theta);
    out += '\n';
  }
  return out;
}

std::vector<StampedPose> ParseTrajectoryCsv(const std::string& text,
                                            const std::string& file) {
  std::vector<StampedPose> trajectory;
  std::istringstream in(text);
  std::string line;
  int line_number = 0;
  while (std::getline(in, line)) {
    ++line_number;
    if (line.empty() || line[0] == '#') continue;
    StampedPose pose;
    const char* cursor = line.c_str();
    char* end = nullptr;
    errno = 0;
    pose.timestamp_ns = std::strtoll(cursor, &end, 10);
    bool ok = end != cursor && *end == ',' && errno == 0;
    double values[3] = {0, 0, 0};
    for (int i = 0; ok && i < 3; ++i) {
      cursor = end + 1;
      values[i] = std::strtod(cursor, &end);
      ok = end != cursor &&
           (i < 2 ? *end == ',' : (*end == '\0' || *end == '\r'));
    }
    if (!ok) {
      throw InputError(file,
                       line_number,
                       "expected `timestamp_ns,x,y,theta`; re-run `stripeslam "
                       "smooth` to rewrite the result folder");
    }
    pose.world_from_base = SE2d(values[0], values[1], values[2]);
    trajectory.push_back(pose);
  }
  return trajectory;
}

std::string FormatTrajectoryTum(const std::vector<StampedPose>& trajectory) {
  std::string out = "# timestamp[s] tx ty tz qx qy qz qw\n";
  out.reserve(out.size() + trajectory.size() * 96);
  for (const StampedPose& pose : trajectory) {
    // NormalizeAngle keeps theta/2 in [-pi/2, pi/2), so qw = cos >= 0.
    const double half_yaw = 0.5 * NormalizeAngle(pose.world_from_base.theta);
    out += FormatSeconds(pose.timestamp_ns);
    out += ' ';
    out += FormatDouble(pose.world_from_base.x);
    out += ' ';
    out += FormatDouble(pose.world_from_base.y);
    out += " 0 0 0 ";
    out += FormatDouble(std::sin(half_yaw));
    out += ' ';
    out += FormatDouble(std::cos(half_yaw));
    out += '\n';
  }
  return out;
}

}  // namespace stripeslam
