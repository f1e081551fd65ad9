// Captures that look like photographs rather than the robot's 208x160
// frames: a 1280x720 camera with strong barrel distortion, lens blur,
// uneven ambient light, sensor noise and JPEG compression, a green laser
// that saturates on the white squares and is dim on the black ones, and
// the bad frames a real session has (no board, board half out of view,
// laser off). Both commands must skip the bad frames by name and still
// meet their floors on the rest.
#include "calibration/board_target.h"
#include "calibration/camera_calibration.h"
#include "calibration/image_folder.h"
#include "calibration/laser_calibration.h"
#include "calibration/stripe_pixels.h"
#include "tests/calibration/synthetic_board.h"

#include <gtest/gtest.h>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <random>
#include <string>
#include <unistd.h>

namespace stripeslam {
namespace {

// A wide-angle 1280x720 camera (about 68 degrees across) with the strong
// barrel distortion of a small lens.
PinholeCamera PhotoCamera() {
  PinholeCamera camera;
  camera.width = 1280;
  camera.height = 720;
  camera.fx = 940;
  camera.fy = 938;
  camera.cx = 652;
  camera.cy = 351;
  camera.k1 = -0.32;
  camera.k2 = 0.14;
  camera.p1 = 0.0006;
  camera.p2 = -0.0004;
  return camera;
}

BoardTarget PhotoBoard() { return ParseBoardTarget("8x5", 0.02, "chessboard"); }

std::string Folder(const std::string& name) {
  const auto path = std::filesystem::temp_directory_path() /
                    (name + "_" + std::to_string(::getpid()));
  std::filesystem::remove_all(path);
  std::filesystem::create_directories(path);
  return path.string();
}

// The colour cast of the room light (b, g, r added to every pixel).
const cv::Vec3d kWarmLight(0, 4, 10);
// Fluorescent light: white paper turns slightly green, the laser's hue.
const cv::Vec3d kGreenishLight(3, 14, 0);

// Lens blur of `blur_px` (Gaussian sigma), light falling off towards one
// corner (a lamp to the side) with an ambient colour cast, then JPEG at
// quality 85.
void WritePhoto(const cv::Mat& rendered,
                double blur_px,
                const std::string& path,
                const cv::Vec3d& cast = kWarmLight) {
  cv::Mat image;
  cv::GaussianBlur(rendered, image, cv::Size(0, 0), blur_px);
  cv::Mat lit(image.size(), CV_8UC3);
  for (int v = 0; v < image.rows; ++v) {
    for (int u = 0; u < image.cols; ++u) {
      const double gain = 0.8 +
                          0.3 * (1.0 - static_cast<double>(u) / image.cols) -
                          0.1 * static_cast<double>(v) / image.rows;
      const cv::Vec3b in = image.at<cv::Vec3b>(v, u);
      for (int c = 0; c < 3; ++c) {
        lit.at<cv::Vec3b>(v, u)[c] = static_cast<uint8_t>(
            std::clamp(std::round(gain * in[c] + cast[c]), 0.0, 255.0));
      }
    }
  }
  ASSERT_TRUE(cv::imwrite(path, lit, {cv::IMWRITE_JPEG_QUALITY, 85}));
}

std::string Name(const char* prefix, size_t i) {
  char name[48];
  std::snprintf(name, sizeof(name), "/%s%02zu.jpg", prefix, i);
  return name;
}

// The same pose moved so that half of the board leaves the image.
Rigid3d HalfOutOfView(const Rigid3d& pose) {
  Rigid3d moved = pose;
  moved.translation.x() += 0.6 * moved.translation.z();
  return moved;
}

// A pose with the board far to the side: nothing of it in the image.
Rigid3d NoBoard(const Rigid3d& pose) {
  Rigid3d moved = pose;
  moved.translation.x() += 5.0;
  return moved;
}

bool Mentions(const std::string& report,
              const std::string& file,
              const std::string& what) {
  for (size_t at = report.find(file); at != std::string::npos;
       at = report.find(file, at + 1)) {
    const size_t end = report.find('\n', at);
    if (report.substr(at, end - at).find(what) != std::string::npos) {
      return true;
    }
  }
  return false;
}

TEST(CalibrationPhotos, CameraFromBlurredJpegsWithBadFrames) {
  const PinholeCamera truth = PhotoCamera();
  const testing::SyntheticBoardRenderer renderer(truth, PhotoBoard());
  const std::vector<Rigid3d> poses = renderer.Poses(9, 41);
  ASSERT_EQ(poses.size(), 9u);
  const std::string folder = Folder("stripeslam_photo_camera");
  for (size_t i = 0; i < poses.size(); ++i) {
    // Every fourth photo more blurred (hand shake, focus).
    WritePhoto(renderer.Render(
                   poses[i], std::nullopt, cv::Vec3d(0, 0, 0), 2.0, 300 + i),
               i % 4 == 3 ? 2.5 : 1.0,
               folder + Name("view", i));
  }
  WritePhoto(
      renderer.Render(
          HalfOutOfView(poses[0]), std::nullopt, cv::Vec3d(0, 0, 0), 2.0, 400),
      1.0,
      folder + "/partial.jpg");
  WritePhoto(renderer.Render(
                 NoBoard(poses[1]), std::nullopt, cv::Vec3d(0, 0, 0), 2.0, 401),
             1.0,
             folder + "/empty.jpg");
  CameraCalibrationOptions options;
  options.board = PhotoBoard();
  const CameraCalibration result =
      CalibrateCameraFromImages(ListImages(folder), options, folder);
  const std::string report = FormatCameraReport(result);
  std::printf("%s", report.c_str());
  EXPECT_TRUE(Mentions(report, "partial.jpg", "no board found")) << report;
  EXPECT_TRUE(Mentions(report, "empty.jpg", "no board found")) << report;
  EXPECT_NEAR(result.camera.fx, truth.fx, 0.005 * truth.fx);
  EXPECT_NEAR(result.camera.fy, truth.fy, 0.005 * truth.fy);
  EXPECT_NEAR(result.camera.cx, truth.cx, 4.0);
  EXPECT_NEAR(result.camera.cy, truth.cy, 4.0);
  EXPECT_NEAR(result.camera.k1, truth.k1, 0.02);
  int used = 0;
  for (const CalibrationView& view : result.views) used += view.used;
  EXPECT_GE(used, 8);
  std::filesystem::remove_all(folder);
  // Pixels land where the true camera puts them, out to the corners.
  for (double x : {-0.6, 0.0, 0.6}) {
    for (double y : {-0.35, 0.0, 0.35}) {
      const Eigen::Vector3d p(x, y, 1.0);
      EXPECT_LT((result.camera.Project(p) - truth.Project(p)).norm(), 1.5)
          << x << " " << y;
    }
  }
}

// A large photo (2560x1440: the board is found on a half-size copy, then
// refined on the full image) gives corners as accurate as the 1280x720
// original, against the true projection of the board's corners.
TEST(CalibrationPhotos, LargePhotoCornersAreAccurate) {
  const PinholeCamera camera = PhotoCamera();
  const testing::SyntheticBoardRenderer renderer(camera, PhotoBoard());
  const Rigid3d pose = renderer.Poses(1, 47)[0];
  const cv::Mat half = renderer.Render(pose, std::nullopt, {}, 1.0, 700);
  cv::Mat large;
  cv::resize(half, large, cv::Size(2560, 1440), 0, 0, cv::INTER_CUBIC);
  const auto half_corners = FindBoard(half, PhotoBoard());
  const auto large_corners = FindBoard(large, PhotoBoard());
  ASSERT_TRUE(half_corners.has_value());
  ASSERT_TRUE(large_corners.has_value());
  const auto object = PhotoBoard().ObjectPoints();
  ASSERT_EQ(large_corners->size(), object.size());
  double half_sum = 0, large_sum = 0;
  for (size_t k = 0; k < object.size(); ++k) {
    const Eigen::Vector2d truth = camera.Project(Eigen::Vector3d(
        pose * Eigen::Vector3d(object[k].x, object[k].y, object[k].z)));
    const Eigen::Vector2d h((*half_corners)[k].x, (*half_corners)[k].y);
    // Large-image pixel x maps to (x - 0.5) / 2 in the original.
    const Eigen::Vector2d l(((*large_corners)[k].x - 0.5) / 2,
                            ((*large_corners)[k].y - 0.5) / 2);
    half_sum += (h - truth).squaredNorm();
    large_sum += (l - truth).squaredNorm();
  }
  const double half_rms = std::sqrt(half_sum / object.size());
  const double large_rms = std::sqrt(large_sum / object.size());
  std::printf(
      "corner RMS vs truth: 1280x720 %.3f px, 2560x1440 %.3f px "
      "(in 1280x720 pixels)\n",
      half_rms,
      large_rms);
  EXPECT_LT(large_rms, 0.15);
  EXPECT_LT(large_rms, 1.5 * half_rms + 0.02);
}

// A laser plane below the camera, tilted up to the far field.
LaserPlaned PhotoPlane() {
  LaserPlaned plane;
  plane.normal = Eigen::Vector3d(0.04, 0.96, -0.27).normalized();
  plane.d = 0.05;
  return plane;
}

std::vector<Rigid3d> CrossedPoses(const testing::SyntheticBoardRenderer& r,
                                  const LaserPlaned& plane,
                                  int count,
                                  uint32_t seed) {
  std::vector<Rigid3d> poses;
  for (const Rigid3d& pose : r.Poses(400, seed)) {
    double low = 1e9, high = -1e9;
    for (const cv::Point3f& c : PhotoBoard().ObjectPoints()) {
      const double e = plane.Distance(pose * Eigen::Vector3d(c.x, c.y, c.z));
      low = std::min(low, e);
      high = std::max(high, e);
    }
    if (low < -0.015 && high > 0.015) poses.push_back(pose);
    if (static_cast<int>(poses.size()) == count) break;
  }
  return poses;
}

double AngleDeg(const LaserPlaned& a, const LaserPlaned& b) {
  return std::acos(std::min(1.0, std::abs(a.normal.dot(b.normal)))) * 180 /
         M_PI;
}

TEST(CalibrationPhotos, GreenLaserOnBlurredJpegsWithBadFrames) {
  const PinholeCamera camera = PhotoCamera();
  const testing::SyntheticBoardRenderer renderer(camera, PhotoBoard());
  const LaserPlaned truth = PhotoPlane();
  const std::vector<Rigid3d> poses = CrossedPoses(renderer, truth, 7, 43);
  ASSERT_EQ(poses.size(), 7u);
  const std::string folder = Folder("stripeslam_photo_laser");
  // A green laser pointer: saturates the green channel on white and
  // blooms into red and blue; on the black squares a dim green line.
  const cv::Vec3d green(70, 330, 70);
  for (size_t i = 0; i < poses.size(); ++i) {
    WritePhoto(renderer.Render(poses[i], truth, green, 2.0, 500 + i),
               i % 3 == 2 ? 1.8 : 0.8,
               folder + Name("laser", i),
               i % 2 == 1 ? kGreenishLight : kWarmLight);
  }
  WritePhoto(renderer.Render(poses[0], std::nullopt, green, 2.0, 600),
             0.8,
             folder + "/laser_off.jpg");
  WritePhoto(renderer.Render(NoBoard(poses[1]), truth, green, 2.0, 601),
             0.8,
             folder + "/no_board.jpg");
  LaserCalibrationOptions options;
  options.board = PhotoBoard();
  options.color = ParseLaserColor("green");
  const LaserCalibration result =
      CalibrateLaserFromImages(ListImages(folder), camera, options, folder);
  const std::string report = FormatLaserReport(result);
  std::printf(
      "photo laser: plane error %.4f deg, %.4f mm; plane RMS %.4f mm\n%s",
      AngleDeg(result.plane, truth),
      (result.plane.d - truth.d) * 1e3,
      result.plane_rms_mm,
      report.c_str());
  EXPECT_TRUE(Mentions(report, "laser_off.jpg", "no stripe")) << report;
  EXPECT_TRUE(Mentions(report, "no_board.jpg", "no board")) << report;
  EXPECT_LT(AngleDeg(result.plane, truth), 0.2);
  EXPECT_NEAR(result.plane.d, truth.d, 0.0005);
  EXPECT_LT(result.plane_rms_mm, 0.5);
  int used = 0;
  for (const LaserView& view : result.views) used += view.used;
  EXPECT_GE(used, 6);
  std::filesystem::remove_all(folder);
}

}  // namespace
}  // namespace stripeslam
