// stripeslam frontend RUN --out DIR: the stripe of every frame as a scan
// (DIR/scans.csv), with optional overlay images; a look at the front end
// alone, before any smoothing.
#include "apps/command_registry.h"
#include "frontend/io/atomic_file.h"
#include "frontend/io/calibration_file.h"
#include "frontend/io/input_error.h"
#include "frontend/io/recorded_run.h"
#include "frontend/range/horizon.h"
#include "frontend/range/range_model.h"
#include "frontend/range/stripe_geometry.h"
#include "frontend/stripe/stripe_detector.h"
#include "frontend/stripe/stripe_scan.h"
#include "frontend/util/progress.h"

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <cinttypes>
#include <cstdio>
#include <memory>
#include <optional>
#include <string>

namespace stripeslam {
namespace {

struct FrontendArgs {
  std::string run;
  std::string out;
  int from = 0;
  int to = -1;
  bool overlays = false;
  std::string calibration;
  std::string range_model = "triangulation";
  std::string table;
};

void DrawOverlay(const cv::Mat& image,
                 const StripeDetections& detections,
                 const Horizon& horizon,
                 const std::string& path) {
  cv::Mat canvas = image.clone();
  for (size_t i = 1; i < horizon.polyline.size(); ++i) {
    const auto& a = horizon.polyline[i - 1];
    const auto& b = horizon.polyline[i];
    cv::line(canvas,
             cv::Point2d(a.x(), a.y()),
             cv::Point2d(b.x(), b.y()),
             cv::Scalar(255, 255, 0),
             1,
             cv::LINE_AA);
  }
  for (const RejectedCandidate& r : detections.rejected) {
    const int v = static_cast<int>(r.v + 0.5);
    if (v < 0 || v >= canvas.rows) continue;
    canvas.at<cv::Vec3b>(v, r.column) = r.reason == RejectedCandidate::kWidth
                                            ? cv::Vec3b(255, 0, 255)
                                            : cv::Vec3b(0, 255, 255);
  }
  for (const StripeDetection& d : detections.detections) {
    const int v = static_cast<int>(d.v + 0.5);
    if (v < 0 || v >= canvas.rows) continue;
    canvas.at<cv::Vec3b>(v, d.column) = cv::Vec3b(0, 255, 0);
  }
  std::vector<uchar> png;
  cv::imencode(".png", canvas, png);
  WriteFileAtomically(path, std::string(png.begin(), png.end()));
}

int RunFrontend(const FrontendArgs& args) {
  const RecordedRun run = ReadRecordedRun(args.run);
  std::optional<CalibrationFile> calibration;
  if (!args.calibration.empty()) {
    calibration = ReadCalibrationFile(args.calibration);
  }
  std::unique_ptr<RangeModel> model;
  try {
    model = MakeRangeModel(args.range_model,
                           run,
                           calibration ? &calibration->values : nullptr,
                           RangeModelOptions(),
                           args.table);
  } catch (const std::invalid_argument& e) {
    std::fprintf(stderr, "stripeslam frontend: %s\n", e.what());
    return kExitUsage;
  }
  StripeDetectorOptions detector_options;
  try {
    detector_options.color = LaserColor::Parse(run.laser.color);
  } catch (const std::invalid_argument& e) {
    throw InputError(run.path + "/laser0/sensor.yaml", 0, e.what());
  }
  const StripeDetector detector(detector_options);

  const int num_frames = static_cast<int>(run.frames.size());
  const int from = std::max(0, args.from);
  const int to =
      args.to < 0 ? num_frames - 1 : std::min(args.to, num_frames - 1);
  MakeDirectories(args.out);
  if (args.overlays) MakeDirectories(args.out + "/overlays");

  std::string csv =
      "#timestamp [ns],column,u [px],v [px],x_base [m],y_base [m],quality\n";
  int processed = 0, bad = 0, points = 0, floor_hits = 0;
  Progress progress("frontend",
                    static_cast<size_t>(std::max(0, to - from + 1)));
  const std::vector<double> zero(6, 0.0);
  for (int frame = from; frame <= to; ++frame) {
    progress.Update(static_cast<size_t>(frame - from));
    std::string why;
    const std::optional<cv::Mat> image = LoadFrameImage(run, frame, &why);
    if (!image) {
      ++bad;
      std::fprintf(stderr,
                   "bad frame %d (%s): %s\n",
                   frame,
                   run.frames[frame].filename.c_str(),
                   why.c_str());
      continue;
    }
    StripeDetections detections;
    const StripeScan scan =
        MakeStripeScan(run, frame, *image, detector, *model, &detections);
    ++processed;
    char line[256];
    for (const StripeScan::Point& p : scan.points) {
      std::snprintf(line,
                    sizeof(line),
                    "%" PRId64 ",%d,%.3f,%.4f,%.5f,%.5f,%.3f\n",
                    scan.timestamp_ns,
                    p.column,
                    p.u,
                    p.v,
                    p.xy_in_base.x(),
                    p.xy_in_base.y(),
                    p.quality);
      csv += line;
      ++points;
      floor_hits += p.floor_hit;
    }
    if (args.overlays) {
      const Rigid3d base_from_cam = BaseFromCamera<double>(run.config.chain,
                                                           scan.joints.data(),
                                                           scan.ground,
                                                           zero.data(),
                                                           zero.data());
      const Horizon horizon = ComputeHorizon(
          model->camera().Scaled(image->cols, image->rows), base_from_cam);
      char name[64];
      std::snprintf(name, sizeof(name), "/overlays/%06d.png", frame);
      DrawOverlay(*image, detections, horizon, args.out + name);
    }
  }
  progress.Finish();
  WriteFileAtomically(args.out + "/scans.csv", csv);
  std::printf("frames %d processed, %d bad; %d points (%d floor hits) -> %s\n",
              processed,
              bad,
              points,
              floor_hits,
              (args.out + "/scans.csv").c_str());
  return kExitOk;
}

CommandRunner AddFrontend(CLI::App* parent) {
  auto* sub = parent->add_subcommand(
      "frontend",
      "Detect the laser stripe in every frame of a run and write the scans "
      "(DIR/scans.csv: one row per detected column, the point in base).\n"
      "Example: stripeslam frontend data/runs/sample --out /tmp/fe "
      "--overlays");
  auto args = std::make_shared<FrontendArgs>();
  sub->add_option("RUN", args->run, "Recorded-run folder")->required();
  sub->add_option("--out", args->out, "Output folder")->required();
  sub->add_option("--from", args->from, "First frame index (default 0)");
  sub->add_option("--to", args->to, "Last frame index (default: the last)");
  sub->add_flag("--overlays",
                args->overlays,
                "Also write DIR/overlays/NNNNNN.png: stripe (green), "
                "horizon (cyan), rejected candidates (magenta: width, "
                "yellow: weak/continuity)");
  sub->add_option("--calibration",
                  args->calibration,
                  "A stripe-calibration/1 file (calibration.yaml, "
                  "RUN.truth.yaml) instead of the nominal calibration");
  sub->add_option("--range-model",
                  args->range_model,
                  "triangulation (default) or disparity")
      ->check(CLI::IsMember({"triangulation", "disparity"}));
  sub->add_option("--table",
                  args->table,
                  "table.yaml of `calibrate table` for --range-model "
                  "disparity (default: the thesis's table)");
  return [args]() { return RunFrontend(*args); };
}

const CommandRegistration kRegistration("frontend", AddFrontend);

}  // namespace
}  // namespace stripeslam
