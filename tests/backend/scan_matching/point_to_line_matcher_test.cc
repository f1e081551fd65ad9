#include "backend/scan_matching/point_to_line_matcher.h"

#include <Eigen/LU>
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <utility>

namespace stripeslam {
namespace {

using Segment = std::pair<Eigen::Vector2d, Eigen::Vector2d>;

// A 6 m x 4 m room with a 1 m x 0.5 m box and a slanted wall piece.
std::vector<Segment> Room() {
  const Eigen::Vector2d c0(-3, -2), c1(3, -2), c2(3, 2), c3(-3, 2);
  const Eigen::Vector2d b0(1, 0.5), b1(2, 0.5), b2(2, 1), b3(1, 1);
  return {{c0, c1},
          {c1, c2},
          {c2, c3},
          {c3, c0},
          {b0, b1},
          {b1, b2},
          {b2, b3},
          {b3, b0},
          {{-2.5, -1.0}, {-1.5, -1.8}}};
}

// Ray-cast hits, one beam per degree over 360 degrees, in beam order, in
// the scan frame. `phase` shifts the beams so two scans never share points.
std::vector<Eigen::Vector2d> Scan(const SE2d& world_from_scan, double phase) {
  std::vector<Eigen::Vector2d> hits;
  for (int b = 0; b < 360; ++b) {
    const double angle = DegreesToRadians(b + phase);
    const Eigen::Vector2d origin = world_from_scan.translation();
    const Eigen::Vector2d direction(std::cos(world_from_scan.theta + angle),
                                    std::sin(world_from_scan.theta + angle));
    double best = std::numeric_limits<double>::infinity();
    for (const auto& [a, c] : Room()) {
      // origin + t direction = a + u (c - a)
      Eigen::Matrix2d m;
      m.col(0) = direction;
      m.col(1) = a - c;
      if (std::abs(m.determinant()) < 1e-12) continue;
      const Eigen::Vector2d tu = m.inverse() * (a - origin);
      if (tu(0) > 0 && tu(1) >= 0 && tu(1) <= 1) best = std::min(best, tu(0));
    }
    if (std::isfinite(best)) {
      hits.push_back(world_from_scan.inverse() * (origin + best * direction));
    }
  }
  return hits;
}

TEST(PointToLine, NormalsAreWallNormalsAndNoneAtCorners) {
  const SE2d pose(0.0, 0.0, 0.0);
  const std::vector<Eigen::Vector2d> hits = Scan(pose, 0.3);
  const std::vector<Eigen::Vector2d> normals =
      FitScanNormals(hits, PointToLineOptions{});
  ASSERT_EQ(normals.size(), hits.size());
  int on_floor_wall = 0;
  for (size_t i = 0; i < hits.size(); ++i) {
    const Eigen::Vector2d& p = hits[i];
    // Well inside the y = -2 wall, away from the slanted piece.
    if (std::abs(p.y() + 2) < 1e-9 && p.x() > 0.2 && p.x() < 2.5) {
      ++on_floor_wall;
      ASSERT_FALSE(normals[i].isZero());
      EXPECT_NEAR(std::abs(normals[i].y()), 1.0, 1e-6);
    }
    // The room's corner (3, -2): its neighbours turn 90 degrees.
    if ((p - Eigen::Vector2d(3, -2)).norm() < 0.02) {
      EXPECT_TRUE(normals[i].isZero());
    }
  }
  EXPECT_GT(on_floor_wall, 10);
}

TEST(PointToLine, RecoversThePoseAgainstOtherScansLines) {
  const PointToLineOptions options;
  const SE2d first(-1.0, 0.2, 0.3), second(0.8, -0.6, -0.5);
  const std::vector<Eigen::Vector2d> hits_first = Scan(first, 0.0);
  const std::vector<Eigen::Vector2d> hits_second = Scan(second, 0.5);
  const std::vector<Eigen::Vector2d> normals_first =
      FitScanNormals(hits_first, options);
  const std::vector<Eigen::Vector2d> normals_second =
      FitScanNormals(hits_second, options);
  const PointToLineMap map({&hits_first, &hits_second},
                           {&normals_first, &normals_second},
                           {first, second},
                           options.max_correspondence_meters);
  ASSERT_FALSE(map.empty());

  const SE2d truth(0.1, -0.3, 0.7);
  const std::vector<Eigen::Vector2d> query = Scan(truth, 0.25);
  const SE2d initial = truth * SE2d(0.04, -0.03, DegreesToRadians(1.5));
  const PointToLineResult result =
      RefinePointToLine(map, query, initial, options);
  ASSERT_TRUE(result.success);
  EXPECT_NEAR(result.world_from_scan.x, truth.x, 0.002);
  EXPECT_NEAR(result.world_from_scan.y, truth.y, 0.002);
  EXPECT_NEAR(
      result.world_from_scan.theta, truth.theta, DegreesToRadians(0.05));
  EXPECT_LT(result.rms_meters, 0.01);  // corners: lines fitted across them
  EXPECT_GT(result.matched, static_cast<int>(query.size() / 2));
}

TEST(PointToLine, FailsWithoutCorrespondences) {
  const PointToLineOptions options;
  const SE2d pose(0.0, 0.0, 0.0);
  const std::vector<Eigen::Vector2d> hits = Scan(pose, 0.0);
  const std::vector<Eigen::Vector2d> normals = FitScanNormals(hits, options);
  // The map lies 10 m away from the query.
  const PointToLineMap map({&hits},
                           {&normals},
                           {SE2d(10.0, 0.0, 0.0)},
                           options.max_correspondence_meters);
  EXPECT_EQ(map.Nearest(Eigen::Vector2d(0.0, -2.0), 0.15), nullptr);
  const PointToLineResult result =
      RefinePointToLine(map, Scan(pose, 0.5), pose, options);
  EXPECT_FALSE(result.success);
  EXPECT_EQ(result.world_from_scan.x, pose.x);
}

}  // namespace
}  // namespace stripeslam
