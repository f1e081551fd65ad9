// stripeslam smooth INPUT --out OUT: smooths a CARMEN laser log or a
// recorded-run folder and writes every output file of the output contract
// (and report.html) into OUT.
#include "apps/command_registry.h"
#include "backend/laser_slam/carmen_pipeline.h"
#include "backend/laser_slam/laser_slam_options.h"
#include "backend/output/output_options_yaml.h"
#include "backend/output/output_writer.h"
#include "backend/report/html_report.h"
#include "backend/stripe_slam/stripe_smoother.h"
#include "frontend/io/carmen_log.h"
#include "frontend/io/input_error.h"

#include <yaml-cpp/yaml.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <optional>

namespace stripeslam {
namespace {

struct SmoothArgs {
  std::string input, output, config;
  std::optional<double> resolution_meters;  // unset: output.resolution_meters
  std::string calibration_mode, range_model, calibration_file, motion_file;
};

YAML::Node LoadConfigNode(const std::string& config_file) {
  if (config_file.empty()) return YAML::Node();
  try {
    return YAML::LoadFile(config_file);
  } catch (const YAML::Exception& error) {
    throw InputError(config_file,
                     error.mark.line + 1,
                     std::string("cannot read the YAML: ") + error.msg);
  }
}

// A recorded run: the joint stripe smoother.
int SmoothRun(const SmoothArgs& args, const std::string& config) {
  const YAML::Node node = LoadConfigNode(config);
  StripeSmoothingOptions options = LoadStripeSmoothingOptions(
      node ? node["stripe_slam"] : YAML::Node(), config);
  if (!args.calibration_mode.empty())
    options.calibration = args.calibration_mode;
  if (!args.range_model.empty()) options.range_model = args.range_model;
  if (!args.calibration_file.empty())
    options.calibration_file = args.calibration_file;
  if (!args.motion_file.empty()) options.motion_file = args.motion_file;
  options.threads = std::max(1, Globals().threads);
  // Checked before the solve, so a bad output: section fails fast.
  OutputOptions output_options =
      LoadOutputOptions(node ? node["output"] : YAML::Node(), config);
  if (args.resolution_meters) {
    output_options.resolution_meters = *args.resolution_meters;
  }
  SmoothingResult result = SmoothRecordedRun(args.input, options);
  result.report["config"] = config;
  OutputSummary summary;
  WriteSmoothingOutputs(result, args.output, output_options, &summary);
  WriteHtmlReport(result, args.output);
  if (!Globals().quiet) {
    const auto& counts = result.report["counts"];
    std::printf("%s: %zu frames (%d bad), %zu keyframes, %zu loop closures\n",
                args.input.c_str(),
                result.trajectory.size(),
                counts["bad_frames"].get<int>(),
                counts["keyframes"].get<size_t>(),
                result.report["constraints"]["loop_closure"].get<size_t>());
    std::printf("wrote %zu files and report.html into %s\n",
                summary.files.size(),
                args.output.c_str());
  }
  return kExitOk;
}

LaserSlamOptions LoadOptions(const std::string& config_file) {
  if (config_file.empty()) return LaserSlamOptions{};
  YAML::Node node;
  try {
    node = YAML::LoadFile(config_file);
  } catch (const YAML::Exception& error) {
    throw InputError(config_file,
                     error.mark.line + 1,
                     std::string("cannot read the YAML: ") + error.msg);
  }
  return LoadLaserSlamOptions(node, config_file);
}

int RunSmooth(const SmoothArgs& args) {
  namespace fs = std::filesystem;
  if (!fs::exists(args.input)) {
    throw InputError(args.input, 0, "no such file or folder");
  }
  std::error_code error;
  if (fs::equivalent(args.input, args.output, error) ||
      (fs::is_directory(args.input) &&
       fs::weakly_canonical(args.output)
               .string()
               .rfind(fs::weakly_canonical(args.input).string() + "/", 0) ==
           0)) {
    std::fprintf(stderr, "smooth: --out must not be INPUT or inside it\n");
    return kExitUsage;
  }
  const std::string config =
      args.config.empty() ? Globals().config_file : args.config;
  if (fs::is_directory(args.input)) return SmoothRun(args, config);
  LaserSlamOptions options = LoadOptions(config);
  options.quiet = options.quiet || Globals().quiet;
  options.num_threads = std::max(1, Globals().threads);
  // The config's output: section (checked before the solve); the laser's
  // usable range unless it sets max_range_meters; --resolution over both.
  const YAML::Node node = LoadConfigNode(config);
  const YAML::Node output = node ? node["output"] : YAML::Node();
  OutputOptions output_options = LoadOutputOptions(output, config);
  if (!(output && output.IsMap() && output["max_range_meters"])) {
    output_options.max_range_meters = options.max_usable_range_meters;
  }
  if (args.resolution_meters) {
    output_options.resolution_meters = *args.resolution_meters;
  }

  const auto start = std::chrono::steady_clock::now();
  const CarmenLog log = ReadCarmenLog(args.input);
  const double read_seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start)
          .count();
  if (log.scans.empty()) {
    throw InputError(
        args.input, 0, "no laser messages (FLASER, RLASER, ROBOTLASER1)");
  }
  SmoothingResult result = SmoothCarmenLog(log, options);
  result.report["timings"]["read_seconds"] = read_seconds;
  result.report["config"] = config;

