#pragma once

#include "frontend/geometry/kinematic_chain.h"
#include "frontend/geometry/se2.h"
#include "frontend/range/stripe_geometry.h"

#include <Eigen/Core>

namespace stripeslam {

// One stripe point as the smoother sees it: the raw measurement (the ray of
// the detected pixel, the frame's joints and reported ground) so that every
// change of the calibration re-projects it, and where its frame sits in its
// submap.
struct StripeObservation {
  Eigen::Vector3d ray_in_cam = Eigen::Vector3d::UnitZ();
  const double* joints = nullptr;  // the frame's joint values, chain order
  BodyAttitude<double> ground;     // reported body attitude at the frame
  SE2d anchor_from_frame;          // short-term odometry, nominal scale
  // The disparity model gives fixed points (no calibration to refine).
  bool use_fixed_point = false;
  Eigen::Vector3d fixed_point_in_base = Eigen::Vector3d::Zero();
  Eigen::Matrix2d covariance = Eigen::Matrix2d::Identity();  // xy in base
  int submap = 0;
  int frame = 0;
  double pan_radians = 0;
  bool floor_hit = false;
};

// The observation's point in `base` under the calibration parameters.
template <typename T>
bool ObservationPointInBase(const StripeGeometry& geometry,
                            const StripeObservation& obs,
                            const T* laser_delta,
                            const T* mount,
                            const T* ground_bias,
                            Eigen::Matrix<T, 3, 1>* point_in_base) {
  if (obs.use_fixed_point) {
    *point_in_base = obs.fixed_point_in_base.cast<T>();
    return true;
  }
  return StripePointInBase(geometry,
                           obs.ray_in_cam,
                           obs.joints,
                           obs.ground,
                           laser_delta,
                           mount,
                           ground_bias,
                           point_in_base);
}

// The observation's point in `world`: world_from_anchor * anchor_from_frame
// * point, with the odometry scale applied to the in-submap offset.
template <typename T>
bool ObservationPointInWorld(const StripeGeometry& geometry,
                             const StripeObservation& obs,
                             const T* world_from_anchor,
                             const T* laser_delta,
                             const T* mount,
                             const T* ground_bias,
                             const T* odometry,
                             Eigen::Matrix<T, 2, 1>* point_in_world) {
  Eigen::Matrix<T, 3, 1> point_in_base;
  if (!ObservationPointInBase(
          geometry, obs, laser_delta, mount, ground_bias, &point_in_base)) {
    return false;
  }
  const SE2<T> anchor_from_frame(T(obs.anchor_from_frame.x) * odometry[0],
                                 T(obs.anchor_from_frame.y) * odometry[0],
                                 T(obs.anchor_from_frame.theta));
  const SE2<T> anchor(
      world_from_anchor[0], world_from_anchor[1], world_from_anchor[2]);
  const Eigen::Matrix<T, 2, 1> xy = point_in_base.template head<2>();
  *point_in_world = anchor * (anchor_from_frame * xy);
  return true;
}

}  // namespace stripeslam
