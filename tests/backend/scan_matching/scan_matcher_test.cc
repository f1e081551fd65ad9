#include "backend/scan_matching/scan_matcher.h"

#include <Eigen/LU>
#include <gtest/gtest.h>

#include <cmath>

namespace stripeslam {
namespace {

// Wall points of a 6 m x 4 m room with a 1 m x 0.5 m box, every 2 cm.
WeightedPoints2D RoomInWorld() {
  WeightedPoints2D points;
  const auto segment = [&points](Eigen::Vector2d a, Eigen::Vector2d b) {
    const int n = static_cast<int>((b - a).norm() / 0.02);
    for (int i = 0; i <= n; ++i) {
      points.push_back({a + (b - a) * (static_cast<double>(i) / n), 1.0});
    }
  };
  const Eigen::Vector2d c0(-3, -2), c1(3, -2), c2(3, 2), c3(-3, 2);
  segment(c0, c1);
  segment(c1, c2);
  segment(c2, c3);
  segment(c3, c0);
  const Eigen::Vector2d b0(1, 0.5), b1(2, 0.5), b2(2, 1), b3(1, 1);
  segment(b0, b1);
  segment(b1, b2);
  segment(b2, b3);
  segment(b3, b0);
  return points;
}

// The room seen from `world_from_scan`: every third wall point, in the scan
// frame.
WeightedPoints2D ScanOfRoom(const SE2d& world_from_scan) {
  WeightedPoints2D scan;
  const WeightedPoints2D room = RoomInWorld();
  for (size_t i = 0; i < room.size(); i += 3) {
    scan.push_back({world_from_scan.inverse() * room[i].point, 1.0});
  }
  return scan;
}

TEST(ScanMatcher, RecoversKnownOffsetInRoom) {
  const LikelihoodGrid grid(RoomInWorld(), LikelihoodGridOptions{});
  const SE2d truth(0.23, -0.17, 0.12);
  const WeightedPoints2D scan = ScanOfRoom(truth);
  ScanMatcherOptions options;
  options.correlative.linear_window_meters = 0.4;
  options.correlative.angular_window_radians = 0.25;
  const SE2d initial(0.0, 0.0, 0.0);
  const ScanMatchResult result = MatchScan(grid, scan, initial, options);
  ASSERT_TRUE(result.success);
  EXPECT_NEAR(result.map_from_scan.x, truth.x, 0.01);
  EXPECT_NEAR(result.map_from_scan.y, truth.y, 0.01);
  EXPECT_NEAR(result.map_from_scan.theta, truth.theta, DegreesToRadians(0.3));
  EXPECT_GT(result.score, 0.9);
  // The information is symmetric positive definite.
  EXPECT_TRUE(result.information.isApprox(result.information.transpose()));
  EXPECT_GT(result.information.determinant(), 0.0);
}

TEST(ScanMatcher, BranchAndBoundEqualsExhaustiveSearch) {
  const LikelihoodGrid grid(RoomInWorld(), LikelihoodGridOptions{});
  const SE2d truth(-0.9, 0.6, -0.3);
  const WeightedPoints2D scan = ScanOfRoom(truth);
  CorrelativeSearchOptions options;
  options.linear_window_meters = 1.5;
  options.angular_window_radians = 0.4;
  options.max_angular_step_radians = DegreesToRadians(2.0);
  const CorrelativeMatch bnb =
      CorrelativeMatchScan(grid, scan, SE2d(0, 0, 0), options);
  options.branch_and_bound_depth = 1;  // no pruning levels: exhaustive
  const CorrelativeMatch exhaustive =
      CorrelativeMatchScan(grid, scan, SE2d(0, 0, 0), options);
  ASSERT_TRUE(bnb.found);
  ASSERT_TRUE(exhaustive.found);
  EXPECT_DOUBLE_EQ(bnb.score, exhaustive.score);
  EXPECT_NEAR(bnb.map_from_scan.x, truth.x, 0.06);
  EXPECT_NEAR(bnb.map_from_scan.y, truth.y, 0.06);
}

TEST(ScanMatcher, PyramidBoundsTheField) {
  const LikelihoodGrid grid(RoomInWorld(), LikelihoodGridOptions{});
  grid.EnsurePyramid(4);
  for (int y = -7; y < grid.height(); y += 5) {
    for (int x = -7; x < grid.width(); x += 5) {
      float expected = 0.f;
      for (int dy = 0; dy < 8; ++dy) {
        for (int dx = 0; dx < 8; ++dx) {
          expected = std::max(expected, grid.Value(x + dx, y + dy));
        }
      }
      ASSERT_EQ(grid.PyramidValue(3, x, y), expected) << x << "," << y;
    }
  }
}

TEST(ScanMatcher, FarOffsetOutsideWindowFails) {
  const LikelihoodGrid grid(RoomInWorld(), LikelihoodGridOptions{});
  const WeightedPoints2D scan = ScanOfRoom(SE2d(1.5, 1.0, 0.9));
  ScanMatcherOptions options;
  options.min_score = 0.7;
  const ScanMatchResult result = MatchScan(grid, scan, SE2d(0, 0, 0), options);
  EXPECT_FALSE(result.success);
}

}  // namespace
}  // namespace stripeslam
