#pragma once

#include "frontend/geometry/kinematic_chain.h"
#include "frontend/geometry/laser_plane.h"
#include "frontend/geometry/pinhole_camera.h"
#include "frontend/io/time_series.h"

#include <Eigen/Core>
#include <opencv2/core.hpp>

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace stripeslam {

// A recorded run as laid out in docs/formats.md (the shared recorded-run
// contract): run.yaml, cam0, laser0, joints0 and the optional sensors.

struct RunConfig {
  std::string format = "stripe-run/1";
  std::string name;
  std::string robot;
  BodyAttitude<double> body;  // used where ground0 is absent
  KinematicChain chain;
};

struct CameraSensor {
  double rate_hz = 0;
  std::string camera_model = "pinhole";
  std::string distortion_model = "radtan";
  PinholeCamera camera;
};

struct LaserSensor {
  std::string frame = "cam0";  // cam0 or body
  LaserPlaned plane;
  std::string color = "red";  // red, green, blue, or a hue in degrees
};

struct CameraFrame {
  int64_t timestamp_ns = 0;
  std::string filename;  // relative to cam0/data/
};

struct RecordedRun {
  std::string path;  // the run folder
  RunConfig config;
  CameraSensor camera;
  LaserSensor laser;
  std::vector<CameraFrame> frames;
  TimeSeries joints;                      // columns in the chain's joint order
  std::optional<TimeSeries> ground;       // body_height, body_pitch, body_roll
  std::optional<TimeSeries> commands;     // v, omega (held until next row)
  std::optional<TimeSeries> odometry;     // x, y, theta (theta unwrapped)
  std::optional<TimeSeries> groundtruth;  // x, y, theta (theta unwrapped)
  std::vector<Eigen::Vector4d> walls;     // x1, y1, x2, y2

  // Joint values at a time, in chain order.
  std::vector<double> JointsAt(int64_t timestamp_ns) const;
  // Reported body attitude at a time (ground0, or run.yaml's body).
  BodyAttitude<double> GroundAt(int64_t timestamp_ns) const;
  // The path of a frame's image.
  std::string ImagePath(size_t frame_index) const;
};

// Reads and validates a run folder. Throws InputError (file, line, what is
// wrong) for a missing required file, a wrong header, a non-numeric or
// non-finite field, non-increasing timestamps, a joint column not in the
// chain, or a chain without cam0. Images are not opened here: a missing or
// undecodable image is a bad frame, found when the frame is loaded.
// When `read_groundtruth` is false the groundtruth/ folder is not touched.
RecordedRun ReadRecordedRun(const std::string& run_folder,
                            bool read_groundtruth = false);

// Reads only run.yaml (used by the reader and by tools that need the chain).
RunConfig ReadRunConfig(const std::string& run_yaml_path);
CameraSensor ReadCameraSensor(const std::string& sensor_yaml_path);
LaserSensor ReadLaserSensor(const std::string& sensor_yaml_path);

// Decodes a frame's image (8-bit BGR). Empty, with the reason in `why`, when
// the file is missing or does not decode: the caller counts a bad frame.
std::optional<cv::Mat> LoadFrameImage(const RecordedRun& run,
                                      size_t frame_index,
                                      std::string* why);

// Writes run.yaml, the sensor YAMLs and every CSV of `run` into `folder`
// (created if needed). Images are the caller's: it writes them into
// folder/cam0/data/ under the frames' filenames.
void WriteRecordedRun(const RecordedRun& run, const std::string& folder);

}  // namespace stripeslam
