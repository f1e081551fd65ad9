#include "calibration/laser_calibration.h"

#include "calibration/image_folder.h"
#include "calibration/stripe_pixels.h"
#include "frontend/io/input_error.h"
#include "simulation/board_capture.h"
#include "tests/calibration/synthetic_board.h"

#include <gtest/gtest.h>
#include <opencv2/imgcodecs.hpp>

#include <cmath>
#include <filesystem>
#include <string>

namespace stripeslam {
namespace {

PinholeCamera TestCamera() {
  PinholeCamera camera;
  camera.width = 320;
  camera.height = 240;
  camera.fx = 300;
  camera.fy = 302;
  camera.cx = 162;
  camera.cy = 118;
  camera.k1 = -0.15;
  camera.k2 = 0.08;
  camera.p1 = 0.001;
  camera.p2 = -0.0008;
  return camera;
}

BoardTarget TestBoard() { return ParseBoardTarget("8x5", 0.02, "chessboard"); }

// A plane below the optical axis, tilted up towards the far field, as a
// laser mounted above the camera and pointing down gives.
LaserPlaned TruePlane() {
  LaserPlaned plane;
  plane.normal = Eigen::Vector3d(-0.03, 0.97, -0.24).normalized();
  plane.d = 0.075;
  return plane;
}

// Poses whose board the plane crosses well inside the corner grid.
std::vector<Rigid3d> CrossedPoses(const testing::SyntheticBoardRenderer& r,
                                  const LaserPlaned& plane,
                                  int count,
                                  uint32_t seed = 11) {
  const BoardTarget board = TestBoard();
  std::vector<Rigid3d> poses;
  for (const Rigid3d& pose : r.Poses(400, seed)) {
    double low = 1e9, high = -1e9;
    for (const cv::Point3f& c : board.ObjectPoints()) {
      const double e = plane.Distance(pose * Eigen::Vector3d(c.x, c.y, c.z));
      low = std::min(low, e);
      high = std::max(high, e);
    }
    // The line must cross the middle of the board.
    if (low < -0.015 && high > 0.015) poses.push_back(pose);
    if (static_cast<int>(poses.size()) == count) break;
  }
  return poses;
}

std::string Folder(const std::string& name) {
  const auto path = std::filesystem::temp_directory_path() / name;
  std::filesystem::remove_all(path);
  std::filesystem::create_directories(path);
  return path.string();
}

std::string Render(const std::string& name,
                   const std::vector<Rigid3d>& poses,
                   const std::optional<LaserPlaned>& plane,
                   const cv::Vec3d& bgr) {
  const std::string folder = Folder(name);
  const testing::SyntheticBoardRenderer renderer(TestCamera(), TestBoard());
  for (size_t i = 0; i < poses.size(); ++i) {
    char file[32];
    std::snprintf(file, sizeof(file), "/laser%02zu.png", i);
    cv::imwrite(folder + file, renderer.Render(poses[i], plane, bgr, 1.5, i));
  }
  return folder;
}

LaserCalibrationOptions Options(const std::string& color) {
  LaserCalibrationOptions options;
  options.board = TestBoard();
  options.color = ParseLaserColor(color);
  return options;
}

double AngleDeg(const LaserPlaned& a, const LaserPlaned& b) {
  return std::acos(std::min(1.0, std::abs(a.normal.dot(b.normal)))) * 180 /
         M_PI;
}

TEST(LaserCalibration, RecoversAGreenPlaneWithinTolerance) {
  const testing::SyntheticBoardRenderer renderer(TestCamera(), TestBoard());
  const LaserPlaned truth = TruePlane();
  const auto poses = CrossedPoses(renderer, truth, 8);
  ASSERT_EQ(poses.size(), 8u);
  const std::string folder =
      Render("stripeslam_laser_green", poses, truth, cv::Vec3d(60, 255, 60));
  const LaserCalibration result = CalibrateLaserFromImages(
      ListImages(folder), TestCamera(), Options("green"), folder);
  std::printf("plane error %.4f deg, %.4f mm; plane RMS %.4f mm\n%s",
              AngleDeg(result.plane, truth),
              (result.plane.d - truth.d) * 1e3,
              result.plane_rms_mm,
              FormatLaserReport(result).c_str());
  EXPECT_LT(AngleDeg(result.plane, truth), 0.2);
  EXPECT_NEAR(result.plane.d, truth.d, 0.0005);
  EXPECT_LT(result.plane_rms_mm, 0.5);
  ASSERT_TRUE(result.std.has_value());
  EXPECT_GT((*result.std)(2), 0.0);
  EXPECT_LT((*result.std)(2), 0.001);
  int used = 0;
  for (const auto& view : result.views) used += view.used;
  EXPECT_GE(used, 6);
}

// The robot's camera: 208x160 with its strong radial distortion.
PinholeCamera RobotCamera() {
  PinholeCamera camera;
  camera.width = 208;
  camera.height = 160;
  camera.fx = 199;
  camera.fy = 201;
  camera.cx = 103.5;
  camera.cy = 84.2;
  camera.k1 = -0.15;
  camera.k2 = 0.39;
  camera.p1 = -0.003;
  camera.p2 = 0.0005;
  return camera;
}

// The accuracy floor at the robot's resolution on the simulator's capture
// (horizontal red stripe, saturated on the white squares): a seed no other
// number in the docs was tuned on.
TEST(LaserCalibration, SimulatedRobotCaptureMeetsTheFloor) {
  const std::string folder = Folder("stripeslam_laser_sim");
  BoardCaptureOptions capture;
  capture.kind = BoardCaptureOptions::Kind::kLaserBoard;
  capture.seed = 31;
  capture.quiet = true;
  BoardCaptureTruth truth;
  SimulateBoardCapture(capture, folder, &truth);
  LaserCalibrationOptions options;
  options.board = ParseBoardTarget("9x6", 0.025, "chessboard");
  options.color = ParseLaserColor("red");
  const LaserCalibration result = CalibrateLaserFromImages(
      ListImages(folder), truth.camera, options, folder);
  std::printf("simulated: plane error %.4f deg, %.4f mm; plane RMS %.4f mm\n",
              AngleDeg(result.plane, truth.laser_plane),
              (result.plane.d - truth.laser_plane.d) * 1e3,
              result.plane_rms_mm);
  EXPECT_LT(AngleDeg(result.plane, truth.laser_plane), 0.2);
  EXPECT_NEAR(result.plane.d, truth.laser_plane.d, 0.0005);
  EXPECT_LT(result.plane_rms_mm, 0.5);
}

// A vertical green sheet (as on turntable scanners) at 208x160.
TEST(LaserCalibration, VerticalGreenStripeAtRobotResolution) {
  const testing::SyntheticBoardRenderer renderer(RobotCamera(), TestBoard());
  LaserPlaned truth;
  truth.normal = Eigen::Vector3d(0.96, 0.02, -0.28).normalized();
  truth.d = 0.06;
  const auto poses = CrossedPoses(renderer, truth, 10, 23);
  ASSERT_EQ(poses.size(), 10u);
  const std::string folder = Folder("stripeslam_laser_vertical");
  for (size_t i = 0; i < poses.size(); ++i) {
    char file[32];
    std::snprintf(file, sizeof(file), "/laser%02zu.png", i);
    cv::imwrite(
        folder + file,
        renderer.Render(poses[i], truth, cv::Vec3d(60, 255, 60), 1.5, 100 + i));
  }
  const LaserCalibration result = CalibrateLaserFromImages(
      ListImages(folder), RobotCamera(), Options("green"), folder);
  std::printf("vertical: plane error %.4f deg, %.4f mm; plane RMS %.4f mm\n",
              AngleDeg(result.plane, truth),
              (result.plane.d - truth.d) * 1e3,
              result.plane_rms_mm);
  EXPECT_LT(AngleDeg(result.plane, truth), 0.2);
  EXPECT_NEAR(result.plane.d, truth.d, 0.0005);
  EXPECT_LT(result.plane_rms_mm, 0.5);
}

TEST(StripePixels, FindsAVerticalRedStripeToSubpixel) {
  cv::Mat image(60, 80, CV_8UC3, cv::Scalar(120, 120, 120));
  const double centre = 41.3;
  for (int v = 0; v < image.rows; ++v) {
    for (int u = 0; u < image.cols; ++u) {
      const double s = std::exp(-0.5 * std::pow((u - centre) / 1.2, 2));
      // Additive laser light: red saturates and blooms into green and blue.
      image.at<cv::Vec3b>(v, u) =
          cv::Vec3b(120 + 40 * s, 120 + 40 * s, std::min(255.0, 120 + 200 * s));
    }
  }
  const cv::Mat mask(image.size(), CV_8U, cv::Scalar(255));
  const auto pixels = FindStripePixels(image, ParseLaserColor("red"), mask);
  ASSERT_GE(pixels.size(), 50u);
  for (const StripePixel& p : pixels) EXPECT_NEAR(p.pixel.x(), centre, 0.1);
  // Nothing in the laser's colour on a blue search.
  EXPECT_TRUE(FindStripePixels(image, ParseLaserColor("blue"), mask).empty());
}

TEST(LaserCalibration, NoStripeIsAClearError) {
  const testing::SyntheticBoardRenderer renderer(TestCamera(), TestBoard());
  const auto poses = CrossedPoses(renderer, TruePlane(), 3);
  const std::string folder =
      Render("stripeslam_laser_none", poses, std::nullopt, cv::Vec3d(0, 0, 0));
  try {
    CalibrateLaserFromImages(
        ListImages(folder), TestCamera(), Options("green"), folder);
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("no stripe"), std::string::npos)
        << e.what();
  }
}

TEST(LaserCalibration, TooFewViewsIsAClearError) {
  const testing::SyntheticBoardRenderer renderer(TestCamera(), TestBoard());
  const auto poses = CrossedPoses(renderer, TruePlane(), 2);
  const std::string folder = Render(
      "stripeslam_laser_two", poses, TruePlane(), cv::Vec3d(60, 255, 60));
  try {
    CalibrateLaserFromImages(
        ListImages(folder), TestCamera(), Options("green"), folder);
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("too few views"), std::string::npos)
        << e.what();
  }
}

TEST(LaserCalibration, OneRepeatedPoseIsDegenerate) {
  const testing::SyntheticBoardRenderer renderer(TestCamera(), TestBoard());
  const auto one = CrossedPoses(renderer, TruePlane(), 1);
  ASSERT_EQ(one.size(), 1u);
  const std::vector<Rigid3d> poses(3, one[0]);
  const std::string folder = Render(
      "stripeslam_laser_same", poses, TruePlane(), cv::Vec3d(60, 255, 60));
  try {
    CalibrateLaserFromImages(
        ListImages(folder), TestCamera(), Options("green"), folder);
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("degenerate"), std::string::npos)
        << e.what();
  }
}

TEST(LaserHue, ParsesNamesAndHues) {
  EXPECT_EQ(ParseLaserColor("green").hue_deg, 120);
  EXPECT_EQ(ParseLaserColor("-30").hue_deg, 330);
  EXPECT_THROW(ParseLaserColor("purple"), InputError);
}

}  // namespace
}  // namespace stripeslam
