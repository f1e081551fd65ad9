// stripeslam evaluate OUT: measures a smoothed result (OUT/trajectory.csv,
// OUT/map.pgm) against relation files (Kuemmerle et al. 2009) or a run's
// ground truth.
#include "apps/command_registry.h"
#include "backend/evaluation/groundtruth_metric.h"
#include "backend/evaluation/relation_metric.h"
#include "backend/output/trajectory_files.h"
#include "frontend/io/carmen_log.h"
#include "frontend/io/input_error.h"

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <memory>
#include <optional>
#include <stdexcept>

namespace stripeslam {
namespace {

struct EvaluateArgs {
  std::string out, relations, groundtruth;
  bool json = false;
};

// ipc minus logger time of a CARMEN result (report.json `clock`), if the
// log had logger timestamps; a missing or unreadable report has none.
std::optional<double> LoggerOffsetSeconds(const std::string& report_path) {
  std::ifstream in(report_path);
  if (!in) return std::nullopt;
  const nlohmann::json report = nlohmann::json::parse(in, nullptr, false);
  if (!report.is_object()) return std::nullopt;
  const auto clock = report.find("clock");
  if (clock == report.end() || !clock->is_object()) return std::nullopt;
  const auto offset = clock->find("logger_offset_seconds");
  if (offset == clock->end() || !offset->is_number()) return std::nullopt;
  return offset->get<double>();
}

int RunEvaluate(const EvaluateArgs& args) {
  namespace fs = std::filesystem;
  if (args.relations.empty() && args.groundtruth.empty()) {
    std::fprintf(stderr,
                 "evaluate: give --relations FILE or --groundtruth RUN\n");
    return kExitUsage;
  }
  const std::string trajectory_path =
      (fs::path(args.out) / "trajectory.csv").string();
  if (!fs::exists(trajectory_path)) {
    throw InputError(
        trajectory_path, 0, "missing: run `stripeslam smooth` first");
  }
  const std::vector<StampedPose> trajectory = ParseTrajectoryCsv(
      ReadMaybeCompressedFile(trajectory_path), trajectory_path);
  nlohmann::json json;
  json["trajectory"] = trajectory_path;
  json["poses"] = trajectory.size();
  std::string text;
  char line[512];

  if (!args.relations.empty()) {
    const std::vector<Relation> relations = ReadRelationFile(args.relations);
    const ClockedRelationMetric clocked = EvaluateRelationsOnEitherClock(
        trajectory,
        relations,
        LoggerOffsetSeconds((fs::path(args.out) / "report.json").string()));
    const RelationMetric& metric = clocked.metric;
    json["relations"] = metric.ToJson();
    json["relations"]["file"] = args.relations;
    json["relations"]["clock"] = clocked.clock;
    if (clocked.clock == "logger") {
      text +=
          "relation times read as logger timestamps (seconds since the log "
          "started): on the ipc clock most were outside the trajectory\n";
    }
    std::snprintf(line,
                  sizeof(line),
                  "relations %s: %d evaluated, %d missing\n"
                  "  translation %.4f +- %.4f m (max %.3f)\n"
                  "  rotation    %.3f +- %.3f deg\n",
                  args.relations.c_str(),
                  metric.count,
                  metric.missing,
                  metric.translation_mean_meters,
                  metric.translation_std_meters,
                  metric.translation_max_meters,
                  metric.rotation_mean_degrees,
                  metric.rotation_std_degrees);
    text += line;
  }
  if (!args.groundtruth.empty()) {
    const fs::path run(args.groundtruth);
    const std::vector<StampedPose> truth =
        ReadGroundTruthCsv((run / "groundtruth" / "data.csv").string());
    GroundTruthMetric metric;
    try {
      metric = EvaluateAgainstGroundTruth(trajectory, truth);
    } catch (const std::invalid_argument& error) {
      throw InputError(
          (run / "groundtruth" / "data.csv").string(), 0, error.what());
    }
    const fs::path walls_path = run / "groundtruth" / "walls.csv";
    const fs::path map_yaml = fs::path(args.out) / "map.yaml";
    if (fs::exists(walls_path) && fs::exists(map_yaml) &&
        fs::exists(fs::path(args.out) / "map.pgm")) {
      metric.map = EvaluateMap(map_yaml.string(),
                               ReadWallsCsv(walls_path.string()),
                               truth,
                               metric.truth_from_estimate);
    }
    json["groundtruth"] = metric.ToJson();
    json["groundtruth"]["run"] = args.groundtruth;
    std::snprintf(line,
                  sizeof(line),
                  "ground truth %s: %d poses\n  ATE RMSE %.4f m, RPE %.4f m/m "
                  "(%d segments), end drift %.4f m\n",
                  args.groundtruth.c_str(),
                  metric.count,
                  metric.ate_rmse_meters,
                  metric.rpe_per_meter,
                  metric.rpe_segments,
                  metric.end_drift_meters);
    text += line;
    if (metric.map) {
      std::snprintf(line,
                    sizeof(line),
                    "  map precision %.3f (%d occupied cells), recall %.3f "
                    "(%d wall samples)\n",
                    metric.map->precision,
                    metric.map->occupied_cells,
                    metric.map->recall,
                    metric.map->wall_samples);
      text += line;
    }
  }
  if (args.json) {
    std::printf("%s\n", json.dump(2).c_str());
  } else {
    std::printf("%s", text.c_str());
  }
  return kExitOk;
}

CommandRunner AddEvaluate(CLI::App* parent) {
  auto* sub = parent->add_subcommand(
      "evaluate",
      "Measure a smoothed result: the relation metric of Kuemmerle et al. "
      "(2009) against a relation file, and/or ATE, RPE, end drift and map "
      "precision/recall against a recorded run's ground truth.\n"
      "Example: stripeslam evaluate out/intel --relations intel.relations");
  auto args = std::make_shared<EvaluateArgs>();
  sub->add_option("OUT", args->out, "Folder written by `smooth`")->required();
  sub->add_option("--relations",
                  args->relations,
                  "Relation file: t1 t2 x y z roll pitch yaw per line");
  sub->add_option("--groundtruth",
                  args->groundtruth,
                  "Recorded-run folder with groundtruth/data.csv (walls.csv)");
  sub->add_flag("--json", args->json, "Print JSON");
  return [args]() { return RunEvaluate(*args); };
}

const CommandRegistration kRegistration("evaluate", AddEvaluate);

}  // namespace
}  // namespace stripeslam
