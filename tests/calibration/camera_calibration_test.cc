#include "calibration/camera_calibration.h"

#include "calibration/image_folder.h"
#include "frontend/io/input_error.h"
#include "tests/calibration/synthetic_board.h"

#include <gtest/gtest.h>
#include <opencv2/imgcodecs.hpp>

#include <algorithm>
#include <filesystem>
#include <random>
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

std::string Folder(const std::string& name) {
  const auto path = std::filesystem::temp_directory_path() / name;
  std::filesystem::remove_all(path);
  std::filesystem::create_directories(path);
  return path.string();
}

std::string WriteViews(const std::string& name,
                       const std::vector<Rigid3d>& poses) {
  const std::string folder = Folder(name);
  const testing::SyntheticBoardRenderer renderer(TestCamera(), TestBoard());
  for (size_t i = 0; i < poses.size(); ++i) {
    const cv::Mat image = renderer.Render(
        poses[i], std::nullopt, cv::Vec3d(0, 0, 0), 1.5, 10 + i);
    char file[32];
    std::snprintf(file, sizeof(file), "/view%02zu.png", i);
    cv::imwrite(folder + file, image);
  }
  return folder;
}

CameraCalibrationOptions Options() {
  CameraCalibrationOptions options;
  options.board = TestBoard();
  return options;
}

TEST(CameraCalibration, RecoversIntrinsicsWithinOnePercent) {
  const testing::SyntheticBoardRenderer renderer(TestCamera(), TestBoard());
  const std::string folder =
      WriteViews("stripeslam_camera_views", renderer.Poses(14, 3));
  const CameraCalibration result =
      CalibrateCameraFromImages(ListImages(folder), Options(), folder);
  const PinholeCamera truth = TestCamera();
  EXPECT_NEAR(result.camera.fx, truth.fx, 0.01 * truth.fx);
  EXPECT_NEAR(result.camera.fy, truth.fy, 0.01 * truth.fy);
  EXPECT_NEAR(result.camera.cx, truth.cx, 0.01 * truth.cx);
  EXPECT_NEAR(result.camera.cy, truth.cy, 0.01 * truth.cy);
  EXPECT_NEAR(result.camera.k1, truth.k1, 0.02);
  EXPECT_EQ(result.camera.k3, 0.0);
  EXPECT_LT(result.rms_px, 0.3);
  EXPECT_EQ(result.camera.width, 320);
  // Pixels land where the true camera puts them, over the image.
  for (double x : {-0.3, 0.0, 0.3}) {
    for (double y : {-0.2, 0.0, 0.2}) {
      const Eigen::Vector3d p(x, y, 1.0);
      EXPECT_LT((result.camera.Project(p) - truth.Project(p)).norm(), 1.0);
    }
  }
}

// Photos with a red stripe across the board (--laser-color red): the
// corners under it are left out and the intrinsics stay within 1 %.
TEST(CameraCalibration, LeavesOutCornersUnderTheLaserStripe) {
  const testing::SyntheticBoardRenderer renderer(TestCamera(), TestBoard());
  LaserPlaned plane;
  plane.normal = Eigen::Vector3d(-0.03, 0.97, -0.24).normalized();
  plane.d = 0.02;
  const std::vector<Rigid3d> poses = renderer.Poses(14, 3);
  const std::string folder = Folder("stripeslam_camera_stripe");
  for (size_t i = 0; i < poses.size(); ++i) {
    char file[32];
    std::snprintf(file, sizeof(file), "/view%02zu.png", i);
    cv::imwrite(
        folder + file,
        renderer.Render(poses[i], plane, cv::Vec3d(60, 60, 400), 1.5, 10 + i));
  }
  CameraCalibrationOptions options = Options();
  options.laser_color = ParseLaserColor("red");
  const CameraCalibration result =
      CalibrateCameraFromImages(ListImages(folder), options, folder);
  int left_out = 0, views_with_stripe = 0;
  for (const CalibrationView& view : result.views) {
    const int n = static_cast<int>(
        std::count(view.corner_used.begin(), view.corner_used.end(), false));
    left_out += n;
    views_with_stripe += n > 0;
  }
  std::printf("%d corners left out in %d views; fx %.2f cy %.2f\n",
              left_out,
              views_with_stripe,
              result.camera.fx,
              result.camera.cy);
  EXPECT_GE(views_with_stripe, 3);
  const PinholeCamera truth = TestCamera();
  EXPECT_NEAR(result.camera.fx, truth.fx, 0.01 * truth.fx);
  EXPECT_NEAR(result.camera.fy, truth.fy, 0.01 * truth.fy);
  EXPECT_NEAR(result.camera.cx, truth.cx, 0.01 * truth.cx);
  EXPECT_NEAR(result.camera.cy, truth.cy, 0.01 * truth.cy);
}

