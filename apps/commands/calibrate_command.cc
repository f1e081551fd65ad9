// stripeslam calibrate camera|laser|table|motion: measure the calibration
// files that `frontend` and `smooth` read (docs/calibration.md).
#include "apps/command_registry.h"
#include "calibration/board_target.h"
#include "calibration/camera_calibration.h"
#include "calibration/disparity_table.h"
#include "calibration/disparity_table_fit.h"
#include "calibration/image_folder.h"
#include "calibration/laser_calibration.h"
#include "calibration/motion_calibration.h"
#include "calibration/sensor_yaml.h"
#include "calibration/table_capture.h"
#include "frontend/io/atomic_file.h"
#include "frontend/io/calibration_file.h"
#include "frontend/io/input_error.h"
#include "frontend/io/recorded_run.h"

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <memory>
#include <string>
#include <vector>

namespace stripeslam {
namespace {

void WriteOutput(const std::string& path, const std::string& text) {
  const std::filesystem::path parent =
      std::filesystem::path(path).parent_path();
  if (!parent.empty()) MakeDirectories(parent.string());
  WriteFileAtomically(path, text);
}

void Say(const std::string& text) {
  if (!Globals().quiet) std::printf("%s", text.c_str());
}

// Writes a calibration file, then prints the report and where it went.
int Finish(const std::string& out,
           const std::string& text,
           const std::string& report) {
  WriteOutput(out, text);
  Say(report);
  Say("wrote " + out + "\n");
  return kExitOk;
}

// An option that shows its default in --help.
template <typename T>
CLI::Option* Option(CLI::App* cmd,
                    const std::string& name,
                    T* value,
                    const std::string& help) {
  return cmd->add_option(name, *value, help)->capture_default_str();
}

// A required option (no default to show).
template <typename T>
CLI::Option* Required(CLI::App* cmd,
                      const std::string& name,
                      T* value,
                      const std::string& help) {
  return cmd->add_option(name, *value, help)->required();
}

struct BoardArgs {
  std::string images;
  std::string board = "9x6";
  double square = 0.025;
  std::string pattern = "chessboard";
};

void AddBoardOptions(CLI::App* cmd, BoardArgs* args) {
  Required(cmd, "--images", &args->images, "Folder of board images");
  Option(cmd, "--board", &args->board, "Inner corners, COLSxROWS");
  Option(cmd, "--square", &args->square, "Square size [m]");
  Option(cmd,
         "--pattern",
         &args->pattern,
         "chessboard, circles or acircles (asymmetric circles)");
}

BoardTarget Board(const BoardArgs& args) {
  return ParseBoardTarget(args.board, args.square, args.pattern);
}

struct CameraArgs {
  BoardArgs board;
  std::string out = "cam0.yaml";
  bool fit_k3 = false;
  double rate_hz = 15;
  std::string laser_color;
};

struct LaserArgs {
  BoardArgs board;
  std::string camera;
  std::string color = "red";
  std::string out = "laser0.yaml";
};

struct MotionArgs {
  std::string csv;
  std::string out = "motion.yaml";
  double commanded_speed = 0.1;
  double seconds_per_metre = 7.82;
  std::vector<int> straight_sets;
};

struct TableArgs {
  std::string csv;
  std::string run;
  std::string out = "table.yaml";
};

int RunCamera(const CameraArgs& args) {
  CameraCalibrationOptions options;
  options.board = Board(args.board);
  options.fit_k3 = args.fit_k3;
  if (!args.laser_color.empty()) {
    options.laser_color = ParseLaserColor(args.laser_color);
  }
  const CameraCalibration calibration = CalibrateCameraFromImages(
      ListImages(args.board.images), options, args.board.images);
  char comment[256];
  std::snprintf(
      comment,
      sizeof(comment),
      "Calibrated by `stripeslam calibrate camera` from %s:\n"
      "reprojection RMS %.3f px over %d views.",
      args.board.images.c_str(),
      calibration.rms_px,
      static_cast<int>(calibration.views.size()) - calibration.rejected_views);
  return Finish(
      args.out,
      FormatCameraSensorYaml(calibration.camera, args.rate_hz, comment),
      FormatCameraReport(calibration));
}

// --camera: a cam0/sensor.yaml (what `calibrate camera` writes), or a
// stripe-calibration/1 file with a camera: section (a simulated capture's
// DIR.truth.yaml, or what `smooth` refined).
PinholeCamera ReadCameraForLaser(const std::string& path) {
  std::ifstream in(path);
  std::string line;
  bool calibration_file = false;
  while (in && std::getline(in, line)) {
    if (line.rfind("format:", 0) == 0) {
      calibration_file = line.find("stripe-calibration/") != std::string::npos;
      break;
    }
  }
  if (!calibration_file) return ReadCameraSensor(path).camera;
  const CalibrationFile file = ReadCalibrationFile(path);
  if (!file.values.camera) {
    throw InputError(path,
                     0,
                     "has no camera: section; give --camera the "
                     "cam0/sensor.yaml that `calibrate camera` wrote");
  }
  return *file.values.camera;
}

int RunLaser(const LaserArgs& args) {
  LaserCalibrationOptions options;
  options.board = Board(args.board);
  options.color = ParseLaserColor(args.color);
  const PinholeCamera camera = ReadCameraForLaser(args.camera);
  const LaserCalibration calibration = CalibrateLaserFromImages(
      ListImages(args.board.images), camera, options, args.board.images);
  char comment[320];
  std::snprintf(comment,
                sizeof(comment),
                "Calibrated by `stripeslam calibrate laser` from %s\n"
                "with the camera %s: stripe %.3f px RMS, plane %.3f mm RMS.",
                args.board.images.c_str(),
                args.camera.c_str(),
                calibration.stripe_rms_px,
                calibration.plane_rms_mm);
  return Finish(args.out,
                FormatLaserSensorYaml(calibration.plane,
                                      "cam0",
                                      options.color.name,
                                      calibration.std,
                                      calibration.plane_rms_mm,
                                      comment),
                FormatLaserReport(calibration));
}

int RunMotion(const MotionArgs& args) {
  const std::vector<MotionTrial> trials = ReadMotionTrials(args.csv);
  MotionFitOptions options;
  options.commanded_speed_m_s = args.commanded_speed;
  options.seconds_per_metre = args.seconds_per_metre;
  options.straight_sets = args.straight_sets;
  const MotionFit fit = FitMotionModel(trials, options, args.csv);
  return Finish(
      args.out, FormatMotionYaml(fit, args.csv), FormatMotionReport(fit));
}

int RunTable(const TableArgs& args) {
  if (args.csv.empty() == args.run.empty()) {
    std::fprintf(stderr,
                 "stripeslam: error: calibrate table needs exactly one of "
                 "--csv FILE or --run DIR\n");
    return kExitUsage;
  }
  if (!args.csv.empty()) {
    const auto data = ReadDisparityCsv(args.csv);
    const DisparityFit fit = FitDisparityCurve(data, args.csv);
    return Finish(args.out,
                  FormatDisparityTable(fit.curve, args.csv),
                  FormatDisparityReport(fit));
  }
  const TableCapture capture = ReadTableCapture(args.run);
  const DisparityFit fit =
      FitDisparityCurve(capture.observations, capture.distances_path);
  return Finish(args.out,
                FormatDisparityTable(fit.curve, args.run),
                FormatTableCaptureReport(capture) + FormatDisparityReport(fit));
}

CommandRunner AddCalibrate(CLI::App* parent) {
  auto* sub = parent->add_subcommand(
      "calibrate",
      "Measure calibration files: camera intrinsics, the laser plane, the "
      "disparity curve, the walk motion model (docs/calibration.md).");
  sub->require_subcommand(1);

  auto camera = std::make_shared<CameraArgs>();
  auto* camera_cmd = sub->add_subcommand(
      "camera",
      "Camera intrinsics (pinhole, radtan) from board images.\n"
      "Example: stripeslam calibrate camera --images captures/cam --board 9x6 "
      "--square 0.025 --out cam0.yaml");
  AddBoardOptions(camera_cmd, &camera->board);
  Option(camera_cmd, "--out", &camera->out, "Output cam0/sensor.yaml");
  camera_cmd->add_flag("--k3", camera->fit_k3, "Also fit the k3 radial term");
  Option(camera_cmd, "--rate-hz", &camera->rate_hz, "Frame rate to write [Hz]");
  camera_cmd->add_option("--laser-color",
                         camera->laser_color,
                         "Photos with the laser on: its colour (red, green, "
                         "blue or a hue); corners under the stripe are left "
                         "out");

  auto laser = std::make_shared<LaserArgs>();
  auto* laser_cmd = sub->add_subcommand(
      "laser",
      "The laser plane in cam0 from board images crossed by the stripe.\n"
      "Example: stripeslam calibrate laser --images captures/laser --board "
      "9x6 --square 0.025 --camera cam0.yaml --color green --out laser0.yaml");
  AddBoardOptions(laser_cmd, &laser->board);
  Required(
      laser_cmd, "--camera", &laser->camera, "cam0/sensor.yaml of the camera");
  Option(laser_cmd,
         "--color",
         &laser->color,
         "Laser colour: red, green, blue or a hue in degrees");
  Option(laser_cmd, "--out", &laser->out, "Output laser0/sensor.yaml");

  auto motion = std::make_shared<MotionArgs>();
  auto* motion_cmd = sub->add_subcommand(
      "motion",
      "Fit the walk motion model to trial end points.\n"
      "Example: stripeslam calibrate motion --csv "
      "../shared/data/thesis/motion_trials_summary.csv --out motion.yaml");
  Required(motion_cmd, "--csv", &motion->csv, "Trials CSV");
  Option(motion_cmd, "--out", &motion->out, "Output motion.yaml");
  Option(motion_cmd,
         "--commanded-speed",
         &motion->commanded_speed,
         "Commanded walk speed of the trials [m/s]");
  Option(motion_cmd,
         "--seconds-per-metre",
         &motion->seconds_per_metre,
         "Measured walk time per metre at that command [s]");
  motion_cmd->add_option("--straight-sets",
                         motion->straight_sets,
                         "Trial sets walked straight (default: the first set "
                         "of each series)");

  auto table = std::make_shared<TableArgs>();
  auto* table_cmd = sub->add_subcommand(
      "table",
      "Fit the stripe disparity curve to distance/pixel trials, or to a "
      "capture of the robot at known distances from a wall.\n"
      "Example: stripeslam calibrate table --csv "
      "../shared/data/thesis/stripe_disparity_table.csv --out table.yaml\n"
      "         stripeslam calibrate table --run captures/table --out "
      "table.yaml");
  auto* csv_option =
      table_cmd->add_option("--csv", table->csv, "Disparity trials CSV");
  table_cmd
      ->add_option("--run",
                   table->run,
                   "Recorded-run folder with distances.csv "
                   "(docs/calibration.md)")
      ->excludes(csv_option);
  Option(table_cmd, "--out", &table->out, "Output table.yaml");

  return [=]() {
    if (camera_cmd->parsed()) return RunCamera(*camera);
    if (laser_cmd->parsed()) return RunLaser(*laser);
    if (motion_cmd->parsed()) return RunMotion(*motion);
    if (table_cmd->parsed()) return RunTable(*table);
    return static_cast<int>(kExitUsage);
  };
}

const CommandRegistration kRegistration("calibrate", AddCalibrate);

}  // namespace
}  // namespace stripeslam
