// Floor texture tracked between frames of a simulated run, checked against
// the run's true cameras: a tracked feature's floor point seen from frame a
// and from frame b must be the same point on the floor.
#include "frontend/odometry/floor_features.h"

#include "frontend/geometry/lift.h"
#include "frontend/io/calibration_file.h"
#include "frontend/io/recorded_run.h"
#include "frontend/range/range_model.h"
#include "frontend/stripe/stripe_detector.h"
#include "frontend/stripe/stripe_scan.h"
#include "simulation/simulate_run.h"
#include "tests/support/sample_run.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

namespace stripeslam {
namespace {

struct PairStats {
  int pairs = 0, tracked_pairs = 0, features = 0;
  double sum_squared_error = 0;
  // The error along the step the robot took: a bias here is a wrong
  // distance walked.
  double sum_along_walk = 0;
  double MeanAlongWalk() const {
    return features > 0 ? sum_along_walk / features : NAN;
  }
  double Rms() const {
    return features > 0 ? std::sqrt(sum_squared_error / features) : NAN;
  }
};

// Tracks every consecutive pair with camera b's guess moved by
// guess_error (metres along the floor, radians of yaw) and scores the
// features at the TRUE cameras.
PairStats TrackRun(const std::string& scene,
                   const Eigen::Vector3d& guess_error) {
  SimulationOptions options;
  options.scene = scene;
  options.seed = 404;
  options.frames = 60;
  options.quiet = true;
  const std::string dir =
      testing::TemporaryFolder("floor-features-" + scene) + "/run";
  SimulationTruth truth;
  SimulateRun(options, dir, &truth);
  const RecordedRun run = ReadRecordedRun(dir);
  StripeDetectorOptions detector_options;
  detector_options.color = LaserColor::Parse(run.laser.color);
  const StripeDetector detector(detector_options);
  const FloorFeatureTracker tracker(run.camera.camera, FloorFeatureOptions());
  const CalibrationFile calibration = ReadCalibrationFile(TruthFilePath(dir));
  const auto model = MakeRangeModel(
      "triangulation", run, &calibration.values, RangeModelOptions());
  const Rigid3d guess_offset =
      Lift(SE2d(guess_error.x(), guess_error.y(), guess_error.z()));

  PairStats stats;
  cv::Mat previous;
  std::vector<double> previous_clear;
  for (size_t frame = 0; frame < run.frames.size(); ++frame) {
    std::string why;
    const auto image = LoadFrameImage(run, frame, &why);
    EXPECT_TRUE(image) << why;
    if (!image) return stats;
    const cv::Mat channel =
        TrackingChannel(*image, detector_options.color.bgr_channel);
    // The stripe's points (true calibration) in world, for the floor mask.
    const StripeScan scan =
        MakeStripeScan(run, frame, *image, detector, *model);
    const SE2d& base = truth.world_from_base[frame];
    std::vector<StripePixelPoint> points;
    for (const StripeScan::Point& p : scan.points) {
      StripePixelPoint q;
      q.pixel = Eigen::Vector2d(p.u, p.v);
      const Eigen::Vector2d xy = base * p.xy_in_base;
      q.point_in_floor = Eigen::Vector3d(xy.x(), xy.y(), p.z_in_base);
      q.on_floor = p.floor_hit;
      points.push_back(q);
    }
    const std::vector<double> clear = ClearFloorRows(
        run.camera.camera, truth.world_from_camera[frame], points);
    if (frame > 0) {
      ++stats.pairs;
      const Rigid3d& a = truth.world_from_camera[frame - 1];
      const Rigid3d& b = truth.world_from_camera[frame];
      const std::vector<FloorCorrespondence> found =
          tracker.Track(previous, channel, a, guess_offset * b, previous_clear);
      if (!found.empty()) ++stats.tracked_pairs;
      for (const FloorCorrespondence& c : found) {
        Eigen::Vector3d pa, pb;
        EXPECT_TRUE(RayOnFloor(a, c.ray_a, &pa));
        EXPECT_TRUE(RayOnFloor(b, c.ray_b, &pb));
        stats.sum_squared_error += (pa - pb).head<2>().squaredNorm();
        const Eigen::Vector2d walk =
            truth.world_from_base[frame].translation() -
            truth.world_from_base[frame - 1].translation();
        if (walk.norm() > 1e-4) {
          stats.sum_along_walk += (pa - pb).head<2>().dot(walk.normalized());
        }
        ++stats.features;
      }
    }
    previous = channel.clone();
    previous_clear = clear;
  }
  return stats;
}

// Unbiased along the walk: before wall texture near the wall's foot was
// masked (ClearFloorRows), it passed as floor and the hallway's features
// were 2.6 mm behind per 8.5 mm step (the walk over-measured by a third).
TEST(FloorFeatureTracker, TracksTheFloorToTheSamePoint) {
  for (const std::string scene : {"hallway", "rooms"}) {
    const PairStats stats = TrackRun(scene, Eigen::Vector3d::Zero());
    SCOPED_TRACE(scene);
    std::printf(
        "%s: %d of %d pairs, %d features, RMS %.2f mm, %.3f mm "
        "along the walk\n",
        scene.c_str(),
        stats.tracked_pairs,
        stats.pairs,
        stats.features,
        1e3 * stats.Rms(),
        1e3 * stats.MeanAlongWalk());
    EXPECT_GE(stats.tracked_pairs, 0.5 * stats.pairs);
    EXPECT_GE(stats.features, 4 * stats.pairs);
    // A pixel at 0.6 m spans about 5 mm of floor along the view.
    EXPECT_LT(stats.Rms(), 0.0045) << stats.features << " features";
    EXPECT_LT(std::abs(stats.MeanAlongWalk()), 0.0006);
  }
}

TEST(FloorFeatureTracker, FollowsTheTextureNotTheGuess) {
  // A guess 2 cm and 1.5 degrees off moves every prediction by several
  // pixels; the features still land on the same floor points.
  const PairStats stats =
      TrackRun("hallway", Eigen::Vector3d(0.02, -0.01, 0.026));
  EXPECT_GE(stats.tracked_pairs, 0.5 * stats.pairs);
  EXPECT_LT(stats.Rms(), 0.0045) << stats.features << " features";
  EXPECT_LT(std::abs(stats.MeanAlongWalk()), 0.0006);
}

}  // namespace
}  // namespace stripeslam
