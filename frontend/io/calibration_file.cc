#include "frontend/io/calibration_file.h"

#include "frontend/io/input_error.h"
#include "frontend/util/significant_digits.h"

#include <yaml-cpp/yaml.h>

#include <cmath>
#include <filesystem>
#include <sstream>

namespace stripeslam {
namespace {

// Twelve significant digits: micrometres and microradians with room to
// spare, and a file that reads back to the same plane.
std::string Number(double value) { return SignificantText(value, 12); }

std::string List(const std::vector<double>& values) {
  std::string text = "[";
  for (size_t i = 0; i < values.size(); ++i) {
    text += (i ? ", " : "") + Number(values[i]);
  }
  return text + "]";
}

std::string List(const Eigen::Vector3d& v) {
  return List(std::vector<double>{v.x(), v.y(), v.z()});
}

// Writes one section's body at `indent`; sections without values are
// skipped by the caller.
void FormatCamera(const PinholeCamera& c,
                  const std::string& indent,
                  std::ostringstream* out) {
  *out << indent
       << "intrinsics: " << List(std::vector<double>{c.fx, c.fy, c.cx, c.cy})
       << "\n"
       << indent << "distortion_coefficients: "
       << List(c.k3 != 0 ? std::vector<double>{c.k1, c.k2, c.p1, c.p2, c.k3}
                         : std::vector<double>{c.k1, c.k2, c.p1, c.p2})
       << "\n";
  if (c.width > 0 && c.height > 0) {
    *out << indent << "resolution: [" << c.width << ", " << c.height << "]\n";
  }
}

void FormatLaser(const CalibrationValues& v,
                 const std::string& indent,
                 std::ostringstream* out) {
  const LaserPlaned& p = *v.laser_plane;
  *out << indent << "frame: " << v.laser_frame << "\n"
       << indent << "plane: "
       << List(std::vector<double>{
              p.normal.x(), p.normal.y(), p.normal.z(), p.d})
       << "\n";
  if (v.laser_plane_std) {
    *out << indent << "std: " << List(*v.laser_plane_std) << "\n";
  }
}

void FormatMount(const CalibrationValues& v,
                 const std::string& indent,
                 std::ostringstream* out) {
  *out << indent
       << "xyz: " << List(v.camera_mount_xyz.value_or(Eigen::Vector3d::Zero()))
       << "\n"
       << indent
       << "rpy: " << List(v.camera_mount_rpy.value_or(Eigen::Vector3d::Zero()))
       << "\n";
  if (v.camera_mount_std_xyz) {
    *out << indent << "std_xyz: " << List(*v.camera_mount_std_xyz) << "\n";
  }
  if (v.camera_mount_std_rpy) {
    *out << indent << "std_rpy: " << List(*v.camera_mount_std_rpy) << "\n";
  }
}

void FormatGround(const CalibrationValues& v,
                  const std::string& indent,
                  std::ostringstream* out) {
  const Eigen::Vector3d& b = *v.ground_bias;
  *out << indent << "body_height: " << Number(b(0)) << "\n"
       << indent << "body_pitch: " << Number(b(1)) << "\n"
       << indent << "body_roll: " << Number(b(2)) << "\n";
  if (v.ground_bias_std) {
    *out << indent << "std: " << List(*v.ground_bias_std) << "\n";
  }
}

bool HasMount(const CalibrationValues& v) {
  return v.camera_mount_xyz || v.camera_mount_rpy;
}

// Reading: every error names the file and line.
struct Reader {
  std::string path;

  [[noreturn]] void Fail(const YAML::Node& node,
                         const std::string& what) const {
    throw InputError(path, node.Mark().line + 1, what);
  }
  double Number(const YAML::Node& node, const std::string& what) const {
    double value = 0;
    try {
      value = node.as<double>();
    } catch (const YAML::Exception&) {
      Fail(node, "'" + what + "' must be a number");
    }
    if (!std::isfinite(value)) Fail(node, "'" + what + "' must be finite");
    return value;
  }
  std::vector<double> Numbers(const YAML::Node& node,
                              const std::string& what,
                              size_t min_size,
                              size_t max_size) const {
    if (!node.IsSequence() || node.size() < min_size ||
        node.size() > max_size) {
      Fail(node,
           "'" + what + "' must be a list of " + std::to_string(min_size) +
               (max_size != min_size ? " to " + std::to_string(max_size)
                                     : std::string()) +
               " numbers");
    }
    std::vector<double> values;
    for (const auto& item : node) values.push_back(Number(item, what));
    return values;
  }
  Eigen::Vector3d Vector3(const YAML::Node& node,
                          const std::string& what) const {
    const auto v = Numbers(node, what, 3, 3);
    return {v[0], v[1], v[2]};
  }
  YAML::Node Require(const YAML::Node& parent,
                     const std::string& key,
                     const std::string& section) const {
    const YAML::Node child = parent[key];
    if (!child) {
      Fail(parent, "section '" + section + "' needs '" + key + "'");
    }
    return child;
  }

