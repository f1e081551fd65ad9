#include "frontend/range/horizon.h"

#include <cmath>
#include <limits>

namespace stripeslam {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

Eigen::Vector2d ProjectNormalized(const PinholeCamera& camera,
                                  const Eigen::Vector2d& xy) {
  const Eigen::Vector2d d = camera.Distort<double>(xy);
  return Eigen::Vector2d(camera.fx * d.x() + camera.cx,
                         camera.fy * d.y() + camera.cy);
}

}  // namespace

double Horizon::DistanceBelow(const PinholeCamera& camera,
                              const Eigen::Vector2d& pixel) const {
  const auto xy = camera.Unproject(pixel);
  if (!valid || !xy) return kNaN;
  return -camera.fy * line_normalized.dot(Eigen::Vector3d(xy->x(), xy->y(), 1));
}

Horizon ComputeHorizon(const PinholeCamera& camera,
                       const Rigid3d& base_from_camera) {
  Horizon horizon;
  horizon.row_per_column.assign(camera.width, kNaN);
  // Horizontal directions h satisfy up . h = 0 with up the floor normal in
  // cam0; the normalized points (x, y, 1) on that plane form the line.
  const Eigen::Vector3d up_in_cam =
      base_from_camera.rotation.transpose() * Eigen::Vector3d::UnitZ();
  const double in_plane = std::hypot(up_in_cam.x(), up_in_cam.y());
  if (in_plane < 1e-6) return horizon;
  horizon.valid = true;
  // up . (x, y, 1) > 0 for rays above the horizon (towards the sky).
  horizon.line_normalized = up_in_cam / in_plane;

  const Eigen::Vector3d& l = horizon.line_normalized;
  const Eigen::Vector2d foot = -l.z() * l.head<2>();  // closest to the axis
  const Eigen::Vector2d along(-l.y(), l.x());         // unit tangent
  if (std::abs(along.x()) < 1e-6) return horizon;     // vertical in image
  const Eigen::Vector2d tangent =
      along.x() > 0 ? along : Eigen::Vector2d(-along);

  // Each column: Newton on s so that the distorted u of foot + s tangent is
  // the column (monotonic inside the image, where the distortion is valid).
  const double u_step = 1e-4;
  for (int column = 0; column < camera.width; ++column) {
    double s = ((column - camera.cx) / camera.fx - foot.x()) / tangent.x();
    bool converged = false;
    for (int iteration = 0; iteration < 20; ++iteration) {
      const double u = ProjectNormalized(camera, foot + s * tangent).x();
      const double du =
          (ProjectNormalized(camera, foot + (s + u_step) * tangent).x() - u) /
          u_step;
      if (!(du > 1e-6)) break;
      const double step = (u - column) / du;
      s -= step;
      if (std::abs(step) < 1e-9) {
        converged = true;
        break;
      }
    }
    if (converged) {
      horizon.row_per_column[column] =
          ProjectNormalized(camera, foot + s * tangent).y();
    }
  }
  for (int column = 0; column < camera.width; column += 4) {
    if (!std::isnan(horizon.row_per_column[column])) {
      horizon.polyline.emplace_back(column, horizon.row_per_column[column]);
    }
  }
  const int last = camera.width - 1;
  if (last % 4 != 0 && !std::isnan(horizon.row_per_column[last])) {
    horizon.polyline.emplace_back(last, horizon.row_per_column[last]);
  }
  return horizon;
}

}  // namespace stripeslam
