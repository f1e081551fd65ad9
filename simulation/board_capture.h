#pragma once

#include "frontend/geometry/laser_plane.h"
#include "frontend/geometry/pinhole_camera.h"
#include "frontend/geometry/rigid3.h"

#include <cstdint>
#include <string>
#include <vector>

namespace stripeslam {

// A calibration capture: a chessboard held in front of the camera at
// varied poses, for camera intrinsics (camera-board) or for the laser
// plane (laser-board: the stripe crosses the board in every image).
struct BoardCaptureOptions {
  enum class Kind { kCameraBoard, kLaserBoard };
  Kind kind = Kind::kCameraBoard;
  uint64_t seed = 1;
  int inner_cols = 9, inner_rows = 6;  // inner corners
  double square_meters = 0.025;
  int views = 20;
  int width = 208, height = 160;
  int jpeg_quality = 0;       // 0 writes PNG
  double sensor_noise = 1.5;  // DN
  bool quiet = false;
};

// What the capture was rendered with.
struct BoardCaptureTruth {
  PinholeCamera camera;     // true intrinsics (sensor.yaml holds nominal)
  LaserPlaned laser_plane;  // true plane in cam0 (laser-board)
  std::vector<int64_t> timestamps_ns;
  std::vector<Rigid3d> camera_from_board;  // board frame: x along cols,
                                           // y along rows, z into board
};

// Writes DIR/cam0/{sensor.yaml,data.csv,data/}, DIR/board.yaml (the
// board's geometry), DIR/laser0/sensor.yaml (laser-board, nominal plane),
// DIR/groundtruth/board_poses.csv, and DIR.truth.yaml (camera intrinsics,
// and the true laser plane for laser-board).
void SimulateBoardCapture(const BoardCaptureOptions& options,
                          const std::string& out_dir,
                          BoardCaptureTruth* truth = nullptr);

}  // namespace stripeslam
