#pragma once

#include "frontend/geometry/pinhole_camera.h"
#include "frontend/geometry/rigid3.h"

#include <Eigen/Core>
#include <opencv2/core.hpp>

#include <cstdint>
#include <vector>

namespace stripeslam {

// The walls' texture, tracked from one camera frame to the next, measures
// the walk along them, which the stripe's own shape along a corridor does
// not. The frame's stripe says where the wall is: texture just above a
// wall's stripe lies on the vertical plane through the stripe's local
// line. A head laser moves with the camera, so a head-joint error turns
// stripe and texture together and hardly moves the texture's point
// relative to the wall; a floor feature's point instead moves by
// distance^2 / height times the camera's pitch error (floor_features.h).
struct WallFeatureOptions {
  int max_features = 40;
  int band_above_stripe_px = 45;  // texture rows above the wall's stripe
  int stripe_margin_px = 5;       // the laser's own light
  int band_half_columns = 2;      // each stripe column clears its neighbours
  int border_px = 6;
  // A wall's top edge below the camera ends the band (RowBelowTopEdge): a
  // step in brightness of at least top_edge_min_step grey levels and
  // top_edge_ratio times the band's median step; 0 keeps the whole band.
  double top_edge_ratio = 5;
  double top_edge_min_step = 6;
  // The local wall: a line through the stripe's wall points within this
  // many columns of the feature, at least min_line_points of them, whose
  // RMS distance from the line stays below max_line_rms_m (no corner).
  double line_half_columns = 12;
  int min_line_points = 4;
  double max_line_rms_m = 0.004;
  // The stripe must run cover_columns past the feature's column on both
  // sides (a tracking window's half and one), no two of its points there
  // further apart than max_gap_columns: else the window may look past the
  // wall's end or through a doorway. 0 skips the check.
  double cover_columns = 6;
  double max_gap_columns = 3;
  int window_px = 11;  // Lucas-Kanade
  int pyramid_levels = 2;
  double max_forward_backward_px = 0.3;
  // The pair's wall points must agree on one rigid motion of the floor
  // plane (the guess's error) within this.
  double max_disagreement_m = 0.006;
  int min_inliers = 4;
  uint64_t seed = 1;  // RANSAC draws
};

// A stripe point on a wall (not a floor hit) of one frame.
struct WallStripePoint {
  Eigen::Vector2d pixel = Eigen::Vector2d::Zero();
  Eigen::Vector2d xy_in_base = Eigen::Vector2d::Zero();
};

// A vertical plane of `base`: points x with normal . x.head<2>() = offset.
struct WallPlane {
  Eigen::Vector2d normal = Eigen::Vector2d::UnitX();
  double offset = 0;
};

// The wall at image column u: the vertical plane through the line fitted
// to `walls` within options.line_half_columns of u; false when too few
// points are there, they do not lie on one line, or the stripe does not
// cover u (options.cover_columns).
bool WallAt(const std::vector<WallStripePoint>& walls,
            double u,
            const WallFeatureOptions& options,
            WallPlane* wall);

// Where a wall lower than the camera ends in image column u: when the
// strongest brightness step up rows v_high..v_low (the band above the
// stripe) stands out of the band's texture, the first row below it that
// a tracking window can use without reaching over it; else v_high. What
// lies above a wall's top edge is whatever is behind the wall, and a
// corner there (the edge against the background) slides along the edge
// as the view changes: tracked, it walks with the background.
int RowBelowTopEdge(const cv::Mat& image,
                    int u,
                    int v_high,
                    int v_low,
                    const WallFeatureOptions& options);

// Where a ray from a camera at base_from_camera meets the wall; false when
// it runs parallel to it or away from it.
bool RayOnWall(const Rigid3d& base_from_camera,
               const Eigen::Vector3d& ray_in_camera,
               const WallPlane& wall,
               Eigen::Vector3d* point_in_base);

// A wall feature seen in two frames: unit rays in each frame's cam0 and
// the wall each frame's stripe gave under it.
struct WallCorrespondence {
  Eigen::Vector2d pixel_a = Eigen::Vector2d::Zero();
  Eigen::Vector2d pixel_b = Eigen::Vector2d::Zero();
  Eigen::Vector3d ray_a = Eigen::Vector3d::UnitZ();
  Eigen::Vector3d ray_b = Eigen::Vector3d::UnitZ();
  Eigen::Vector3d point_a = Eigen::Vector3d::Zero();  // in base a
  Eigen::Vector3d point_b = Eigen::Vector3d::Zero();  // in base b
};

class WallFeatureTracker {
 public:
  WallFeatureTracker(const PinholeCamera& camera,
                     const WallFeatureOptions& options);

  // Tracks wall texture from image a to image b (8-bit, one channel; see
  // TrackingChannel). base_from_camera_* place each camera in its own
  // frame's base; base_a_from_base_b is the guess of the step (it predicts
  // where each feature lands; the tracking itself is photometric).
  // walls_a, walls_b: each frame's stripe points on walls. Returns the
  // correspondences that agree on one rigid motion, or none when fewer
  // than min_inliers do.
  std::vector<WallCorrespondence> Track(
      const cv::Mat& image_a,
      const cv::Mat& image_b,
      const Rigid3d& base_from_camera_a,
      const Rigid3d& base_from_camera_b,
      const Rigid3d& base_a_from_base_b,
      const std::vector<WallStripePoint>& walls_a,
      const std::vector<WallStripePoint>& walls_b) const;

 private:
  PinholeCamera camera_;
  WallFeatureOptions options_;
};

}  // namespace stripeslam