  // Reads the sections of `root` (the file, or one `prior:` level) into v.
  void ReadSections(const YAML::Node& camera,
                    const YAML::Node& laser,
                    const YAML::Node& mount,
                    const YAML::Node& ground,
                    CalibrationValues* v) const {
    if (camera) {
      PinholeCamera c;
      const auto k =
          Numbers(Require(camera, "intrinsics", "camera"), "intrinsics", 4, 4);
      c.fx = k[0];
      c.fy = k[1];
      c.cx = k[2];
      c.cy = k[3];
      if (camera["distortion_coefficients"]) {
        const auto d = Numbers(
            camera["distortion_coefficients"], "distortion_coefficients", 4, 5);
        c.k1 = d[0];
        c.k2 = d[1];
        c.p1 = d[2];
        c.p2 = d[3];
        if (d.size() > 4) c.k3 = d[4];
      }
      if (camera["resolution"]) {
        const auto r = Numbers(camera["resolution"], "resolution", 2, 2);
        c.width = static_cast<int>(r[0]);
        c.height = static_cast<int>(r[1]);
      }
      v->camera = c;
    }
    if (laser) {
      if (laser["frame"]) {
        v->laser_frame = laser["frame"].as<std::string>("");
        if (v->laser_frame != "cam0" && v->laser_frame != "body") {
          Fail(laser["frame"], "laser_plane.frame must be 'cam0' or 'body'");
        }
      }
      const YAML::Node plane_node = Require(laser, "plane", "laser_plane");
      const auto p = Numbers(plane_node, "plane", 4, 4);
      const Eigen::Vector3d normal(p[0], p[1], p[2]);
      if (std::abs(normal.norm() - 1.0) > 1e-3) {
        Fail(plane_node, "the plane normal must have unit length");
      }
      LaserPlaned plane;
      plane.normal = normal / normal.norm();
      plane.d = p[3] / normal.norm();
      v->laser_plane = plane;
      if (laser["std"]) v->laser_plane_std = Vector3(laser["std"], "std");
    }
    if (mount) {
      if (mount["xyz"]) v->camera_mount_xyz = Vector3(mount["xyz"], "xyz");
      if (mount["rpy"]) v->camera_mount_rpy = Vector3(mount["rpy"], "rpy");
      if (mount["std_xyz"]) {
        v->camera_mount_std_xyz = Vector3(mount["std_xyz"], "std_xyz");
      }
      if (mount["std_rpy"]) {
        v->camera_mount_std_rpy = Vector3(mount["std_rpy"], "std_rpy");
      }
    }
    if (ground) {
      Eigen::Vector3d bias = Eigen::Vector3d::Zero();
      if (ground["body_height"]) {
        bias(0) = Number(ground["body_height"], "body_height");
      }
      if (ground["body_pitch"]) {
        bias(1) = Number(ground["body_pitch"], "body_pitch");
      }
      if (ground["body_roll"]) {
        bias(2) = Number(ground["body_roll"], "body_roll");
      }
      v->ground_bias = bias;
      if (ground["std"]) v->ground_bias_std = Vector3(ground["std"], "std");
    }
  }
};

// The `prior:` of a section; undefined (false) when either is absent.
YAML::Node Prior(const YAML::Node& section) {
  if (section && section.IsMap()) {
    const YAML::Node prior = section["prior"];
    if (prior) return prior;
  }
  // A failed lookup on a const node is the one node that reliably tests
  // false (a Node built as NodeType::Undefined does not on every yaml-cpp).
  static const YAML::Node kEmptyMap(YAML::NodeType::Map);
  return kEmptyMap["prior"];
}

}  // namespace

static CalibrationFile ReadCalibrationFileOrThrowYaml(const std::string& path) {
  if (!std::filesystem::exists(path)) {
    throw InputError(path, 0, "calibration file is missing");
  }
  YAML::Node loaded;
  try {
    loaded = YAML::LoadFile(path);
  } catch (const YAML::Exception& e) {
    throw InputError(path, e.mark.line + 1, "YAML error: " + e.msg);
  }
  const YAML::Node& root = loaded;  // const: lookups never insert keys
  if (!root.IsMap()) throw InputError(path, 1, "expected a YAML mapping");
  const Reader reader{path};
  const YAML::Node format = root["format"];
  if (!format) {
    throw InputError(
        path,
        1,
        "missing 'format: stripe-calibration/1' (not a calibration file?)");
  }
  if (format.as<std::string>("").rfind("stripe-calibration/", 0) != 0) {
    reader.Fail(format, "format must be 'stripe-calibration/1'");
  }
  CalibrationFile file;
  const YAML::Node camera = root["camera"], laser = root["laser_plane"],
                   mount = root["camera_mount"], ground = root["ground_bias"];
  for (const auto& [node, name] :
       {std::pair<YAML::Node, const char*>{camera, "camera"},
        {laser, "laser_plane"},
        {mount, "camera_mount"},
        {ground, "ground_bias"}}) {
    if (node && !node.IsMap())
      reader.Fail(node, std::string(name) + " must be a mapping");
  }
  reader.ReadSections(camera, laser, mount, ground, &file.values);
  const YAML::Node camera_prior = Prior(camera), laser_prior = Prior(laser),
                   mount_prior = Prior(mount), ground_prior = Prior(ground);
  if (camera_prior || laser_prior || mount_prior || ground_prior) {
    CalibrationValues prior;
    reader.ReadSections(
        camera_prior, laser_prior, mount_prior, ground_prior, &prior);
    file.prior = prior;
  }
  if (const YAML::Node constrained = root["constrained_by_data"]) {
    if (!constrained.IsSequence()) {
      reader.Fail(constrained, "constrained_by_data must be a list of names");
    }
    for (const auto& item : constrained) {
      file.constrained_by_data.push_back(item.as<std::string>(""));
    }
  }
  return file;
}

CalibrationFile ReadCalibrationFile(const std::string& path) {
  // A section of the wrong shape (a scalar `prior:`, a list for a mapping)
  // makes yaml-cpp throw from deep inside; name the file and line instead.
  try {
    return ReadCalibrationFileOrThrowYaml(path);
  } catch (const YAML::Exception& e) {
    throw InputError(
        path, e.mark.line + 1, "unexpected YAML structure: " + e.msg);
  }
}

std::string FormatCalibrationFile(const CalibrationFile& file) {
  std::ostringstream out;
  const CalibrationValues& v = file.values;
  const CalibrationValues* prior = file.prior ? &*file.prior : nullptr;
  out << "format: stripe-calibration/1\n";
  if (v.camera || (prior && prior->camera)) {
    out << "camera:\n";
    if (v.camera) FormatCamera(*v.camera, "  ", &out);
    if (prior && prior->camera) {
      out << "  prior:\n";
      FormatCamera(*prior->camera, "    ", &out);
    }
  }
  if (v.laser_plane || (prior && prior->laser_plane)) {
    out << "laser_plane:\n";
    if (v.laser_plane) FormatLaser(v, "  ", &out);
    if (prior && prior->laser_plane) {
      out << "  prior:\n";
      FormatLaser(*prior, "    ", &out);
    }
  }
  if (HasMount(v) || (prior && HasMount(*prior))) {
    out << "camera_mount:\n";
    if (HasMount(v)) FormatMount(v, "  ", &out);
    if (prior && HasMount(*prior)) {
      out << "  prior:\n";
      FormatMount(*prior, "    ", &out);
    }
  }
  if (v.ground_bias || (prior && prior->ground_bias)) {
    out << "ground_bias:\n";
    if (v.ground_bias) FormatGround(v, "  ", &out);
    if (prior && prior->ground_bias) {
      out << "  prior:\n";
      FormatGround(*prior, "    ", &out);
    }
  }
  if (!file.constrained_by_data.empty()) {
    out << "constrained_by_data: [";
    for (size_t i = 0; i < file.constrained_by_data.size(); ++i) {
      out << (i ? ", " : "") << file.constrained_by_data[i];
    }
    out << "]\n";
  }
  return out.str();
}

}  // namespace stripeslam
