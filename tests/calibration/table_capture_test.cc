#include "calibration/table_capture.h"

#include "calibration/disparity_table.h"
#include "calibration/disparity_table_fit.h"
#include "frontend/geometry/kinematic_chain.h"
#include "frontend/io/input_error.h"
#include "tests/support/sample_run.h"

#include <gtest/gtest.h>
#include <opencv2/imgcodecs.hpp>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <random>
#include <string>
#include <sys/wait.h>
#include <vector>

namespace stripeslam {
namespace {

// Renders the robot facing a wall `distance_m` ahead of its base origin
// (plane x = distance in base), grey floor below, the laser stripe where
// the run's plane meets the first surface each pixel sees.
cv::Mat RenderWall(const RecordedRun& run,
                   int64_t timestamp_ns,
                   double distance_m,
                   bool laser_on,
                   uint32_t seed) {
  const PinholeCamera& camera = run.camera.camera;
  const Rigid3d base_from_camera =
      BaseFromBody(run.GroundAt(timestamp_ns)) *
      run.config.chain.BodyFromCamera(run.JointsAt(timestamp_ns));
  const Rigid3d camera_from_base = base_from_camera.inverse();
  std::mt19937 rng(seed);
  std::normal_distribution<double> noise(0.0, 1.5);
  cv::Mat image(camera.height, camera.width, CV_8UC3);
  for (int v = 0; v < camera.height; ++v) {
    for (int u = 0; u < camera.width; ++u) {
      double bgr[3] = {70, 70, 70};
      if (const auto ray = camera.PixelRay(Eigen::Vector2d(u, v))) {
        const Eigen::Vector3d direction = base_from_camera.rotation * *ray;
        const Eigen::Vector3d& origin = base_from_camera.translation;
        double s = direction.x() > 1e-9
                       ? (distance_m - origin.x()) / direction.x()
                       : 1e9;
        double albedo = 0.6;  // wall
        if (direction.z() < -1e-9 && -origin.z() / direction.z() < s) {
          s = -origin.z() / direction.z();
          albedo = 0.35;  // floor
        }
        if (s < 1e8) {
          const Eigen::Vector3d in_cam =
              camera_from_base * Eigen::Vector3d(origin + s * direction);
          // One pixel of Gaussian width at this depth.
          const double sigma_m = in_cam.z() / camera.fy;
          const double e = run.laser.plane.Distance(in_cam) / sigma_m;
          const double stripe = laser_on ? std::exp(-0.5 * e * e) : 0.0;
          const double grey = 200 * albedo;
          bgr[0] = grey + 20 * stripe;
          bgr[1] = grey + 15 * stripe;
          bgr[2] = grey + 250 * albedo * stripe;
        }
      }
      for (int c = 0; c < 3; ++c) {
        image.at<cv::Vec3b>(v, u)[c] = static_cast<uint8_t>(
            std::clamp(std::round(bgr[c] + noise(rng)), 0.0, 255.0));
      }
    }
  }
  return image;
}

// A capture folder: `distances` (one per frame) and their images.
std::string WriteCapture(const std::string& name,
                         const std::vector<double>& distances,
                         bool laser_on = true) {
  const std::string folder = testing::TemporaryFolder(name);
  RecordedRun run = testing::MakeSampleRun(static_cast<int>(distances.size()));
  run.joints.values.col(1).setZero();  // head straight ahead
  WriteRecordedRun(run, folder);
  std::string csv = "#timestamp [ns],distance [m]\n";
  for (size_t i = 0; i < distances.size(); ++i) {
    const CameraFrame& frame = run.frames[i];
    cv::imwrite(folder + "/cam0/data/" + frame.filename,
                RenderWall(run,
                           frame.timestamp_ns,
                           distances[i],
                           laser_on,
                           static_cast<uint32_t>(17 + i)));
    csv += std::to_string(frame.timestamp_ns) + "," +
           std::to_string(distances[i]) + "\n";
  }
  FILE* file = std::fopen((folder + "/distances.csv").c_str(), "w");
  std::fputs(csv.c_str(), file);
  std::fclose(file);
  return folder;
}

std::string ErrorOf(const std::string& folder) {
  try {
    ReadTableCapture(folder);
  } catch (const InputError& e) {
    return e.what();
  }
  return "no error";
}

TEST(TableCapture, FitsTheCurveFromWallImages) {
  std::vector<double> distances;
  for (double d : {0.25, 0.3, 0.35, 0.4, 0.5, 0.6, 0.7}) {
    distances.push_back(d);
    distances.push_back(d);  // two trials each
  }
  const std::string folder = WriteCapture("table_capture", distances);
  const TableCapture capture = ReadTableCapture(folder);
  ASSERT_EQ(capture.frames.size(), distances.size());
  ASSERT_EQ(capture.observations.size(), 7u);
  const DisparityFit fit =
      FitDisparityCurve(capture.observations, capture.distances_path);
  std::printf("%s%s",
              FormatTableCaptureReport(capture).c_str(),
              FormatDisparityReport(fit).c_str());
  // Subpixel stripes on a flat wall: the curve fits to a few millimetres
  // and, for a distance left out, beats the whole-pixel lookup (which is
  // exact in-sample: every distance has its own pixel here).
  EXPECT_LT(fit.model_rms_mm, 5.0);
  EXPECT_LT(fit.model_holdout_rms_mm, 5.0);
  EXPECT_LT(fit.model_holdout_rms_mm, fit.lookup_holdout_rms_mm);
  for (const TableCaptureFrame& frame : capture.frames) {
    const auto range = fit.curve.RangeAt(frame.pixel_below_horizon);
    ASSERT_TRUE(range.has_value());
    EXPECT_NEAR(*range, frame.distance_m, 0.01);
  }
}

TEST(TableCapture, NoStripeIsAClearError) {
  const std::string folder = WriteCapture(
      "table_capture_dark", {0.3, 0.4, 0.5, 0.6}, /*laser_on=*/false);
  EXPECT_NE(ErrorOf(folder).find("no stripe"), std::string::npos)
      << ErrorOf(folder);
}

TEST(TableCapture, TooFewDistancesIsAClearError) {
  const std::string folder =
      WriteCapture("table_capture_few", {0.3, 0.3, 0.4, 0.5});
  EXPECT_NE(ErrorOf(folder).find("too few distances"), std::string::npos)
      << ErrorOf(folder);
}

TEST(TableCapture, InconsistentDistancesAreAClearError) {
  // The frames at 0.4 and 0.6 m are labelled the other way round.
  const std::string folder =
      WriteCapture("table_capture_swapped", {0.3, 0.6, 0.5, 0.4, 0.7});
  const std::string csv = folder + "/distances.csv";
  std::string text;
  {
    FILE* file = std::fopen(csv.c_str(), "r");
    char buffer[512];
    while (std::fgets(buffer, sizeof(buffer), file)) text += buffer;
    std::fclose(file);
  }
  // Relabel: swap the 2nd and 4th distances.
  const auto swap_at = [&](const std::string& a, const std::string& b) {
    const size_t i = text.find(a), j = text.find(b);
    ASSERT_NE(i, std::string::npos);
    ASSERT_NE(j, std::string::npos);
    text.replace(j, b.size(), a);
    text.replace(i, a.size(), b);
  };
  swap_at("0.600000", "0.400000");
  FILE* file = std::fopen(csv.c_str(), "w");
  std::fputs(text.c_str(), file);
  std::fclose(file);
  EXPECT_NE(ErrorOf(folder).find("inconsistent distances"), std::string::npos)
      << ErrorOf(folder);
  // A timestamp that is no frame of the run.
  file = std::fopen(csv.c_str(), "a");
  std::fputs("5,0.8\n", file);
  std::fclose(file);
  EXPECT_NE(ErrorOf(folder).find("not a frame"), std::string::npos)
      << ErrorOf(folder);
}

// `stripeslam calibrate table --run DIR` as a user runs it: the binary
// (STRIPESLAM_BINARY) writes a table.yaml that reads back and maps every
// frame's pixel to its distance; a capture without distances.csv exits 1
// with a message naming that file and leaves no table behind.
std::string RunBinary(const std::string& args, int* exit_code) {
  const char* binary = std::getenv("STRIPESLAM_BINARY");
  const std::string command =
      std::string("STRIPESLAM_QUIET=1 '") + binary + "' " + args + " 2>&1";
  FILE* pipe = popen(command.c_str(), "r");
  std::string output;
  char buffer[512];
  while (pipe && std::fgets(buffer, sizeof(buffer), pipe)) output += buffer;
  const int status = pipe ? pclose(pipe) : -1;
  *exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return output;
}

TEST(TableCapture, CalibrateTableRunThroughTheCommandLine) {
  const char* binary = std::getenv("STRIPESLAM_BINARY");
  if (!binary || !std::filesystem::exists(binary)) {
    GTEST_SKIP() << "STRIPESLAM_BINARY not built";
  }
  std::vector<double> distances;
  for (double d : {0.25, 0.3, 0.35, 0.4, 0.5, 0.6, 0.7}) distances.push_back(d);
  const std::string folder = WriteCapture("table_capture_cli", distances);
  const std::string out = testing::TemporaryFolder("table_capture_cli_out");
  int code = -1;
  const std::string output = RunBinary(
      "calibrate table --run '" + folder + "' --out '" + out + "/table.yaml'",
      &code);
  ASSERT_EQ(code, 0) << output;
  const DisparityCurve curve = ReadDisparityTable(out + "/table.yaml");
  const TableCapture capture = ReadTableCapture(folder);
  ASSERT_EQ(capture.frames.size(), distances.size());
  for (const TableCaptureFrame& frame : capture.frames) {
    const auto range = curve.RangeAt(frame.pixel_below_horizon);
    ASSERT_TRUE(range.has_value());
    EXPECT_NEAR(*range, frame.distance_m, 0.01);
  }
  EXPECT_NEAR(curve.min_range_m, 0.25, 1e-9);
  EXPECT_NEAR(curve.max_range_m, 0.7, 1e-9);

  std::filesystem::remove(folder + "/distances.csv");
  const std::string failed = RunBinary(
      "calibrate table --run '" + folder + "' --out '" + out + "/bad.yaml'",
      &code);
  EXPECT_EQ(code, 1) << failed;
  EXPECT_NE(failed.find("distances.csv"), std::string::npos) << failed;
  EXPECT_FALSE(std::filesystem::exists(out + "/bad.yaml"));
}

}  // namespace
}  // namespace stripeslam
