#include "backend/laser_slam/carmen_summary.h"

#include "frontend/io/carmen_log.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>

namespace stripeslam {
namespace {

std::string Format(const char* format, double value) {
  char buffer[64];
  std::snprintf(buffer, sizeof(buffer), format, value);
  return buffer;
}

}  // namespace

std::vector<std::pair<std::string, std::string>> InspectCarmenLog(
    const std::string& path) {
  const CarmenLog log = ReadCarmenLog(path);
  std::vector<std::pair<std::string, std::string>> facts;
  facts.emplace_back("format", "CARMEN log");
  facts.emplace_back("lines", std::to_string(log.total_lines));
  std::map<std::string, int> by_kind;
  std::map<size_t, int> by_beams;
  int empty_scans = 0, backwards = 0;
  double max_range = 0;
  for (size_t i = 0; i < log.scans.size(); ++i) {
    const CarmenLaserScan& scan = log.scans[i];
    ++by_kind[scan.kind];
    ++by_beams[scan.ranges_meters.size()];
    max_range = std::max(max_range, scan.max_range_meters);
    const bool any = std::any_of(
        scan.ranges_meters.begin(), scan.ranges_meters.end(), [&scan](float r) {
          return r > 0 && r < scan.max_range_meters;
        });
    if (!any) ++empty_scans;
    if (i > 0 && scan.timestamp_ns <= log.scans[i - 1].timestamp_ns) {
      ++backwards;
    }
  }
  for (const auto& [kind, count] : by_kind) {
    facts.emplace_back(kind + " messages", std::to_string(count));
  }
  facts.emplace_back("ODOM messages", std::to_string(log.odometry.size()));
  facts.emplace_back("skipped lines (other messages)",
                     std::to_string(log.skipped_lines));
  if (!log.scans.empty()) {
    const double span =
        (log.scans.back().timestamp_ns - log.scans.front().timestamp_ns) * 1e-9;
    facts.emplace_back("laser time span", Format("%.1f s", span));
    if (span > 0) {
      facts.emplace_back("scan rate",
                         Format("%.2f Hz", (log.scans.size() - 1) / span));
    }
    std::string beams;
    for (const auto& [count, scans] : by_beams) {
      if (!beams.empty()) beams += ", ";
      beams += std::to_string(count) + " (" + std::to_string(scans) + " scans)";
    }
    facts.emplace_back("beams per scan", beams);
    facts.emplace_back(
        "angular resolution",
        Format("%.3f deg",
               RadiansToDegrees(log.scans.front().angular_resolution_radians)));
    facts.emplace_back("max range", Format("%.2f m", max_range));
    double path_length = 0;
    for (size_t i = 1; i < log.scans.size(); ++i) {
      const SE2d motion =
          log.scans[i - 1].odometry_pose.between(log.scans[i].odometry_pose);
      path_length += std::hypot(motion.x, motion.y);
    }
    facts.emplace_back("odometry path length", Format("%.1f m", path_length));
  }
  std::string problems;
  if (log.scans.empty()) problems += "no laser messages; ";
  if (backwards > 0) {
    problems += std::to_string(backwards) +
                " laser timestamps not increasing (sorted before smoothing); ";
  }
  if (empty_scans > 0) {
    problems += std::to_string(empty_scans) + " scans without a valid return; ";
  }
  facts.emplace_back(
      "problems",
      problems.empty() ? "none" : problems.substr(0, problems.size() - 2));
  return facts;
}

}  // namespace stripeslam
