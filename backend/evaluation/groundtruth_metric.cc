#include "backend/evaluation/groundtruth_metric.h"

#include "backend/evaluation/trajectory_lookup.h"
#include "frontend/io/csv_reader.h"
#include "frontend/io/input_error.h"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>

namespace stripeslam {
namespace {

double DistanceToSegment(const Eigen::Vector2d& p, const WallSegment& wall) {
  const Eigen::Vector2d ab = wall.b - wall.a;
  const double length2 = ab.squaredNorm();
  const double t =
      length2 > 0 ? std::clamp((p - wall.a).dot(ab) / length2, 0.0, 1.0) : 0.0;
  return (wall.a + t * ab - p).norm();
}

struct GrayImage {
  int width = 0, height = 0;
  std::vector<unsigned char> pixels;
};

// Binary (P5) or ASCII (P2) 8-bit PGM.
GrayImage ReadPgm(const std::string& path) {
  std::ifstream file(path, std::ios::binary);
  if (!file) throw InputError(path, 0, "cannot open the map image");
  std::string magic;
  file >> magic;
  const auto next_number = [&file, &path]() {
    std::string token;
    while (file >> token) {
      if (token[0] == '#') {
        std::string rest;
        std::getline(file, rest);
        continue;
      }
      return std::stoi(token);
    }
    throw InputError(path, 0, "truncated PGM header");
  };
  if (magic != "P5" && magic != "P2") {
    throw InputError(path, 0, "not a PGM (P5/P2) image");
  }
  GrayImage image;
  image.width = next_number();
  image.height = next_number();
  const int max_value = next_number();
  if (image.width <= 0 || image.height <= 0 || max_value <= 0 ||
      max_value > 255) {
    throw InputError(path, 0, "unsupported PGM size or depth");
  }
  image.pixels.resize(static_cast<size_t>(image.width) * image.height);
  if (magic == "P5") {
    file.get();  // the single whitespace after the header
    file.read(reinterpret_cast<char*>(image.pixels.data()),
              static_cast<std::streamsize>(image.pixels.size()));
    if (!file) throw InputError(path, 0, "truncated PGM data");
  } else {
    for (auto& pixel : image.pixels)
      pixel = static_cast<unsigned char>(next_number());
  }
  return image;
}

}  // namespace

SE2d AlignRigid2D(const std::vector<Eigen::Vector2d>& estimate,
                  const std::vector<Eigen::Vector2d>& truth) {
  const size_t n = std::min(estimate.size(), truth.size());
  if (n == 0) return SE2d();
  Eigen::Vector2d mean_e = Eigen::Vector2d::Zero(), mean_t = mean_e;
  for (size_t i = 0; i < n; ++i) {
    mean_e += estimate[i];
    mean_t += truth[i];
  }
  mean_e /= static_cast<double>(n);
  mean_t /= static_cast<double>(n);
  // theta maximises sum (t_i)^T R(theta) e_i of the centred points.
  double sin_sum = 0, cos_sum = 0;
  for (size_t i = 0; i < n; ++i) {
    const Eigen::Vector2d e = estimate[i] - mean_e, t = truth[i] - mean_t;
    cos_sum += e.x() * t.x() + e.y() * t.y();
    sin_sum += e.x() * t.y() - e.y() * t.x();
  }
  const double theta = std::atan2(sin_sum, cos_sum);
  const SE2d rotation(0, 0, theta);
  const Eigen::Vector2d translation = mean_t - rotation * mean_e;
  return SE2d(translation.x(), translation.y(), theta);
}

nlohmann::json GroundTruthMetric::ToJson() const {
  nlohmann::json json = {{"count", count},
                         {"ate_rmse_meters", ate_rmse_meters},
                         {"rpe_per_meter", rpe_per_meter},
                         {"rpe_segments", rpe_segments},
                         {"end_drift_meters", end_drift_meters},
                         {"alignment",
                          {truth_from_estimate.x,
                           truth_from_estimate.y,
                           truth_from_estimate.theta}}};
  if (map) {
    json["map"] = {{"occupied_cells", map->occupied_cells},
                   {"precision", map->precision},
                   {"wall_samples", map->wall_samples},
                   {"recall", map->recall}};
  }
  return json;
}

GroundTruthMetric EvaluateAgainstGroundTruth(
    const std::vector<StampedPose>& trajectory,
    const std::vector<StampedPose>& groundtruth) {
  std::vector<SE2d> estimate, truth;
  for (const StampedPose& pose : trajectory) {
    const auto true_pose = PoseAt(groundtruth, pose.timestamp_ns);
    if (!true_pose) continue;
    estimate.push_back(pose.world_from_base);
    truth.push_back(*true_pose);
  }
  if (estimate.size() < 2) {
    throw std::invalid_argument(
        "fewer than two trajectory poses fall inside the ground truth");
  }
  GroundTruthMetric metric;
  metric.count = static_cast<int>(estimate.size());
  std::vector<Eigen::Vector2d> e_points, t_points;
  for (size_t i = 0; i < estimate.size(); ++i) {
    e_points.push_back(estimate[i].translation());
    t_points.push_back(truth[i].translation());
  }
  metric.truth_from_estimate = AlignRigid2D(e_points, t_points);
  double sum2 = 0;
  for (size_t i = 0; i < estimate.size(); ++i) {
    sum2 +=
        (metric.truth_from_estimate * e_points[i] - t_points[i]).squaredNorm();
  }
  metric.ate_rmse_meters = std::sqrt(sum2 / estimate.size());
  metric.end_drift_meters =
      (metric.truth_from_estimate * e_points.back() - t_points.back()).norm();

  // RPE over segments of at least 1 m of true path, error per metre.
  std::vector<double> path(truth.size(), 0.0);
  for (size_t i = 1; i < truth.size(); ++i) {
    path[i] = path[i - 1] + (t_points[i] - t_points[i - 1]).norm();
  }
  double rpe_sum = 0;
  size_t j = 0;
  for (size_t i = 0; i < truth.size(); ++i) {
    j = std::max(j, i);
    while (j < truth.size() && path[j] - path[i] < 1.0) ++j;
    if (j >= truth.size()) break;
    const SE2d true_motion = truth[i].between(truth[j]);
    const SE2d estimated_motion = estimate[i].between(estimate[j]);
    const SE2d error = true_motion.between(estimated_motion);
    rpe_sum += std::hypot(error.x, error.y) / (path[j] - path[i]);
    ++metric.rpe_segments;
  }
  if (metric.rpe_segments > 0) {
    metric.rpe_per_meter = rpe_sum / metric.rpe_segments;
  }
  return metric;
}

MapMetric EvaluateMap(const std::string& map_yaml_path,
                      const std::vector<WallSegment>& walls,
                      const std::vector<StampedPose>& groundtruth,
                      const SE2d& truth_from_estimate,
                      double tolerance_meters,
                      double sample_step_meters,
                      double seen_radius_meters) {
  YAML::Node yaml;
  try {
    yaml = YAML::LoadFile(map_yaml_path);
  } catch (const YAML::Exception& error) {
    throw InputError(map_yaml_path, error.mark.line + 1, error.msg);
  }
  if (!yaml["image"] || !yaml["resolution"] || !yaml["origin"]) {
    throw InputError(map_yaml_path, 0, "needs image, resolution and origin");
  }
  std::filesystem::path image_path = yaml["image"].as<std::string>();
  if (image_path.is_relative()) {
    image_path =
        std::filesystem::path(map_yaml_path).parent_path() / image_path;
  }
  const double resolution = yaml["resolution"].as<double>();
  const std::vector<double> origin = yaml["origin"].as<std::vector<double>>();
  const bool negate = yaml["negate"] ? yaml["negate"].as<int>() != 0 : false;
  const double occupied_thresh =
      yaml["occupied_thresh"] ? yaml["occupied_thresh"].as<double>() : 0.65;
  if (origin.size() < 3 || !(resolution > 0)) {
    throw InputError(map_yaml_path, 0, "bad origin or resolution");
  }
  const GrayImage image = ReadPgm(image_path.string());
  // ROS map_server: row 0 is the top (largest y); the origin is the
  // lower-left pixel's corner, rotated by origin yaw.
  const SE2d map_origin(origin[0], origin[1], origin[2]);
  std::vector<char> occupied(image.pixels.size(), 0);
  std::vector<Eigen::Vector2d> occupied_in_truth;
  for (int row = 0; row < image.height; ++row) {
    for (int col = 0; col < image.width; ++col) {
      const size_t index = static_cast<size_t>(row) * image.width + col;
      const double v = image.pixels[index];
      const double p = negate ? v / 255.0 : (255.0 - v) / 255.0;
      if (p > occupied_thresh) {
        occupied[index] = 1;
        const Eigen::Vector2d centre(
            (col + 0.5) * resolution,
            (image.height - 1 - row + 0.5) * resolution);
        occupied_in_truth.push_back(truth_from_estimate *
                                    (map_origin * centre));
      }
    }
  }
  MapMetric metric;
  metric.occupied_cells = static_cast<int>(occupied_in_truth.size());
  int precise = 0;
  for (const Eigen::Vector2d& cell : occupied_in_truth) {
    for (const WallSegment& wall : walls) {
      if (DistanceToSegment(cell, wall) <= tolerance_meters) {
        ++precise;
        break;
      }
    }
  }
  if (metric.occupied_cells > 0) {
    metric.precision = static_cast<double>(precise) / metric.occupied_cells;
  }
  const SE2d map_from_truth = (truth_from_estimate * map_origin).inverse();
  const int reach =
      static_cast<int>(std::ceil(tolerance_meters / resolution)) + 1;
  int found = 0;
  for (const WallSegment& wall : walls) {
    const double length = (wall.b - wall.a).norm();
    const int samples =
        std::max(1, static_cast<int>(length / sample_step_meters));
    for (int s = 0; s <= samples; ++s) {
      const Eigen::Vector2d point =
          wall.a + (wall.b - wall.a) * (static_cast<double>(s) / samples);
      bool seen = false;
      for (const StampedPose& pose : groundtruth) {
        if ((pose.world_from_base.translation() - point).norm() <=
            seen_radius_meters) {
          seen = true;
          break;
        }
      }
      if (!seen) continue;
      ++metric.wall_samples;
      const Eigen::Vector2d in_map = map_from_truth * point;
      const int col = static_cast<int>(std::floor(in_map.x() / resolution));
      const int row_from_bottom =
          static_cast<int>(std::floor(in_map.y() / resolution));
      bool hit = false;
      for (int dr = -reach; dr <= reach && !hit; ++dr) {
        for (int dc = -reach; dc <= reach && !hit; ++dc) {
          const int c = col + dc, rb = row_from_bottom + dr;
          const int row = image.height - 1 - rb;
          if (c < 0 || row < 0 || c >= image.width || row >= image.height)
            continue;
          if (!occupied[static_cast<size_t>(row) * image.width + c]) continue;
          const Eigen::Vector2d centre((c + 0.5) * resolution,
                                       (rb + 0.5) * resolution);
          if ((centre - in_map).norm() <= tolerance_meters) hit = true;
        }
      }
      if (hit) ++found;
    }
  }
  if (metric.wall_samples > 0) {
    metric.recall = static_cast<double>(found) / metric.wall_samples;
  }
  return metric;
}

std::vector<StampedPose> ReadGroundTruthCsv(const std::string& path) {
  const CsvFile csv = ReadCsvFile(path);
  if (csv.header.size() < 4) {
    throw InputError(
        path, 1, "expected #timestamp [ns],x [m],y [m],theta [rad]");
  }
  std::vector<StampedPose> poses;
  for (const CsvRow& row : csv.rows) {
    StampedPose pose;
    pose.timestamp_ns = ParseInt64Field(csv, row, 0);
    pose.world_from_base = SE2d(ParseDoubleField(csv, row, 1),
                                ParseDoubleField(csv, row, 2),
                                NormalizeAngle(ParseDoubleField(csv, row, 3)));
    if (!poses.empty() && pose.timestamp_ns <= poses.back().timestamp_ns) {
      throw InputError(path, row.line, "timestamps must increase");
    }
    poses.push_back(pose);
  }
  return poses;
}

std::vector<WallSegment> ReadWallsCsv(const std::string& path) {
  const CsvFile csv = ReadCsvFile(path);
  if (csv.header.size() < 4) {
    throw InputError(path, 1, "expected #x1 [m],y1 [m],x2 [m],y2 [m]");
  }
  std::vector<WallSegment> walls;
  for (const CsvRow& row : csv.rows) {
    walls.push_back({Eigen::Vector2d(ParseDoubleField(csv, row, 0),
                                     ParseDoubleField(csv, row, 1)),
                     Eigen::Vector2d(ParseDoubleField(csv, row, 2),
                                     ParseDoubleField(csv, row, 3))});
  }
  return walls;
}

}  // namespace stripeslam
