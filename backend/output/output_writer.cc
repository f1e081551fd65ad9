#include "backend/output/output_writer.h"

#include "backend/output/map_files.h"
#include "backend/output/point_cloud_file.h"
#include "backend/output/saved_result.h"
#include "backend/output/trajectory_files.h"
#include "frontend/io/atomic_file.h"
#include "frontend/io/pose_graph_file.h"

#include <chrono>
#include <filesystem>
#include <optional>
#include <set>
#include <sstream>
#include <stdexcept>
#include <utility>
#include <vector>

namespace stripeslam {
namespace {

const std::set<std::string>& KnownFormats() {
  static const std::set<std::string> formats = {
      "pgm", "png", "csv", "tum", "g2o", "ply", "calibration", "report"};
  return formats;
}

// The requested formats; "all" expands to every one.
std::set<std::string> ParseFormats(const std::string& list) {
  std::set<std::string> formats;
  std::stringstream in(list);
  std::string item;
  while (std::getline(in, item, ',')) {
    const size_t first = item.find_first_not_of(" \t");
    const size_t last = item.find_last_not_of(" \t");
    if (first == std::string::npos) continue;
    item = item.substr(first, last - first + 1);
    if (item == "all") {
      formats.insert(KnownFormats().begin(), KnownFormats().end());
    } else if (KnownFormats().count(item)) {
      formats.insert(item);
    } else {
      std::string known = "all";
      for (const std::string& name : KnownFormats()) known += ", " + name;
      throw std::invalid_argument("unknown output format '" + item +
                                  "' (known: " + known + ")");
    }
  }
  if (formats.empty()) {
    throw std::invalid_argument("no output format given (try \"all\")");
  }
  return formats;
}

bool IsAll(const std::string& list) {
  return list.find("all") != std::string::npos;
}

// Every file WriteSmoothingOutputs may write into OUT, with its format.
const std::vector<std::pair<std::string, std::string>>& OutputFiles() {
  static const std::vector<std::pair<std::string, std::string>> files = {
      {"map.pgm", "pgm"},
      {"map.yaml", "pgm"},
      {"map.png", "png"},
      {"trajectory.csv", "csv"},
      {"trajectory.tum", "tum"},
      {"graph.g2o", "g2o"},
      {"points.ply", "ply"},
      {"calibration.yaml", "calibration"},
      {"report.json", "report"}};
  return files;
}

// The output files of an earlier run in `out_dir`: those its report.json
// lists, or every known output name when it holds a saved result
// (result/manifest.json). A file of another program is never among them.
std::set<std::string> EarlierOutputs(const std::filesystem::path& out_dir) {
  std::set<std::string> earlier;
  std::error_code error;
  if (std::filesystem::is_regular_file(out_dir / "result" / "manifest.json",
                                       error)) {
    try {
      ReadSavedManifest(out_dir.string());
      for (const auto& [name, format] : OutputFiles()) earlier.insert(name);
      return earlier;
    } catch (const std::exception&) {
      // Not ours after all: fall back to the report's list.
    }
  }
  const std::filesystem::path report_path = out_dir / "report.json";
  if (!std::filesystem::is_regular_file(report_path, error)) return earlier;
  try {
    const nlohmann::json report =
        nlohmann::json::parse(ReadWholeFile(report_path.string()));
    if (!report.is_object() || !report.contains("outputs") ||
        !report["outputs"].is_array()) {
      return earlier;
    }
    for (const nlohmann::json& name : report["outputs"]) {
      if (!name.is_string()) continue;
      for (const auto& [known, format] : OutputFiles()) {
        if (known == name.get<std::string>()) earlier.insert(known);
      }
    }
  } catch (const std::exception&) {
    // An unreadable report is not evidence of ours.
  }
  return earlier;
}

}  // namespace

void OutputOptions::Check() const {
  ParseFormats(formats);
  if (!(resolution_meters >= 0.01 && resolution_meters <= 1.0)) {
    throw std::invalid_argument("map resolution must be in [0.01, 1] m, got " +
                                std::to_string(resolution_meters));
  }
  if (!(max_range_meters > 0)) {
    throw std::invalid_argument("max range must be > 0 m");
  }
  OccupancyGridOptions checked = grid;
  checked.resolution_meters = resolution_meters;
  checked.max_range_meters = max_range_meters;
  checked.Check();
}

OccupancyGrid BuildOccupancyGrid(const SmoothingResult& result,
                                 const OutputOptions& options) {
  OccupancyGridOptions grid_options = options.grid;
  grid_options.resolution_meters = options.resolution_meters;
  grid_options.max_range_meters = options.max_range_meters;
  OccupancyGrid grid(grid_options);
  grid.InsertScans(result.scans);
  return grid;
}

void WriteSmoothingOutputs(const SmoothingResult& result,
                           const std::string& out_dir,
                           const OutputOptions& options,
                           OutputSummary* summary) {
  options.Check();
  const std::set<std::string> formats = ParseFormats(options.formats);
  OutputSummary local_summary;
  OutputSummary& done = summary ? *summary : local_summary;
  done = OutputSummary();
  auto path = [&](const char* name) {
    return (std::filesystem::path(out_dir) / name).string();
  };
  auto write = [&](const char* name, const std::string& contents) {
    WriteFileAtomically(path(name), contents);
    done.files.push_back(path(name));
  };

  // Which files this result gives: "all" skips an empty point cloud (2D
  // lasers), asking for ply writes it; no calibration, no calibration.yaml.
  bool any_points = false;
  for (const MapScan& scan : result.scans) {
    any_points = any_points || !scan.points_in_base.empty();
  }
  const bool write_ply =
      formats.count("ply") && (any_points || !IsAll(options.formats));
  const bool write_calibration =
      formats.count("calibration") && result.calibration_yaml.has_value();
  auto produced = [&](const std::string& format) {
    if (!formats.count(format)) return false;
    if (format == "ply") return write_ply;
    if (format == "calibration") return write_calibration;
    return true;
  };

  nlohmann::json report =
      result.report.is_object() ? result.report : nlohmann::json::object();
  // The grid first: it is the step that can refuse (an absurd map), and
  // nothing in OUT may change before that.
  std::optional<OccupancyGrid> grid;
  if (formats.count("pgm") || formats.count("png")) {
    const auto start = std::chrono::steady_clock::now();
    grid.emplace(BuildOccupancyGrid(result, options));
    done.map_seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start)
            .count();
  }
  // Outputs of an earlier, different result that this one does not give
  // (a calibration.yaml of a stripe run, then a CARMEN log into the same
  // OUT) must not survive looking current. When re-rendering the saved
  // result (export), the formats not asked for are of the same result and
  // stay: `export --format pgm` re-renders only the map.
  MakeDirectories(out_dir);
  const std::set<std::string> earlier = EarlierOutputs(out_dir);
  std::vector<std::string> kept;
  auto remove_stale = [](const std::string& file) {
    std::error_code error;
    std::filesystem::remove(file, error);
    if (error) {
      throw std::runtime_error("cannot remove the stale " + file + ": " +
                               error.message());
    }
  };
  for (const auto& [name, format] : OutputFiles()) {
    if (!earlier.count(name)) continue;
    std::error_code error;
    if (!options.new_result && !formats.count(format)) {
      if (std::filesystem::is_regular_file(path(name.c_str()), error)) {
        kept.push_back(name);
      }
    } else if (!produced(format)) {
      remove_stale(path(name.c_str()));
    }
  }
  if (options.new_result && !options.write_saved_state) {
    // A saved result of an earlier run would be re-rendered as this one.
    const std::filesystem::path saved =
        std::filesystem::path(out_dir) / "result";
    std::error_code error;
    if (std::filesystem::is_regular_file(saved / "manifest.json", error)) {
      remove_stale((saved / "manifest.json").string());  // first: see below
      for (const char* name : {"trajectory.csv",
                               "initial_trajectory.csv",
                               "scans.bin",
                               "graph.bin",
                               "report.json",
                               "calibration.yaml"}) {
        remove_stale((saved / name).string());
      }
      std::filesystem::remove(saved, error);  // only if now empty
    }
  }
  if (grid) {
    const MapCrop crop = CropToKnown(*grid, /*border_cells=*/5);
    done.map_width_cells = crop.geometry.width_cells();
    done.map_height_cells = crop.geometry.height_cells();
    const RosMapThresholds thresholds;
    if (formats.count("pgm")) {
      write("map.pgm", FormatPgm(*grid, crop, thresholds));
      write("map.yaml", FormatMapYaml(crop, "map.pgm", thresholds));
    }
    if (formats.count("png")) {
      write("map.png",
            RenderMapPng(*grid,
                         crop,
                         result.trajectory,
                         result.initial_trajectory,
                         options.png_min_size_pixels));
    }
    int64_t occupied = 0, free = 0, known = 0;
    for (int j = 0; j < crop.geometry.height_cells(); ++j) {
      for (int i = 0; i < crop.geometry.width_cells(); ++i) {
        const Eigen::Vector2i cell =
            crop.first_cell_in_grid + Eigen::Vector2i(i, j);
        known += grid->IsKnown(cell);
        const CellState state =
            grid->Classify(cell, thresholds.occupied, thresholds.free);
        occupied += state == CellState::kOccupied;
        free += state == CellState::kFree;
      }
    }
    report["map"] = {{"resolution_meters", options.resolution_meters},
                     {"width_cells", crop.geometry.width_cells()},
                     {"height_cells", crop.geometry.height_cells()},
                     {"origin",
                      {crop.geometry.origin_in_world().x(),
                       crop.geometry.origin_in_world().y(),
                       0.0}},
                     {"observed_cells", known},
                     {"occupied_cells", occupied},
                     {"free_cells", free},
                     {"scans", result.scans.size()},
                     {"cells_visited", grid->cells_visited()},
                     {"skipped_points", grid->skipped_points()},
                     {"seconds", done.map_seconds}};
  }
  if (formats.count("csv")) {
    write("trajectory.csv", FormatTrajectoryCsv(result.trajectory));
  }
  if (formats.count("tum")) {
    write("trajectory.tum", FormatTrajectoryTum(result.trajectory));
  }
  if (formats.count("g2o")) {
    WriteG2oFile(result.graph, path("graph.g2o"));  // atomic
    done.files.push_back(path("graph.g2o"));
  }
  if (write_ply) write("points.ply", FormatPointCloudPly(result.scans));
  if (write_calibration) write("calibration.yaml", *result.calibration_yaml);
  if (formats.count("report")) {
    // Every output of this result now in OUT: written now, or kept from
    // the run that wrote the formats not asked for this time.
    nlohmann::json files = nlohmann::json::array();
    for (const std::string& file : done.files) {
      files.push_back(std::filesystem::path(file).filename().string());
    }
    for (const std::string& name : kept) files.push_back(name);
    files.push_back("report.json");
    report["outputs"] = files;
    write("report.json", report.dump(2) + "\n");
  }
  if (options.write_saved_state) {
    WriteSavedResult(result,
                     out_dir,
                     {{"resolution_meters", options.resolution_meters},
                      {"max_range_meters", options.max_range_meters}});
  }
}

}  // namespace stripeslam
