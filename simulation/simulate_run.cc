#include "simulation/simulate_run.h"

#include "frontend/geometry/lift.h"
#include "frontend/io/atomic_file.h"
#include "frontend/io/calibration_file.h"
#include "frontend/io/input_error.h"
#include "frontend/io/recorded_run.h"
#include "frontend/util/progress.h"
#include "simulation/scene.h"

#include <opencv2/imgcodecs.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <unistd.h>

namespace stripeslam {
namespace {

namespace fs = std::filesystem;

constexpr int64_t kStartNs = 1000000000;  // the run's clock starts at 1 s

int64_t PeriodNs(double rate_hz) {
  return static_cast<int64_t>(std::llround(1e9 / rate_hz));
}

double Seconds(int64_t t_ns) { return (t_ns - kStartNs) * 1e-9; }

std::string Number(double value) {
  char buffer[32];
  std::snprintf(buffer, sizeof(buffer), "%.10g", value);
  return buffer;
}

// Everything about the robot at one instant.
struct RobotState {
  SE2d world_from_base;
  BodyAttitude<double> body;
  std::vector<double> joints;
};

}  // namespace

Scene RunScene(const SimulationOptions& options) {
  Scene scene = ResolveScene(options.scene, options.seed);
  if (options.distractors) AddDistractors(options.seed, &scene);
  return scene;
}

uint64_t RunTextureSeed(uint64_t seed) { return HashCombine(seed, 3); }

std::string StripTrailingSlashes(std::string dir) {
  while (dir.size() > 1 && dir.back() == '/') dir.pop_back();
  return dir;
}

std::string TruthFilePath(const std::string& out_dir) {
  return StripTrailingSlashes(out_dir) + ".truth.yaml";
}

Rigid3d WorldFromCamera(const SE2d& world_from_base,
                        const BodyAttitude<double>& body,
                        const KinematicChain& chain,
                        const std::vector<double>& joints,
                        const Rigid3d& cam0_nominal_from_cam0_true) {
  return Lift(world_from_base) * BaseFromBody(body) *
         chain.BodyFromCamera(joints) * cam0_nominal_from_cam0_true;
}

void ReplaceFolder(const std::string& staging_dir,
                   const std::string& out_dir,
                   const std::string& marker_file) {
  const std::string dir = StripTrailingSlashes(out_dir);
  if (fs::exists(dir)) {
    const bool ours = fs::exists(fs::path(dir) / marker_file);
    const bool empty = fs::is_directory(dir) && fs::is_empty(dir);
    if (!ours && !empty) {
      fs::remove_all(staging_dir);
      throw InputError(dir,
                       0,
                       "exists and is not a simulated output (no " +
                           marker_file +
                           "): choose another --out or remove it");
    }
    fs::remove_all(dir);
  }
  fs::rename(staging_dir, dir);
}

void SimulateRun(const SimulationOptions& options, const std::string& out_dir) {
  SimulateRun(options, out_dir, nullptr);
}

void SimulateRun(const SimulationOptions& options,
                 const std::string& out_dir,
                 SimulationTruth* truth_out) {
  if (options.camera_rate_hz <= 0 || options.width < 8 || options.height < 8) {
    throw InputError(
        "simulate", 0, "camera rate and resolution must be positive");
  }
  const uint64_t seed = options.seed;
  const Scene scene = RunScene(options);
  PinholeCamera camera = Ers7Camera();
  if (options.width != camera.width || options.height != camera.height) {
    camera = camera.Scaled(options.width, options.height);
  }
  const RunConfig config = Ers7RunConfig(scene.name);
  if (options.laser_frame != "cam0" && options.laser_frame != "body") {
    throw InputError("simulate", 0, "the laser frame must be cam0 or body");
  }
  const bool body_laser = options.laser_frame == "body";
  // A body-mounted laser is the head's laser carried over to the body at
  // the head's centre pose (time 0), so its stripe lands where the head's
  // would; from there the head moves the camera alone.
  const Rigid3d body_from_centre_camera =
      config.chain.BodyFromCamera(HeadJointsAt(options.head, 0.0));
  const LaserPlaned nominal_plane =
      body_laser ? TransformPlane(body_from_centre_camera, NominalLaserPlane())
                 : NominalLaserPlane();

  SimulationTruth truth;
  {
    Rng rng(HashCombine(seed, 1));
    if (options.perturb_calibration) {
      truth.calibration = PerturbCalibration(
          camera, NominalLaserPlane(), options.perturbation, &rng);
    } else {
      truth.calibration.camera = camera;
      truth.calibration.laser_plane = NominalLaserPlane();
    }
    if (body_laser) {
      // The perturbed plane as the true head would have carried it: the
      // mount error moves the camera, not this laser.
      truth.calibration.laser_plane = TransformPlane(
          body_from_centre_camera * truth.calibration.Cam0NominalFromCam0True(),
          truth.calibration.laser_plane);
      truth.calibration.laser_frame = "body";
    }
  }
  {
    Rng rng(HashCombine(seed, 2));
    truth.motion = DrawMotionTruth(options.motion, &rng);
  }
  const int64_t frame_period = PeriodNs(options.camera_rate_hz);
  const int64_t margin_ns = 300000000;
  const int64_t duration_ns =
      options.frames > 0 ? (options.frames - 1) * frame_period + margin_ns : 0;
  const TrueMotion motion = SimulateMotion(
      scene, options.motion, truth.motion, seed, kStartNs, duration_ns);
  int frames = options.frames;
  if (frames <= 0) {
    frames = static_cast<int>(
                 std::max<int64_t>(0, motion.end_ns() - kStartNs - margin_ns) /
                 frame_period) +
             1;
  }

  const Rigid3d mount = truth.calibration.Cam0NominalFromCam0True();
  const auto state_at = [&](int64_t t_ns) {
    RobotState s;
    s.world_from_base = motion.WorldFromBase(t_ns);
    s.body =
        BodyAttitudeAt(options.gait, Seconds(t_ns), motion.WalkingAt(t_ns));
    s.joints = HeadJointsAt(options.head, Seconds(t_ns));
    return s;
  };
  const auto camera_at = [&](int64_t t_ns) {
    const RobotState s = state_at(t_ns);
    return WorldFromCamera(
        s.world_from_base, s.body, config.chain, s.joints, mount);
  };

  RenderOptions render = options.render;
  render.light_level = scene.light_level;
  const Renderer renderer(camera, scene.world, render, RunTextureSeed(seed));

  const std::string staging =
      StripTrailingSlashes(out_dir) + ".partial." + std::to_string(::getpid());
  fs::remove_all(staging);
  MakeDirectories(staging + "/cam0/data");

  RecordedRun run;
  run.config = config;
  run.camera.rate_hz = options.camera_rate_hz;
  run.camera.camera = camera;
  run.laser.frame = options.laser_frame;
  run.laser.plane = nominal_plane;
  run.laser.color = "red";
  const std::string extension = options.jpeg_quality > 0 ? ".jpg" : ".png";
  std::vector<int> encode_params;
  if (options.jpeg_quality > 0) {
    encode_params = {cv::IMWRITE_JPEG_QUALITY,
                     std::clamp(options.jpeg_quality, 1, 100)};
  } else {
    encode_params = {cv::IMWRITE_PNG_COMPRESSION, 6};
  }

  Progress progress(
      "simulate " + scene.name, static_cast<size_t>(frames), options.quiet);
  const double fx = camera.fx;
  for (int i = 0; i < frames; ++i) {
    const int64_t t = kStartNs + i * frame_period;
    const RobotState s = state_at(t);
    // Image motion during the exposure: from the camera's angular rate.
    int subframes = 1;
    if (options.motion_blur && options.exposure_seconds > 0) {
      const int64_t half = static_cast<int64_t>(options.exposure_seconds * 5e8);
      const Rigid3d before = camera_at(t - half), after = camera_at(t + half);
      const Eigen::Matrix3d relative =
          before.rotation.transpose() * after.rotation;
      const double angle =
          std::acos(std::clamp((relative.trace() - 1) / 2, -1.0, 1.0));
      const double blur_pixels = angle * fx;
      subframes = std::clamp(static_cast<int>(std::ceil(blur_pixels / 1.5)),
                             1,
                             std::max(1, options.max_subframes));
    }
    std::vector<Rigid3d> poses;
    for (int k = 0; k < subframes; ++k) {
      const double offset = subframes == 1 ? 0.0
                                           : ((k + 0.5) / subframes - 0.5) *
                                                 options.exposure_seconds;
      poses.push_back(
          camera_at(t + static_cast<int64_t>(std::llround(offset * 1e9))));
    }
    truth.subframes_total += subframes;
    LaserPlaned plane_in_camera = truth.calibration.laser_plane;
    if (body_laser) {
      // The head's pose at mid-exposure; blur sub-frames share it. The
      // renderer puts the emitter at the foot of the plane's normal from
      // the camera, so for a body laser its shadows and fan edges move
      // with the head (approximate); the stripe's geometry is exact.
      const Rigid3d camera_from_body =
          (config.chain.BodyFromCamera(s.joints) * mount).inverse();
      plane_in_camera =
          TransformPlane(camera_from_body, truth.calibration.laser_plane);
    }
    const cv::Mat image =
        renderer.Render(poses, &plane_in_camera, HashCombine(seed, 1000 + i));
    const std::string filename = std::to_string(t) + extension;
    if (!cv::imwrite(
            staging + "/cam0/data/" + filename, image, encode_params)) {
      throw std::runtime_error("cannot write image " + filename);
    }
    run.frames.push_back({t, filename});
    truth.frame_timestamps_ns.push_back(t);
    truth.world_from_camera.push_back(WorldFromCamera(
        s.world_from_base, s.body, config.chain, s.joints, mount));
    truth.world_from_base.push_back(s.world_from_base);
    truth.joints.push_back(s.joints);
    truth.body.push_back(s.body);
    progress.Update(static_cast<size_t>(i + 1));
  }
  progress.Finish();

  // Logs span the frames with a tenth of a second to spare each side.
  const int64_t log_begin = kStartNs - 100000000;
  const int64_t log_end = run.frames.back().timestamp_ns + 100000000;
  const auto sample_times = [&](double rate_hz) {
    std::vector<int64_t> times;
    const int64_t period = PeriodNs(rate_hz);
    for (int64_t t = log_begin; t <= log_end; t += period) times.push_back(t);
    return times;
  };
  Rng noise(HashCombine(seed, 4));
  {
    const std::vector<int64_t> times = sample_times(options.joint_rate_hz);
    TimeSeries& joints = run.joints;
    joints.columns = config.chain.joint_names();
    joints.timestamps_ns = times;
    joints.values.resize(static_cast<Eigen::Index>(times.size()), 3);
    truth.joints_noise_free = joints;
    const int64_t latency =
        static_cast<int64_t>(std::llround(options.joint_latency_seconds * 1e9));
    for (size_t r = 0; r < times.size(); ++r) {
      const std::vector<double> q =
          HeadJointsAt(options.head, Seconds(times[r] - latency));
      for (int c = 0; c < 3; ++c) {
        const auto row = static_cast<Eigen::Index>(r);
        truth.joints_noise_free.values(row, c) = q[c];
        joints.values(row, c) =
            q[c] + noise.Gaussian(options.joint_noise_radians);
      }
    }
  }
  {
    const std::vector<int64_t> times = sample_times(options.ground_rate_hz);
    TimeSeries ground;
    ground.columns = {"body_height", "body_pitch", "body_roll"};
    ground.timestamps_ns = times;
    ground.values.resize(static_cast<Eigen::Index>(times.size()), 3);
    truth.ground_noise_free = ground;
    const Eigen::Vector3d& bias = truth.calibration.ground_bias;
    for (size_t r = 0; r < times.size(); ++r) {
      const auto row = static_cast<Eigen::Index>(r);
      const BodyAttitude<double> a = BodyAttitudeAt(
          options.gait, Seconds(times[r]), motion.WalkingAt(times[r]));
      const Eigen::Vector3d reported =
          Eigen::Vector3d(a.height, a.pitch, a.roll) + bias;
      truth.ground_noise_free.values.row(row) = reported.transpose();
      ground.values(row, 0) =
          reported(0) + noise.Gaussian(options.ground_height_noise_meters);
      ground.values(row, 1) =
          reported(1) + noise.Gaussian(options.ground_angle_noise_radians);
      ground.values(row, 2) =
          reported(2) + noise.Gaussian(options.ground_angle_noise_radians);
    }
    run.ground = ground;
  }
  {
    TimeSeries commands;
    commands.columns = {"v", "omega"};
    for (size_t k = 0; k < motion.command_ns.size(); ++k) {
      if (motion.command_ns[k] > log_end) break;
      commands.timestamps_ns.push_back(motion.command_ns[k]);
    }
    commands.values.resize(
        static_cast<Eigen::Index>(commands.timestamps_ns.size()), 2);
    for (size_t k = 0; k < commands.timestamps_ns.size(); ++k) {
      commands.values.row(static_cast<Eigen::Index>(k)) =
          motion.commands[k].transpose();
    }
    run.commands = commands;
  }
  {
    const std::vector<int64_t> times =
        sample_times(options.groundtruth_rate_hz);
    TimeSeries gt;
    gt.columns = {"x", "y", "theta"};
    gt.timestamps_ns = times;
    gt.values.resize(static_cast<Eigen::Index>(times.size()), 3);
    for (size_t r = 0; r < times.size(); ++r) {
      gt.values.row(static_cast<Eigen::Index>(r)) =
          motion.PoseAt(times[r]).transpose();
    }
    run.groundtruth = gt;
  }
  run.walls = scene.world.WallSegments();
  WriteRecordedRun(run, staging);

  // The true calibration beside the folder, plus what the calibration
  // schema has no place for (unknown keys are ignored by readers).
  std::string text =
      FormatCalibrationFile(ToCalibrationFile(truth.calibration));
  text += "simulation:\n";
  text += "  scene: " + scene.name + "\n";
  text += "  seed: " + std::to_string(seed) + "\n";
  text += "  frames: " + std::to_string(frames) + "\n";
  text += "  speed_scale: " + Number(truth.motion.speed_scale) + "\n";
  text += "  yaw_drift_per_meter: " + Number(truth.motion.yaw_drift_per_meter) +
          "\n";
  text += "  lateral_drift_per_meter: " +
          Number(truth.motion.lateral_drift_per_meter) + "\n";
  text += "  turn_gain: " + Number(truth.motion.turn_gain) + "\n";
  text += "  joint_latency_seconds: " + Number(options.joint_latency_seconds) +
          "\n";
  text +=
      "  joint_noise_radians: " + Number(options.joint_noise_radians) + "\n";
  ReplaceFolder(staging, out_dir, "run.yaml");
  WriteFileAtomically(TruthFilePath(out_dir), text);
  if (truth_out) *truth_out = std::move(truth);
}

}  // namespace stripeslam
