#pragma once

#include "calibration/board_target.h"
#include "frontend/geometry/laser_plane.h"
#include "frontend/geometry/pinhole_camera.h"
#include "frontend/geometry/rigid3.h"

#include <Eigen/Core>
#include <opencv2/core.hpp>

#include <cstdint>
#include <optional>
#include <vector>

namespace stripeslam::testing {

// Renders board images with a known camera by casting each (sub)pixel's
// ray onto the board plane, so the truth is exact: a chessboard of
// `board.cols` x `board.rows` inner corners (board frame: x along cols,
// y along rows, z = 0), one white square of margin, and optionally a
// Gaussian laser stripe where the plane (in cam0) meets the board.
class SyntheticBoardRenderer {
 public:
  SyntheticBoardRenderer(const PinholeCamera& camera, const BoardTarget& board);

  cv::Mat Render(const Rigid3d& cam_from_board,
                 const std::optional<LaserPlaned>& plane_in_cam,
                 const cv::Vec3d& laser_bgr,
                 double noise_dn,
                 uint32_t seed) const;

  // Varied, deterministic poses that keep the whole board in view.
  std::vector<Rigid3d> Poses(int count, uint32_t seed) const;

 private:
  static constexpr int kSupersample = 2;
  PinholeCamera camera_;
  BoardTarget board_;
  std::vector<Eigen::Vector3d> rays_;  // per subpixel, row-major
};

}  // namespace stripeslam::testing
