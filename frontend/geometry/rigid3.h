#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <cmath>

namespace stripeslam {

// A rigid motion in 3D, `target_from_source`. Templated for ceres::Jet.
template <typename T>
struct Rigid3 {
  using Matrix3 = Eigen::Matrix<T, 3, 3>;
  using Vector3 = Eigen::Matrix<T, 3, 1>;

  Matrix3 rotation = Matrix3::Identity();
  Vector3 translation = Vector3::Zero();

  Rigid3() = default;
  Rigid3(const Matrix3& r, const Vector3& t) : rotation(r), translation(t) {}

  static Rigid3 Identity() { return Rigid3(); }

  Rigid3 operator*(const Rigid3& b_from_c) const {
    return Rigid3(rotation * b_from_c.rotation,
                  rotation * b_from_c.translation + translation);
  }
  Vector3 operator*(const Vector3& p) const {
    return rotation * p + translation;
  }
  Rigid3 inverse() const {
    const Matrix3 rt = rotation.transpose();
    return Rigid3(rt, -(rt * translation));
  }

  template <typename U>
  Rigid3<U> cast() const {
    return Rigid3<U>(rotation.template cast<U>(),
                     translation.template cast<U>());
  }
};

using Rigid3d = Rigid3<double>;

// Rotation about a unit axis by an angle (Rodrigues).
template <typename T>
Eigen::Matrix<T, 3, 3> AxisAngleRotation(const Eigen::Matrix<T, 3, 1>& axis,
                                         const T& angle_radians) {
  using std::cos;
  using std::sin;
  const T c = cos(angle_radians), s = sin(angle_radians), v = T(1) - c;
  const T &x = axis(0), &y = axis(1), &z = axis(2);
  Eigen::Matrix<T, 3, 3> r;
  r << c + x * x * v, x * y * v - z * s, x * z * v + y * s,  //
      y * x * v + z * s, c + y * y * v, y * z * v - x * s,   //
      z * x * v - y * s, z * y * v + x * s, c + z * z * v;
  return r;
}

// URDF roll-pitch-yaw: R = Rz(yaw) Ry(pitch) Rx(roll), about fixed axes.
template <typename T>
Eigen::Matrix<T, 3, 3> RotationFromRpy(const T& roll,
                                       const T& pitch,
                                       const T& yaw) {
  using std::cos;
  using std::sin;
  const T cr = cos(roll), sr = sin(roll);
  const T cp = cos(pitch), sp = sin(pitch);
  const T cy = cos(yaw), sy = sin(yaw);
  Eigen::Matrix<T, 3, 3> r;
  r << cy * cp, cy * sp * sr - sy * cr, cy * sp * cr + sy * sr,  //
      sy * cp, sy * sp * sr + cy * cr, sy * sp * cr - cy * sr,   //
      -sp, cp * sr, cp * cr;
  return r;
}

// Inverse of RotationFromRpy (pitch in [-pi/2, pi/2]).
inline Eigen::Vector3d RpyFromRotation(const Eigen::Matrix3d& r) {
  const double pitch = std::atan2(-r(2, 0), std::hypot(r(0, 0), r(1, 0)));
  const double roll = std::atan2(r(2, 1), r(2, 2));
  const double yaw = std::atan2(r(1, 0), r(0, 0));
  return Eigen::Vector3d(roll, pitch, yaw);
}

template <typename T>
Rigid3<T> RigidFromXyzRpy(const Eigen::Matrix<T, 3, 1>& xyz,
                          const Eigen::Matrix<T, 3, 1>& rpy) {
  return Rigid3<T>(RotationFromRpy(rpy(0), rpy(1), rpy(2)), xyz);
}

}  // namespace stripeslam
