#include "backend/laser_slam/carmen_pipeline.h"
#include "backend/laser_slam/carmen_summary.h"
#include "backend/laser_slam/laser_slam_options.h"
#include "backend/laser_slam/loop_closure.h"
#include "frontend/io/carmen_log.h"
#include "frontend/io/input_error.h"

#include <gtest/gtest.h>

#include <filesystem>

namespace stripeslam {
namespace {

using Segment = std::pair<Eigen::Vector2d, Eigen::Vector2d>;

WeightedPoints2D Sample(const std::vector<Segment>& segments) {
  WeightedPoints2D points;
  for (const auto& [a, b] : segments) {
    const int n = static_cast<int>((b - a).norm() / 0.02);
    for (int i = 0; i <= n; ++i) {
      points.push_back({a + (b - a) * (static_cast<double>(i) / n), 1.0});
    }
  }
  return points;
}

std::vector<Segment> Box(double x0, double y0, double x1, double y1) {
  return {{{x0, y0}, {x1, y0}},
          {{x1, y0}, {x1, y1}},
          {{x1, y1}, {x0, y1}},
          {{x0, y1}, {x0, y0}}};
}

// A room with a pillar; `pillar_x` moves the pillar (another room).
std::vector<Segment> Room(double pillar_x) {
  std::vector<Segment> room = Box(-4, -3, 4, 3);
  for (const Segment& s : Box(pillar_x, 0.5, pillar_x + 0.6, 1.1)) {
    room.push_back(s);
  }
  const std::vector<Segment> shelf = {{{-4, -1}, {-2.5, -1}}};
  room.insert(room.end(), shelf.begin(), shelf.end());
  return room;
}

WeightedPoints2D SeenFrom(const WeightedPoints2D& world, const SE2d& pose) {
  WeightedPoints2D scan;
  for (size_t i = 0; i < world.size(); i += 2) {
    scan.push_back({pose.inverse() * world[i].point, 1.0});
  }
  return scan;
}

TEST(LoopClosure, AcceptsTrueCandidateWithDrift) {
  const WeightedPoints2D world = Sample(Room(1.5));
  const LikelihoodGrid submap(world, LikelihoodGridOptions{});
  const SE2d truth(0.4, -0.3, 0.2);
  const SE2d truth_previous = truth * SE2d(-0.2, 0.0, -0.05);
  LaserSlamOptions options;
  // The drifted guess: 0.8 m and 8 degrees off.
  const SE2d guess = truth * SE2d(0.6, -0.5, DegreesToRadians(8));
  const LoopClosureCheck check =
      VerifyLoopClosure(submap,
                        SeenFrom(world, truth),
                        guess,
                        1.2,
                        {SeenFrom(world, truth_previous)},
                        {truth.between(truth_previous)},
                        options);
  ASSERT_TRUE(check.accepted) << check.reason;
  EXPECT_NEAR(check.submap_from_scan.x, truth.x, 0.02);
  EXPECT_NEAR(check.submap_from_scan.y, truth.y, 0.02);
  EXPECT_NEAR(check.submap_from_scan.theta, truth.theta, 0.01);
}

TEST(LoopClosure, RejectsWrongCandidate) {
  // The submap is another, smaller room with its pillar elsewhere: at most
  // a corner lines up, below the score threshold.
  std::vector<Segment> other = Box(-3, -2, 3, 2);
  for (const Segment& s : Box(-1.0, -1.2, -0.4, -0.6)) other.push_back(s);
  const LikelihoodGrid other_room(Sample(other), LikelihoodGridOptions{});
  const WeightedPoints2D world = Sample(Room(1.5));
  const SE2d truth(0.4, -0.3, 0.2);
  const SE2d truth_previous = truth * SE2d(-0.3, 0.1, -0.1);
  const LaserSlamOptions options;
  const LoopClosureCheck check =
      VerifyLoopClosure(other_room,
                        SeenFrom(world, truth),
                        truth,
                        1.0,
                        {SeenFrom(world, truth_previous)},
                        {truth.between(truth_previous)},
                        options);
  EXPECT_FALSE(check.accepted);

  // A wrong neighbour chain: the scan matches, its neighbour placed by the
  // closure does not, so the consistency check fails.
  const LikelihoodGrid submap(world, LikelihoodGridOptions{});
  const LoopClosureCheck inconsistent =
      VerifyLoopClosure(submap,
                        SeenFrom(world, truth),
                        truth,
                        0.5,
                        {SeenFrom(world, truth_previous)},
                        {SE2d(0.5, 0.4, 0.3)},
                        options);
  EXPECT_FALSE(inconsistent.accepted);
  EXPECT_EQ(inconsistent.reason, "geometric consistency check failed");
}

TEST(LaserSlamOptions, LoadsYamlAndRejectsBadValues) {
  const YAML::Node node = YAML::Load(
      "laser_slam:\n  keyframe_distance_meters: 0.5\n  loop_closure: false\n"
      "  sequential: {min_score: 0.4, linear_window_meters: 0.1}\n"
      "  grid: {resolution_meters: 0.03}\n"
      "  refinement_passes: 3\n"
      "  point_to_line: {huber_meters: 0.01}\n");
  const LaserSlamOptions options = LoadLaserSlamOptions(node, "test.yaml");
  EXPECT_DOUBLE_EQ(options.keyframe_distance_meters, 0.5);
  EXPECT_FALSE(options.loop_closure);
  EXPECT_DOUBLE_EQ(options.sequential.min_score, 0.4);
  EXPECT_DOUBLE_EQ(options.sequential.correlative.linear_window_meters, 0.1);
  EXPECT_DOUBLE_EQ(options.grid.resolution_meters, 0.03);
  EXPECT_EQ(options.refinement_passes, 3);
  EXPECT_DOUBLE_EQ(options.point_to_line.huber_meters, 0.01);
  EXPECT_EQ(options.local_map_keyframes,
            LaserSlamOptions{}.local_map_keyframes);
  EXPECT_THROW(LoadLaserSlamOptions(YAML::Load("keyframe_distance_meters: x"),
                                    "bad.yaml"),
               InputError);
  EXPECT_THROW(LoadLaserSlamOptions(YAML::Load("keyframe_distance_meters: -1"),
                                    "bad.yaml"),
               InputError);
  EXPECT_THROW(LoadLaserSlamOptions(
                   YAML::Load("point_to_line: {huber_meters: 0}"), "bad.yaml"),
               InputError);
}

TEST(CarmenPipeline, IntelPrefixEndToEnd) {
  const std::string path = "../shared/data/radish-slamevaluation/intel.clf.bz2";
  if (!std::filesystem::exists(path)) {
    GTEST_SKIP() << "../shared/data not present";
  }
  CarmenLog log = ReadCarmenLog(path);
  ASSERT_EQ(log.scans.size(), 13631u);
  log.scans.resize(300);
  LaserSlamOptions options;
  options.quiet = true;
  const SmoothingResult result = SmoothCarmenLog(log, options);
  ASSERT_EQ(result.trajectory.size(), 300u);
  ASSERT_EQ(result.scans.size(), 300u);
  for (size_t i = 1; i < result.trajectory.size(); ++i) {
    ASSERT_LE(result.trajectory[i - 1].timestamp_ns,
              result.trajectory[i].timestamp_ns);
  }
  const int keyframes = result.report["keyframes"].get<int>();
  EXPECT_GT(keyframes, 10);
  EXPECT_EQ(static_cast<int>(result.graph.vertices.size()), keyframes);
  EXPECT_EQ(result.report["constraints"]["odometry"].get<int>(), keyframes - 1);
  // Scan matching works on real data: nearly every keyframe matched.
  EXPECT_GE(result.report["constraints"]["scan_match"].get<int>(),
            (keyframes - 1) * 9 / 10);
  EXPECT_FALSE(result.scans[100].hits_in_base.empty());
  EXPECT_GT(result.report["peak_memory_megabytes"].get<double>(), 0.0);

  const auto facts = InspectCarmenLog(path);
  bool found = false;
  for (const auto& [key, value] : facts) {
    if (key == "FLASER messages") {
      EXPECT_EQ(value, "13631");
      found = true;
    }
  }
  EXPECT_TRUE(found);
}

}  // namespace
}  // namespace stripeslam
