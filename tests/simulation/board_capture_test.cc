#include "simulation/board_capture.h"

#include "frontend/io/calibration_file.h"
#include "simulation/simulate_run.h"
#include "tests/support/sample_run.h"

#include <gtest/gtest.h>
#include <opencv2/calib3d.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <filesystem>

namespace stripeslam {
namespace {

namespace fs = std::filesystem;

std::vector<std::string> Images(const std::string& dir) {
  std::vector<std::string> files;
  for (const auto& entry : fs::directory_iterator(dir + "/cam0/data")) {
    files.push_back(entry.path().string());
  }
  std::sort(files.begin(), files.end());
  return files;
}

// The rendered chessboards are found by OpenCV, their corners sit where the
// true camera projects the true board corners, and calibrating from them
// recovers the true focal length.
TEST(BoardCapture, CameraBoardCornersMatchTheTruth) {
  const std::string root = testing::TemporaryFolder("board-camera");
  BoardCaptureOptions options;
  options.views = 16;
  options.quiet = true;
  BoardCaptureTruth truth;
  SimulateBoardCapture(options, root + "/capture", &truth);
  ASSERT_TRUE(fs::exists(root + "/capture.truth.yaml"));
  ASSERT_TRUE(fs::exists(root + "/capture/board.yaml"));
  const auto files = Images(root + "/capture");
  ASSERT_EQ(files.size(), 16u);
  const cv::Size pattern(options.inner_cols, options.inner_rows);
  std::vector<std::vector<cv::Point3f>> object_points;
  std::vector<std::vector<cv::Point2f>> image_points;
  double worst = 0;
  std::string missed;
  for (size_t k = 0; k < files.size(); ++k) {
    const cv::Mat gray = cv::imread(files[k], cv::IMREAD_GRAYSCALE);
    std::vector<cv::Point2f> corners;
    if (!cv::findChessboardCorners(gray, pattern, corners)) {
      missed += " " + std::to_string(k);
      continue;
    }
    cv::cornerSubPix(
        gray,
        corners,
        cv::Size(3, 3),
        cv::Size(-1, -1),
        cv::TermCriteria(
            cv::TermCriteria::EPS + cv::TermCriteria::COUNT, 40, 0.001));
    std::vector<cv::Point3f> object;
    for (int j = 0; j < options.inner_rows; ++j) {
      for (int i = 0; i < options.inner_cols; ++i) {
        object.emplace_back(static_cast<float>(i * options.square_meters),
                            static_cast<float>(j * options.square_meters),
                            0.0f);
      }
    }
    // OpenCV may order the corners from either end: compare both ways.
    double forward = 0, backward = 0;
    for (size_t c = 0; c < corners.size(); ++c) {
      const Eigen::Vector2d expected = truth.camera.Project(
          Eigen::Vector3d(truth.camera_from_board[k] *
                          Eigen::Vector3d(object[c].x, object[c].y, 0)));
      const cv::Point2f& a = corners[c];
      const cv::Point2f& b = corners[corners.size() - 1 - c];
      forward =
          std::max(forward, std::hypot(a.x - expected.x(), a.y - expected.y()));
      backward = std::max(backward,
                          std::hypot(b.x - expected.x(), b.y - expected.y()));
    }
    if (backward < forward) std::reverse(corners.begin(), corners.end());
    worst = std::max(worst, std::min(forward, backward));
    object_points.push_back(object);
    image_points.push_back(corners);
  }
  EXPECT_GE(image_points.size(), 15u) << "not found in views" << missed;
  EXPECT_LT(worst, 0.5);  // pixels
  cv::Mat k, d;
  std::vector<cv::Mat> r, t;
  const double rms =
      cv::calibrateCamera(object_points,
                          image_points,
                          cv::Size(options.width, options.height),
                          k,
                          d,
                          r,
                          t);
  EXPECT_LT(rms, 0.3);
  EXPECT_NEAR(k.at<double>(0, 0), truth.camera.fx, 0.01 * truth.camera.fx);
  EXPECT_NEAR(k.at<double>(1, 1), truth.camera.fy, 0.01 * truth.camera.fy);
  const CalibrationFile file =
      ReadCalibrationFile(root + "/capture.truth.yaml");
  ASSERT_TRUE(file.values.camera.has_value());
  EXPECT_NEAR(file.values.camera->fx, truth.camera.fx, 1e-6);
  EXPECT_FALSE(file.values.laser_plane.has_value());
}

// In a laser-board capture the stripe crosses the board in every view, and
// its pixels back-project onto the board plane and the true laser plane.
TEST(BoardCapture, LaserBoardStripeLiesOnBoardAndPlane) {
  const std::string root = testing::TemporaryFolder("board-laser");
  BoardCaptureOptions options;
  options.kind = BoardCaptureOptions::Kind::kLaserBoard;
  options.views = 15;
  options.sensor_noise = 0;
  options.quiet = true;
  BoardCaptureTruth truth;
  SimulateBoardCapture(options, root + "/capture", &truth);
  ASSERT_TRUE(fs::exists(root + "/capture/laser0/sensor.yaml"));
  const CalibrationFile file =
      ReadCalibrationFile(root + "/capture.truth.yaml");
  ASSERT_TRUE(file.values.laser_plane.has_value());
  const auto files = Images(root + "/capture");
  ASSERT_EQ(files.size(), 15u);
  int views_with_stripe = 0;
  for (size_t k = 0; k < files.size(); ++k) {
    const cv::Mat image = cv::imread(files[k], cv::IMREAD_COLOR);
    const Eigen::Vector3d normal = truth.camera_from_board[k].rotation.col(2);
    const double offset = normal.dot(truth.camera_from_board[k].translation);
    int on_board = 0;
    for (int u = 0; u < image.cols; ++u) {
      // The stripe saturates red on the white squares: the brightest red
      // pixel of a column crossing one.
      int best = -1;
      int best_red = 220;
      for (int v = 0; v < image.rows; ++v) {
        const int red = image.at<cv::Vec3b>(v, u)[2];
        if (red > best_red) {
          best_red = red;
          best = v;
        }
      }
      if (best < 0) continue;
      const auto ray = truth.camera.PixelRay(Eigen::Vector2d(u, best));
      ASSERT_TRUE(ray.has_value());
      const double t_board = offset / normal.dot(*ray);
      if (!(t_board > 0)) continue;
      // The board point under the pixel lies on the true laser plane to
      // within a pixel's footprint (whole-pixel rows here).
      const double footprint = t_board / truth.camera.fy;
      if (std::abs(truth.laser_plane.Distance(t_board * *ray)) <
          1.5 * footprint) {
        ++on_board;
      }
    }
    if (on_board > 25) ++views_with_stripe;
  }
  EXPECT_EQ(views_with_stripe, 15);
}

}  // namespace
}  // namespace stripeslam
