#include "backend/stripe_slam/linearized_point.h"

#include <ceres/jet.h>

namespace stripeslam {

LinearizedPoint LinearizePoint(const StripeGeometry& geometry,
                               const StripeObservation& observation,
                               const StripeCalibrationState& around) {
  using Jet = ceres::Jet<double, kCalibrationSize>;
  Jet laser[kLaserDeltaSize], mount[kMountSize], ground[kGroundBiasSize];
  int k = 0;
  for (int i = 0; i < kLaserDeltaSize; ++i) {
    laser[i] = Jet(around.laser_delta[i], k++);
  }
  for (int i = 0; i < kMountSize; ++i) mount[i] = Jet(around.mount[i], k++);
  for (int i = 0; i < kGroundBiasSize; ++i) {
    ground[i] = Jet(around.ground_bias[i], k++);
  }
  LinearizedPoint p;
  p.observation = &observation;
  p.around = around;
  Eigen::Matrix<Jet, 3, 1> point;
  p.valid = ObservationPointInBase(
      geometry, observation, laser, mount, ground, &point);
  if (!p.valid) return p;
  for (int r = 0; r < 3; ++r) {
    p.point(r) = point(r).a;
    p.jacobian.row(r) = point(r).v.transpose();
  }
  p.valid = p.point.allFinite() && p.jacobian.allFinite();
  return p;
}

}  // namespace stripeslam
