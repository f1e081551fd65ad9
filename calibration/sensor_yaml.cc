#include "calibration/sensor_yaml.h"

#include <cstdio>
#include <sstream>

namespace stripeslam {
namespace {

std::string Num(double value) {
  char buffer[64];
  std::snprintf(buffer, sizeof(buffer), "%.9g", value);
  return buffer;
}

std::string Comment(const std::string& text) {
  std::ostringstream out;
  std::istringstream lines(text);
  std::string line;
  while (std::getline(lines, line)) out << "# " << line << "\n";
  return out.str();
}

}  // namespace

std::string FormatCameraSensorYaml(const PinholeCamera& c,
                                   double rate_hz,
                                   const std::string& comment) {
  std::ostringstream out;
  out << Comment(comment) << "sensor_type: camera\n"
      << "rate_hz: " << Num(rate_hz) << "\n"
      << "resolution: [" << c.width << ", " << c.height << "]\n"
      << "camera_model: pinhole\n"
      << "intrinsics: [" << Num(c.fx) << ", " << Num(c.fy) << ", " << Num(c.cx)
      << ", " << Num(c.cy) << "]\n"
      << "distortion_model: radtan\n"
      << "distortion_coefficients: [" << Num(c.k1) << ", " << Num(c.k2) << ", "
      << Num(c.p1) << ", " << Num(c.p2);
  if (c.k3 != 0) out << ", " << Num(c.k3);
  out << "]\n";
  return out.str();
}

std::string FormatLaserSensorYaml(const LaserPlaned& plane,
                                  const std::string& frame,
                                  const std::string& color,
                                  const std::optional<Eigen::Vector3d>& std,
                                  double plane_rms_mm,
                                  const std::string& comment) {
  std::ostringstream out;
  out << Comment(comment) << "sensor_type: line_laser\n"
      << "frame: " << frame << "\n"
      << "plane: [" << Num(plane.normal.x()) << ", " << Num(plane.normal.y())
      << ", " << Num(plane.normal.z()) << ", " << Num(plane.d) << "]\n"
      << "color: " << color << "\n";
  if (std) {
    out << "plane_std: [" << Num((*std)(0)) << ", " << Num((*std)(1)) << ", "
        << Num((*std)(2)) << "]   # tilt a, tilt b [rad], d [m]\n";
  }
  out << "plane_rms_mm: " << Num(plane_rms_mm) << "\n";
  return out.str();
}

}  // namespace stripeslam
