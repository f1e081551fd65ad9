#pragma once

#include <Eigen/Core>

#include <optional>

namespace stripeslam {

// Pinhole camera with radial-tangential (OpenCV "plumb bob") distortion:
//   r2 = x^2 + y^2,  s = 1 + k1 r2 + k2 r2^2 + k3 r2^3
//   x_d = x s + 2 p1 x y + p2 (r2 + 2 x^2)
//   y_d = y s + p1 (r2 + 2 y^2) + 2 p2 x y
//   u = fx x_d + cx,  v = fy y_d + cy
// (x, y) = (X/Z, Y/Z) in cam0 (x right, y down, z forward).
struct PinholeCamera {
  int width = 0, height = 0;
  double fx = 0, fy = 0, cx = 0, cy = 0;
  double k1 = 0, k2 = 0, p1 = 0, p2 = 0, k3 = 0;

  // Applies the distortion to a normalized image point.
  template <typename T>
  Eigen::Matrix<T, 2, 1> Distort(const Eigen::Matrix<T, 2, 1>& xy) const {
    const T& x = xy(0);
    const T& y = xy(1);
    const T r2 = x * x + y * y;
    const T s = T(1) + r2 * (T(k1) + r2 * (T(k2) + r2 * T(k3)));
    return Eigen::Matrix<T, 2, 1>(
        x * s + T(2 * p1) * x * y + T(p2) * (r2 + T(2) * x * x),
        y * s + T(p1) * (r2 + T(2) * y * y) + T(2 * p2) * x * y);
  }

  // Projects a point in cam0 to pixels. The caller checks Z > 0.
  template <typename T>
  Eigen::Matrix<T, 2, 1> Project(const Eigen::Matrix<T, 3, 1>& p) const {
    const Eigen::Matrix<T, 2, 1> d =
        Distort(Eigen::Matrix<T, 2, 1>(p(0) / p(2), p(1) / p(2)));
    return Eigen::Matrix<T, 2, 1>(T(fx) * d(0) + T(cx), T(fy) * d(1) + T(cy));
  }

  // Undistorts a pixel to the normalized point (x, y) by Newton iteration on
  // the distortion model; empty if it does not converge (far outside the
  // image, where the polynomial folds over).
  std::optional<Eigen::Vector2d> Unproject(const Eigen::Vector2d& pixel) const;

  // The unit viewing ray of a pixel in cam0.
  std::optional<Eigen::Vector3d> PixelRay(const Eigen::Vector2d& pixel) const;

  // The same camera for another image size (intrinsics scale with it).
  PinholeCamera Scaled(int new_width, int new_height) const;
};

}  // namespace stripeslam
