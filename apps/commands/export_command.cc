// stripeslam export OUT: re-renders the output files of a finished
// `stripeslam smooth --out OUT` from OUT/result/, without solving again
// (another resolution, only some formats, or the PLY point cloud).
#include "apps/command_registry.h"
#include "backend/output/output_options_yaml.h"
#include "backend/output/output_writer.h"
#include "backend/output/saved_result.h"
#include "frontend/io/input_error.h"

#include <yaml-cpp/yaml.h>

#include <cstdio>
#include <filesystem>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>

namespace stripeslam {
namespace {

struct ExportArgs {
  std::string out;
  // Unset: as `smooth` rendered them (OUT/result/manifest.json).
  std::optional<double> resolution_meters;
  std::optional<double> max_range_meters;
  std::string format = "all";
};

// The global --config FILE's output: section (grid model, PNG size), or
// the defaults.
OutputOptions ConfigOutputOptions() {
  const std::string& config = Globals().config_file;
  if (config.empty()) return OutputOptions();
  YAML::Node node;
  try {
    node = YAML::LoadFile(config);
  } catch (const YAML::Exception& error) {
    throw InputError(config,
                     error.mark.is_null() ? 0 : error.mark.line + 1,
                     std::string("cannot read the YAML: ") + error.msg);
  }
  return LoadOutputOptions(node.IsMap() ? node["output"] : YAML::Node(),
                           config);
}

int RunExport(const ExportArgs& args) {
  const nlohmann::json render =
      ReadSavedManifest(args.out).value("render", nlohmann::json::object());
  // The map is drawn as `smooth` drew it (manifest), unless told otherwise.
  OutputOptions options = ConfigOutputOptions();
  options.resolution_meters = args.resolution_meters.value_or(
      render.value("resolution_meters", options.resolution_meters));
  options.max_range_meters = args.max_range_meters.value_or(
      render.value("max_range_meters", options.max_range_meters));
  options.formats = args.format;
  options.write_saved_state = false;  // OUT/result/ is the source here
  options.new_result = false;         // the other formats stay current
  try {
    options.Check();
  } catch (const std::invalid_argument& error) {
    std::fprintf(stderr, "stripeslam export: %s\n", error.what());
    return kExitUsage;
  }
  const SmoothingResult result = ReadSavedResult(args.out);
  OutputSummary summary;
  WriteSmoothingOutputs(result, args.out, options, &summary);
  if (!Globals().quiet) {
    for (const std::string& file : summary.files) {
      std::printf("wrote %s\n", file.c_str());
    }
    if (summary.map_width_cells > 0) {
      std::printf("map: %d x %d cells at %g m, built in %.3f s\n",
                  summary.map_width_cells,
                  summary.map_height_cells,
                  options.resolution_meters,
                  summary.map_seconds);
    }
  }
  return kExitOk;
}

CommandRunner AddExport(CLI::App* parent) {
  auto* sub = parent->add_subcommand(
      "export",
      "Re-render the outputs of a smoothed run from OUT/result/ without "
      "solving: map.pgm/map.yaml (pgm), map.png (png), trajectory.tum (tum), "
      "trajectory.csv (csv), graph.g2o (g2o), points.ply (ply), "
      "calibration.yaml, report.json.\n"
      "Example: stripeslam export out/intel --resolution 0.02 --format "
      "pgm,png");
  auto args = std::make_shared<ExportArgs>();
  sub->add_option("OUT", args->out, "The --out folder of `stripeslam smooth`")
      ->required();
  sub->add_option("--resolution",
                  args->resolution_meters,
                  "Map cell size [m], 0.01 to 1 (default: as smoothed)");
  sub->add_option("--max-range",
                  args->max_range_meters,
                  "Hits farther than this [m] are free space only (default: "
                  "as smoothed)");
  sub->add_option("--format",
                  args->format,
                  "pgm|png|csv|tum|g2o|ply|calibration|report|all, or a "
                  "comma-separated list")
      ->capture_default_str();
  return [args]() { return RunExport(*args); };
}

const CommandRegistration kRegistration("export", AddExport);

}  // namespace
}  // namespace stripeslam
