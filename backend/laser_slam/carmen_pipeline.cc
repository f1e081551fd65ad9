#include "backend/laser_slam/carmen_pipeline.h"

#include "backend/laser_slam/scan_slam.h"
#include "frontend/util/median.h"

#include <algorithm>
#include <cmath>
#include <numeric>

namespace stripeslam {
namespace {

SlamScan PrepareScan(const CarmenLaserScan& scan,
                     const LaserSlamOptions& options) {
  SlamScan out;
  out.timestamp_ns = scan.timestamp_ns;
  out.odometry = scan.odometry_pose;
  out.sensor_in_base = scan.robot_from_laser.translation();
  WeightedPoints2D points;
  for (size_t i = 0; i < scan.ranges_meters.size(); ++i) {
    const double range = scan.ranges_meters[i];
    const double angle =
        scan.start_angle_radians +
        static_cast<double>(i) * scan.angular_resolution_radians;
    const Eigen::Vector2d direction(std::cos(angle), std::sin(angle));
    if (!(range >= options.min_range_meters)) continue;
    if (range >= scan.max_range_meters ||
        range > options.max_usable_range_meters) {
      const double free_range = std::min(range, options.free_ray_range_meters);
      out.free_ends_in_base.push_back(
          (scan.robot_from_laser * (free_range * direction)).cast<float>());
      continue;
    }
    const Eigen::Vector2d point_in_base =
        scan.robot_from_laser * (range * direction);
    out.hits_in_base.push_back(point_in_base.cast<float>());
    points.push_back({point_in_base, 1.0});
  }
  out.match_points = VoxelFilter(points, options.voxel_filter_meters);
  return out;
}

}  // namespace

SmoothingResult SmoothCarmenLog(const CarmenLog& log,
                                const LaserSlamOptions& options) {
  std::vector<size_t> order(log.scans.size());
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(), [&log](size_t a, size_t b) {
    return log.scans[a].timestamp_ns < log.scans[b].timestamp_ns;
  });
  std::vector<SlamScan> scans;
  scans.reserve(order.size());
  for (size_t index : order) {
    scans.push_back(PrepareScan(log.scans[index], options));
  }
  const size_t num_scans = scans.size();
  SmoothingResult result = SmoothScans(std::move(scans), options);
  result.input = log.path;
  nlohmann::json& report = result.report;
  report["input"] = log.path;
  report["input_kind"] = "carmen_log";
  report["frames"] = num_scans;
  report["bad_frames"] = 0;
  report["odometry_messages"] = log.odometry.size();
  report["skipped_lines"] = log.skipped_lines;
  // ipc minus logger time (median over the scans): `evaluate` reads
  // relation files on either clock.
  std::vector<double> offsets;
  for (const CarmenLaserScan& scan : log.scans) {
    if (std::isfinite(scan.logger_seconds)) {
      offsets.push_back(scan.timestamp_ns * 1e-9 - scan.logger_seconds);
    }
  }
  if (!offsets.empty()) {
    report["clock"]["logger_offset_seconds"] = UpperMedianInPlace(&offsets);
  }
  return result;
}

}  // namespace stripeslam
