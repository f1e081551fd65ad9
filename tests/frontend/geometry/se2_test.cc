#include "frontend/geometry/se2.h"

#include <ceres/jet.h>
#include <gtest/gtest.h>

#include <random>

namespace stripeslam {
namespace {

void ExpectPoseNear(const SE2d& a, const SE2d& b, double tolerance = 1e-12) {
  EXPECT_NEAR(a.x, b.x, tolerance);
  EXPECT_NEAR(a.y, b.y, tolerance);
  EXPECT_NEAR(NormalizeAngle(a.theta - b.theta), 0.0, tolerance);
}

TEST(NormalizeAngle, WrapsIntoHalfOpenRange) {
  EXPECT_NEAR(NormalizeAngle(3 * kPi), -kPi, 1e-12);
  EXPECT_NEAR(NormalizeAngle(-kPi), -kPi, 1e-12);
  EXPECT_NEAR(NormalizeAngle(kPi - 1e-9), kPi - 1e-9, 1e-12);
  EXPECT_NEAR(NormalizeAngle(7.0), 7.0 - 2 * kPi, 1e-12);
  EXPECT_NEAR(NormalizeAngle(-7.0), -7.0 + 2 * kPi, 1e-12);
}

TEST(NormalizeAngle, PassesJetDerivativeThrough) {
  using Jet = ceres::Jet<double, 1>;
  const Jet wrapped = NormalizeAngle(Jet(7.0, 0));
  EXPECT_DOUBLE_EQ(wrapped.v[0], 1.0);
}

TEST(SE2, ComposeWithInverseIsIdentity) {
  std::mt19937 rng(1);
  std::uniform_real_distribution<double> u(-4, 4);
  for (int i = 0; i < 100; ++i) {
    const SE2d a(u(rng), u(rng), u(rng));
    ExpectPoseNear(a * a.inverse(), SE2d::Identity());
    ExpectPoseNear(a.inverse() * a, SE2d::Identity());
  }
}

TEST(SE2, ComposeMatchesMatrixProduct) {
  const SE2d a(1.0, 2.0, 0.5), b(-0.3, 0.7, 2.9);
  const SE2d c = a * b;
  const Eigen::Vector2d t = a.rotation() * b.translation() + a.translation();
  EXPECT_NEAR(c.x, t.x(), 1e-12);
  EXPECT_NEAR(c.y, t.y(), 1e-12);
  EXPECT_NEAR(c.theta, NormalizeAngle(3.4), 1e-12);
  const Eigen::Vector2d p(0.4, -1.1);
  const Eigen::Vector2d via_c = c * p;
  const Eigen::Vector2d via_ab = a * (b * p);
  EXPECT_NEAR((via_c - via_ab).norm(), 0.0, 1e-12);
}

TEST(SE2, BetweenRecoversRelativePose) {
  const SE2d world_from_a(1.0, -2.0, 0.3), a_from_b(0.5, 0.25, -1.2);
  const SE2d world_from_b = world_from_a * a_from_b;
  ExpectPoseNear(world_from_a.between(world_from_b), a_from_b);
}

TEST(SE2, ExpLogRoundTrip) {
  std::mt19937 rng(2);
  std::uniform_real_distribution<double> u(-3, 3);
  for (int i = 0; i < 100; ++i) {
    const Eigen::Vector3d tangent(u(rng), u(rng), u(rng));
    const Eigen::Vector3d back = SE2d::Exp(tangent).Log();
    EXPECT_NEAR((back - tangent).norm(), 0.0, 1e-9);
  }
  // Small angles take the series branch.
  const Eigen::Vector3d small(0.1, 0.2, 1e-12);
  EXPECT_NEAR((SE2d::Exp(small).Log() - small).norm(), 0.0, 1e-12);
}

TEST(SE2, ExpTracesAnArc) {
  // Driving 1 m while turning by pi/2 ends on the quarter circle of radius
  // 2/pi.
  const SE2d end = SE2d::Exp(Eigen::Vector3d(1.0, 0.0, kPi / 2));
  EXPECT_NEAR(end.x, 2 / kPi, 1e-12);
  EXPECT_NEAR(end.y, 2 / kPi, 1e-12);
}

TEST(SE2, WorksWithJets) {
  using Jet = ceres::Jet<double, 3>;
  const SE2<Jet> a(Jet(1.0, 0), Jet(2.0, 1), Jet(0.5, 2));
  const SE2<Jet> b = a.inverse() * SE2<Jet>(Jet(0.1), Jet(0.2), Jet(0.3));
  // d(inverse.x)/dx = -cos(theta).
  const SE2<Jet> inv = a.inverse();
  EXPECT_NEAR(inv.x.v[0], -std::cos(0.5), 1e-12);
  EXPECT_TRUE(std::isfinite(b.theta.a));
}

}  // namespace
}  // namespace stripeslam
