#pragma once

#include "frontend/range/range_model.h"
#include "frontend/range/stripe_geometry.h"

#include <array>

namespace stripeslam {

// Current values of the calibration parameters that StripePointInBase
// perturbs (zero = the nominal calibration).
struct StripeCalibrationState {
  std::array<double, kLaserDeltaSize> laser_delta{0, 0, 0};
  std::array<double, kMountSize> mount{0, 0, 0, 0, 0, 0};
  std::array<double, kGroundBiasSize> ground_bias{0, 0, 0};
};

// Triangulation: pixel -> undistorted ray -> laser plane -> base, with the
// 2x2 covariance from the pixel noise through the Jacobian of the whole
// chain (central differences in u and v).
class TriangulationRangeModel : public RangeModel {
 public:
  TriangulationRangeModel(PinholeCamera camera,
                          StripeGeometry geometry,
                          StripeCalibrationState state = {},
                          RangeModelOptions options = {});

  std::string Name() const override { return "triangulation"; }
  const PinholeCamera& camera() const override { return camera_; }
  const StripeGeometry& geometry() const { return geometry_; }
  const StripeCalibrationState& state() const { return state_; }
  void set_state(const StripeCalibrationState& state) { state_ = state; }

  bool Measure(const std::vector<double>& joints,
               const BodyAttitude<double>& reported_ground,
               const Eigen::Vector2d& pixel,
               RangeMeasurement* measurement) const override;

  // The point of a known ray (no undistortion), for re-projection.
  bool PointOfRay(const std::vector<double>& joints,
                  const BodyAttitude<double>& reported_ground,
                  const Eigen::Vector3d& ray_in_cam,
                  Eigen::Vector3d* point_in_base) const;

 private:
  PinholeCamera camera_;
  StripeGeometry geometry_;
  StripeCalibrationState state_;
  RangeModelOptions options_;
};

// The StripeCalibrationState that turns a run's nominal calibration into
// `values` (laser plane as a delta of the nominal, mount, ground bias).
StripeCalibrationState CalibrationStateOf(const StripeGeometry& geometry,
                                          const CalibrationValues& values);

}  // namespace stripeslam
