#include "frontend/geometry/laser_plane.h"

#include <ceres/jet.h>
#include <gtest/gtest.h>

namespace stripeslam {
namespace {

LaserPlaned NominalPlane() {
  LaserPlaned plane;
  plane.normal = Eigen::Vector3d(0.0, -0.9976, 0.0698).normalized();
  plane.d = 0.035;
  return plane;
}

TEST(LaserPlane, RayMeetsPlane) {
  const LaserPlaned plane = NominalPlane();
  const Eigen::Vector3d ray = Eigen::Vector3d(0.1, 0.2, 1.0).normalized();
  const double t = plane.RayParameter(ray);
  ASSERT_GT(t, 0);
  EXPECT_NEAR(plane.Distance(t * ray), 0.0, 1e-12);
}

TEST(LaserPlaneParameterization, ZeroDeltaIsNominal) {
  const LaserPlaneParameterization parameterization(NominalPlane());
  const double zero[3] = {0, 0, 0};
  const LaserPlaned plane = parameterization.Apply(zero);
  EXPECT_NEAR((plane.normal - NominalPlane().normal).norm(), 0, 1e-12);
  EXPECT_NEAR(plane.d, 0.035, 1e-12);
  // The basis is orthonormal and perpendicular to the normal.
  EXPECT_NEAR(
      parameterization.tilt_axis_a().dot(NominalPlane().normal), 0, 1e-12);
  EXPECT_NEAR(
      parameterization.tilt_axis_b().dot(NominalPlane().normal), 0, 1e-12);
  EXPECT_NEAR(
      parameterization.tilt_axis_a().dot(parameterization.tilt_axis_b()),
      0,
      1e-12);
}

TEST(LaserPlaneParameterization, DeltaOfInvertsApply) {
  const LaserPlaneParameterization parameterization(NominalPlane());
  const double delta[3] = {0.03, -0.05, 0.002};
  const LaserPlaned plane = parameterization.Apply(delta);
  const Eigen::Vector3d back = parameterization.DeltaOf(plane);
  EXPECT_NEAR(back(0), delta[0], 1e-12);
  EXPECT_NEAR(back(1), delta[1], 1e-12);
  EXPECT_NEAR(back(2), delta[2], 1e-12);
  // A small delta is a tilt of that many radians.
  const double tilt = std::acos(plane.normal.dot(NominalPlane().normal));
  EXPECT_NEAR(tilt, std::hypot(0.03, 0.05), 2e-3);
}

TEST(LaserPlaneParameterization, DifferentiableWithJets) {
  const LaserPlaneParameterization parameterization(NominalPlane());
  using Jet = ceres::Jet<double, 3>;
  const Jet delta[3] = {Jet(0, 0), Jet(0, 1), Jet(0, 2)};
  const LaserPlane<Jet> plane = parameterization.Apply(delta);
  EXPECT_DOUBLE_EQ(plane.d.v[2], 1.0);
  EXPECT_NEAR(plane.normal(0).v[0], parameterization.tilt_axis_a()(0), 1e-12);
}

}  // namespace
}  // namespace stripeslam
