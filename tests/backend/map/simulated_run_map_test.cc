// The occupancy grid of a simulated run, drawn from the TRUE trajectory and
// the front end's stripe scans (true calibration), scored against the run's
// groundtruth/walls.csv: what the map code alone does to good scans.
#include "backend/evaluation/groundtruth_metric.h"
#include "backend/map/occupancy_grid.h"
#include "backend/map/stripe_map_points.h"
#include "backend/output/map_files.h"
#include "backend/stripe_slam/stripe_slam_options.h"
#include "frontend/io/atomic_file.h"
#include "frontend/io/calibration_file.h"
#include "frontend/io/recorded_run.h"
#include "frontend/range/range_model.h"
#include "frontend/stripe/stripe_detector.h"
#include "frontend/stripe/stripe_scan.h"
#include "simulation/simulate_run.h"
#include "tests/support/sample_run.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <ostream>
#include <set>
#include <string>
#include <vector>

namespace stripeslam {
namespace {

double DistanceToWalls(const std::vector<WallSegment>& walls,
                       const Eigen::Vector2d& p) {
  double best = std::numeric_limits<double>::infinity();
  for (const WallSegment& wall : walls) {
    const Eigen::Vector2d ab = wall.b - wall.a;
    const double t = std::clamp(
        (p - wall.a).dot(ab) / std::max(ab.squaredNorm(), 1e-18), 0.0, 1.0);
    best = std::min(best, (wall.a + t * ab - p).norm());
  }
  return best;
}

struct SceneCase {
  const char* scene;
  uint64_t seed;
  int frames;
};

void PrintTo(const SceneCase& c, std::ostream* os) {
  *os << c.scene << " seed " << c.seed << ", " << c.frames << " frames";
}

class SimulatedRunMap : public ::testing::TestWithParam<SceneCase> {};

TEST_P(SimulatedRunMap, TrueTrajectoryMapMatchesTheWalls) {
  const SceneCase& param = GetParam();
  SimulationOptions options;
  options.scene = param.scene;
  options.seed = param.seed;
  options.frames = param.frames;
  options.quiet = true;
  const std::string folder =
      testing::TemporaryFolder(std::string("map-sim-") + param.scene);
  const std::string dir = folder + "/run";
  SimulationTruth truth;
  SimulateRun(options, dir, &truth);
  const RecordedRun run = ReadRecordedRun(dir);
  ASSERT_EQ(run.frames.size(), truth.world_from_base.size());
  const CalibrationFile calibration = ReadCalibrationFile(TruthFilePath(dir));
  // The front end as the smoother runs it: its range cut and quality floor.
  const StripeSmoothingOptions smoothing;
  RangeModelOptions range_options;
  range_options.max_range_m = smoothing.max_range_m;
  const auto model =
      MakeRangeModel("triangulation", run, &calibration.values, range_options);
  const StripeMapPointOptions point_options;
  StripeDetectorOptions detector_options;
  detector_options.color = LaserColor::Parse(run.laser.color);
  const StripeDetector detector(detector_options);
  const LaserPlaned& true_plane = truth.calibration.laser_plane;
  const Scene scene = RunScene(options);

  // One MapScan per frame, as the smoother builds them, but at the true
  // pose; and the wall points the stripe truly lit where the front end
  // ranged a point (the true surface along the detected pixel's ray, kept
  // when it lies on the true laser plane).
  std::vector<MapScan> scans;
  std::vector<Eigen::Vector2d> lit_in_world;
  int floor_hits = 0, wall_points = 0;
  for (size_t frame = 0; frame < run.frames.size(); ++frame) {
    std::string why;
    const auto image = LoadFrameImage(run, frame, &why);
    ASSERT_TRUE(image) << why;
    const StripeScan stripe =
        MakeStripeScan(run, frame, *image, detector, *model);
    const SE2d& world_from_base = truth.world_from_base[frame];
    const Rigid3d& world_from_cam = truth.world_from_camera[frame];
    MapScan scan;
    scan.timestamp_ns = run.frames[frame].timestamp_ns;
    scan.world_from_base = world_from_base;
    scan.sensor_in_base = world_from_base.inverse() *
                          Eigen::Vector2d(world_from_cam.translation.head<2>());
    for (const StripeScan::Point& point : stripe.points) {
      if (point.quality < smoothing.min_quality) continue;
      const StripePointUse use = AddStripePoint(
          Eigen::Vector3d(
              point.xy_in_base.x(), point.xy_in_base.y(), point.z_in_base),
          point_options,
          &scan);
      if (use == StripePointUse::kFreeEnd) ++floor_hits;
      if (use != StripePointUse::kHit) continue;
      ++wall_points;
      const RayHit hit =
          scene.world.RayCast(world_from_cam.translation,
                              world_from_cam.rotation * point.ray_in_cam);
      if (hit.surface < 0) continue;
      const Eigen::Vector3d in_cam =
          world_from_cam.inverse() * hit.point_in_world;
      if (std::abs(true_plane.normal.dot(in_cam) + true_plane.d) > 0.005) {
        continue;  // a detection off the true stripe
      }
      lit_in_world.push_back(hit.point_in_world.head<2>());
    }
    scans.push_back(std::move(scan));
  }
  ASSERT_GT(wall_points, 2000);
  ASSERT_GT(floor_hits, 0);
  ASSERT_GT(lit_in_world.size(), 0.9 * wall_points);

  OccupancyGrid grid;  // the defaults `smooth` uses: 5 cm
  grid.InsertScans(scans);
  const MapCrop crop = CropToKnown(grid, 5);
  const RosMapThresholds thresholds;
  WriteFileAtomically(folder + "/map.pgm", FormatPgm(grid, crop, thresholds));
  WriteFileAtomically(folder + "/map.yaml",
                      FormatMapYaml(crop, "map.pgm", thresholds));

  const std::vector<WallSegment> walls =
      ReadWallsCsv(dir + "/groundtruth/walls.csv");
  const std::vector<StampedPose> groundtruth =
      ReadGroundTruthCsv(dir + "/groundtruth/data.csv");
  const MapMetric metric =
      EvaluateMap(folder + "/map.yaml", walls, groundtruth, SE2d::Identity());

  // Recall over the lit points: an occupied cell centre within 5 cm.
  const GridGeometry& geometry = grid.geometry();
  int found = 0;
  for (const Eigen::Vector2d& point : lit_in_world) {
    const Eigen::Vector2i c = geometry.CellIndexOf(point);
    bool near = false;
    for (int dy = -2; dy <= 2 && !near; ++dy) {
      for (int dx = -2; dx <= 2 && !near; ++dx) {
        const Eigen::Vector2i cell = c + Eigen::Vector2i(dx, dy);
        near = grid.Classify(cell, thresholds.occupied, thresholds.free) ==
                   CellState::kOccupied &&
               (geometry.CellCenterInWorld(cell) - point).norm() <= 0.05;
      }
    }
    found += near;
  }
  const double lit_recall = static_cast<double>(found) / lit_in_world.size();
  // Where the occupied cells off the walls are (a hint when this fails).
  int off_wall = 0;
  double worst = 0;
  for (int y = 0; y < geometry.height_cells(); ++y) {
    for (int x = 0; x < geometry.width_cells(); ++x) {
      const Eigen::Vector2i cell(x, y);
      if (grid.Classify(cell) != CellState::kOccupied) continue;
      const double d = DistanceToWalls(walls, geometry.CellCenterInWorld(cell));
      if (d > 0.05) {
        ++off_wall;
        worst = std::max(worst, d);
      }
    }
  }
  std::printf(
      "%s seed %d, %zu frames: %d wall points, %d floor hits; %d occupied "
      "cells, precision %.2f%% (%d off the walls, worst %.3f m); recall of "
      "the %zu lit wall points %.2f%%; EvaluateMap recall %.2f%% of %d wall "
      "samples within 1.2 m of the path\n",
      param.scene,
      static_cast<int>(param.seed),
      run.frames.size(),
      wall_points,
      floor_hits,
      metric.occupied_cells,
      100 * metric.precision,
      off_wall,
      worst,
      lit_in_world.size(),
      100 * lit_recall,
      100 * metric.recall,
      metric.wall_samples);
  RecordProperty("precision", std::to_string(metric.precision));
  RecordProperty("lit_recall", std::to_string(lit_recall));
  // Walls drawn along the whole lit stretch: at least 80 % as many
  // occupied cells as there are cells the lit points fall in.
  std::set<std::pair<int, int>> lit_cells;
  for (const Eigen::Vector2d& point : lit_in_world) {
    const Eigen::Vector2i c = geometry.CellIndexOf(point);
    lit_cells.insert({c.x(), c.y()});
  }
  std::printf("%zu cells hold lit points\n", lit_cells.size());
  EXPECT_GE(metric.occupied_cells, 0.8 * lit_cells.size());
  EXPECT_GE(metric.precision, 0.95);
  EXPECT_GE(lit_recall, 0.90);
}

INSTANTIATE_TEST_SUITE_P(Scenes,
                         SimulatedRunMap,
                         ::testing::Values(SceneCase{"loop", 61, 150},
                                           SceneCase{"rooms", 62, 150}),
                         [](const auto& info) {
                           return std::string(info.param.scene);
                         });

}  // namespace
}  // namespace stripeslam
