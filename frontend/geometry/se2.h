#pragma once

#include "frontend/geometry/angle.h"

#include <Eigen/Core>

#include <cmath>

namespace stripeslam {

// A rigid motion of the plane, the pose of one 2D frame in another.
// Stored as [x, y, theta] (metres, radians), the layout of a Ceres parameter
// block for a pose. Templated so ceres::Jet passes through every operation.
// Naming: `world_from_base` maps points in `base` into `world`.
template <typename T>
struct SE2 {
  T x{0}, y{0}, theta{0};

  SE2() = default;
  SE2(const T& x_in, const T& y_in, const T& theta_in)
      : x(x_in), y(y_in), theta(theta_in) {}
  // Reads a pose from a parameter block [x, y, theta].
  static SE2 FromArray(const T* xyt) { return SE2(xyt[0], xyt[1], xyt[2]); }
  static SE2 Identity() { return SE2(T(0), T(0), T(0)); }

  Eigen::Matrix<T, 2, 1> translation() const {
    return Eigen::Matrix<T, 2, 1>(x, y);
  }
  Eigen::Matrix<T, 2, 2> rotation() const {
    using std::cos;
    using std::sin;
    const T c = cos(theta), s = sin(theta);
    Eigen::Matrix<T, 2, 2> r;
    r << c, -s, s, c;
    return r;
  }

  // a_from_c = a_from_b * b_from_c.
  SE2 operator*(const SE2& b_from_c) const {
    using std::cos;
    using std::sin;
    const T c = cos(theta), s = sin(theta);
    return SE2(x + c * b_from_c.x - s * b_from_c.y,
               y + s * b_from_c.x + c * b_from_c.y,
               NormalizeAngle(theta + b_from_c.theta));
  }

  // Maps a point of the source frame into the target frame.
  Eigen::Matrix<T, 2, 1> operator*(const Eigen::Matrix<T, 2, 1>& p) const {
    using std::cos;
    using std::sin;
    const T c = cos(theta), s = sin(theta);
    return Eigen::Matrix<T, 2, 1>(x + c * p.x() - s * p.y(),
                                  y + s * p.x() + c * p.y());
  }

  SE2 inverse() const {
    using std::cos;
    using std::sin;
    const T c = cos(theta), s = sin(theta);
    return SE2(-c * x - s * y, s * x - c * y, NormalizeAngle(-theta));
  }

  // The pose of `other` seen from this one: this^-1 * other.
  SE2 between(const SE2& other) const { return inverse() * other; }

  // Exponential map of se(2): tangent [v_x, v_y, omega] -> SE2. Moving with
  // constant body velocity for unit time traces an arc, not a line.
  static SE2 Exp(const Eigen::Matrix<T, 3, 1>& tangent) {
    using std::abs;
    using std::cos;
    using std::sin;
    const T& w = tangent(2);
    T a, b;  // V = [a -b; b a]
    if (abs(w) < T(1e-9)) {
      a = T(1) - w * w / T(6);
      b = w / T(2);
    } else {
      a = sin(w) / w;
      b = (T(1) - cos(w)) / w;
    }
    return SE2(a * tangent(0) - b * tangent(1),
               b * tangent(0) + a * tangent(1),
               NormalizeAngle(w));
  }

  // Inverse of Exp for |theta| < pi.
  Eigen::Matrix<T, 3, 1> Log() const {
    using std::abs;
    using std::cos;
    using std::sin;
    const T w = NormalizeAngle(theta);
    T a, b;
    if (abs(w) < T(1e-9)) {
      a = T(1) - w * w / T(6);
      b = w / T(2);
    } else {
      a = sin(w) / w;
      b = (T(1) - cos(w)) / w;
    }
    const T det = a * a + b * b;
    return Eigen::Matrix<T, 3, 1>(
        (a * x + b * y) / det, (-b * x + a * y) / det, w);
  }

  template <typename U>
  SE2<U> cast() const {
    return SE2<U>(U(x), U(y), U(theta));
  }
};

using SE2d = SE2<double>;

}  // namespace stripeslam
