#include "frontend/range/triangulation_range_model.h"

#include "frontend/io/calibration_file.h"

#include <cmath>
#include <utility>

namespace stripeslam {

TriangulationRangeModel::TriangulationRangeModel(PinholeCamera camera,
                                                 StripeGeometry geometry,
                                                 StripeCalibrationState state,
                                                 RangeModelOptions options)
    : camera_(std::move(camera)),
      geometry_(std::move(geometry)),
      state_(state),
      options_(options) {}

bool TriangulationRangeModel::PointOfRay(
    const std::vector<double>& joints,
    const BodyAttitude<double>& reported_ground,
    const Eigen::Vector3d& ray_in_cam,
    Eigen::Vector3d* point_in_base) const {
  return StripePointInBase<double>(geometry_,
                                   ray_in_cam,
                                   joints.data(),
                                   reported_ground,
                                   state_.laser_delta.data(),
                                   state_.mount.data(),
                                   state_.ground_bias.data(),
                                   point_in_base);
}

bool TriangulationRangeModel::Measure(
    const std::vector<double>& joints,
    const BodyAttitude<double>& reported_ground,
    const Eigen::Vector2d& pixel,
    RangeMeasurement* measurement) const {
  const auto ray = camera_.PixelRay(pixel);
  if (!ray) return false;
  Eigen::Vector3d point;
  if (!PointOfRay(joints, reported_ground, *ray, &point)) return false;
  if (point.head<2>().norm() > options_.max_range_m) return false;

  // d(xyz)/d(u, v) by central differences: two more rays per axis, cheap
  // beside the detector, and exact enough for a covariance.
  Eigen::Matrix<double, 3, 2> jacobian;
  const double step_px = 0.05;
  for (int axis = 0; axis < 2; ++axis) {
    Eigen::Vector2d offset = Eigen::Vector2d::Zero();
    offset(axis) = step_px;
    const auto ray_plus = camera_.PixelRay(pixel + offset);
    const auto ray_minus = camera_.PixelRay(pixel - offset);
    Eigen::Vector3d plus, minus;
    if (!ray_plus || !ray_minus ||
        !PointOfRay(joints, reported_ground, *ray_plus, &plus) ||
        !PointOfRay(joints, reported_ground, *ray_minus, &minus)) {
      return false;  // at the edge of the plane: not a usable point
    }
    jacobian.col(axis) = (plus - minus) / (2 * step_px);
  }
  const Eigen::Vector2d pixel_variance(
      options_.sigma_u_px * options_.sigma_u_px,
      options_.sigma_v_px * options_.sigma_v_px);
  measurement->ray_in_cam = *ray;
  measurement->xy_in_base = point.head<2>();
  measurement->z_in_base = point.z();
  const Eigen::Matrix3d covariance =
      jacobian * pixel_variance.asDiagonal() * jacobian.transpose();
  measurement->covariance = covariance.topLeftCorner<2, 2>() +
                            Eigen::Matrix2d::Identity() *
                                options_.sigma_floor_m * options_.sigma_floor_m;
  measurement->height_variance = covariance(2, 2);
  measurement->floor_hit =
      std::abs(point.z()) < options_.floor_hit_max_height_m;
  return true;
}

StripeCalibrationState CalibrationStateOf(const StripeGeometry& geometry,
                                          const CalibrationValues& values) {
  StripeCalibrationState state;
  if (values.laser_plane) {
    const Eigen::Vector3d delta = geometry.laser.DeltaOf(*values.laser_plane);
    for (int i = 0; i < 3; ++i) state.laser_delta[i] = delta(i);
  }
  if (values.camera_mount_rpy) {
    for (int i = 0; i < 3; ++i) state.mount[i] = (*values.camera_mount_rpy)(i);
  }
  if (values.camera_mount_xyz) {
    for (int i = 0; i < 3; ++i) {
      state.mount[3 + i] = (*values.camera_mount_xyz)(i);
    }
  }
  if (values.ground_bias) {
    for (int i = 0; i < 3; ++i) state.ground_bias[i] = (*values.ground_bias)(i);
  }
  return state;
}

}  // namespace stripeslam
