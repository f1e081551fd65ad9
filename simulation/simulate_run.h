#pragma once

#include "frontend/geometry/kinematic_chain.h"
#include "frontend/geometry/rigid3.h"
#include "frontend/geometry/se2.h"
#include "frontend/io/time_series.h"
#include "simulation/renderer.h"
#include "simulation/robot_model.h"
#include "simulation/scene.h"
#include "simulation/true_calibration.h"

#include <cstdint>
#include <string>
#include <vector>

namespace stripeslam {

struct SimulationOptions {
  std::string scene = "loop";  // a built-in name or a floor-plan .yaml
  uint64_t seed = 1;
  int frames = 0;  // 0: until the route (and its laps) is done
  int width = 208, height = 160;
  double camera_rate_hz = 15;
  int jpeg_quality = 0;      // 0 writes PNG; 1-100 writes JPEG
  bool distractors = false;  // red posters on some walls

  // Motion blur: sub-frames across the exposure when the image moves by
  // more than a pixel during it.
  bool motion_blur = true;
  double exposure_seconds = 0.02;
  int max_subframes = 4;

  double joint_rate_hz = 30;
  double joint_noise_radians = DegreesToRadians(0.2);
  double joint_latency_seconds = 0.006;  // joints0 reports the past
  double ground_rate_hz = 30;
  double ground_height_noise_meters = 0.002;
  double ground_angle_noise_radians = DegreesToRadians(0.3);
  double groundtruth_rate_hz = 30;

  // Where the laser is mounted: "cam0" (on the head, the ERS-7 of the
  // thesis) or "body" (fixed to the body; the head moves the camera alone).
  std::string laser_frame = "cam0";
  bool perturb_calibration = true;  // false: truth = nominal
  CalibrationPerturbation perturbation;
  HeadMotionOptions head;
  GaitOptions gait;
  MotionTruthOptions motion;
  RenderOptions render;  // light_level is taken from the scene
  bool quiet = false;
};

// What the simulator knows and the run folder does not (beyond
// groundtruth/): for tests and evaluation.
struct SimulationTruth {
  TrueCalibration calibration;
  MotionTruth motion;
  std::vector<int64_t> frame_timestamps_ns;
  std::vector<Rigid3d> world_from_camera;  // true cam0 at mid-exposure
  std::vector<SE2d> world_from_base;
  std::vector<std::vector<double>> joints;  // true, chain order
  std::vector<BodyAttitude<double>> body;   // true attitude
  // The noise-free values behind joints0 and ground0 at their timestamps
  // (joints0: true at t - latency; ground0: true + bias).
  TimeSeries joints_noise_free;
  TimeSeries ground_noise_free;
  int subframes_total = 0;
};

// Renders a recorded run (docs/simulation.md) into `out_dir` and its true
// calibration into TruthFilePath(out_dir). The folder is built beside
// `out_dir` and renamed into place when complete; an existing `out_dir`
// is replaced only when it holds a run.yaml.
void SimulateRun(const SimulationOptions& options, const std::string& out_dir);
void SimulateRun(const SimulationOptions& options,
                 const std::string& out_dir,
                 SimulationTruth* truth);

// The scene a run uses (distractors included) and the seed of its surface
// textures: with them a Renderer reproduces the run's images (tests).
Scene RunScene(const SimulationOptions& options);
uint64_t RunTextureSeed(uint64_t seed);

std::string StripTrailingSlashes(std::string dir);
// DIR.truth.yaml beside DIR (trailing slashes ignored).
std::string TruthFilePath(const std::string& out_dir);

// The true cam0 pose: world_from_base * base_from_body * chain * mount.
Rigid3d WorldFromCamera(const SE2d& world_from_base,
                        const BodyAttitude<double>& body,
                        const KinematicChain& chain,
                        const std::vector<double>& joints,
                        const Rigid3d& cam0_nominal_from_cam0_true);

// Replaces `out_dir` with the finished folder `staging_dir` (see
// SimulateRun); throws InputError when `out_dir` exists and is not ours.
void ReplaceFolder(const std::string& staging_dir,
                   const std::string& out_dir,
                   const std::string& marker_file);

}  // namespace stripeslam
