#include "backend/stripe_slam/stripe_residuals.h"

#include "backend/stripe_slam/point_associations.h"
#include "tests/support/sample_run.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <memory>

namespace stripeslam {
namespace {

// The sample run's chain and nominal plane.
StripeGeometry SampleGeometry() {
  const RecordedRun run = testing::MakeSampleRun();
  StripeGeometry geometry;
  geometry.chain = run.config.chain;
  geometry.laser = LaserPlaneParameterization(run.laser.plane);
  return geometry;
}

// An observation whose ray hits the plane at a point ahead of the robot.
StripeObservation MakeObservation(const StripeGeometry& geometry,
                                  const std::vector<double>& joints,
                                  double ray_x) {
  StripeObservation obs;
  obs.joints = joints.data();
  obs.ground = {0.18, 0.0, 0.0};
  // A ray in the plane: pick x, solve for y on the plane n.X + d = 0 at z=1
  // scaled, then normalize (any ray whose t > 0 works).
  const LaserPlaned& plane = geometry.laser.nominal();
  const double z = 1.0;
  const double y =
      -(plane.normal.x() * ray_x + plane.normal.z() * z + plane.d * 3.0) /
      plane.normal.y();
  obs.ray_in_cam = Eigen::Vector3d(ray_x, y, z).normalized();
  return obs;
}

TEST(StripeResiduals, PointToLineIsZeroForTheSamePointAndOneSigmaPerSigma) {
  const StripeGeometry geometry = SampleGeometry();
  const std::vector<double> joints = {0.3, 0.1, 0.0};
  StripeObservation a = MakeObservation(geometry, joints, 0.1);
  StripeObservation b = a;
  b.keyframe = 1;
  const Eigen::Vector2d normal(0.0, 1.0);
  double pose_a[3] = {0.5, -0.2, 0.3}, pose_b[3] = {0.5, -0.2, 0.3};
  double laser[3] = {0.01, -0.02, 0.001};
  double mount[6] = {0.01, 0.0, -0.01, 0, 0, 0};
  double ground[3] = {0.002, 0.01, -0.01};
  StripeCalibrationState around;
  std::copy(laser, laser + 3, around.laser_delta.begin());
  std::copy(mount, mount + 6, around.mount.begin());
  std::copy(ground, ground + 3, around.ground_bias.begin());
  const LinearizedPoint la = LinearizePoint(geometry, a, around);
  const LinearizedPoint lb = LinearizePoint(geometry, b, around);
  ASSERT_TRUE(la.valid && lb.valid);
  std::unique_ptr<ceres::CostFunction> cost(
      PointToLineResidual::Create(&la, &lb, normal, 0.003));
  double odometry[4] = {1.02, 0.0, 0.0, 0.0};
  const double* parameters[] = {pose_a, pose_b, laser, mount, ground, odometry};
  double residual = std::nan("");
  ASSERT_TRUE(cost->Evaluate(parameters, &residual, nullptr));
  EXPECT_NEAR(residual, 0.0, 1e-9);
  // Move pose b sideways by 3 mm along the normal: one sigma.
  pose_b[1] += 0.003;
  ASSERT_TRUE(cost->Evaluate(parameters, &residual, nullptr));
  EXPECT_NEAR(residual, -1.0, 1e-6);
}

// The linearized point is the exact one at the round's calibration and
// agrees with it to second order nearby.
TEST(StripeResiduals, LinearizedPointMatchesTheChainNearItsCalibration) {
  const StripeGeometry geometry = SampleGeometry();
  const std::vector<double> joints = {0.3, 0.1, 0.0};
  const StripeObservation obs = MakeObservation(geometry, joints, 0.1);
  StripeCalibrationState around;
  around.laser_delta = {0.01, -0.02, 0.001};
  around.mount = {0.01, 0.0, -0.01, 0, 0, 0};
  around.ground_bias = {0.002, 0.01, -0.01};
  const LinearizedPoint p = LinearizePoint(geometry, obs, around);
  ASSERT_TRUE(p.valid);
  for (double step : {0.0, 1e-4, 1e-3}) {
    SCOPED_TRACE(step);
    StripeCalibrationState c = around;
    c.laser_delta[0] += step;
    c.laser_delta[2] -= 0.1 * step;
    c.mount[1] += step;
    c.ground_bias[1] -= step;
    Eigen::Vector3d exact;
    ASSERT_TRUE(ObservationPointInBase(geometry,
                                       obs,
                                       c.laser_delta.data(),
                                       c.mount.data(),
                                       c.ground_bias.data(),
                                       &exact));
    const Eigen::Vector3d linear = LinearizedPointInBase(
        p, c.laser_delta.data(), c.mount.data(), c.ground_bias.data());
    // Second order: the error shrinks with the square of the step.
    EXPECT_LT((linear - exact).norm(), 1e-9 + 2.0 * step * step);
    if (step > 0) {
      EXPECT_GT((exact - p.point).norm(), 0.1 * step);
    }
  }
}

TEST(StripeResiduals, FloorHitMeasuresHeight) {
  const StripeGeometry geometry = SampleGeometry();
  const std::vector<double> joints = {0.5, 0.0, 0.0};
  const StripeObservation obs = MakeObservation(geometry, joints, 0.0);
  double laser[3] = {0, 0, 0}, mount[6] = {0, 0, 0, 0, 0, 0},
         ground[3] = {0, 0, 0};
  Eigen::Vector3d p;
  ASSERT_TRUE(ObservationPointInBase(geometry, obs, laser, mount, ground, &p));
  const double range = p.head<2>().norm();
  const LinearizedPoint linearized =
      LinearizePoint(geometry, obs, StripeCalibrationState());
  std::unique_ptr<ceres::CostFunction> cost(
      FloorHitResidual::Create(&linearized, 0.002));
  const double* parameters[] = {laser, mount, ground};
  double residual = 0;
  ASSERT_TRUE(cost->Evaluate(parameters, &residual, nullptr));
  EXPECT_NEAR(residual, p.z() / 0.002, 1e-9);
  // A height bias of +1 cm (reported minus true) lowers the point by 1 cm;
  // its sigma follows its new range.
  ground[0] = 0.01;
  Eigen::Vector3d q;
  ASSERT_TRUE(ObservationPointInBase(geometry, obs, laser, mount, ground, &q));
  EXPECT_NEAR(q.z() - p.z(), -0.01, 1e-9);
  double biased = 0;
  ASSERT_TRUE(cost->Evaluate(parameters, &biased, nullptr));
  EXPECT_NEAR(biased, q.z() / (0.002 * q.head<2>().norm() / range), 1e-9);
}

TEST(StripeResiduals, OdometryResidualWeighsWithUpperCholesky) {
  const SE2d measured(0.2, 0.01, 0.1);
  Eigen::Matrix3d information;
  information << 400, 50, 10, 50, 900, 20, 10, 20, 300;
  const Eigen::Matrix3d s = Eigen::LLT<Eigen::Matrix3d>(information).matrixU();
  std::unique_ptr<ceres::CostFunction> cost(
      OdometryResidual::Create(measured, 0.2, s));
  double a[3] = {0, 0, 0}, b[3] = {0.21, 0.0, 0.12}, odometry[4] = {1, 0, 0, 0};
  const double* parameters[] = {a, b, odometry};
  double r[3];
  ASSERT_TRUE(cost->Evaluate(parameters, r, nullptr));
  const Eigen::Vector3d e(0.01, -0.01, 0.02);
  const Eigen::Map<Eigen::Vector3d> residual(r);
  EXPECT_NEAR(residual.squaredNorm(), e.dot(information * e), 1e-12);
}

// Scaling the whole run (both poses' positions and the odometry scale s by
// one factor) must leave the odometry residual unchanged, as it leaves the
// point residuals: otherwise shrinking the run lowers every odometry
// residual and the run collapses against the scale priors.
TEST(StripeResiduals, OdometryResidualIsUnchangedWhenTheRunIsScaled) {
  const SE2d measured(0.2, 0.01, 0.1);
  const Eigen::Matrix3d s = Eigen::Vector3d(20, 30, 17).asDiagonal();
  std::unique_ptr<ceres::CostFunction> cost(
      OdometryResidual::Create(measured, 0.2, s));
  const auto residual = [&](double factor) {
    double a[3] = {0.3 * factor, -0.1 * factor, 0.2};
    double b[3] = {0.5 * factor, -0.03 * factor, 0.31};
    double odometry[4] = {1.02 * factor, 0.01, 0.02, -0.03};
    const double* parameters[] = {a, b, odometry};
    Eigen::Vector3d r;
    EXPECT_TRUE(cost->Evaluate(parameters, r.data(), nullptr));
    return r;
  };
  const Eigen::Vector3d at_one = residual(1.0);
  EXPECT_GT(at_one.norm(), 0.1);  // not trivially zero
  EXPECT_NEAR((residual(0.8) - at_one).norm(), 0, 1e-12);
  EXPECT_NEAR((residual(1.3) - at_one).norm(), 0, 1e-12);
}

TEST(AssociatePoints, FindsTheOtherSubmapsWallAndItsNormal) {
  // Two submaps seeing the wall y = 0.5; points 1 cm apart.
  std::vector<StripeObservation> observations;
  std::vector<Eigen::Vector2d> points;
  for (int submap = 0; submap < 2; ++submap) {
    for (int i = 0; i < 20; ++i) {
      StripeObservation obs;
      obs.keyframe = submap;
      obs.frame = submap;
      obs.covariance = Eigen::Matrix2d::Identity() * 1e-6;
      observations.push_back(obs);
      points.emplace_back(0.01 * i + 0.005 * submap, 0.5 + 0.002 * submap);
    }
  }
  const std::vector<bool> usable(points.size(), true);
  AssociationOptions options;
  const auto associations =
      AssociatePoints(observations, points, usable, options);
  ASSERT_GE(associations.size(), 30u);
  for (const auto& a : associations) {
    EXPECT_NE(observations[a.a].keyframe, observations[a.b].keyframe);
    EXPECT_NEAR(std::abs(a.normal.y()), 1.0, 1e-6);
    EXPECT_GT(a.sigma_m, options.model_sigma_m);
  }
}

}  // namespace
}  // namespace stripeslam
