// Wall texture tracked between frames of a simulated run, placed on the
// wall each frame's own stripe gives and checked against the true walk:
// a feature's wall point seen from frame a and from frame b must be the
// same point. The cameras are the ones the smoother has: the run's
// readings (joints0, ground0) at the true calibration, noise and all.
#include "frontend/odometry/wall_features.h"

#include "frontend/geometry/lift.h"
#include "frontend/io/calibration_file.h"
#include "frontend/io/recorded_run.h"
#include "frontend/io/time_series_smoothing.h"
#include "frontend/odometry/floor_features.h"
#include "frontend/odometry/planar_consensus.h"
#include "frontend/range/range_model.h"
#include "frontend/range/stripe_geometry.h"
#include "frontend/stripe/stripe_detector.h"
#include "frontend/stripe/stripe_scan.h"
#include "simulation/robot_model.h"
#include "simulation/scene.h"
#include "simulation/simulate_run.h"
#include "simulation/world.h"
#include "tests/support/sample_run.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <functional>
#include <string>
#include <vector>

namespace stripeslam {
namespace {

TEST(WallAt, FitsTheStripesLineAndRefusesACorner) {
  WallFeatureOptions options;
  std::vector<WallStripePoint> straight, corner;
  for (int k = 0; k < 20; ++k) {
    WallStripePoint p;
    p.pixel = Eigen::Vector2d(100 + k, 80);
    // The wall y = 0.5 + 0.2 x, seen from the base's origin.
    const double x = 0.3 + 0.01 * k;
    p.xy_in_base = Eigen::Vector2d(x, 0.5 + 0.2 * x);
    straight.push_back(p);
    // The same, bent by 90 degrees halfway.
    if (k >= 10) p.xy_in_base = Eigen::Vector2d(0.4, 0.58 + 0.01 * (k - 10));
    corner.push_back(p);
  }
  WallPlane wall;
  ASSERT_TRUE(WallAt(straight, 110, options, &wall));
  const Eigen::Vector2d on_wall(1.0, 0.7);
  EXPECT_NEAR(wall.normal.dot(on_wall), wall.offset, 1e-9);
  EXPECT_NEAR(std::abs(wall.normal.dot(Eigen::Vector2d(1, 0.2).normalized())),
              0.0,
              1e-9);
  EXPECT_FALSE(WallAt(corner, 110, options, &wall));
  EXPECT_FALSE(WallAt(straight, 160, options, &wall)) << "no stripe there";
  EXPECT_FALSE(WallAt(straight, 116, options, &wall))
      << "a window there reaches past the wall's end";
  std::vector<WallStripePoint> doorway = straight;
  doorway.erase(doorway.begin() + 8, doorway.begin() + 13);
  EXPECT_FALSE(WallAt(doorway, 110, options, &wall))
      << "a break in the stripe: a window there looks through it";

  // A camera at 0.2 m looking along +y meets the wall where y = 0.5.
  const Rigid3d camera(Eigen::Matrix3d::Identity(), Eigen::Vector3d(0, 0, 0.2));
  ASSERT_TRUE(WallAt(straight, 110, options, &wall));
  Eigen::Vector3d p;
  ASSERT_TRUE(RayOnWall(camera, Eigen::Vector3d(0, 1, 0), wall, &p));
  EXPECT_NEAR(p.y(), 0.5, 1e-9);
  EXPECT_NEAR(p.z(), 0.2, 1e-9);
  EXPECT_FALSE(RayOnWall(camera, Eigen::Vector3d(0, -1, 0), wall, &p))
      << "the wall is behind";
}

TEST(RowBelowTopEdge, EndsTheBandBelowAWallsTopEdge) {
  // Textured wall from row 40 down, a brighter background above it.
  cv::Mat image(120, 60, CV_8UC1);
  cv::randu(image, cv::Scalar(90), cv::Scalar(110));
  image.rowRange(0, 40) += cv::Scalar(60);
  const WallFeatureOptions options;
  const int half_window = options.window_px / 2;
  // The band runs from row 10 to row 90; no window may reach row 39.
  const int row = RowBelowTopEdge(image, 30, 10, 90, options);
  EXPECT_GE(row - half_window, 40);
  EXPECT_LE(row - half_window, 42);
  // Without the edge the whole band is kept.
  cv::Mat plain(120, 60, CV_8UC1);
  cv::randu(plain, cv::Scalar(90), cv::Scalar(110));
  EXPECT_EQ(RowBelowTopEdge(plain, 30, 10, 90, options), 10);
  WallFeatureOptions off = options;
  off.top_edge_ratio = 0;
  off.top_edge_min_step = 1e9;
  EXPECT_EQ(RowBelowTopEdge(image, 30, 10, 90, off), 10);
}

TEST(PlanarConsensus, KeepsThePointsOfOneRigidMotion) {
  std::vector<Eigen::Vector2d> a, b;
  const double angle = 0.05;
  const Eigen::Matrix2d r = (Eigen::Matrix2d() << std::cos(angle),
                             -std::sin(angle),
                             std::sin(angle),
                             std::cos(angle))
                                .finished();
  for (int k = 0; k < 12; ++k) {
    const Eigen::Vector2d p(0.1 * k, 0.05 * (k % 3));
    a.push_back(p);
    // b sees p moved by the inverse motion; every fourth point moved on.
    Eigen::Vector2d q = r.transpose() * (p - Eigen::Vector2d(0.02, -0.01));
    if (k % 4 == 3) q += Eigen::Vector2d(0.02, 0);
    b.push_back(q);
  }
  const std::vector<int> in = PlanarConsensus(a, b);
  EXPECT_EQ(in, (std::vector<int>{0, 1, 2, 4, 5, 6, 8, 9, 10}));
  PlanarConsensusOptions strict;
  strict.min_inliers = 10;
  EXPECT_TRUE(PlanarConsensus(a, b, strict).empty());
}

struct WallStats {
  int pairs = 0, tracked_pairs = 0, features = 0;
  double sum_squared_error = 0;
  double sum_along_walk = 0;  // a bias here is a wrong distance walked
  double Rms() const { return std::sqrt(sum_squared_error / features); }
  double MeanAlongWalk() const { return sum_along_walk / features; }
};

struct TrackSettings {
  std::string scene = "hallway";
  uint64_t seed = 404;
  int frames = 80;
  // Added to the guess of each step: metres along the floor, radians of
  // yaw.
  Eigen::Vector3d guess_error = Eigen::Vector3d::Zero();
  // The readings' cameras (as the smoother has them) or the true ones.
  bool true_cameras = false;
};

// Tracks every consecutive pair of a run and hands each
// correspondence, with its frame a, to `each`; returns the pairs' counts
// in a WallStats whose error sums are left to `each`.
WallStats TrackRun(const TrackSettings& settings,
                   const std::function<void(size_t frame_a,
                                            const SimulationTruth& truth,
                                            const WallCorrespondence& c,
                                            WallStats* stats)>& each) {
  SimulationOptions options;
  options.scene = settings.scene;
  options.seed = settings.seed;
  options.frames = settings.frames;
  options.quiet = true;
  const std::string dir =
      testing::TemporaryFolder("wall-features-" + settings.scene) + "/run";
  SimulationTruth truth;
  SimulateRun(options, dir, &truth);
  RecordedRun run = ReadRecordedRun(dir);
  // As the smoother reads ground0 (its "auto" smoothing).
  run.ground =
      SmoothTimeSeriesAdaptively(*run.ground, kAutoSmoothingHalfWindows);
  StripeDetectorOptions detector_options;
  detector_options.color = LaserColor::Parse(run.laser.color);
  const StripeDetector detector(detector_options);
  const CalibrationFile calibration = ReadCalibrationFile(TruthFilePath(dir));
  const CalibrationValues& values = calibration.values;
  const auto model =
      MakeRangeModel("triangulation", run, &values, RangeModelOptions());
  double mount[kMountSize] = {0, 0, 0, 0, 0, 0};
  double ground_bias[kGroundBiasSize] = {0, 0, 0};
  for (int i = 0; i < 3; ++i) {
    if (values.camera_mount_rpy) mount[i] = (*values.camera_mount_rpy)[i];
    if (values.camera_mount_xyz) mount[3 + i] = (*values.camera_mount_xyz)[i];
    if (values.ground_bias) ground_bias[i] = (*values.ground_bias)[i];
  }
  const WallFeatureTracker tracker(run.camera.camera, WallFeatureOptions());

  WallStats stats;
  cv::Mat previous;
  std::vector<WallStripePoint> previous_walls;
  Rigid3d previous_camera;
  for (size_t frame = 0; frame < run.frames.size(); ++frame) {
    std::string why;
    const auto image = LoadFrameImage(run, frame, &why);
    EXPECT_TRUE(image) << why;
    if (!image) return stats;
    const cv::Mat channel =
        TrackingChannel(*image, detector_options.color.bgr_channel);
    const StripeScan scan =
        MakeStripeScan(run, frame, *image, detector, *model);
    std::vector<WallStripePoint> walls;
    for (const StripeScan::Point& p : scan.points) {
      if (p.floor_hit || p.z_in_base < 0.03) continue;
      walls.push_back({Eigen::Vector2d(p.u, p.v), p.xy_in_base});
    }
    Rigid3d camera = BaseFromCamera<double>(
        run.config.chain, scan.joints.data(), scan.ground, mount, ground_bias);
    if (settings.true_cameras) {
      camera = Lift(truth.world_from_base[frame]).inverse() *
               truth.world_from_camera[frame];
    }
    if (frame > 0) {
      ++stats.pairs;
      const SE2d& base_a = truth.world_from_base[frame - 1];
      const SE2d& base_b = truth.world_from_base[frame];
      const SE2d step = base_a.inverse() * base_b;
      const Eigen::Vector3d& error = settings.guess_error;
      const Rigid3d guess = Lift(
          SE2d(step.x + error.x(), step.y + error.y(), step.theta + error.z()));
      const std::vector<WallCorrespondence> found =
          tracker.Track(previous,
                        channel,
                        previous_camera,
                        camera,
                        guess,
                        previous_walls,
                        walls);
      if (!found.empty()) ++stats.tracked_pairs;
      for (const WallCorrespondence& c : found) {
        ++stats.features;
        each(frame - 1, truth, c, &stats);
      }
    }
    previous = channel.clone();
    previous_walls = walls;
    previous_camera = camera;
  }
  return stats;
}

// A feature's wall point seen from frame a and from frame b, in world at
// the true poses: the same point when it is tracked and placed right.
WallStats TrackHallway(const Eigen::Vector3d& guess_error) {
  TrackSettings settings;
  settings.guess_error = guess_error;
  return TrackRun(
      settings,
      [](size_t a,
         const SimulationTruth& truth,
         const WallCorrespondence& c,
         WallStats* stats) {
        const SE2d& base_a = truth.world_from_base[a];
        const SE2d& base_b = truth.world_from_base[a + 1];
        const Eigen::Vector2d walk =
            (base_b.translation() - base_a.translation()).normalized();
        const Eigen::Vector2d error =
            base_a * Eigen::Vector2d(c.point_a.head<2>()) -
            base_b * Eigen::Vector2d(c.point_b.head<2>());
        stats->sum_squared_error += error.squaredNorm();
        stats->sum_along_walk += error.dot(walk);
      });
}

// Unbiased along the walk at the readings' cameras, where a floor
// feature is off by ~1 cm a frame pair (the camera's pitch noise times
// distance^2 / height), and tracked on most frame pairs of a hallway.
TEST(WallFeatureTracker, TracksTheWallToTheSamePointAtTheReadings) {
  const WallStats stats = TrackHallway(Eigen::Vector3d::Zero());
  std::printf(
      "hallway: %d of %d pairs, %d features, RMS %.2f mm, %.3f mm "
      "along the walk\n",
      stats.tracked_pairs,
      stats.pairs,
      stats.features,
      1e3 * stats.Rms(),
      1e3 * stats.MeanAlongWalk());
  EXPECT_GE(stats.tracked_pairs, 0.75 * stats.pairs);
  EXPECT_GE(stats.features, 8 * stats.pairs);
  EXPECT_LT(stats.Rms(), 0.004);
  EXPECT_LT(std::abs(stats.MeanAlongWalk()), 0.0006);
}

TEST(WallFeatureTracker, FollowsTheTextureNotTheGuess) {
  // 2 cm and 1.5 degrees off moves every prediction by several pixels.
  const WallStats stats = TrackHallway(Eigen::Vector3d(0.02, -0.01, 0.026));
  EXPECT_GE(stats.tracked_pairs, 0.75 * stats.pairs);
  EXPECT_LT(stats.Rms(), 0.004);
  EXPECT_LT(std::abs(stats.MeanAlongWalk()), 0.0006);
}

// In the rooms the camera looks over walls lower than itself and through
// doorways. Texture there lies behind the wall the stripe gives, and a
// corner of a wall's top edge against the background slides along the
// edge: either walks with the background. Each feature's ray, cast from
// the true camera into the scene, must meet the wall it was placed on.
TEST(WallFeatureTracker, PlacesItsFeaturesOnTheWallTheyAreOn) {
  TrackSettings settings;
  settings.scene = "rooms";
  settings.frames = 100;
  settings.true_cameras = true;
  SimulationOptions options;
  options.scene = settings.scene;
  options.seed = settings.seed;
  const Scene scene = RunScene(options);
  int elsewhere = 0;
  const WallStats stats = TrackRun(
      settings,
      [&](size_t a,
          const SimulationTruth& truth,
          const WallCorrespondence& c,
          WallStats*) {
        const Rigid3d& camera = truth.world_from_camera[a];
        const RayHit hit =
            scene.world.RayCast(camera.translation, camera.rotation * c.ray_a);
        const Eigen::Vector3d placed =
            Lift(truth.world_from_base[a]) * c.point_a;
        if (!hit.hit() || (hit.point_in_world - placed).norm() > 0.02) {
          ++elsewhere;
        }
      });
  std::printf("rooms: %d of %d pairs, %d features, %d not on their wall\n",
              stats.tracked_pairs,
              stats.pairs,
              stats.features,
              elsewhere);
  EXPECT_GE(stats.tracked_pairs, 0.3 * stats.pairs);
  EXPECT_GE(stats.features, 5 * stats.tracked_pairs);
  // Without the top-edge and doorway checks, 74 of 560 (13 %).
  EXPECT_LT(elsewhere, 0.04 * stats.features);
}

}  // namespace
}  // namespace stripeslam
