#include "frontend/odometry/floor_features.h"

#include "frontend/odometry/lucas_kanade.h"
#include "frontend/odometry/planar_consensus.h"

#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>
#include <limits>

namespace stripeslam {

cv::Mat TrackingChannel(const cv::Mat& image, int laser_bgr_channel) {
  cv::Mat channel = image;
  if (image.channels() > 1) {
    cv::extractChannel(image, channel, laser_bgr_channel == 1 ? 0 : 1);
  }
  // High-pass: shading that moves with the camera (a light on the robot,
  // vignetting) would otherwise pull every feature towards standing still.
  cv::Mat local_mean, texture;
  cv::GaussianBlur(channel, local_mean, cv::Size(0, 0), 3.0);
  cv::addWeighted(channel, 2.0, local_mean, -2.0, 128.0, texture);
  return texture;
}

std::vector<double> ClearFloorRows(const PinholeCamera& camera,
                                   const Rigid3d& floor_from_camera,
                                   const std::vector<StripePixelPoint>& points,
                                   int spread_columns) {
  std::vector<double> rows(camera.width,
                           std::numeric_limits<double>::infinity());
  std::vector<double> at_column(camera.width,
                                std::numeric_limits<double>::quiet_NaN());
  const Rigid3d camera_from_floor = floor_from_camera.inverse();
  for (const StripePixelPoint& p : points) {
    const int u = static_cast<int>(std::lround(p.pixel.x()));
    if (u < 0 || u >= camera.width) continue;
    double row = p.pixel.y();
    if (!p.on_floor) {
      const Eigen::Vector3d foot(p.point_in_floor.x(), p.point_in_floor.y(), 0);
      const Eigen::Vector3d in_camera = camera_from_floor * foot;
      if (!(in_camera.z() > 0.01)) continue;
      row = std::max(row, camera.Project(in_camera).y());
    }
    at_column[u] = std::isnan(at_column[u]) ? row : std::max(at_column[u], row);
  }
  // A column is as clear as the worst stripe point near it says.
  for (int u = 0; u < camera.width; ++u) {
    double worst = -std::numeric_limits<double>::infinity();
    bool seen = false;
    for (int k = std::max(0, u - spread_columns);
         k <= std::min(camera.width - 1, u + spread_columns);
         ++k) {
      if (std::isnan(at_column[k])) continue;
      worst = std::max(worst, at_column[k]);
      seen = true;
    }
    if (seen) rows[u] = worst;
  }
  return rows;
}

FloorFeatureTracker::FloorFeatureTracker(const PinholeCamera& camera,
                                         const FloorFeatureOptions& options)
    : camera_(camera), options_(options) {
  const Eigen::Vector3d none =
      Eigen::Vector3d::Constant(std::numeric_limits<double>::quiet_NaN());
  pixel_rays_.assign(static_cast<size_t>(camera.width) * camera.height, none);
  for (int v = 0; v < camera.height; ++v) {
    for (int u = 0; u < camera.width; ++u) {
      const auto ray = camera.PixelRay(Eigen::Vector2d(u, v));
      if (ray) pixel_rays_[static_cast<size_t>(v) * camera.width + u] = *ray;
    }
  }
}

std::vector<FloorCorrespondence> FloorFeatureTracker::Track(
    const cv::Mat& image_a,
    const cv::Mat& image_b,
    const Rigid3d& floor_from_camera_a,
    const Rigid3d& floor_from_camera_b,
    const std::vector<double>& clear_below_row_a) const {
  const FloorFeatureOptions& o = options_;
  const int width = camera_.width, height = camera_.height;
  if (static_cast<int>(clear_below_row_a.size()) != width ||
      image_a.cols != width || image_a.rows != height ||
      image_b.size() != image_a.size() || image_a.type() != CV_8UC1 ||
      image_b.type() != CV_8UC1) {
    return {};
  }
  // The floor region of image a at the guess, minus the stripe.
  cv::Mat mask(height, width, CV_8UC1, cv::Scalar(0));
  const double min_d2 = o.min_floor_distance_m * o.min_floor_distance_m;
  const double max_d2 = o.max_floor_distance_m * o.max_floor_distance_m;
  const Eigen::Vector2d camera_xy = floor_from_camera_a.translation.head<2>();
  for (int v = o.border_px; v < height - o.border_px; ++v) {
    for (int u = o.border_px; u < width - o.border_px; ++u) {
      if (!(v > clear_below_row_a[u] + o.stripe_margin_px)) continue;
      const Eigen::Vector3d& ray =
          pixel_rays_[static_cast<size_t>(v) * width + u];
      Eigen::Vector3d p;
      if (!ray.allFinite() || !RayOnFloor(floor_from_camera_a, ray, &p)) {
        continue;
      }
      const double d2 = (p.head<2>() - camera_xy).squaredNorm();
      if (d2 >= min_d2 && d2 <= max_d2) mask.at<uint8_t>(v, u) = 255;
    }
  }
  std::vector<cv::Point2f> corners;
  cv::goodFeaturesToTrack(
      image_a, corners, o.max_features, 0.02, o.window_px * 0.7, mask, 5);
  if (static_cast<int>(corners.size()) < o.min_inliers) return {};

  // Where each lands at the guess: the floor point seen from camera b.
  const Rigid3d camera_b_from_floor = floor_from_camera_b.inverse();
  std::vector<Eigen::Vector2d> from, guess;
  for (const cv::Point2f& c : corners) {
    const auto ray = camera_.PixelRay(Eigen::Vector2d(c.x, c.y));
    Eigen::Vector3d p;
    if (!ray || !RayOnFloor(floor_from_camera_a, *ray, &p)) continue;
    const Eigen::Vector3d in_b = camera_b_from_floor * p;
    if (!(in_b.z() > 0.01)) continue;
    const Eigen::Vector2d pixel = camera_.Project(in_b);
    if (pixel.x() < o.border_px || pixel.y() < o.border_px ||
        pixel.x() > width - 1 - o.border_px ||
        pixel.y() > height - 1 - o.border_px) {
      continue;
    }
    from.emplace_back(c.x, c.y);
    guess.push_back(pixel);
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

  std::vector<FloorCorrespondence> tracked;
  std::vector<Eigen::Vector2d> floor_a, floor_b;
  for (size_t i = 0; i < from.size(); ++i) {
    if (!kept_tracking[i]) continue;
    FloorCorrespondence c;
    c.pixel_a = from[i];
    c.pixel_b = to[i];
    const auto ray_a = camera_.PixelRay(c.pixel_a);
    const auto ray_b = camera_.PixelRay(c.pixel_b);
    Eigen::Vector3d pa, pb;
    if (!ray_a || !ray_b || !RayOnFloor(floor_from_camera_a, *ray_a, &pa) ||
        !RayOnFloor(floor_from_camera_b, *ray_b, &pb)) {
      continue;
    }
    c.ray_a = *ray_a;
    c.ray_b = *ray_b;
    tracked.push_back(c);
    floor_a.push_back(pa.head<2>());
    floor_b.push_back(pb.head<2>());
  }
  const int n = static_cast<int>(tracked.size());
  if (n < o.min_inliers) return {};

  // The floor points agree on one rigid motion (the guess's error); a
  // wall's texture taken for floor does not.
  PlanarConsensusOptions consensus;
  consensus.max_disagreement_m = o.max_disagreement_m;
  consensus.seed = o.seed;
  consensus.min_inliers = o.min_inliers;
  const std::vector<int> best = PlanarConsensus(floor_a, floor_b, consensus);
  if (best.empty()) return {};
  std::vector<FloorCorrespondence> kept;
  kept.reserve(best.size());
  for (int i : best) kept.push_back(tracked[i]);
  return kept;
}

}  // namespace stripeslam
