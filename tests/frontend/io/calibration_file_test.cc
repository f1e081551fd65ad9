#include "frontend/io/calibration_file.h"

#include "frontend/io/atomic_file.h"
#include "frontend/io/input_error.h"
#include "tests/support/sample_run.h"

#include <gtest/gtest.h>

namespace stripeslam {
namespace {

CalibrationValues SomeValues(double offset) {
  CalibrationValues v;
  PinholeCamera c;
  c.width = 208;
  c.height = 160;
  c.fx = 198.807 + offset;
  c.fy = 200.333;
  c.cx = 102.689;
  c.cy = 85.0399;
  c.k1 = -0.147005;
  c.k2 = 0.38485;
  c.p1 = -0.00347777;
  c.p2 = 0.00012873;
  v.camera = c;
  LaserPlaned plane;
  plane.normal = Eigen::Vector3d(0.02, -0.9976, 0.0698 + offset).normalized();
  plane.d = 0.035 + offset;
  v.laser_plane = plane;
  v.laser_plane_std = Eigen::Vector3d(0.01, 0.02, 0.001);
  v.camera_mount_xyz = Eigen::Vector3d(0.001, -0.002, 0.0005);
  v.camera_mount_rpy = Eigen::Vector3d(0.003, -0.001, 0.002 + offset);
  v.camera_mount_std_xyz = Eigen::Vector3d(0.001, 0.001, 0.002);
  v.camera_mount_std_rpy = Eigen::Vector3d(0.002, 0.002, 0.003);
  v.ground_bias = Eigen::Vector3d(0.003, 0.0123456789012, -0.001);
  v.ground_bias_std = Eigen::Vector3d(0.001, 0.002, 0.003);
  return v;
}

void ExpectSameValues(const CalibrationValues& a, const CalibrationValues& b) {
  ASSERT_EQ(a.camera.has_value(), b.camera.has_value());
  if (a.camera) {
    EXPECT_DOUBLE_EQ(a.camera->fx, b.camera->fx);
    EXPECT_DOUBLE_EQ(a.camera->cy, b.camera->cy);
    EXPECT_DOUBLE_EQ(a.camera->k2, b.camera->k2);
    EXPECT_DOUBLE_EQ(a.camera->p2, b.camera->p2);
    EXPECT_EQ(a.camera->width, b.camera->width);
  }
  EXPECT_EQ(a.laser_frame, b.laser_frame);
  ASSERT_EQ(a.laser_plane.has_value(), b.laser_plane.has_value());
  if (a.laser_plane) {
    EXPECT_LT((a.laser_plane->normal - b.laser_plane->normal).norm(), 1e-11);
    EXPECT_NEAR(a.laser_plane->d, b.laser_plane->d, 1e-12);
  }
  ASSERT_EQ(a.laser_plane_std.has_value(), b.laser_plane_std.has_value());
  ASSERT_EQ(a.camera_mount_xyz.has_value(), b.camera_mount_xyz.has_value());
  if (a.camera_mount_xyz) {
    EXPECT_LT((*a.camera_mount_xyz - *b.camera_mount_xyz).norm(), 1e-12);
    EXPECT_LT((*a.camera_mount_rpy - *b.camera_mount_rpy).norm(), 1e-12);
  }
  ASSERT_EQ(a.camera_mount_std_rpy.has_value(),
            b.camera_mount_std_rpy.has_value());
  ASSERT_EQ(a.ground_bias.has_value(), b.ground_bias.has_value());
  if (a.ground_bias) {
    EXPECT_LT((*a.ground_bias - *b.ground_bias).norm(), 1e-12);
  }
  ASSERT_EQ(a.ground_bias_std.has_value(), b.ground_bias_std.has_value());
}

TEST(CalibrationFile, RoundTripsValuesPriorsAndConstraints) {
  CalibrationFile file;
  file.values = SomeValues(0.0);
  file.prior = SomeValues(0.01);
  file.prior->laser_plane_std.reset();
  file.constrained_by_data = {"laser_plane", "ground_bias.body_pitch"};
  const std::string folder = testing::TemporaryFolder("calibration-file");
  const std::string path = folder + "/calibration.yaml";
  WriteFileAtomically(path, FormatCalibrationFile(file));
  const CalibrationFile read = ReadCalibrationFile(path);
  ExpectSameValues(file.values, read.values);
  ASSERT_TRUE(read.prior.has_value());
  ExpectSameValues(*file.prior, *read.prior);
  EXPECT_EQ(read.constrained_by_data, file.constrained_by_data);
  // Formatting what was read gives the same text.
  EXPECT_EQ(FormatCalibrationFile(read), FormatCalibrationFile(file));
}

TEST(CalibrationFile, OptionalSectionsStayAbsent) {
  CalibrationFile file;
  LaserPlaned plane;
  plane.normal = Eigen::Vector3d(0, -1, 0);
  plane.d = 0.03;
  file.values.laser_plane = plane;
  const std::string folder = testing::TemporaryFolder("calibration-partial");
  const std::string path = folder + "/c.yaml";
  WriteFileAtomically(path, FormatCalibrationFile(file));
  const CalibrationFile read = ReadCalibrationFile(path);
  EXPECT_FALSE(read.values.camera.has_value());
  EXPECT_FALSE(read.values.ground_bias.has_value());
  EXPECT_FALSE(read.values.camera_mount_xyz.has_value());
  EXPECT_FALSE(read.prior.has_value());
  ASSERT_TRUE(read.values.laser_plane.has_value());
}

TEST(CalibrationFile, BadInputNamesFileAndLine) {
  const std::string folder = testing::TemporaryFolder("calibration-bad");
  const std::string path = folder + "/bad.yaml";
  WriteFileAtomically(path,
                      "format: stripe-calibration/1\n"
                      "laser_plane:\n"
                      "  frame: cam0\n"
                      "  plane: [0.0, -0.5, 0.0, 0.035]\n");
  try {
    ReadCalibrationFile(path);
    FAIL() << "a non-unit normal must be rejected";
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), path);
    EXPECT_EQ(e.line(), 4);
  }
  WriteFileAtomically(path, "laser_plane: {plane: [0, -1, 0, 0.03]}\n");
  EXPECT_THROW(ReadCalibrationFile(path), InputError);  // no format
  WriteFileAtomically(path,
                      "format: stripe-calibration/1\n"
                      "ground_bias:\n"
                      "  body_pitch: abc\n");
  EXPECT_THROW(ReadCalibrationFile(path), InputError);
  EXPECT_THROW(ReadCalibrationFile(folder + "/missing.yaml"), InputError);
}

}  // namespace
}  // namespace stripeslam
