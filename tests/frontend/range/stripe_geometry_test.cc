#include "frontend/range/stripe_geometry.h"

#include "frontend/geometry/pinhole_camera.h"
#include "tests/support/sample_run.h"

#include <ceres/jet.h>
#include <gtest/gtest.h>

#include <array>
#include <vector>

namespace stripeslam {
namespace {

constexpr int kNumParameters = kLaserDeltaSize + kMountSize + kGroundBiasSize;

struct Fixture {
  StripeGeometry geometry;
  PinholeCamera camera;
  std::vector<double> joints{-0.45, 0.25, 0.1};
  BodyAttitude<double> reported{0.185, 0.03, -0.02};
  // laser delta, mount, ground bias in one array.
  std::array<double, kNumParameters> parameters{0.02,
                                                -0.015,
                                                0.004,  // laser
                                                0.01,
                                                -0.02,
                                                0.015,
                                                0.003,
                                                -0.002,
                                                0.001,  // mount
                                                0.004,
                                                0.01,
                                                -0.006};  // ground bias
};

Fixture MakeFixture(const std::string& laser_frame) {
  const RecordedRun run = testing::MakeSampleRun(2);
  Fixture f;
  f.geometry.chain = run.config.chain;
  f.geometry.laser_frame = laser_frame;
  LaserPlaned plane = run.laser.plane;
  if (laser_frame == "body") {
    // A body-mounted laser: the nominal head plane carried into body at a
    // head pose other than the test's, so rays and plane move apart.
    const Rigid3d body_from_cam =
        f.geometry.chain.BodyFromCamera(std::vector<double>{-0.3, 0.0, 0.0});
    const Eigen::Vector3d normal = body_from_cam.rotation * plane.normal;
    plane.d -= normal.dot(body_from_cam.translation);
    plane.normal = normal;
  }
  f.geometry.laser = LaserPlaneParameterization(plane);
  f.camera = run.camera.camera;
  return f;
}

template <typename T>
bool Evaluate(const Fixture& f,
              const Eigen::Vector3d& ray,
              const T* parameters,
              Eigen::Matrix<T, 3, 1>* point) {
  return StripePointInBase<T>(f.geometry,
                              ray,
                              f.joints.data(),
                              f.reported,
                              parameters,
                              parameters + kLaserDeltaSize,
                              parameters + kLaserDeltaSize + kMountSize,
                              point);
}

// An independent composition of the same transforms: the plane point for a
// ray, in true cam0, mapped to base.
Eigen::Vector3d PlanePointInCamera(const Fixture& f,
                                   const Eigen::Vector3d& ray) {
  const double* p = f.parameters.data();
  const LaserPlaned plane = f.geometry.laser.Apply(p);
  const Rigid3d body_from_cam = f.geometry.chain.BodyFromCamera(f.joints) *
                                MountCorrection(p + kLaserDeltaSize);
  if (f.geometry.laser_frame == "cam0") {
    return ray * (-plane.d / plane.normal.dot(ray));
  }
  const Eigen::Vector3d o = body_from_cam.translation;
  const Eigen::Vector3d r = body_from_cam.rotation * ray;
  const double t = -(plane.normal.dot(o) + plane.d) / plane.normal.dot(r);
  return ray * t;
}

Eigen::Vector3d CameraToBase(const Fixture& f, const Eigen::Vector3d& x) {
  const double* p = f.parameters.data();
  const double* bias = p + kLaserDeltaSize + kMountSize;
  const BodyAttitude<double> truth{f.reported.height - bias[0],
                                   f.reported.pitch - bias[1],
                                   f.reported.roll - bias[2]};
  return BaseFromBody(truth) * (f.geometry.chain.BodyFromCamera(f.joints) *
                                (MountCorrection(p + kLaserDeltaSize) * x));
}

class StripeGeometryTest : public ::testing::TestWithParam<std::string> {};

TEST_P(StripeGeometryTest, InvertsProjection) {
  const Fixture f = MakeFixture(GetParam());
  int checked = 0;
  for (double u = 10; u < f.camera.width; u += 37) {
    for (double v = 5; v < f.camera.height; v += 29) {
      // A direction through the image, its point on the plane, projected
      // with the distortion, then recovered from the pixel alone.
      const auto xy = f.camera.Unproject(Eigen::Vector2d(u, v));
      ASSERT_TRUE(xy);
      const Eigen::Vector3d direction(xy->x(), xy->y(), 1.0);
      const Eigen::Vector3d point_in_cam =
          PlanePointInCamera(f, direction.normalized());
      if (!(point_in_cam.z() > 0)) continue;
      const Eigen::Vector2d pixel = f.camera.Project(point_in_cam);
      const auto ray = f.camera.PixelRay(pixel);
      ASSERT_TRUE(ray);
      Eigen::Vector3d point_in_base;
      ASSERT_TRUE(Evaluate(f, *ray, f.parameters.data(), &point_in_base));
      EXPECT_LT((point_in_base - CameraToBase(f, point_in_cam)).norm(), 1e-9)
          << "pixel " << pixel.transpose();
      ++checked;
    }
  }
  EXPECT_GT(checked, 10);
}

TEST_P(StripeGeometryTest, JetDerivativesMatchFiniteDifferences) {
  const Fixture f = MakeFixture(GetParam());
  using Jet = ceres::Jet<double, kNumParameters>;
  int checked = 0;
  for (const Eigen::Vector2d& pixel : {Eigen::Vector2d(30, 120),
                                       Eigen::Vector2d(104, 100),
                                       Eigen::Vector2d(190, 140),
                                       Eigen::Vector2d(60, 20),
                                       Eigen::Vector2d(150, 50)}) {
    const auto ray = f.camera.PixelRay(pixel);
    ASSERT_TRUE(ray);
    Eigen::Vector3d nominal;
    if (!Evaluate(f, *ray, f.parameters.data(), &nominal)) continue;
    ++checked;
    std::array<Jet, kNumParameters> jets;
    for (int i = 0; i < kNumParameters; ++i) {
      jets[i] = Jet(f.parameters[i], i);
    }
    Eigen::Matrix<Jet, 3, 1> point;
    ASSERT_TRUE(Evaluate<Jet>(f, *ray, jets.data(), &point));
    for (int i = 0; i < kNumParameters; ++i) {
      const double step = 1e-6;
      std::array<double, kNumParameters> plus = f.parameters;
      std::array<double, kNumParameters> minus = f.parameters;
      plus[i] += step;
      minus[i] -= step;
      Eigen::Vector3d p_plus, p_minus;
      ASSERT_TRUE(Evaluate(f, *ray, plus.data(), &p_plus));
      ASSERT_TRUE(Evaluate(f, *ray, minus.data(), &p_minus));
      const Eigen::Vector3d numeric = (p_plus - p_minus) / (2 * step);
      for (int k = 0; k < 3; ++k) {
        EXPECT_NEAR(
            point(k).v(i), numeric(k), 1e-6 + 1e-5 * std::abs(numeric(k)))
            << "parameter " << i << " coordinate " << k;
      }
    }
  }
  EXPECT_GE(checked, 2);
}

TEST_P(StripeGeometryTest, RayAwayFromPlaneMisses) {
  const Fixture f = MakeFixture(GetParam());
  // Find a ray whose plane intersection lies behind: the nominal
  // intersection parameter flips sign for the reversed direction.
  const auto ray = f.camera.PixelRay(Eigen::Vector2d(104, 120));
  ASSERT_TRUE(ray);
  Eigen::Vector3d point;
  const bool forward = Evaluate(f, *ray, f.parameters.data(), &point);
  const bool backward =
      Evaluate(f, Eigen::Vector3d(-*ray), f.parameters.data(), &point);
  EXPECT_NE(forward, backward);
}

INSTANTIATE_TEST_SUITE_P(LaserFrames,
                         StripeGeometryTest,
                         ::testing::Values("cam0", "body"));

}  // namespace
}  // namespace stripeslam
