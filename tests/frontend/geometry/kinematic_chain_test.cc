#include "frontend/geometry/kinematic_chain.h"

#include <ceres/jet.h>
#include <gtest/gtest.h>

namespace stripeslam {
namespace {

KinematicChain Ers7Chain() {
  std::vector<ChainLink> links(4);
  links[0] = {"head_tilt", true, {0.067, 0, 0.110}, {0, 0, 0}, {0, 1, 0}};
  links[1] = {"head_pan", true, {0, 0, 0}, {0, 0, 0}, {0, 0, 1}};
  links[2] = {"head_nod", true, {0, 0, 0.080}, {0, 0, 0}, {0, 1, 0}};
  links[3] = {
      "cam0", false, {0.081, 0, -0.015}, {-kPi / 2, 0, -kPi / 2}, {0, 0, 1}};
  return KinematicChain(links);
}

TEST(RotationFromRpy, MatchesUrdfComposition) {
  const double r = 0.1, p = -0.4, y = 1.3;
  const Eigen::Matrix3d expected =
      (Eigen::AngleAxisd(y, Eigen::Vector3d::UnitZ()) *
       Eigen::AngleAxisd(p, Eigen::Vector3d::UnitY()) *
       Eigen::AngleAxisd(r, Eigen::Vector3d::UnitX()))
          .toRotationMatrix();
  EXPECT_NEAR((RotationFromRpy(r, p, y) - expected).norm(), 0, 1e-12);
  EXPECT_NEAR(
      (RpyFromRotation(expected) - Eigen::Vector3d(r, p, y)).norm(), 0, 1e-12);
}

TEST(KinematicChain, CameraLooksForwardAtZeroJoints) {
  const KinematicChain chain = Ers7Chain();
  ASSERT_EQ(chain.num_joints(), 3);
  EXPECT_EQ(chain.JointIndex("head_pan"), 1);
  EXPECT_EQ(chain.JointIndex("nope"), -1);
  const Rigid3d body_from_cam = chain.BodyFromCamera({0, 0, 0});
  // Optical axis (cam z) along body +x, cam x right = body -y, cam y down.
  EXPECT_NEAR((body_from_cam.rotation.col(2) - Eigen::Vector3d::UnitX()).norm(),
              0,
              1e-6);
  EXPECT_NEAR((body_from_cam.rotation.col(0) + Eigen::Vector3d::UnitY()).norm(),
              0,
              1e-6);
  EXPECT_NEAR((body_from_cam.rotation.col(1) + Eigen::Vector3d::UnitZ()).norm(),
              0,
              1e-6);
  EXPECT_NEAR(
      (body_from_cam.translation - Eigen::Vector3d(0.148, 0, 0.175)).norm(),
      0,
      1e-12);
}

TEST(KinematicChain, PanTurnsTheViewLeft) {
  const KinematicChain chain = Ers7Chain();
  const Rigid3d cam = chain.BodyFromCamera({0, 0.5, 0});
  const Eigen::Vector3d axis = cam.rotation.col(2);
  EXPECT_NEAR(std::atan2(axis.y(), axis.x()), 0.5, 1e-6);
  // Tilt (positive about +y) points the camera down.
  const Rigid3d tilted = chain.BodyFromCamera({0.3, 0, 0});
  EXPECT_LT(tilted.rotation.col(2).z(), -0.29);
}

TEST(KinematicChain, JetDerivativeMatchesFiniteDifference) {
  const KinematicChain chain = Ers7Chain();
  using Jet = ceres::Jet<double, 3>;
  const Jet q[3] = {Jet(0.2, 0), Jet(-0.4, 1), Jet(0.1, 2)};
  const Rigid3<Jet> pose = chain.BodyFromCamera<Jet>(q);
  const double h = 1e-6;
  for (int j = 0; j < 3; ++j) {
    std::vector<double> plus = {0.2, -0.4, 0.1}, minus = plus;
    plus[j] += h;
    minus[j] -= h;
    const Eigen::Vector3d numeric = (chain.BodyFromCamera(plus).translation -
                                     chain.BodyFromCamera(minus).translation) /
                                    (2 * h);
    for (int k = 0; k < 3; ++k) {
      EXPECT_NEAR(pose.translation(k).v[j], numeric(k), 1e-7);
    }
  }
}

TEST(BaseFromBody, PositivePitchTurnsNoseDown) {
  const Rigid3d base_from_body =
      BaseFromBody(BodyAttitude<double>{0.18, 0.1, 0});
  const Eigen::Vector3d nose = base_from_body * Eigen::Vector3d(1, 0, 0);
  EXPECT_LT(nose.z(), 0.18);
  EXPECT_NEAR(base_from_body.translation.z(), 0.18, 1e-12);
}

}  // namespace
}  // namespace stripeslam
