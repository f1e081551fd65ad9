#pragma once

#include "frontend/geometry/pinhole_camera.h"
#include "frontend/geometry/ray_on_floor.h"
#include "frontend/geometry/rigid3.h"

#include <Eigen/Core>
#include <opencv2/core.hpp>

#include <cstdint>
#include <vector>

namespace stripeslam {

// The floor's texture, tracked from one camera frame to the next, is a
// second metric measurement of the walk: with the camera's pose over the
// floor known from the chain and the ground estimate, a floor pixel is a
// point on the floor, and the same texture seen from two frames must be
// the same point. The walls along a hallway say nothing about how far the
// robot walked down it; the floor does.
struct FloorFeatureOptions {
  int max_features = 40;
  double min_floor_distance_m = 0.1;  // horizontal, from the camera
  double max_floor_distance_m = 0.9;  // beyond, a pixel spans centimetres
  int stripe_margin_px = 5;           // the stripe moves with the head
  int border_px = 6;
  int window_px = 11;                    // Lucas-Kanade window
  int pyramid_levels = 2;                // tracking starts at the guess
  double max_forward_backward_px = 0.3;  // tracked back, must come home
  // The pair's floor points must agree on one rigid motion (the guess's
  // error) within this, or they were not floor (a wall's foot, a box).
  double max_disagreement_m = 0.006;
  int min_inliers = 6;
  uint64_t seed = 1;  // RANSAC draws
};

// A stripe point of a frame as the floor mask needs it.
struct StripePixelPoint {
  Eigen::Vector2d pixel = Eigen::Vector2d::Zero();
  Eigen::Vector3d point_in_floor = Eigen::Vector3d::Zero();
  bool on_floor = false;  // a floor hit, not a wall
};

// Per image column, the row below which the floor is clear, read off the
// frame's stripe: a floor hit clears the floor nearer than itself (below
// its row); a wall point's wall reaches down to the floor at its foot (the
// point dropped onto the floor), and only below that row is floor.
// Columns within spread_columns of no stripe point stay +inf: nothing
// says what is there. Wall texture taken for floor, near the wall's foot,
// moves almost like floor between two frames and would bias the walk.
std::vector<double> ClearFloorRows(const PinholeCamera& camera,
                                   const Rigid3d& floor_from_camera,
                                   const std::vector<StripePixelPoint>& points,
                                   int spread_columns = 2);

// A floor feature seen in two frames: unit rays in each frame's cam0.
struct FloorCorrespondence {
  Eigen::Vector2d pixel_a = Eigen::Vector2d::Zero();
  Eigen::Vector2d pixel_b = Eigen::Vector2d::Zero();
  Eigen::Vector3d ray_a = Eigen::Vector3d::UnitZ();
  Eigen::Vector3d ray_b = Eigen::Vector3d::UnitZ();
};

class FloorFeatureTracker {
 public:
  FloorFeatureTracker(const PinholeCamera& camera,
                      const FloorFeatureOptions& options);

  // Tracks floor features from image a to image b (8-bit, one channel).
  // floor_from_camera_* are the best current guess of both cameras over one
  // floor frame (floor at z = 0, z up): the guess picks the floor region
  // and predicts where each feature lands; the tracking itself is
  // photometric. clear_below_row_a: ClearFloorRows of image a (features
  // only below it, by stripe_margin_px). Returns the correspondences that
  // agree on one rigid floor motion, or none when fewer than min_inliers do.
  std::vector<FloorCorrespondence> Track(
      const cv::Mat& image_a,
      const cv::Mat& image_b,
      const Rigid3d& floor_from_camera_a,
      const Rigid3d& floor_from_camera_b,
      const std::vector<double>& clear_below_row_a) const;

 private:
  PinholeCamera camera_;
  FloorFeatureOptions options_;
  std::vector<Eigen::Vector3d> pixel_rays_;  // row-major; NaN: no ray
};

// The channel the floor is tracked in, one the laser hardly lights: green,
// or blue for a green laser (laser_bgr_channel as LaserColor::bgr_channel;
// one-channel images pass through).
cv::Mat TrackingChannel(const cv::Mat& image, int laser_bgr_channel);

}  // namespace stripeslam