  OutputSummary summary;
  WriteSmoothingOutputs(result, args.output, output_options, &summary);
  WriteHtmlReport(result, args.output);
  if (!Globals().quiet) {
    const auto& constraints = result.report["constraints"];
    std::printf("%s: %zu scans, %d keyframes, %d loop closures (%d rejected)\n",
                args.input.c_str(),
                result.trajectory.size(),
                result.report["keyframes"].get<int>(),
                constraints["loop_closure"].get<int>(),
                constraints["rejected_loop_closure"].get<int>());
    std::printf(
        "wrote %zu files into %s\n", summary.files.size(), args.output.c_str());
  }
  return kExitOk;
}

CommandRunner AddSmooth(CLI::App* parent) {
  auto* sub = parent->add_subcommand(
      "smooth",
      "Smooth a CARMEN laser log (FLASER/RLASER/ROBOTLASER1 + ODOM; plain, "
      ".gz or .bz2) or a recorded-run folder, and write trajectory, map, "
      "graph and report into OUT.\n"
      "Example: stripeslam smooth ../shared/data/radish-slamevaluation/"
      "intel.clf.bz2 --out out/intel");
  auto args = std::make_shared<SmoothArgs>();
  sub->add_option("INPUT", args->input, "CARMEN log or run folder")->required();
  sub->add_option("--out", args->output, "Output folder")->required();
  sub->add_option("--config",
                  args->config,
                  "YAML options (laser_slam: keys of docs/laser_slam.md)");
  sub->add_option("--resolution",
                  args->resolution_meters,
                  "Occupancy grid cell size [m] (default: the config's "
                  "output.resolution_meters, 0.05)")
      ->check(CLI::Range(0.01, 1.0));
  sub->add_option("--calibration",
                  args->calibration_mode,
                  "Recorded runs: refine (default) or fixed laser plane, "
                  "camera mount and ground bias")
      ->check(CLI::IsMember({"refine", "fixed"}));
  sub->add_option("--range-model",
                  args->range_model,
                  "Recorded runs: triangulation (default) or disparity")
      ->check(CLI::IsMember({"triangulation", "disparity"}));
  sub->add_option("--calibration-file",
                  args->calibration_file,
                  "Recorded runs: stripe-calibration/1 prior (e.g. from "
                  "calibrate laser)");
  sub->add_option("--motion",
                  args->motion_file,
                  "Recorded runs: motion.yaml from calibrate motion");
  return [args]() { return RunSmooth(*args); };
}

const CommandRegistration kRegistration("smooth", AddSmooth);

}  // namespace
}  // namespace stripeslam
