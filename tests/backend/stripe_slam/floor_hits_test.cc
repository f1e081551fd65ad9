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

// A hallway on the sample's chain: walls at y = +-half_width in the base
// frame, the head tilted down and panning. Each of a frame's columns is
// where the laser's fan meets the floor or a wall first, seen along the
// camera ray with ray_noise_rad of noise along the image column.
struct HallwayScene {
  RecordedRun run = testing::MakeSampleRun();
  StripeGeometry geometry;
  std::vector<std::vector<double>> joints;
  std::vector<StripeObservation> observations;
  int floor_hits = 0;

  HallwayScene(const LaserPlaned& plane,
               double half_width_m,
               double tilt_rad,
               double pan_rad,
               double ray_noise_rad,
               double pitch_bias_rad = 0) {
    geometry.chain = run.config.chain;
    geometry.laser = LaserPlaneParameterization(plane);
    const double zero[6] = {0, 0, 0, 0, 0, 0};
    constexpr int kFrames = 120, kColumns = 100;
    joints.resize(kFrames);
    std::mt19937 random(11);
    std::normal_distribution<double> noise(0.0, ray_noise_rad);
    for (int f = 0; f < kFrames; ++f) {
      const double phase = 2 * kPi * f / 40.0;
      joints[f] = {tilt_rad, pan_rad * std::sin(phase), 0.0};
      StripeObservation obs;
      obs.joints = joints[f].data();
      obs.ground = {0.18, 0.0, 0.0};
      obs.frame = f;
      // The body pitches by pitch_bias_rad more than ground0 reports.
      const double bias[3] = {0.0, -pitch_bias_rad, 0.0};
      const Rigid3d base_from_cam =
          BaseFromCamera(geometry.chain, obs.joints, obs.ground, zero, bias);
      const Eigen::Matrix3d& r = base_from_cam.rotation;
      const Eigen::Vector3d& o = base_from_cam.translation;
      const Eigen::Vector3d emitter = -plane.d * plane.normal;
      const Eigen::Vector3d forward =
          (Eigen::Vector3d::UnitZ() -
           plane.normal * plane.normal.dot(Eigen::Vector3d::UnitZ()))
              .normalized();
      const Eigen::Vector3d side = plane.normal.cross(forward);
      const Eigen::Vector3d e_base = r * emitter + o;
      for (int c = 0; c < kColumns; ++c) {
        const double fan = DegreesToRadians(-30.0 + 60.0 * c / (kColumns - 1));
        const Eigen::Vector3d u =
            std::cos(fan) * forward + std::sin(fan) * side;
        const Eigen::Vector3d u_base = r * u;
        double s = 3.0;  // out of range beyond
        bool floor = false;
        if (u_base.z() < 0) {
          s = -e_base.z() / u_base.z();
          floor = true;
        }
        for (double wall : {-half_width_m, half_width_m}) {
          const double t = (wall - e_base.y()) / u_base.y();
          if (t > 0 && t < s) {
            s = t;
            floor = false;
          }
        }
        if (s >= 3.0) continue;
        const Eigen::Vector3d point = emitter + s * u;
        if (point.z() <= 0.05) continue;
        obs.ray_in_cam =
            (point.normalized() + Eigen::Vector3d(0, noise(random), 0))
                .normalized();
        obs.floor_hit = floor;
        observations.push_back(obs);
        floor_hits += floor;
      }
    }
  }
};

double AngleBetween(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  return std::acos(std::min(1.0, a.dot(b)));
}

// A prior 1.5 degrees and 3 mm off: its own inliers do not count.
LaserPlaned PriorOff(const LaserPlaned& plane) {
  LaserPlaned prior = plane;
  prior.normal = (plane.normal + Eigen::Vector3d(0.0, 0.0, 0.026)).normalized();
  prior.d += 0.003;
  return prior;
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
  const LaserPlaned prior = PriorOff(plane);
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
  EXPECT_LT(AngleBetween(one.plane.normal, plane.normal),
            DegreesToRadians(0.1));
  EXPECT_NEAR(one.plane.d, plane.d, 0.0005);
  options.ransac_rounds = 4;
  const FloorHitSearch more =
      FindFloorHits(geometry, observations, zero, zero, prior, options);
  EXPECT_EQ(one.rounds, 1);
  EXPECT_EQ(more.rounds, 1);
  EXPECT_EQ(more.inliers, one.inliers);
  EXPECT_EQ(more.floor_hit, one.floor_hit);
  EXPECT_EQ(more.plane.normal, one.plane.normal);
  EXPECT_EQ(more.plane.d, one.plane.d);
  // Where no plane is ever enough (more inliers than candidates), every
  // round is drawn, and none found.
  options.min_inlier_fraction = 1.01;
  const FloorHitSearch none =
      FindFloorHits(geometry, observations, zero, zero, prior, options);
  EXPECT_FALSE(none.found);
  EXPECT_EQ(none.rounds, 4);
}

// A shallow laser (seed 101's) in a hallway, the body pitched 0.6 degrees
// more than ground0 says. Where the stripe climbs a wall its first columns
// meet the floor just beyond the plane, inside the band, all on one side,
// and the pitch error spreads the floor points themselves: planes tilted
// toward the feet hold more candidates in the band. Counting inliers
// follows them further than weighing each inlier by how close it lies.
TEST(FindFloorHits, PrefersThePlaneThatHoldsItsPointsClosest) {
  LaserPlaned plane;
  plane.normal = Eigen::Vector3d(-0.031, -0.999, 0.029).normalized();
  plane.d = 0.0375;
  const HallwayScene scene(plane, 0.6, 0.3, 0.9, 0.0005, 0.01);
  const double zero[6] = {0, 0, 0, 0, 0, 0};
  FloorHitSearchOptions options;
  const FloorHitSearch closest = FindFloorHits(
      scene.geometry, scene.observations, zero, zero, PriorOff(plane), options);
  options.score_by_closeness = false;
  const FloorHitSearch most = FindFloorHits(
      scene.geometry, scene.observations, zero, zero, PriorOff(plane), options);
  ASSERT_TRUE(closest.found);
  ASSERT_TRUE(most.found);
  const auto report = [&](const char* name, const FloorHitSearch& search) {
    std::printf(
        "%s: %d candidates, %d floor hits, %d inliers; plane %.3f "
        "deg, %.2f mm off\n",
        name,
        search.candidates,
        scene.floor_hits,
        search.inliers,
        RadiansToDegrees(AngleBetween(search.plane.normal, plane.normal)),
        1000 * (search.plane.d - plane.d));
  };
  report("closest", closest);
  report("most", most);
  EXPECT_LT(AngleBetween(closest.plane.normal, plane.normal),
            DegreesToRadians(0.25));
  EXPECT_LT(
      AngleBetween(closest.plane.normal, plane.normal) + DegreesToRadians(0.05),
      AngleBetween(most.plane.normal, plane.normal));
  EXPECT_LT(std::abs(closest.plane.d - plane.d) + 0.001,
            std::abs(most.plane.d - plane.d));
}

}  // namespace
}  // namespace stripeslam
