#include "frontend/geometry/lift.h"

#include <gtest/gtest.h>

namespace stripeslam {
namespace {

TEST(Lift, MapsPointsOfThePlaneAsTheSE2PoseDoes) {
  const SE2d pose(0.4, -1.2, 2.5);
  const Eigen::Vector2d p(0.3, 0.7);
  const Eigen::Vector3d lifted =
      Lift(pose) * Eigen::Vector3d(p.x(), p.y(), 0.25);
  const Eigen::Vector2d planar = pose * p;
  EXPECT_NEAR(lifted.x(), planar.x(), 1e-12);
  EXPECT_NEAR(lifted.y(), planar.y(), 1e-12);
  EXPECT_NEAR(lifted.z(), 0.25, 1e-12);  // heights are kept
}

TEST(Lift, ComposesLikeSE2) {
  const SE2d a(1.0, 2.0, 0.3), b(-0.5, 0.25, -1.9);
  const Rigid3d product = Lift(a) * Lift(b);
  const Rigid3d lifted = Lift(a * b);
  EXPECT_TRUE(product.rotation.isApprox(lifted.rotation, 1e-12));
  EXPECT_TRUE(product.translation.isApprox(lifted.translation, 1e-12));
}

}  // namespace
}  // namespace stripeslam
