// stripeslam simulate: renders a recorded run (or a calibration capture)
// with ground truth from a built-in or YAML scene.
#include "apps/command_registry.h"
#include "frontend/io/input_error.h"
#include "simulation/board_capture.h"
#include "simulation/simulate_run.h"

#include <cstdio>
#include <memory>
#include <string>

namespace stripeslam {
namespace {

// Parses "AxB" into two positive integers; throws InputError otherwise.
void ParsePair(const std::string& flag,
               const std::string& text,
               int* first,
               int* second) {
  const size_t x = text.find('x');
  int a = 0, b = 0;
  try {
    if (x == std::string::npos) throw std::invalid_argument("no x");
    size_t used = 0;
    a = std::stoi(text.substr(0, x), &used);
    if (used != x) throw std::invalid_argument("junk");
    b = std::stoi(text.substr(x + 1), &used);
    if (used != text.size() - x - 1) throw std::invalid_argument("junk");
  } catch (const std::exception&) {
    throw InputError(
        flag, 0, "expected AxB (e.g. 208x160), got '" + text + "'");
  }
  if (a <= 0 || b <= 0) {
    throw InputError(flag, 0, "both numbers must be positive: '" + text + "'");
  }
  *first = a;
  *second = b;
}

struct SimulateArgs {
  std::string scene = "loop";
  uint64_t seed = 1;
  std::string out;
  int frames = 0;
  std::string resolution = "208x160";
  int jpeg = 0;
  bool distractors = false;
  double rate_hz = 15;
  bool no_blur = false;
  std::string laser_frame = "cam0";
  std::string capture;
  std::string board = "9x6";
  double square = 0.025;
  int views = 20;
};

CommandRunner AddSimulate(CLI::App* parent) {
  auto* sub = parent->add_subcommand(
      "simulate",
      "Render a recorded run with ground truth (DIR/groundtruth/ and the "
      "true calibration in DIR.truth.yaml), or a chessboard calibration "
      "capture.\n"
      "Examples: stripeslam simulate --scene loop --seed 7 --out /tmp/loop\n"
      "          stripeslam simulate --capture laser-board --seed 3 --out "
      "/tmp/board");
  auto args = std::make_shared<SimulateArgs>();
  sub->add_option("--scene",
                  args->scene,
                  "hallway, curve, loop, rooms, or a floor-plan .yaml "
                  "(docs/simulation.md)")
      ->default_val("loop");
  sub->add_option("--seed", args->seed, "Seed of every random choice")
      ->default_val(1);
  sub->add_option("--out", args->out, "Output folder")->required();
  sub->add_option("--frames",
                  args->frames,
                  "Number of frames (default: until the route is done)")
      ->check(CLI::NonNegativeNumber);
  sub->add_option("--resolution", args->resolution, "Image size WxH")
      ->default_val("208x160");
  sub->add_option("--jpeg",
                  args->jpeg,
                  "Write JPEG images at this quality (1-100) instead of PNG")
      ->check(CLI::Range(1, 100));
  sub->add_flag("--distractors", args->distractors, "Add red posters to walls");
  sub->add_option("--rate", args->rate_hz, "Camera rate in Hz")
      ->default_val(15)
      ->check(CLI::PositiveNumber);
  sub->add_flag("--no-blur", args->no_blur, "Render without motion blur");
  sub->add_option("--laser-frame",
                  args->laser_frame,
                  "Where the laser is mounted: cam0 (on the head) or body")
      ->default_val("cam0")
      ->check(CLI::IsMember({"cam0", "body"}));
  sub->add_option("--capture",
                  args->capture,
                  "Render a calibration capture instead of a run")
      ->check(CLI::IsMember({"camera-board", "laser-board"}));
  sub->add_option("--board", args->board, "Chessboard inner corners COLSxROWS")
      ->default_val("9x6");
  sub->add_option("--square", args->square, "Chessboard square size, metres")
      ->default_val(0.025)
      ->check(CLI::PositiveNumber);
  sub->add_option("--views", args->views, "Board poses in a capture")
      ->default_val(20)
      ->check(CLI::Range(1, 1000));
  return [args]() {
    int width = 0, height = 0;
    ParsePair("--resolution", args->resolution, &width, &height);
    if (!args->capture.empty()) {
      BoardCaptureOptions options;
      options.kind = args->capture == "laser-board"
                         ? BoardCaptureOptions::Kind::kLaserBoard
                         : BoardCaptureOptions::Kind::kCameraBoard;
      options.seed = args->seed;
      ParsePair(
          "--board", args->board, &options.inner_cols, &options.inner_rows);
      options.square_meters = args->square;
      options.views = args->views;
      options.width = width;
      options.height = height;
      options.jpeg_quality = args->jpeg;
      options.quiet = Globals().quiet;
      SimulateBoardCapture(options, args->out);
    } else {
      SimulationOptions options;
      options.scene = args->scene;
      options.seed = args->seed;
      options.frames = args->frames;
      options.width = width;
      options.height = height;
      options.camera_rate_hz = args->rate_hz;
      options.jpeg_quality = args->jpeg;
      options.distractors = args->distractors;
      options.motion_blur = !args->no_blur;
      options.laser_frame = args->laser_frame;
      options.quiet = Globals().quiet;
      SimulateRun(options, args->out);
    }
    if (!Globals().quiet) {
      std::fprintf(stderr,
                   "simulate: wrote %s and %s\n",
                   args->out.c_str(),
                   TruthFilePath(args->out).c_str());
    }
    return kExitOk;
  };
}

const CommandRegistration kRegistration("simulate", AddSimulate);

}  // namespace
}  // namespace stripeslam
