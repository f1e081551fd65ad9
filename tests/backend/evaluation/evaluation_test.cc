#include "backend/evaluation/groundtruth_metric.h"
#include "backend/evaluation/relation_metric.h"
#include "backend/evaluation/trajectory_lookup.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <unistd.h>

namespace stripeslam {
namespace {

std::vector<StampedPose> Circle(int n) {
  std::vector<StampedPose> poses;
  for (int i = 0; i < n; ++i) {
    const double a = 0.05 * i;
    poses.push_back({1000000000LL + i * 100000000LL,
                     SE2d(3 * std::cos(a), 2 * std::sin(a), a + 1.0)});
  }
  return poses;
}

TEST(Evaluation, AlignmentRecoversKnownTransform) {
  const std::vector<StampedPose> truth = Circle(100);
  const SE2d estimate_from_truth(1.5, -2.0, 0.7);
  std::vector<StampedPose> estimate = truth;
  for (StampedPose& p : estimate) {
    p.world_from_base = estimate_from_truth * p.world_from_base;
  }
  const GroundTruthMetric metric = EvaluateAgainstGroundTruth(estimate, truth);
  const SE2d expected = estimate_from_truth.inverse();
  EXPECT_NEAR(metric.truth_from_estimate.x, expected.x, 1e-9);
  EXPECT_NEAR(metric.truth_from_estimate.y, expected.y, 1e-9);
  EXPECT_NEAR(metric.truth_from_estimate.theta, expected.theta, 1e-9);
  EXPECT_NEAR(metric.ate_rmse_meters, 0.0, 1e-9);
  EXPECT_NEAR(metric.rpe_per_meter, 0.0, 1e-9);
  EXPECT_GT(metric.rpe_segments, 0);
  EXPECT_EQ(metric.count, 100);

  // A constant 10 cm offset in y of every pose.
  std::vector<StampedPose> shifted = truth;
  for (StampedPose& p : shifted) p.world_from_base.x += 0.1;
  EXPECT_NEAR(
      EvaluateAgainstGroundTruth(shifted, truth).ate_rmse_meters, 0.0, 1e-9);
}

TEST(Evaluation, RelationErrorOfPerfectTrajectoryIsZero) {
  const std::vector<StampedPose> trajectory = Circle(50);
  std::vector<Relation> relations;
  for (size_t i = 0; i + 3 < trajectory.size(); i += 2) {
    relations.push_back({trajectory[i].timestamp_ns,
                         trajectory[i + 3].timestamp_ns,
                         trajectory[i].world_from_base.between(
                             trajectory[i + 3].world_from_base),
                         0});
  }
  const RelationMetric perfect = EvaluateRelations(trajectory, relations);
  EXPECT_EQ(perfect.count, static_cast<int>(relations.size()));
  EXPECT_EQ(perfect.missing, 0);
  EXPECT_NEAR(perfect.translation_mean_meters, 0.0, 1e-12);
  EXPECT_NEAR(perfect.rotation_mean_degrees, 0.0, 1e-9);

  // One relation off by 0.1 m, one with a time outside the trajectory.
  relations[0].displacement.x += 0.1;
  relations.push_back({5, 6, SE2d(), 0});
  const RelationMetric off = EvaluateRelations(trajectory, relations);
  EXPECT_EQ(off.missing, 1);
  EXPECT_NEAR(off.translation_max_meters, 0.1, 1e-9);
  EXPECT_NEAR(off.translation_mean_meters, 0.1 / (relations.size() - 1), 1e-9);
}

TEST(Evaluation, RelationsOnTheLoggerClockAreFound) {
  const std::vector<StampedPose> trajectory = Circle(50);  // from t = 1 s
  const int64_t logger_offset_ns = 400000000;  // ipc - logger = 0.4 s
  std::vector<Relation> relations;
  for (size_t i = 0; i + 3 < trajectory.size(); i += 3) {
    relations.push_back({trajectory[i].timestamp_ns - logger_offset_ns,
                         trajectory[i + 3].timestamp_ns - logger_offset_ns,
                         trajectory[i].world_from_base.between(
                             trajectory[i + 3].world_from_base),
                         0});
  }
  // On the ipc clock the early relations fall before the trajectory and
  // the others compare poses 0.4 s apart.
  const ClockedRelationMetric ipc =
      EvaluateRelationsOnEitherClock(trajectory, relations, std::nullopt);
  EXPECT_EQ(ipc.clock, "ipc");
  EXPECT_GT(ipc.metric.missing, 0);
  const ClockedRelationMetric logger =
      EvaluateRelationsOnEitherClock(trajectory, relations, 0.4);
  EXPECT_EQ(logger.clock, "logger");
  EXPECT_EQ(logger.metric.missing, 0);
  EXPECT_EQ(logger.metric.count, static_cast<int>(relations.size()));
  EXPECT_NEAR(logger.metric.translation_mean_meters, 0.0, 1e-9);
  // Relations already on the ipc clock stay there.
  for (Relation& r : relations) {
    r.t1_ns += logger_offset_ns;
    r.t2_ns += logger_offset_ns;
  }
  EXPECT_EQ(EvaluateRelationsOnEitherClock(trajectory, relations, 0.4).clock,
            "ipc");
}

TEST(Evaluation, PoseAtInterpolatesAndReadsRelationFiles) {
  const std::vector<StampedPose> trajectory = {
      {1000000000LL, SE2d(0, 0, 3.1)}, {2000000000LL, SE2d(1, 2, -3.1)}};
  const auto mid = PoseAt(trajectory, 1500000000LL);
  ASSERT_TRUE(mid.has_value());
  EXPECT_NEAR(mid->x, 0.5, 1e-12);
  EXPECT_NEAR(mid->y, 1.0, 1e-12);
  EXPECT_NEAR(std::abs(mid->theta), kPi, 1e-9);  // across the wrap
  EXPECT_FALSE(PoseAt(trajectory, 3000000000LL).has_value());

  const auto path = std::filesystem::temp_directory_path() /
                    ("stripeslam_rel_" + std::to_string(::getpid()));
  {
    std::ofstream file(path);
    file << "# comment\n976052890.244111 976052892.4424 0.1 -0.03 0 0 0 "
            "-0.58\nFLASER 1.5 2.5 1 2 0 0 0 0.5\n";
  }
  const std::vector<Relation> relations = ReadRelationFile(path.string());
  ASSERT_EQ(relations.size(), 2u);
  EXPECT_EQ(relations[0].t1_ns, 976052890244111000LL);
  EXPECT_EQ(relations[0].t2_ns, 976052892442400000LL);
  EXPECT_NEAR(relations[0].displacement.theta, -0.58, 1e-12);
  EXPECT_EQ(relations[1].t1_ns, 1500000000LL);
  {
    std::ofstream file(path);
    file << "1 2 3\n";
  }
  EXPECT_THROW(ReadRelationFile(path.string()), std::exception);
  std::filesystem::remove(path);
}

TEST(Evaluation, MapPrecisionAndRecallOfExactWall) {
  // A 2 m x 1 m map at 5 cm with one occupied row along the wall y = 0.5.
  const auto dir = std::filesystem::temp_directory_path() /
                   ("stripeslam_map_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  const int width = 40, height = 20;
  std::vector<unsigned char> pixels(width * height, 254);
  const int wall_row_from_bottom = 10;  // cell centre y = 0.525
  for (int c = 0; c < width; ++c) {
    pixels[(height - 1 - wall_row_from_bottom) * width + c] = 0;
  }
  pixels[2 * width + 5] = 0;  // a stray occupied cell far from the wall
  {
    std::ofstream pgm(dir / "map.pgm", std::ios::binary);
    pgm << "P5\n" << width << " " << height << "\n255\n";
    pgm.write(reinterpret_cast<const char*>(pixels.data()), pixels.size());
    std::ofstream yaml(dir / "map.yaml");
    yaml << "image: map.pgm\nresolution: 0.05\norigin: [0.0, 0.0, 0.0]\n"
            "negate: 0\noccupied_thresh: 0.65\nfree_thresh: 0.196\n";
  }
  const std::vector<WallSegment> walls = {
      {Eigen::Vector2d(0.0, 0.5), Eigen::Vector2d(2.0, 0.5)},
      {Eigen::Vector2d(50, 50), Eigen::Vector2d(51, 50)}};  // never seen
  const std::vector<StampedPose> path = {{0, SE2d(1.0, 0.2, 0.0)}};
  const MapMetric metric =
      EvaluateMap((dir / "map.yaml").string(), walls, path, SE2d());
  EXPECT_EQ(metric.occupied_cells, width + 1);
  EXPECT_NEAR(metric.precision, static_cast<double>(width) / (width + 1), 1e-9);
  EXPECT_GT(metric.wall_samples, 100);
  EXPECT_NEAR(metric.recall, 1.0, 1e-9);
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace stripeslam
