#include "frontend/odometry/wall_features.h"

#include "frontend/odometry/lucas_kanade.h"
#include "frontend/odometry/planar_consensus.h"

#include <Eigen/Eigenvalues>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>

namespace stripeslam {

bool WallAt(const std::vector<WallStripePoint>& walls,
            double u,
            const WallFeatureOptions& options,
            WallPlane* wall) {
  Eigen::Vector2d mean = Eigen::Vector2d::Zero();
  int n = 0;
  for (const WallStripePoint& p : walls) {
    if (std::abs(p.pixel.x() - u) > options.line_half_columns) continue;
    mean += p.xy_in_base;
    ++n;
  }
  if (n < std::max(2, options.min_line_points)) return false;
  if (options.cover_columns > 0) {
    // The wall must run on both sides of u without a break (a doorway, the
    // end of a wall): a window there sees whatever lies beyond.
    std::vector<double> columns;
    for (const WallStripePoint& p : walls) {
      if (std::abs(p.pixel.x() - u) <=
          options.cover_columns + options.max_gap_columns) {
        columns.push_back(p.pixel.x());
      }
    }
    std::sort(columns.begin(), columns.end());
    if (columns.empty() || columns.front() > u - options.cover_columns ||
        columns.back() < u + options.cover_columns) {
      return false;
    }
    for (size_t i = 1; i < columns.size(); ++i) {
      if (columns[i] - columns[i - 1] > options.max_gap_columns) return false;
    }
  }
  mean /= n;
  Eigen::Matrix2d scatter = Eigen::Matrix2d::Zero();
  for (const WallStripePoint& p : walls) {
    if (std::abs(p.pixel.x() - u) > options.line_half_columns) continue;
    const Eigen::Vector2d d = p.xy_in_base - mean;
    scatter += d * d.transpose();
  }
  // The line runs along the larger eigenvector; the smaller eigenvalue is
  // the points' squared distances from it.
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> solver(scatter);
  if (solver.eigenvalues()(0) / n >
      options.max_line_rms_m * options.max_line_rms_m) {
    return false;
  }
  wall->normal = solver.eigenvectors().col(0);
  wall->offset = wall->normal.dot(mean);
  return true;
}

bool RayOnWall(const Rigid3d& base_from_camera,
               const Eigen::Vector3d& ray_in_camera,
               const WallPlane& wall,
               Eigen::Vector3d* point_in_base) {
  const Eigen::Vector3d direction = base_from_camera.rotation * ray_in_camera;
  const Eigen::Vector3d& origin = base_from_camera.translation;
  const double along = wall.normal.dot(direction.head<2>());
  if (std::abs(along) < 1e-3) return false;
  const double t = (wall.offset - wall.normal.dot(origin.head<2>())) / along;
  if (!(t > 0) || !std::isfinite(t)) return false;
  *point_in_base = origin + t * direction;
  return true;
}

int RowBelowTopEdge(const cv::Mat& image,
                    int u,
                    int v_high,
                    int v_low,
                    const WallFeatureOptions& options) {
  const WallFeatureOptions& o = options;
  const int c0 = std::max(0, u - o.band_half_columns);
  const int c1 = std::min(image.cols - 1, u + o.band_half_columns);
  const int top = std::max(2, v_high);
  const int bottom = std::min(image.rows - 3, v_low);
  if (bottom - top < 5 || c1 < c0) return v_high;
  // The step at row v: rows v+1, v+2 against v-1, v-2, over the columns.
  std::vector<double> steps;
  int best_row = -1;
  double best = 0;
  for (int v = top; v < bottom; ++v) {
    double sum = 0;
    for (int c = c0; c <= c1; ++c) {
      sum += static_cast<double>(image.at<uint8_t>(v + 1, c)) +
             image.at<uint8_t>(v + 2, c) - image.at<uint8_t>(v - 1, c) -
             image.at<uint8_t>(v - 2, c);
    }
    const double step = std::abs(sum) / (2.0 * (c1 - c0 + 1));
    steps.push_back(step);
    if (step > best) {
      best = step;
      best_row = v;
    }
  }
  std::nth_element(
      steps.begin(), steps.begin() + steps.size() / 2, steps.end());
  const double median = steps[steps.size() / 2];
  if (best < o.top_edge_min_step || best < o.top_edge_ratio * median) {
    return v_high;
  }
  return best_row + o.window_px / 2 + 1;
}

WallFeatureTracker::WallFeatureTracker(const PinholeCamera& camera,
                                       const WallFeatureOptions& options)
    : camera_(camera), options_(options) {}

std::vector<WallCorrespondence> WallFeatureTracker::Track(
    const cv::Mat& image_a,
    const cv::Mat& image_b,
    const Rigid3d& base_from_camera_a,
    const Rigid3d& base_from_camera_b,
    const Rigid3d& base_a_from_base_b,
    const std::vector<WallStripePoint>& walls_a,
    const std::vector<WallStripePoint>& walls_b) const {
  const WallFeatureOptions& o = options_;
  const int width = camera_.width, height = camera_.height;
  if (image_a.cols != width || image_a.rows != height ||
      image_b.size() != image_a.size() || image_a.type() != CV_8UC1 ||
      image_b.type() != CV_8UC1 || walls_a.empty() || walls_b.empty()) {
    return {};
  }
  // The band above each wall stripe point, clear of the laser's light.
  cv::Mat mask(height, width, CV_8UC1, cv::Scalar(0));
  for (const WallStripePoint& p : walls_a) {
    const int u = static_cast<int>(std::lround(p.pixel.x()));
    const int v_low =
        static_cast<int>(std::floor(p.pixel.y())) - o.stripe_margin_px;
    int v_high = v_low - o.band_above_stripe_px;
    if (o.top_edge_ratio > 0) {
      v_high = std::max(v_high, RowBelowTopEdge(image_a, u, v_high, v_low, o));
    }
    for (int du = -o.band_half_columns; du <= o.band_half_columns; ++du) {
      const int c = u + du;
      if (c < o.border_px || c >= width - o.border_px) continue;
      for (int v = std::max(o.border_px, v_high);
           v < std::min(v_low, height - o.border_px);
           ++v) {
        mask.at<uint8_t>(v, c) = 255;
      }
    }
  }
  std::vector<cv::Point2f> corners;
  cv::goodFeaturesToTrack(
      image_a, corners, o.max_features, 0.02, o.window_px * 0.7, mask, 5);
  if (static_cast<int>(corners.size()) < o.min_inliers) return {};

  // Each corner's wall point, and where it lands in image b at the guess.
  const Rigid3d camera_b_from_base_a =
      (base_a_from_base_b * base_from_camera_b).inverse();
  std::vector<Eigen::Vector2d> from, guess;
  std::vector<Eigen::Vector3d> rays_a, points_a;
  for (const cv::Point2f& corner : corners) {
    const Eigen::Vector2d pixel(corner.x, corner.y);
    const auto ray = camera_.PixelRay(pixel);
    WallPlane wall;
    Eigen::Vector3d p;
    if (!ray || !WallAt(walls_a, pixel.x(), o, &wall) ||
        !RayOnWall(base_from_camera_a, *ray, wall, &p)) {
      continue;
    }
    const Eigen::Vector3d in_b = camera_b_from_base_a * p;
    if (!(in_b.z() > 0.05)) continue;
    const Eigen::Vector2d predicted = camera_.Project(in_b);
    if (predicted.x() < o.border_px || predicted.y() < o.border_px ||
        predicted.x() > width - 1 - o.border_px ||
        predicted.y() > height - 1 - o.border_px) {
      continue;
    }
    from.push_back(pixel);
    guess.push_back(predicted);
    rays_a.push_back(*ray);
    points_a.push_back(p);
  }
  if (static_cast<int>(from.size()) < o.min_inliers) return {};
  LucasKanadeOptions lk;
  lk.window_px = o.window_px;
  lk.pyramid_levels = o.pyramid_levels;
  std::vector<Eigen::Vector2d> to = guess;
  std::vector<bool> kept_tracking;
  TrackForwardBackward(image_a,
                       image_b,
                       from,
                       &to,
                       &kept_tracking,
                       o.max_forward_backward_px,
                       lk);

  // Each tracked feature on frame b's own wall, into base a at the guess.
  std::vector<WallCorrespondence> tracked;
  std::vector<Eigen::Vector2d> in_a, in_a_from_b;
  for (size_t i = 0; i < from.size(); ++i) {
    if (!kept_tracking[i]) continue;
    const auto ray_b = camera_.PixelRay(to[i]);
    WallPlane wall;
    Eigen::Vector3d p;
    if (!ray_b || !WallAt(walls_b, to[i].x(), o, &wall) ||
        !RayOnWall(base_from_camera_b, *ray_b, wall, &p)) {
      continue;
    }
    WallCorrespondence c;
    c.pixel_a = from[i];
    c.pixel_b = to[i];
    c.ray_a = rays_a[i];
    c.ray_b = *ray_b;
    c.point_a = points_a[i];
    c.point_b = p;
    tracked.push_back(c);
    in_a.push_back(points_a[i].head<2>());
    in_a_from_b.push_back((base_a_from_base_b * p).head<2>());
  }
  if (static_cast<int>(tracked.size()) < o.min_inliers) return {};
  PlanarConsensusOptions consensus;
  consensus.max_disagreement_m = o.max_disagreement_m;
  consensus.min_inliers = o.min_inliers;
  consensus.seed = o.seed;
  const std::vector<int> best = PlanarConsensus(in_a, in_a_from_b, consensus);
  std::vector<WallCorrespondence> kept;
  kept.reserve(best.size());
  for (int i : best) kept.push_back(tracked[i]);
  return kept;
}

}  // namespace stripeslam
