#pragma once

#include "frontend/geometry/kinematic_chain.h"
#include "frontend/geometry/se2.h"
#include "frontend/range/stripe_geometry.h"

#include <Eigen/Core>

namespace stripeslam {

// One stripe point as the smoother sees it: the raw measurement (the ray of
// the detected pixel, the frame's joints and reported ground) so that every
// change of the calibration re-projects it, and where its frame sits in its
// keyframe.
struct StripeObservation {
  Eigen::Vector3d ray_in_cam = Eigen::Vector3d::UnitZ();
  const double* joints = nullptr;  // the frame's joint values, chain order
  BodyAttitude<double> ground;     // reported body attitude at the frame
  SE2d anchor_from_frame;  // frame in its keyframe: odometry, nominal scale
  // The disparity model gives fixed points (no calibration to refine).
  bool use_fixed_point = false;
  Eigen::Vector3d fixed_point_in_base = Eigen::Vector3d::Zero();
  Eigen::Matrix2d covariance = Eigen::Matrix2d::Identity();  // xy in base
  double height_variance = 0;  // z in base, from the pixel noise [m^2]
  int keyframe = 0;            // the joint problem's pose block
  int frame = 0;
  double pan_radians = 0;
  bool floor_hit = false;
  // A tracked floor feature, not a stripe point: its ray meets the floor
  // (FloorPointInBase) instead of the laser plane.
  bool floor_feature = false;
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
  if (obs.floor_feature) {
    return FloorPointInBase(geometry,
                            obs.ray_in_cam,
                            obs.joints,
                            obs.ground,
                            mount,
                            ground_bias,
                            point_in_base);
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

// Size of the odometry block: [speed scale s, heading drift k (rad per
// metre), yaw-rate gain correction g, lateral drift l (metres of sideways
// slip per metre walked)].
constexpr int kOdometrySize = 4;

// A frame's pose in its keyframe under the odometry block: the short-term
// motion model's offset scaled by s, plus the sideways slip l over the
// (signed) distance walked from the anchor.
template <typename T>
SE2<T> CorrectedAnchorFromFrame(const SE2d& nominal, const T* odometry) {
  const T x = T(nominal.x) * odometry[0];
  return SE2<T>(
      x, T(nominal.y) * odometry[0] + odometry[3] * x, T(nominal.theta));
}

// A point in the observation's base into `world`: world_from_anchor *
// anchor_from_frame * xy.
template <typename T>
Eigen::Matrix<T, 2, 1> BaseToWorld(const StripeObservation& obs,
                                   const T* world_from_anchor,
                                   const T* odometry,
                                   const Eigen::Matrix<T, 2, 1>& xy_in_base) {
  const SE2<T> anchor_from_frame =
      CorrectedAnchorFromFrame(obs.anchor_from_frame, odometry);
  const SE2<T> anchor(
      world_from_anchor[0], world_from_anchor[1], world_from_anchor[2]);
  return anchor * (anchor_from_frame * xy_in_base);
}

}  // namespace stripeslam
