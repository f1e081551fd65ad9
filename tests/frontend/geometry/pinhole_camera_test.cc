#include "frontend/geometry/pinhole_camera.h"

#include <ceres/jet.h>
#include <gtest/gtest.h>
#include <opencv2/calib3d.hpp>

#include <random>

namespace stripeslam {
namespace {

PinholeCamera Ers7Camera() {
  PinholeCamera c;
  c.width = 208;
  c.height = 160;
  c.fx = 198.807;
  c.fy = 200.333;
  c.cx = 102.689;
  c.cy = 85.0399;
  c.k1 = -0.147005;
  c.k2 = 0.38485;
  c.p1 = -0.00347777;
  c.p2 = 0.00012873;
  return c;
}

cv::Mat CameraMatrix(const PinholeCamera& c) {
  return (cv::Mat_<double>(3, 3) << c.fx, 0, c.cx, 0, c.fy, c.cy, 0, 0, 1);
}
cv::Mat Distortion(const PinholeCamera& c) {
  return (cv::Mat_<double>(1, 5) << c.k1, c.k2, c.p1, c.p2, c.k3);
}

TEST(PinholeCamera, ProjectMatchesOpenCv) {
  PinholeCamera camera = Ers7Camera();
  camera.k3 = 0.05;
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> lateral(-0.4, 0.4), depth(0.2, 2.0);
  std::vector<cv::Point3d> points;
  for (int i = 0; i < 200; ++i) {
    points.emplace_back(lateral(rng), lateral(rng) * 0.8, depth(rng));
  }
  std::vector<cv::Point2d> expected;
  cv::projectPoints(points,
                    cv::Vec3d(0, 0, 0),
                    cv::Vec3d(0, 0, 0),
                    CameraMatrix(camera),
                    Distortion(camera),
                    expected);
  for (size_t i = 0; i < points.size(); ++i) {
    const Eigen::Vector2d uv = camera.Project<double>(
        Eigen::Vector3d(points[i].x, points[i].y, points[i].z));
    EXPECT_NEAR(uv.x(), expected[i].x, 1e-9);
    EXPECT_NEAR(uv.y(), expected[i].y, 1e-9);
  }
}

TEST(PinholeCamera, UnprojectMatchesOpenCvAndInvertsProject) {
  const PinholeCamera camera = Ers7Camera();
  std::vector<cv::Point2d> pixels;
  for (double u = 0; u <= 207; u += 13) {
    for (double v = 0; v <= 159; v += 11) pixels.emplace_back(u + 0.3, v + 0.7);
  }
  std::vector<cv::Point2d> opencv;
  cv::undistortPoints(pixels,
                      opencv,
                      CameraMatrix(camera),
                      Distortion(camera),
                      cv::noArray(),
                      cv::noArray(),
                      cv::TermCriteria(cv::TermCriteria::COUNT, 200, 0));
  for (size_t i = 0; i < pixels.size(); ++i) {
    const auto xy = camera.Unproject({pixels[i].x, pixels[i].y});
    ASSERT_TRUE(xy.has_value());
    // OpenCV's fixed-point iteration converges to ~1e-6 here.
    EXPECT_NEAR(xy->x(), opencv[i].x, 1e-5);
    EXPECT_NEAR(xy->y(), opencv[i].y, 1e-5);
    const Eigen::Vector2d back =
        camera.Project<double>(Eigen::Vector3d(xy->x(), xy->y(), 1.0));
    EXPECT_NEAR(back.x(), pixels[i].x, 1e-8);
    EXPECT_NEAR(back.y(), pixels[i].y, 1e-8);
  }
}

TEST(PinholeCamera, JetJacobianMatchesFiniteDifferences) {
  const PinholeCamera camera = Ers7Camera();
  using Jet = ceres::Jet<double, 3>;
  const Eigen::Vector3d p(0.12, -0.07, 0.6);
  const Eigen::Matrix<Jet, 3, 1> pj(
      Jet(p.x(), 0), Jet(p.y(), 1), Jet(p.z(), 2));
  const Eigen::Matrix<Jet, 2, 1> uv = camera.Project(pj);
  const double h = 1e-6;
  for (int k = 0; k < 3; ++k) {
    Eigen::Vector3d plus = p, minus = p;
    plus(k) += h;
    minus(k) -= h;
    const Eigen::Vector2d numeric =
        (camera.Project<double>(plus) - camera.Project<double>(minus)) /
        (2 * h);
    EXPECT_NEAR(uv(0).v[k], numeric.x(), 1e-5 * std::abs(numeric.x()) + 1e-6);
    EXPECT_NEAR(uv(1).v[k], numeric.y(), 1e-5 * std::abs(numeric.y()) + 1e-6);
  }
}

TEST(PinholeCamera, ScaledKeepsTheSameRays) {
  const PinholeCamera camera = Ers7Camera();
  const PinholeCamera big = camera.Scaled(416, 320);
  EXPECT_DOUBLE_EQ(big.fx, 2 * camera.fx);
  const Eigen::Vector3d p(0.1, 0.05, 0.5);
  const Eigen::Vector2d small_uv = camera.Project<double>(p);
  const Eigen::Vector2d big_uv = big.Project<double>(p);
  EXPECT_NEAR(big_uv.x(), (small_uv.x() + 0.5) * 2 - 0.5, 1e-9);
}

}  // namespace
}  // namespace stripeslam
