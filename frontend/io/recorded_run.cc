#include "frontend/io/recorded_run.h"

#include "frontend/geometry/angle.h"
#include "frontend/io/atomic_file.h"
#include "frontend/io/csv_reader.h"
#include "frontend/io/input_error.h"
#include "frontend/io/unit_checks.h"

#include <opencv2/imgcodecs.hpp>
#include <yaml-cpp/yaml.h>

#include <cstdio>
#include <filesystem>
#include <sstream>

namespace stripeslam {
namespace {

namespace fs = std::filesystem;

YAML::Node LoadYaml(const std::string& path) {
  if (!fs::exists(path)) {
    throw InputError(path, 0, "required file is missing");
  }
  if (!fs::is_regular_file(path)) {
    throw InputError(path, 0, "is not a regular file (a folder?)");
  }
  try {
    YAML::Node node = YAML::LoadFile(path);
    if (!node.IsMap()) throw InputError(path, 1, "expected a YAML mapping");
    return node;
  } catch (const YAML::Exception& e) {
    throw InputError(path, e.mark.line + 1, "YAML error: " + e.msg);
  }
}

// Reads a required key; the error names the key and where it should be.
YAML::Node Require(const YAML::Node& parent,
                   const std::string& key,
                   const std::string& path) {
  const YAML::Node child = parent[key];
  if (!child) {
    throw InputError(
        path, parent.Mark().line + 1, "missing required key '" + key + "'");
  }
  return child;
}

template <typename T>
T As(const YAML::Node& node, const std::string& path, const std::string& what) {
  try {
    return node.as<T>();
  } catch (const YAML::Exception&) {
    throw InputError(
        path, node.Mark().line + 1, "'" + what + "' has the wrong type");
  }
}

double AsFinite(const YAML::Node& node,
                const std::string& path,
                const std::string& what) {
  const double value = As<double>(node, path, what);
  if (!std::isfinite(value)) {
    throw InputError(
        path, node.Mark().line + 1, "'" + what + "' must be a finite number");
  }
  return value;
}

std::vector<double> AsVector(const YAML::Node& node,
                             const std::string& path,
                             const std::string& what,
                             size_t min_size,
                             size_t max_size) {
  if (!node.IsSequence() || node.size() < min_size || node.size() > max_size) {
    throw InputError(
        path,
        node.Mark().line + 1,
        "'" + what + "' must be a list of " + std::to_string(min_size) +
            (max_size != min_size ? " to " + std::to_string(max_size)
                                  : std::string()) +
            " numbers");
  }
  std::vector<double> values;
  for (const auto& item : node) values.push_back(AsFinite(item, path, what));
  return values;
}

Eigen::Vector3d AsVector3(const YAML::Node& node,
                          const std::string& path,
                          const std::string& what) {
  const auto v = AsVector(node, path, what, 3, 3);
  return Eigen::Vector3d(v[0], v[1], v[2]);
}

// Reads a CSV whose first column is the timestamp and the rest numbers, into
// a TimeSeries; checks the header, strictly increasing timestamps and the
// value columns' `limits` (one per column, or none).
TimeSeries ReadSeries(const std::string& path,
                      const std::vector<std::string>& header,
                      const std::vector<ValueLimit>& limits = {}) {
  const CsvFile csv = ReadCsvFile(path);
  ExpectHeader(csv, header);
  TimeSeries series;
  series.columns.assign(header.begin() + 1, header.end());
  series.values.resize(static_cast<Eigen::Index>(csv.rows.size()),
                       static_cast<Eigen::Index>(series.columns.size()));
  for (size_t r = 0; r < csv.rows.size(); ++r) {
    const CsvRow& row = csv.rows[r];
    const int64_t t = ParseInt64Field(csv, row, 0);
    if (!series.timestamps_ns.empty() && t <= series.timestamps_ns.back()) {
      throw InputError(path,
                       row.line,
                       "timestamps must strictly increase (" +
                           std::to_string(t) + " after " +
                           std::to_string(series.timestamps_ns.back()) + ")");
    }
    series.timestamps_ns.push_back(t);
    for (size_t c = 1; c < header.size(); ++c) {
      const double value = ParseDoubleField(csv, row, static_cast<int>(c));
      if (c - 1 < limits.size()) {
        CheckValueLimit(path, row.line, header[c], value, limits[c - 1]);
      }
      series.values(static_cast<Eigen::Index>(r),
                    static_cast<Eigen::Index>(c - 1)) = value;
    }
  }
  if (series.empty()) throw InputError(path, 0, "no data rows");
  return series;
}

const char* kJointsUnitSuffix = " [rad]";

// Plausible magnitudes in the contract's units (unit_checks.h). A head
// joint stays within two turns; a legged or wheeled robot's body within
// metres and a quarter turn of level, its commands within 10 m/s and two
// turns a second.
const ValueLimit kJointLimit{4 * kPi, "degrees instead of radians?"};
const ValueLimit kHeightLimit{5.0, "millimetres instead of metres?"};
const ValueLimit kTiltLimit{kPi / 2, "degrees instead of radians?"};
const ValueLimit kSpeedLimit{10.0, "mm/s instead of m/s?"};
const ValueLimit kTurnRateLimit{4 * kPi, "degrees/s instead of rad/s?"};
const ValueLimit kLengthLimit{2.0, "millimetres instead of metres?"};

TimeSeries ReadJoints(const std::string& path, const KinematicChain& chain) {
  const CsvFile csv = ReadCsvFile(path);
  if (csv.header.empty() || csv.header[0] != "timestamp [ns]") {
    throw InputError(path, 1, "first column must be 'timestamp [ns]'");
  }
  // Columns may come in any order; map each to its chain index.
  std::vector<int> chain_index(csv.header.size(), -1);
  std::vector<bool> seen(chain.num_joints(), false);
  std::string unknown;  // columns that name no joint of the chain
  for (size_t c = 1; c < csv.header.size(); ++c) {
    std::string name = csv.header[c];
    const std::string suffix = kJointsUnitSuffix;
    if (name.size() > suffix.size() &&
        name.compare(name.size() - suffix.size(), suffix.size(), suffix) == 0) {
      name = name.substr(0, name.size() - suffix.size());
    }
    const int index = chain.JointIndex(name);
    if (index < 0) {
      // An optional extra column (another joint the robot logs): ignored.
      unknown += (unknown.empty() ? "'" : ", '") + csv.header[c] + "'";
      continue;
    }
    if (seen[index]) {
      throw InputError(path, 1, "joint '" + name + "' appears twice");
    }
    seen[index] = true;
    chain_index[c] = index;
  }
  for (int j = 0; j < chain.num_joints(); ++j) {
    if (!seen[j]) {
      throw InputError(path,
                       1,
                       "no column for joint '" + chain.joint_names()[j] +
                           "' of the chain in run.yaml" +
                           (unknown.empty() ? std::string()
                                            : " (columns not in the chain: " +
                                                  unknown + "; misspelt?)"));
    }
  }
  TimeSeries series;
  series.columns = chain.joint_names();
  series.values.resize(static_cast<Eigen::Index>(csv.rows.size()),
                       chain.num_joints());
  for (size_t r = 0; r < csv.rows.size(); ++r) {
    const CsvRow& row = csv.rows[r];
    const int64_t t = ParseInt64Field(csv, row, 0);
    if (!series.timestamps_ns.empty() && t <= series.timestamps_ns.back()) {
      throw InputError(path, row.line, "timestamps must strictly increase");
    }
    series.timestamps_ns.push_back(t);
    for (size_t c = 1; c < csv.header.size(); ++c) {
      if (chain_index[c] < 0) continue;
      const double value = ParseDoubleField(csv, row, static_cast<int>(c));
      CheckValueLimit(path, row.line, csv.header[c], value, kJointLimit);
      series.values(static_cast<Eigen::Index>(r), chain_index[c]) = value;
    }
  }
  if (series.empty()) throw InputError(path, 0, "no data rows");
  return series;
}

std::vector<CameraFrame> ReadFrames(const std::string& path) {
  const CsvFile csv = ReadCsvFile(path);
  ExpectHeader(csv, {"timestamp [ns]", "filename"});
  std::vector<CameraFrame> frames;
  for (const CsvRow& row : csv.rows) {
    CameraFrame frame;
    frame.timestamp_ns = ParseInt64Field(csv, row, 0);
    frame.filename = row.fields[1];
    if (frame.filename.empty()) {
      throw InputError(path, row.line, "empty filename");
    }
    if (!frames.empty() && frame.timestamp_ns <= frames.back().timestamp_ns) {
      throw InputError(path, row.line, "timestamps must strictly increase");
    }
    frames.push_back(frame);
  }
  if (frames.empty()) throw InputError(path, 0, "no frames listed");
  return frames;
}

std::string Number(double value) {
  char buffer[32];
  std::snprintf(buffer, sizeof(buffer), "%.10g", value);
  return buffer;
}

std::string SeriesCsv(const std::vector<std::string>& header,
                      const TimeSeries& series) {
  std::string text = "#";
  for (size_t i = 0; i < header.size(); ++i) {
    text += (i ? "," : "") + header[i];
  }
  text += "\n";
  for (size_t r = 0; r < series.size(); ++r) {
    text += std::to_string(series.timestamps_ns[r]);
    for (Eigen::Index c = 0; c < series.values.cols(); ++c) {
      text += "," + Number(series.values(static_cast<Eigen::Index>(r), c));
    }
    text += "\n";
  }
  return text;
}

std::string FlowList(const std::vector<double>& values) {
  std::string text = "[";
  for (size_t i = 0; i < values.size(); ++i) {
    text += (i ? ", " : "") + Number(values[i]);
  }
  return text + "]";
}

std::string FlowList(const Eigen::Vector3d& v) {
  return FlowList(std::vector<double>{v.x(), v.y(), v.z()});
}

}  // namespace

RunConfig ReadRunConfig(const std::string& path) try {
  const YAML::Node root = LoadYaml(path);
  RunConfig config;
  config.format =
      As<std::string>(Require(root, "format", path), path, "format");
  if (config.format.rfind("stripe-run/", 0) != 0) {
    throw InputError(
        path,
        root["format"].Mark().line + 1,
        "format must be 'stripe-run/1', found '" + config.format + "'");
  }
  if (root["name"]) config.name = As<std::string>(root["name"], path, "name");
  if (root["robot"])
    config.robot = As<std::string>(root["robot"], path, "robot");
  if (const YAML::Node body = root["body"]) {
    const YAML::Node height = Require(body, "height", path);
    config.body.height = AsFinite(height, path, "body.height");
    CheckValueLimit(path,
                    height.Mark().line + 1,
                    "body.height",
                    config.body.height,
                    kHeightLimit);
    if (body["pitch"])
      config.body.pitch = AsFinite(body["pitch"], path, "body.pitch");
    if (body["roll"])
      config.body.roll = AsFinite(body["roll"], path, "body.roll");
  }
  const YAML::Node chain = Require(root, "chain", path);
  if (!chain.IsSequence() || chain.size() == 0) {
    throw InputError(path,
                     chain.Mark().line + 1,
                     "'chain' must be a non-empty list of links");
  }
  std::vector<ChainLink> links;
  bool has_camera = false;
  for (const YAML::Node& item : chain) {
    ChainLink link;
    if (item["joint"]) {
      link.is_joint = true;
      link.name = As<std::string>(item["joint"], path, "joint");
      link.axis = AsVector3(Require(item, "axis", path), path, "axis");
      if (link.axis.norm() < 1e-9) {
        throw InputError(path,
                         item["axis"].Mark().line + 1,
                         "joint '" + link.name + "' has a zero axis");
      }
    } else if (item["fixed"]) {
      link.name = As<std::string>(item["fixed"], path, "fixed");
      if (has_camera) {
        throw InputError(path,
                         item.Mark().line + 1,
                         "links after 'fixed: cam0': the chain must end there");
      }
    } else {
      throw InputError(path,
                       item.Mark().line + 1,
                       "a chain link needs 'joint:' or 'fixed:'");
    }
    if (const YAML::Node origin = item["origin"]) {
      if (origin["xyz"]) {
        link.origin_xyz = AsVector3(origin["xyz"], path, "origin.xyz");
        for (int i = 0; i < 3; ++i) {
          CheckValueLimit(path,
                          origin["xyz"].Mark().line + 1,
                          "origin.xyz of '" + link.name + "'",
                          link.origin_xyz[i],
                          kLengthLimit);
        }
      }
      if (origin["rpy"])
        link.origin_rpy = AsVector3(origin["rpy"], path, "origin.rpy");
    }
    if (!link.is_joint && link.name == "cam0") has_camera = true;
    links.push_back(link);
  }
  if (!has_camera) {
    throw InputError(path,
                     chain.Mark().line + 1,
                     "the chain does not end at a 'fixed: cam0' link");
  }
  config.chain = KinematicChain(std::move(links));
  return config;
} catch (const YAML::Exception& e) {
  // A node of the wrong shape (a scalar where a mapping belongs, ...).
  throw InputError(path, e.mark.line + 1, "malformed YAML: " + e.msg);
}

CameraSensor ReadCameraSensor(const std::string& path) try {
  const YAML::Node root = LoadYaml(path);
  CameraSensor sensor;
  if (root["rate_hz"])
    sensor.rate_hz = AsFinite(root["rate_hz"], path, "rate_hz");
  if (root["camera_model"]) {
    sensor.camera_model =
        As<std::string>(root["camera_model"], path, "camera_model");
  }
  if (sensor.camera_model != "pinhole") {
    throw InputError(path,
                     root["camera_model"].Mark().line + 1,
                     "camera_model '" + sensor.camera_model +
                         "' is not supported (only 'pinhole')");
  }
  const auto resolution =
      AsVector(Require(root, "resolution", path), path, "resolution", 2, 2);
  const auto intrinsics =
      AsVector(Require(root, "intrinsics", path), path, "intrinsics", 4, 4);
  PinholeCamera& camera = sensor.camera;
  camera.width = static_cast<int>(resolution[0]);
  camera.height = static_cast<int>(resolution[1]);
  if (camera.width <= 0 || camera.height <= 0) {
    throw InputError(path,
                     root["resolution"].Mark().line + 1,
                     "resolution must be positive");
  }
  camera.fx = intrinsics[0];
  camera.fy = intrinsics[1];
  camera.cx = intrinsics[2];
  camera.cy = intrinsics[3];
  if (camera.fx <= 0 || camera.fy <= 0) {
    throw InputError(path,
                     root["intrinsics"].Mark().line + 1,
                     "focal lengths must be positive (pixels)");
  }
  if (root["distortion_model"]) {
    sensor.distortion_model =
        As<std::string>(root["distortion_model"], path, "distortion_model");
  }
  if (sensor.distortion_model != "radtan" &&
      sensor.distortion_model != "none") {
    throw InputError(path,
                     root["distortion_model"].Mark().line + 1,
                     "distortion_model '" + sensor.distortion_model +
                         "' is not supported (radtan or none)");
  }
  if (root["distortion_coefficients"] && sensor.distortion_model == "radtan") {
    const auto k = AsVector(
        root["distortion_coefficients"], path, "distortion_coefficients", 4, 5);
    camera.k1 = k[0];
    camera.k2 = k[1];
    camera.p1 = k[2];
    camera.p2 = k[3];
    if (k.size() > 4) camera.k3 = k[4];
  }
  return sensor;
} catch (const YAML::Exception& e) {
  // A node of the wrong shape (a scalar where a mapping belongs, ...).
  throw InputError(path, e.mark.line + 1, "malformed YAML: " + e.msg);
}

LaserSensor ReadLaserSensor(const std::string& path) try {
  const YAML::Node root = LoadYaml(path);
  LaserSensor sensor;
  if (root["frame"])
    sensor.frame = As<std::string>(root["frame"], path, "frame");
  if (sensor.frame != "cam0" && sensor.frame != "body") {
    throw InputError(
        path,
        root["frame"].Mark().line + 1,
        "frame must be 'cam0' or 'body', found '" + sensor.frame + "'");
  }
  const auto plane =
      AsVector(Require(root, "plane", path), path, "plane", 4, 4);
  const Eigen::Vector3d normal(plane[0], plane[1], plane[2]);
  if (std::abs(normal.norm() - 1.0) > 1e-3) {
    throw InputError(path,
                     root["plane"].Mark().line + 1,
                     "the plane normal must have unit length (found |n| = " +
                         Number(normal.norm()) + ")");
  }
  sensor.plane.normal = normal.normalized();
  sensor.plane.d = plane[3] / normal.norm();
  CheckValueLimit(path,
                  root["plane"].Mark().line + 1,
                  "the plane's d",
                  sensor.plane.d,
                  kLengthLimit);
  if (root["color"])
    sensor.color = As<std::string>(root["color"], path, "color");
  return sensor;
} catch (const YAML::Exception& e) {
  // A node of the wrong shape (a scalar where a mapping belongs, ...).
  throw InputError(path, e.mark.line + 1, "malformed YAML: " + e.msg);
}

std::vector<double> RecordedRun::JointsAt(int64_t timestamp_ns) const {
  const Eigen::VectorXd v = joints.At(timestamp_ns);
  return std::vector<double>(v.data(), v.data() + v.size());
}

BodyAttitude<double> RecordedRun::GroundAt(int64_t timestamp_ns) const {
  if (!ground) return config.body;
  const Eigen::VectorXd v = ground->At(timestamp_ns);
  return BodyAttitude<double>{v(0), v(1), v(2)};
}

std::string RecordedRun::ImagePath(size_t frame_index) const {
  return (fs::path(path) / "cam0" / "data" / frames.at(frame_index).filename)
      .string();
}

RecordedRun ReadRecordedRun(const std::string& folder, bool read_groundtruth) {
  if (!fs::is_directory(folder)) {
    throw InputError(folder,
                     0,
                     "not a folder: a recorded run is a folder "
                     "with run.yaml, cam0/, laser0/, joints0/");
  }
  const fs::path root(folder);
  RecordedRun run;
  run.path = folder;
  run.config = ReadRunConfig((root / "run.yaml").string());
  run.camera = ReadCameraSensor((root / "cam0" / "sensor.yaml").string());
  run.laser = ReadLaserSensor((root / "laser0" / "sensor.yaml").string());
  run.frames = ReadFrames((root / "cam0" / "data.csv").string());
  run.joints =
      ReadJoints((root / "joints0" / "data.csv").string(), run.config.chain);
  const auto optional_series = [&](const fs::path& file,
                                   const std::vector<std::string>& header,
                                   const std::vector<ValueLimit>& limits = {})
      -> std::optional<TimeSeries> {
    if (!fs::exists(file)) return std::nullopt;
    return ReadSeries(file.string(), header, limits);
  };
  run.ground = optional_series(root / "ground0" / "data.csv",
                               {"timestamp [ns]",
                                "body_height [m]",
                                "body_pitch [rad]",
                                "body_roll [rad]"},
                               {kHeightLimit, kTiltLimit, kTiltLimit});
  run.commands = optional_series(root / "cmd0" / "data.csv",
                                 {"timestamp [ns]", "v [m/s]", "omega [rad/s]"},
                                 {kSpeedLimit, kTurnRateLimit});
  const std::vector<std::string> pose_header = {
      "timestamp [ns]", "x [m]", "y [m]", "theta [rad]"};
  run.odometry = optional_series(root / "odom0" / "data.csv", pose_header);
  if (run.odometry) UnwrapColumn(2, &run.odometry->values);
  if (!run.commands && !run.odometry) {
    throw InputError((root / "cmd0" / "data.csv").string(),
                     0,
                     "a run needs cmd0/data.csv (walk commands) or "
                     "odom0/data.csv (integrated odometry); neither exists");
  }
  CheckRunTiming(run);
  if (read_groundtruth) {
    run.groundtruth =
        optional_series(root / "groundtruth" / "data.csv", pose_header);
    if (run.groundtruth) UnwrapColumn(2, &run.groundtruth->values);
    const fs::path walls = root / "groundtruth" / "walls.csv";
    if (fs::exists(walls)) {
      const CsvFile csv = ReadCsvFile(walls.string());
      ExpectHeader(csv, {"x1 [m]", "y1 [m]", "x2 [m]", "y2 [m]"});
      for (const CsvRow& row : csv.rows) {
        run.walls.emplace_back(ParseDoubleField(csv, row, 0),
                               ParseDoubleField(csv, row, 1),
                               ParseDoubleField(csv, row, 2),
                               ParseDoubleField(csv, row, 3));
      }
    }
  }
  return run;
}

std::optional<cv::Mat> LoadFrameImage(const RecordedRun& run,
                                      size_t frame_index,
                                      std::string* why) {
  const std::string path = run.ImagePath(frame_index);
  if (!fs::exists(path)) {
    if (why) *why = path + ": image file is missing";
    return std::nullopt;
  }
  cv::Mat image = cv::imread(path, cv::IMREAD_COLOR);
  if (image.empty()) {
    if (why) *why = path + ": image does not decode";
    return std::nullopt;
  }
  return image;
}

void WriteRecordedRun(const RecordedRun& run, const std::string& folder) {
  const fs::path root(folder);
  for (const char* sub : {"cam0/data", "laser0", "joints0"}) {
    MakeDirectories((root / sub).string());
  }
  std::ostringstream yaml;
  yaml << "format: " << run.config.format << "\n"
       << "name: " << run.config.name << "\n"
       << "robot: " << run.config.robot << "\n"
       << "body:\n"
       << "  height: " << Number(run.config.body.height) << "\n"
       << "  pitch: " << Number(run.config.body.pitch) << "\n"
       << "  roll: " << Number(run.config.body.roll) << "\n"
       << "chain:\n";
  for (const ChainLink& link : run.config.chain.links()) {
    yaml << "  - " << (link.is_joint ? "joint: " : "fixed: ") << link.name
         << "\n    origin: {xyz: " << FlowList(link.origin_xyz)
         << ", rpy: " << FlowList(link.origin_rpy) << "}\n";
    if (link.is_joint) yaml << "    axis: " << FlowList(link.axis) << "\n";
  }
  WriteFileAtomically((root / "run.yaml").string(), yaml.str());

  const PinholeCamera& c = run.camera.camera;
  std::ostringstream cam;
  cam << "sensor_type: camera\n"
      << "rate_hz: " << Number(run.camera.rate_hz) << "\n"
      << "resolution: [" << c.width << ", " << c.height << "]\n"
      << "camera_model: pinhole\n"
      << "intrinsics: " << FlowList(std::vector<double>{c.fx, c.fy, c.cx, c.cy})
      << "\n"
      << "distortion_model: radtan\n"
      << "distortion_coefficients: "
      << FlowList(c.k3 != 0 ? std::vector<double>{c.k1, c.k2, c.p1, c.p2, c.k3}
                            : std::vector<double>{c.k1, c.k2, c.p1, c.p2})
      << "\n";
  WriteFileAtomically((root / "cam0" / "sensor.yaml").string(), cam.str());

  const LaserPlaned& p = run.laser.plane;
  std::ostringstream laser;
  laser << "sensor_type: line_laser\n"
        << "frame: " << run.laser.frame << "\n"
        << "plane: "
        << FlowList(std::vector<double>{
               p.normal.x(), p.normal.y(), p.normal.z(), p.d})
        << "\n"
        << "color: " << run.laser.color << "\n";
  WriteFileAtomically((root / "laser0" / "sensor.yaml").string(), laser.str());

  std::string frames = "#timestamp [ns],filename\n";
  for (const CameraFrame& f : run.frames) {
    frames += std::to_string(f.timestamp_ns) + "," + f.filename + "\n";
  }
  WriteFileAtomically((root / "cam0" / "data.csv").string(), frames);

  std::vector<std::string> joint_header = {"timestamp [ns]"};
  for (const auto& name : run.config.chain.joint_names()) {
    joint_header.push_back(name);
  }
  WriteFileAtomically((root / "joints0" / "data.csv").string(),
                      SeriesCsv(joint_header, run.joints));
  const auto write_series = [&](const char* sub,
                                const std::vector<std::string>& header,
                                const std::optional<TimeSeries>& series) {
    if (!series) return;
    MakeDirectories((root / sub).string());
    WriteFileAtomically((root / sub / "data.csv").string(),
                        SeriesCsv(header, *series));
  };
  write_series("ground0",
               {"timestamp [ns]",
                "body_height [m]",
                "body_pitch [rad]",
                "body_roll [rad]"},
               run.ground);
  write_series(
      "cmd0", {"timestamp [ns]", "v [m/s]", "omega [rad/s]"}, run.commands);
  const std::vector<std::string> pose_header = {
      "timestamp [ns]", "x [m]", "y [m]", "theta [rad]"};
  write_series("odom0", pose_header, run.odometry);
  write_series("groundtruth", pose_header, run.groundtruth);
  if (!run.walls.empty()) {
    MakeDirectories((root / "groundtruth").string());
    std::string walls = "#x1 [m],y1 [m],x2 [m],y2 [m]\n";
    for (const auto& w : run.walls) {
      walls += Number(w(0)) + "," + Number(w(1)) + "," + Number(w(2)) + "," +
               Number(w(3)) + "\n";
    }
    WriteFileAtomically((root / "groundtruth" / "walls.csv").string(), walls);
  }
}

}  // namespace stripeslam
