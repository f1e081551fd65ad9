#include "backend/stripe_slam/floor_hits.h"

#include "frontend/geometry/angle.h"
#include "tests/support/sample_run.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

namespace stripeslam {
namespace {

// Two frames of 12 columns: frame 0 climbs a wall at column 8, frame 1
// sees only floor.
TEST(ClearFloorHitsNextToWalls, DropsTheFloorHitsBesideAWallInTheirFrame) {
  std::vector<StripeObservation> observations(24);
  std::vector<bool> wall(24, false), floor(24, false);
  for (int i = 0; i < 24; ++i) {
    observations[i].frame = i < 12 ? 0 : 1;
    floor[i] = true;
  }
  for (int i = 8; i < 12; ++i) {
    wall[i] = true;  // above the floor band
    floor[i] = false;
  }
  ClearFloorHitsNextToWalls(observations, wall, 3, &floor);
  for (int i = 0; i < 5; ++i) EXPECT_TRUE(floor[i]) << i;
  for (int i = 5; i < 12; ++i) EXPECT_FALSE(floor[i]) << i;
  // The wall ends frame 0; frame 1's first columns are not beside it.
  for (int i = 12; i < 24; ++i) EXPECT_TRUE(floor[i]) << i;
}

TEST(ClearFloorHitsNextToWalls, ZeroMarginKeepsEveryFloorHit) {
  std::vector<StripeObservation> observations(4);
  std::vector<bool> wall = {false, true, false, false};
  std::vector<bool> floor = {true, false, true, true};
  ClearFloorHitsNextToWalls(observations, wall, 0, &floor);
  EXPECT_EQ(floor, (std::vector<bool>{true, false, true, true}));
}

// Per frame 40 floor hits and 60 wall hits on the sample's chain with the
// head panning, and a wall ahead at 0.4-1.2 m in each frame (wall hits lie
// on the laser plane and the wall, so their rays meet the floor beyond the
// plane, as in a real run). The search finds the floor hits and the plane
// from a prior 1.5 degrees and 3 mm off; more rounds are drawn only while
// nothing is found, so with the floor found in the first they change
// nothing.
TEST(FindFloorHits, FindsTheFloorAndDrawsNoMoreRoundsOnceFound) {
  const RecordedRun run = testing::MakeSampleRun();
  StripeGeometry geometry;
  geometry.chain = run.config.chain;
  geometry.laser = LaserPlaneParameterization(run.laser.plane);
  const LaserPlaned& plane = geometry.laser.nominal();
  const double zero[6] = {0, 0, 0, 0, 0, 0};
  constexpr int kFrames = 60, kFloor = 40, kWall = 60;
  std::vector<std::vector<double>> joints(kFrames);
  std::vector<StripeObservation> observations;
  std::mt19937 random(7);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  int floor_hits = 0;
  for (int f = 0; f < kFrames; ++f) {
    joints[f] = {DegreesToRadians(25.0),
                 DegreesToRadians(-40.0 + 80.0 * f / kFrames),
                 0.0};
    StripeObservation obs;
    obs.joints = joints[f].data();
    obs.ground = {0.18, 0.0, 0.0};
    obs.frame = f;
    const Rigid3d base_from_cam =
        BaseFromCamera(geometry.chain, obs.joints, obs.ground, zero, zero);
    const Eigen::Matrix3d& r = base_from_cam.rotation;
    const Eigen::Vector3d& o = base_from_cam.translation;
    // Planes in cam0 as (normal, offset) with normal . X = offset: the floor
    // (z = 0 in base), a wall facing the camera, and the laser plane.
    const Eigen::Vector3d floor_normal =
        r.transpose() * Eigen::Vector3d::UnitZ();
    const Eigen::Vector3d ahead =
        Eigen::Vector3d((r * Eigen::Vector3d::UnitZ()).x(),
                        (r * Eigen::Vector3d::UnitZ()).y(),
                        0.0)
            .normalized();
    const double wall_distance = 0.4 + 0.8 * unit(random);
    const Eigen::Vector3d wall_normal = r.transpose() * ahead;
    const double wall_offset = wall_distance - ahead.dot(o);
    const Eigen::Vector3d along = plane.normal.cross(floor_normal).normalized();
    auto meet = [&](const Eigen::Vector3d& normal, double offset, double x) {
      Eigen::Matrix3d a;
      a << plane.normal.transpose(), normal.transpose(), along.transpose();
      return Eigen::Vector3d(a.inverse() *
                             Eigen::Vector3d(-plane.d, offset, x));
    };
    auto add = [&](const Eigen::Vector3d& point, bool floor) {
      const double height = (r * point + o).z();
      if (point.z() <= 0.05 || (!floor && height < 0.03)) return;
      obs.ray_in_cam = point.normalized();
      obs.floor_hit = floor;
      observations.push_back(obs);
      floor_hits += floor;
    };
    for (int k = 0; k < kFloor; ++k) {
      add(meet(floor_normal, -o.z(), -0.1 + 0.2 * unit(random)), true);
    }
    for (int k = 0; k < kWall; ++k) {
      add(meet(wall_normal, wall_offset, -0.3 + 0.6 * unit(random)), false);
    }
  }
  ASSERT_GT(floor_hits, kFrames * kFloor / 2);
  FloorHitSearchOptions options;
  options.ransac_rounds = 1;
  // A prior 1.5 degrees and 3 mm off: its own inliers do not count.
  LaserPlaned prior = plane;
  prior.normal = (plane.normal + Eigen::Vector3d(0.0, 0.0, 0.026)).normalized();
  prior.d += 0.003;
  const FloorHitSearch one =
      FindFloorHits(geometry, observations, zero, zero, prior, options);
  ASSERT_TRUE(one.found);
  int recovered = 0;
  for (size_t i = 0; i < observations.size(); ++i) {
    recovered += one.floor_hit[i] && observations[i].floor_hit;
  }
  std::printf("%d candidates, %d floor hits: %d inliers, %d of them floor\n",
              one.candidates,
              floor_hits,
              one.inliers,
              recovered);
  EXPECT_GE(recovered, 0.95 * floor_hits);
  EXPECT_LE(one.inliers, 1.05 * floor_hits);
  EXPECT_LT(std::acos(std::min(1.0, one.plane.normal.dot(plane.normal))),
            DegreesToRadians(0.1));
  EXPECT_NEAR(one.plane.d, plane.d, 0.0005);
  options.ransac_rounds = 4;
  const FloorHitSearch more =
      FindFloorHits(geometry, observations, zero, zero, prior, options);
  EXPECT_EQ(more.inliers, one.inliers);
  EXPECT_EQ(more.floor_hit, one.floor_hit);
  EXPECT_EQ(more.plane.normal, one.plane.normal);
  EXPECT_EQ(more.plane.d, one.plane.d);
}

}  // namespace
}  // namespace stripeslam