TEST(CameraCalibration, RejectsAViewWithBadCorners) {
  const testing::SyntheticBoardRenderer renderer(TestCamera(), TestBoard());
  std::vector<CalibrationView> views;
  const std::vector<Rigid3d> poses = renderer.Poses(10, 5);
  const auto object = TestBoard().ObjectPoints();
  std::mt19937 rng(1);
  std::normal_distribution<double> noise(0, 0.05);
  for (size_t i = 0; i < poses.size(); ++i) {
    CalibrationView view;
    view.image = "view" + std::to_string(i);
    view.board_found = true;
    for (const cv::Point3f& corner : object) {
      const Eigen::Vector2d uv = TestCamera().Project(
          Eigen::Vector3d(poses[i] * Eigen::Vector3d(corner.x, corner.y, 0)));
      view.corners.emplace_back(uv.x() + noise(rng), uv.y() + noise(rng));
    }
    if (i == 4) {
      for (auto& c : view.corners) c.x += 3 * noise(rng) / 0.05;
    }
    views.push_back(view);
  }
  const CameraCalibration result =
      CalibrateFromViews(views, cv::Size(320, 240), Options(), "test");
  EXPECT_EQ(result.rejected_views, 1);
  EXPECT_FALSE(result.views[4].used);
  EXPECT_TRUE(result.views[3].used);
  EXPECT_NEAR(result.camera.fx, 300, 3);
}

TEST(CameraCalibration, NoBoardIsAClearError) {
  const std::string folder = Folder("stripeslam_camera_noboard");
  cv::Mat noise(240, 320, CV_8UC3);
  cv::randu(noise, 0, 255);
  for (int i = 0; i < 3; ++i) {
    cv::imwrite(folder + "/n" + std::to_string(i) + ".png", noise);
  }
  try {
    CalibrateCameraFromImages(ListImages(folder), Options(), folder);
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("no board found"), std::string::npos)
        << e.what();
  }
}

TEST(CameraCalibration, TooFewViewsIsAClearError) {
  const testing::SyntheticBoardRenderer renderer(TestCamera(), TestBoard());
  const std::string folder =
      WriteViews("stripeslam_camera_two", renderer.Poses(2, 7));
  try {
    CalibrateCameraFromImages(ListImages(folder), Options(), folder);
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("too few views"), std::string::npos)
        << e.what();
  }
}

TEST(CameraCalibration, FrontoParallelViewsAreDegenerate) {
  std::vector<Rigid3d> poses;
  for (int i = 0; i < 5; ++i) {
    poses.emplace_back(Eigen::Matrix3d::Identity(),
                       Eigen::Vector3d(-0.07 + 0.005 * i, -0.04, 0.45));
  }
  const std::string folder = WriteViews("stripeslam_camera_flat", poses);
  try {
    CalibrateCameraFromImages(ListImages(folder), Options(), folder);
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("degenerate"), std::string::npos)
        << e.what();
  }
}

TEST(ImageFolder, MissingFolderAndEmptyFolderAreErrors) {
  EXPECT_THROW(ListImages("/nonexistent/stripeslam"), InputError);
  EXPECT_THROW(ListImages(Folder("stripeslam_empty_images")), InputError);
}

}  // namespace
}  // namespace stripeslam
