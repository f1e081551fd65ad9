#pragma once

#include "frontend/geometry/laser_plane.h"
#include "frontend/geometry/pinhole_camera.h"

#include <Eigen/Core>

#include <optional>
#include <string>

namespace stripeslam {

// cam0/sensor.yaml of the recorded-run spec; `comment` lines (without '#')
// go on top, e.g. the reprojection error.
std::string FormatCameraSensorYaml(const PinholeCamera& camera,
                                   double rate_hz,
                                   const std::string& comment);

// laser0/sensor.yaml of the recorded-run spec, plus the optional keys
// plane_std (tilt a, tilt b [rad], d [m] about the plane's own axes, as in
// calibration.yaml) and plane_rms_mm, which readers may ignore.
std::string FormatLaserSensorYaml(const LaserPlaned& plane,
                                  const std::string& frame,
                                  const std::string& color,
                                  const std::optional<Eigen::Vector3d>& std,
                                  double plane_rms_mm,
                                  const std::string& comment);

}  // namespace stripeslam
