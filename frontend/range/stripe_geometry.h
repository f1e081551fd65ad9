#pragma once

#include "frontend/geometry/kinematic_chain.h"
#include "frontend/geometry/laser_plane.h"
#include "frontend/geometry/ray_on_floor.h"
#include "frontend/geometry/rigid3.h"

#include <Eigen/Core>
#include <ceres/jet.h>

#include <cmath>
#include <string>

namespace stripeslam {

// Everything about the stripe measurement that stays fixed during smoothing:
// the chain body -> cam0, the nominal laser plane (and its 3-parameter
// perturbation) and the frame the plane is given in.
struct StripeGeometry {
  KinematicChain chain;
  LaserPlaneParameterization laser;
  std::string laser_frame = "cam0";  // "cam0" or "body"
};

// Parameter block sizes of StripePointInBase.
constexpr int kLaserDeltaSize = 3;  // LaserPlaneParameterization::Apply
constexpr int kMountSize = 6;       // roll, pitch, yaw, x, y, z
constexpr int kGroundBiasSize = 3;  // height, pitch, roll

// cam0_nominal_from_cam0_true from mount = [roll, pitch, yaw, x, y, z].
template <typename T>
Rigid3<T> MountCorrection(const T* mount) {
  return Rigid3<T>(RotationFromRpy(mount[0], mount[1], mount[2]),
                   Eigen::Matrix<T, 3, 1>(mount[3], mount[4], mount[5]));
}

// base_from_cam0 (the true camera) at the joint values, with the mount
// correction applied after the chain and the true ground attitude
// (reported - bias).
template <typename T>
Rigid3<T> BaseFromCamera(const KinematicChain& chain,
                         const double* joint_values,
                         const BodyAttitude<double>& reported_ground,
                         const T* mount,
                         const T* ground_bias,
                         Rigid3<T>* body_from_camera = nullptr) {
  const Rigid3<T> body_from_nominal =
      chain.BodyFromCamera<double>(joint_values).template cast<T>();
  const Rigid3<T> body_from_true = body_from_nominal * MountCorrection(mount);
  BodyAttitude<T> ground;
  ground.height = T(reported_ground.height) - ground_bias[0];
  ground.pitch = T(reported_ground.pitch) - ground_bias[1];
  ground.roll = T(reported_ground.roll) - ground_bias[2];
  if (body_from_camera != nullptr) *body_from_camera = body_from_true;
  return BaseFromBody(ground) * body_from_true;
}

// The stripe measurement model: the camera ray of a stripe pixel (unit, in
// the true cam0) meets the laser plane; the point is carried through the
// mount correction, the chain and the body attitude into `base`.
//   X_cam  = t r,  t = -d / (n . r)                    (plane in cam0)
//   X_body = o + t R r,  t = -(n . o + d) / (n . R r)   (plane in body,
//            body_from_cam0 = (R, o))
//   X_base = base_from_body(reported - bias) X_body
// The laser in frame "cam0" is rigid with the true camera (it sits on the
// head beside it), so the mount correction moves plane and ray together.
// Returns false when the ray misses the plane (parallel or behind).
template <typename T>
bool StripePointInBase(const StripeGeometry& g,
                       const Eigen::Vector3d& ray_in_cam,
                       const double* joint_values,
                       const BodyAttitude<double>& reported_ground,
                       const T* laser_delta,
                       const T* mount,
                       const T* ground_bias,
                       Eigen::Matrix<T, 3, 1>* point_in_base) {
  using std::isfinite;
  using Vector3 = Eigen::Matrix<T, 3, 1>;
  Rigid3<T> body_from_cam;
  const Rigid3<T> base_from_cam = BaseFromCamera(g.chain,
                                                 joint_values,
                                                 reported_ground,
                                                 mount,
                                                 ground_bias,
                                                 &body_from_cam);
  const LaserPlane<T> plane = g.laser.Apply(laser_delta);
  const Vector3 ray = ray_in_cam.cast<T>();
  if (g.laser_frame == "body") {
    const Vector3 direction = body_from_cam.rotation * ray;
    const Vector3& origin = body_from_cam.translation;
    const T denominator = plane.normal.dot(direction);
    const T t = -(plane.normal.dot(origin) + plane.d) / denominator;
    if (!(t > T(0)) || !isfinite(t)) return false;
    const Rigid3<T> base_from_body = base_from_cam * body_from_cam.inverse();
    *point_in_base = base_from_body * Vector3(origin + direction * t);
    return true;
  }
  const T t = plane.RayParameter(ray);
  if (!(t > T(0)) || !isfinite(t)) return false;
  *point_in_base = base_from_cam * Vector3(ray * t);
  return true;
}

// A floor feature (tracked floor texture, frontend/odometry/floor_features.h):
// the camera ray of its pixel meets the floor, z = 0 of `base`, with the
// same mount correction and ground bias as a stripe point. Returns false
// when the ray points at or above the horizon.
template <typename T>
bool FloorPointInBase(const StripeGeometry& g,
                      const Eigen::Vector3d& ray_in_cam,
                      const double* joint_values,
                      const BodyAttitude<double>& reported_ground,
                      const T* mount,
                      const T* ground_bias,
                      Eigen::Matrix<T, 3, 1>* point_in_base) {
  return RayOnFloor(
      BaseFromCamera(
          g.chain, joint_values, reported_ground, mount, ground_bias),
      Eigen::Matrix<T, 3, 1>(ray_in_cam.cast<T>()),
      point_in_base);
}

}  // namespace stripeslam
