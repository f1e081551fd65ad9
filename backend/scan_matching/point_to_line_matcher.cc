#include "backend/scan_matching/point_to_line_matcher.h"

#include <Eigen/Dense>

#include <algorithm>
#include <cmath>

namespace stripeslam {

std::vector<Eigen::Vector2d> FitScanNormals(
    const std::vector<Eigen::Vector2d>& points,
    const PointToLineOptions& options) {
  const int n = static_cast<int>(points.size());
  std::vector<Eigen::Vector2d> normals(points.size(), Eigen::Vector2d::Zero());
  const double r2 = options.normal_radius_meters * options.normal_radius_meters;
  for (int i = 0; i < n; ++i) {
    Eigen::Vector2d sum = Eigen::Vector2d::Zero();
    Eigen::Matrix2d outer = Eigen::Matrix2d::Zero();
    int count = 0;
    for (int j = std::max(0, i - options.normal_half_window);
         j <= std::min(n - 1, i + options.normal_half_window);
         ++j) {
      const Eigen::Vector2d& q = points[static_cast<size_t>(j)];
      if ((q - points[static_cast<size_t>(i)]).squaredNorm() > r2) continue;
      sum += q;
      outer += q * q.transpose();
      ++count;
    }
    if (count < 3) continue;
    const Eigen::Vector2d mean = sum / count;
    const Eigen::Matrix2d covariance = outer / count - mean * mean.transpose();
    const Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> eigen(covariance);
    const double across = std::max(eigen.eigenvalues()(0), 0.0);
    const double along = eigen.eigenvalues()(1);
    if (!(along > 0) ||
        std::sqrt(across / along) > options.max_normal_flatness) {
      continue;
    }
    normals[static_cast<size_t>(i)] = eigen.eigenvectors().col(0).normalized();
  }
  return normals;
}

PointToLineMap::PointToLineMap(
    const std::vector<const std::vector<Eigen::Vector2d>*>& points,
    const std::vector<const std::vector<Eigen::Vector2d>*>& normals,
    const std::vector<SE2d>& world_from_scan,
    double cell_meters)
    : cell_(cell_meters) {
  for (size_t s = 0; s < points.size(); ++s) {
    const SE2d& pose = world_from_scan[s];
    const Eigen::Rotation2Dd rotation(pose.theta);
    for (size_t i = 0; i < points[s]->size(); ++i) {
      const Eigen::Vector2d& normal = (*normals[s])[i];
      if (normal.isZero()) continue;
      lines_.push_back({pose * (*points[s])[i], rotation * normal});
    }
  }
  if (lines_.empty()) return;
  Eigen::Vector2d lo = lines_[0].point, hi = lo;
  for (const Line& line : lines_) {
    lo = lo.cwiseMin(line.point);
    hi = hi.cwiseMax(line.point);
  }
  origin_ = lo;
  width_ = static_cast<int>((hi.x() - lo.x()) / cell_) + 1;
  height_ = static_cast<int>((hi.y() - lo.y()) / cell_) + 1;
  // Counting sort of the lines by cell.
  std::vector<int> cell_of(lines_.size());
  cell_start_.assign(static_cast<size_t>(width_) * height_ + 1, 0);
  for (size_t i = 0; i < lines_.size(); ++i) {
    const Eigen::Vector2d c = (lines_[i].point - origin_) / cell_;
    const int cx = std::min(width_ - 1, static_cast<int>(c.x()));
    const int cy = std::min(height_ - 1, static_cast<int>(c.y()));
    cell_of[i] = cy * width_ + cx;
    ++cell_start_[static_cast<size_t>(cell_of[i]) + 1];
  }
  for (size_t c = 1; c < cell_start_.size(); ++c) {
    cell_start_[c] += cell_start_[c - 1];
  }
  std::vector<int> fill(cell_start_.begin(), cell_start_.end() - 1);
  cell_lines_.resize(lines_.size());
  for (size_t i = 0; i < lines_.size(); ++i) {
    cell_lines_[static_cast<size_t>(fill[static_cast<size_t>(cell_of[i])]++)] =
        static_cast<int>(i);
  }
}

const PointToLineMap::Line* PointToLineMap::Nearest(
    const Eigen::Vector2d& point_in_world, double max_distance) const {
  if (lines_.empty()) return nullptr;
  const Eigen::Vector2d c = (point_in_world - origin_) / cell_;
  const int cx = static_cast<int>(std::floor(c.x()));
  const int cy = static_cast<int>(std::floor(c.y()));
  const Line* best = nullptr;
  double best_d2 = max_distance * max_distance;
  for (int y = std::max(0, cy - 1); y <= std::min(height_ - 1, cy + 1); ++y) {
    for (int x = std::max(0, cx - 1); x <= std::min(width_ - 1, cx + 1); ++x) {
      const size_t cell = static_cast<size_t>(y) * width_ + x;
      for (int k = cell_start_[cell]; k < cell_start_[cell + 1]; ++k) {
        const Line& line = lines_[static_cast<size_t>(cell_lines_[k])];
        const double d2 = (line.point - point_in_world).squaredNorm();
        if (d2 < best_d2) {
          best_d2 = d2;
          best = &line;
        }
      }
    }
  }
  return best;
}

PointToLineResult RefinePointToLine(
    const PointToLineMap& map,
    const std::vector<Eigen::Vector2d>& points_in_scan,
    const SE2d& initial_world_from_scan,
    const PointToLineOptions& options) {
  PointToLineResult result;
  result.world_from_scan = initial_world_from_scan;
  if (map.empty() || points_in_scan.empty()) return result;
  const double max_distance = options.max_correspondence_meters;
  const int min_matched = static_cast<int>(
      std::ceil(options.min_matched_fraction * points_in_scan.size()));
  SE2d pose = initial_world_from_scan;
  for (int iteration = 0; iteration < options.max_iterations; ++iteration) {
    // Gauss-Newton step of sum_i rho(n_i . (R p_i + t - q_i)), Huber rho as
    // iteratively reweighted least squares.
    const double c = std::cos(pose.theta), s = std::sin(pose.theta);
    Eigen::Matrix3d h = Eigen::Matrix3d::Zero();
    Eigen::Vector3d g = Eigen::Vector3d::Zero();
    int matched = 0;
    double sum_r2 = 0.0;
    for (const Eigen::Vector2d& p : points_in_scan) {
      const Eigen::Vector2d rotated(c * p.x() - s * p.y(),
                                    s * p.x() + c * p.y());
      const Eigen::Vector2d world = rotated + pose.translation();
      const PointToLineMap::Line* line = map.Nearest(world, max_distance);
      if (line == nullptr) continue;
      const double r = line->normal.dot(world - line->point);
      // d(R p)/d theta = (-rotated.y, rotated.x).
      const Eigen::Vector3d j(
          line->normal.x(),
          line->normal.y(),
          line->normal.dot(Eigen::Vector2d(-rotated.y(), rotated.x())));
      const double w = std::abs(r) <= options.huber_meters
                           ? 1.0
                           : options.huber_meters / std::abs(r);
      h += w * j * j.transpose();
      g += w * r * j;
      ++matched;
      sum_r2 += r * r;
    }
    result.matched = matched;
    result.hessian = h;
    result.rms_meters = matched > 0 ? std::sqrt(sum_r2 / matched) : 0.0;
    if (matched < std::max(min_matched, 3)) return result;
    h.diagonal().array() += 1e-9;
    const Eigen::Vector3d step = -h.ldlt().solve(g);
    if (!step.allFinite()) return result;
    pose = SE2d(pose.x + step.x(),
                pose.y + step.y(),
                NormalizeAngle(pose.theta + step.z()));
    if (step.head<2>().norm() < 1e-5 && std::abs(step.z()) < 1e-6) break;
  }
  result.success = true;
  result.world_from_scan = pose;
  return result;
}

}  // namespace stripeslam
