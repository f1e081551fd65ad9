#pragma once

#include "frontend/geometry/pinhole_camera.h"
#include "frontend/geometry/rigid3.h"

#include <Eigen/Core>

#include <vector>

namespace stripeslam {

// The image of the ground plane's vanishing line: where every horizontal
// direction of `base` projects, through the distortion.
struct Horizon {
  bool valid = false;  // false when the camera looks straight up or down
  // The line in undistorted normalized coordinates: line . (x, y, 1) = 0,
  // scaled so that line . (x, y, 1) is positive above the horizon (towards
  // the sky) and (line(0), line(1)) has unit norm.
  Eigen::Vector3d line_normalized = Eigen::Vector3d::Zero();
  // Row of the horizon at each column (NaN where it does not cross the
  // column's vertical, e.g. outside the distortion's valid region).
  std::vector<double> row_per_column;
  // The distorted horizon as pixel points, left to right, for drawing.
  std::vector<Eigen::Vector2d> polyline;

  // Signed de-rotated distance of a pixel below the horizon, in pixels (fy
  // units): positive below (towards the floor). NaN if the pixel does not
  // undistort.
  double DistanceBelow(const PinholeCamera& camera,
                       const Eigen::Vector2d& pixel) const;
};

// The horizon of a camera whose pose over the floor is base_from_camera
// (base z up, floor z = 0).
Horizon ComputeHorizon(const PinholeCamera& camera,
                       const Rigid3d& base_from_camera);

}  // namespace stripeslam
