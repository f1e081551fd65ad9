#include "simulation/simulate_run.h"

#include "frontend/io/calibration_file.h"
#include "frontend/io/input_error.h"
#include "frontend/io/recorded_run.h"
#include "simulation/renderer.h"
#include "simulation/scene.h"
#include "tests/support/sample_run.h"

#include <gtest/gtest.h>
#include <opencv2/imgcodecs.hpp>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

namespace stripeslam {
namespace {

namespace fs = std::filesystem;

std::string ReadBytes(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream out;
  out << in.rdbuf();
  return out.str();
}

// All files under a folder, relative path -> bytes.
std::map<std::string, std::string> FolderContents(const std::string& folder) {
  std::map<std::string, std::string> contents;
  for (const auto& entry : fs::recursive_directory_iterator(folder)) {
    if (entry.is_regular_file()) {
      contents[fs::relative(entry.path(), folder).string()] =
          ReadBytes(entry.path());
    }
  }
  return contents;
}

SimulationOptions QuickOptions(const std::string& scene, int frames) {
  SimulationOptions options;
  options.scene = scene;
  options.frames = frames;
  options.quiet = true;
  return options;
}

double DistanceToSegment(const Eigen::Vector2d& p, const Eigen::Vector4d& s) {
  const Eigen::Vector2d a(s(0), s(1)), b(s(2), s(3));
  const Eigen::Vector2d e = b - a;
  const double f = std::clamp((p - a).dot(e) / e.squaredNorm(), 0.0, 1.0);
  return (a + f * e - p).norm();
}

TEST(SimulateRun, WrittenRunPassesTheReader) {
  const std::string root = testing::TemporaryFolder("sim-reader");
  const std::string dir = root + "/run";
  SimulateRun(QuickOptions("hallway", 12), dir);
  const RecordedRun run = ReadRecordedRun(dir, true);
  EXPECT_EQ(run.frames.size(), 12u);
  EXPECT_EQ(run.config.chain.num_joints(), 3);
  ASSERT_TRUE(run.groundtruth.has_value());
  ASSERT_TRUE(run.ground.has_value());
  ASSERT_TRUE(run.commands.has_value());
  EXPECT_GE(run.groundtruth->size(), run.frames.size());
  EXPECT_EQ(run.walls.size(), BuiltinScene("hallway").world.walls().size());
  std::string why;
  for (size_t i = 0; i < run.frames.size(); ++i) {
    const auto image = LoadFrameImage(run, i, &why);
    ASSERT_TRUE(image.has_value()) << why;
    EXPECT_EQ(image->cols, 208);
    EXPECT_EQ(image->rows, 160);
  }
  // Logs cover every frame.
  EXPECT_LE(run.joints.timestamps_ns.front(), run.frames.front().timestamp_ns);
  EXPECT_GE(run.joints.timestamps_ns.back(), run.frames.back().timestamp_ns);
  const CalibrationFile truth = ReadCalibrationFile(TruthFilePath(dir));
  ASSERT_TRUE(truth.values.laser_plane.has_value());
  ASSERT_TRUE(truth.values.ground_bias.has_value());
  ASSERT_TRUE(truth.values.camera_mount_xyz.has_value());
  // The truth differs from the nominal plane in the run, by a few degrees.
  const double angle = std::acos(std::clamp(
      truth.values.laser_plane->normal.dot(run.laser.plane.normal), -1.0, 1.0));
  EXPECT_GT(angle, DegreesToRadians(0.9));
  EXPECT_LT(angle, DegreesToRadians(4.5));
  EXPECT_FALSE(fs::exists(dir + "/run.truth.yaml"));  // beside, not inside
}

TEST(SimulateRun, SameSeedGivesByteIdenticalRuns) {
  const std::string root = testing::TemporaryFolder("sim-determinism");
  SimulationOptions options = QuickOptions("rooms", 6);
  options.jpeg_quality = 80;
  SimulateRun(options, root + "/a");
  SimulateRun(options, root + "/b");
  options.seed = 2;
  SimulateRun(options, root + "/c");
  const auto a = FolderContents(root + "/a");
  EXPECT_EQ(a.size(), FolderContents(root + "/b").size());
  EXPECT_TRUE(a == FolderContents(root + "/b"));
  EXPECT_EQ(ReadBytes(root + "/a.truth.yaml"),
            ReadBytes(root + "/b.truth.yaml"));
  EXPECT_FALSE(a == FolderContents(root + "/c"));
}

TEST(SimulateRun, RefusesToReplaceAFolderThatIsNotARun) {
  const std::string root = testing::TemporaryFolder("sim-refuse");
  fs::create_directories(root + "/precious");
  std::ofstream(root + "/precious/notes.txt") << "keep me";
  EXPECT_THROW(SimulateRun(QuickOptions("hallway", 2), root + "/precious"),
               InputError);
  EXPECT_TRUE(fs::exists(root + "/precious/notes.txt"));
}

TEST(SimulateRun, LoggedNoiseMatchesItsConfiguration) {
  const std::string root = testing::TemporaryFolder("sim-noise");
  SimulationOptions options = QuickOptions("hallway", 450);
  options.joint_noise_radians = 0.004;
  options.ground_height_noise_meters = 0.003;
  options.ground_angle_noise_radians = 0.006;
  // Only the logs matter here: keep the images cheap.
  options.width = 32;
  options.height = 24;
  SimulationTruth truth;
  SimulateRun(options, root + "/run", &truth);
  const RecordedRun run = ReadRecordedRun(root + "/run");
  ASSERT_EQ(run.joints.size(), truth.joints_noise_free.size());
  ASSERT_GT(run.joints.size(), 500u);
  const auto residual_std = [](const Eigen::MatrixXd& logged,
                               const Eigen::MatrixXd& clean,
                               int column) {
    const Eigen::VectorXd r = logged.col(column) - clean.col(column);
    const double mean = r.mean();
    return std::sqrt((r.array() - mean).square().sum() / (r.size() - 1));
  };
  for (int c = 0; c < 3; ++c) {
    EXPECT_NEAR(
        residual_std(run.joints.values, truth.joints_noise_free.values, c),
        options.joint_noise_radians,
        0.2 * options.joint_noise_radians)
        << "joint " << c;
  }
  ASSERT_TRUE(run.ground.has_value());
  EXPECT_NEAR(
      residual_std(run.ground->values, truth.ground_noise_free.values, 0),
      options.ground_height_noise_meters,
      0.2 * options.ground_height_noise_meters);
  for (int c = 1; c < 3; ++c) {
    EXPECT_NEAR(
        residual_std(run.ground->values, truth.ground_noise_free.values, c),
        options.ground_angle_noise_radians,
        0.2 * options.ground_angle_noise_radians);
  }
  // The ground pitch bias is within its configured range.
  const double pitch_bias = truth.calibration.ground_bias(1);
  EXPECT_GE(std::abs(pitch_bias), DegreesToRadians(0.5));
  EXPECT_LE(std::abs(pitch_bias), DegreesToRadians(1.0));
}

// The follower drives the whole route (laps included) without touching a
// wall, at the true speed scale, and comes back past the start.
TEST(SimulateRun, RobotDrivesTheRouteClearOfTheWalls) {
  for (const std::string scene_name : {"loop", "rooms", "curve"}) {
    const std::string root =
        testing::TemporaryFolder("sim-route-" + scene_name);
    SimulationOptions options = QuickOptions(scene_name, 0);  // whole route
    options.width = 16;  // only the motion matters here
    options.height = 12;
    options.motion_blur = false;
    SimulationTruth truth;
    SimulateRun(options, root + "/run", &truth);
    const RecordedRun run = ReadRecordedRun(root + "/run", true);
    const Scene scene = BuiltinScene(scene_name);
    double closest = std::numeric_limits<double>::infinity();
    double walked = 0;
    for (size_t i = 0; i < truth.world_from_base.size(); ++i) {
      const Eigen::Vector2d p = truth.world_from_base[i].translation();
      for (const auto& segment : run.walls) {
        closest = std::min(closest, DistanceToSegment(p, segment));
      }
      if (i > 0) {
        walked += (p - truth.world_from_base[i - 1].translation()).norm();
      }
    }
    EXPECT_GT(closest, 0.12) << scene_name;  // the body is ~0.18 m wide
    // Commanded distance: v held from each cmd0 row to the next.
    const TimeSeries& cmd = *run.commands;
    double commanded = 0;
    const int64_t last = run.frames.back().timestamp_ns;
    for (size_t k = 0; k + 1 < cmd.size() && cmd.timestamps_ns[k] < last; ++k) {
      const int64_t end = std::min(cmd.timestamps_ns[k + 1], last);
      commanded += cmd.values(static_cast<Eigen::Index>(k), 0) *
                   (end - cmd.timestamps_ns[k]) * 1e-9;
    }
    EXPECT_NEAR(walked / commanded, truth.motion.speed_scale, 0.08)
        << scene_name;
    // Route length: closed routes are driven `laps` times.
    double route = 0;
    const size_t legs = scene.route.size() - (scene.route_closed ? 0 : 1);
    for (size_t k = 0; k < legs; ++k) {
      route +=
          (scene.route[(k + 1) % scene.route.size()] - scene.route[k]).norm();
    }
    if (scene.route_closed) route *= scene.laps;
    EXPECT_GT(walked, 0.9 * route) << scene_name;
    EXPECT_LT(walked, 1.15 * route) << scene_name;
    std::printf(
        "%s: %zu frames, walked %.2f m of %.2f m, closest wall %.3f m\n",
        scene_name.c_str(),
        run.frames.size(),
        walked,
        route,
        closest);
  }
}

// Stripe pixels found in the written images, triangulated with the true
// plane and the true camera pose, lie on the true walls (or the floor).
TEST(SimulateRun, StripePixelsTriangulateOntoTheTrueWalls) {
  const std::string root = testing::TemporaryFolder("sim-stripe");
  SimulationOptions options = QuickOptions("loop", 40);
  options.render.sensor_noise = 0;
  options.render.speckle = 0;
  options.motion_blur = false;
  SimulationTruth truth;
  SimulateRun(options, root + "/run", &truth);
  const RecordedRun run = ReadRecordedRun(root + "/run", true);
  const Scene scene = RunScene(options);
  RenderOptions render = options.render;
  render.light_level = scene.light_level;
  const Renderer renderer(truth.calibration.camera,
                          scene.world,
                          render,
                          RunTextureSeed(options.seed));
  const LaserPlaned& plane = truth.calibration.laser_plane;
  std::vector<double> wall_errors, floor_errors;
  for (size_t i = 0; i < run.frames.size(); ++i) {
    std::string why;
    const auto image = LoadFrameImage(run, i, &why);
    ASSERT_TRUE(image.has_value()) << why;
    // Without noise, the stripe is the difference to a laser-off render.
    const cv::Mat dark =
        renderer.Render({truth.world_from_camera[i]}, nullptr, 0);
    for (int u = 0; u < image->cols; ++u) {
      std::vector<double> column(image->rows);
      for (int v = 0; v < image->rows; ++v) {
        const cv::Vec3b a = image->at<cv::Vec3b>(v, u);
        const cv::Vec3b b = dark.at<cv::Vec3b>(v, u);
        column[v] = (a[0] + a[1] + a[2]) - (b[0] + b[1] + b[2]);
      }
      const int peak = static_cast<int>(
          std::max_element(column.begin(), column.end()) - column.begin());
      if (column[peak] < 60 || peak < 4 || peak >= image->rows - 4) continue;
      double sum = 0, weighted = 0;
      for (int v = peak - 4; v <= peak + 4; ++v) {
        if (column[v] < 0.1 * column[peak]) continue;
        sum += column[v];
        weighted += column[v] * v;
      }
      const auto ray =
          truth.calibration.camera.PixelRay(Eigen::Vector2d(u, weighted / sum));
      ASSERT_TRUE(ray.has_value());
      const double t = plane.RayParameter(*ray);
      if (!(t > 0) || t > 0.7) continue;  // near range: sub-mm precision
      const Eigen::Vector3d p = truth.world_from_camera[i] * (t * *ray);
      double wall = std::numeric_limits<double>::infinity();
      for (const auto& segment : run.walls) {
        wall = std::min(wall, DistanceToSegment(p.head<2>(), segment));
      }
      if (p.z() < 0.01) {
        floor_errors.push_back(std::abs(p.z()));
      } else {
        wall_errors.push_back(wall);
      }
    }
  }
  ASSERT_GT(wall_errors.size(), 300u);
  std::sort(wall_errors.begin(), wall_errors.end());
  const double median = wall_errors[wall_errors.size() / 2];
  const double p95 = wall_errors[wall_errors.size() * 95 / 100];
  EXPECT_LT(median, 0.001);
  EXPECT_LT(p95, 0.005);
  if (!floor_errors.empty()) {
    std::sort(floor_errors.begin(), floor_errors.end());
    EXPECT_LT(floor_errors[floor_errors.size() / 2], 0.002);
  }
  RecordProperty("wall_points", static_cast<int>(wall_errors.size()));
  std::printf(
      "stripe check: %zu wall points, median %.2f mm, p95 %.2f mm, "
      "max %.2f mm; %zu floor points\n",
      wall_errors.size(),
      1e3 * median,
      1e3 * p95,
      1e3 * wall_errors.back(),
      floor_errors.size());
}

}  // namespace
}  // namespace stripeslam
