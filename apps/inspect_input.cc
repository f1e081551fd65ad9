#include "apps/inspect_input.h"

#include "backend/laser_slam/carmen_summary.h"
#include "backend/posegraph/pose_graph_summary.h"
#include "frontend/io/input_error.h"
#include "frontend/io/recorded_run.h"

#include <nlohmann/json.hpp>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

namespace stripeslam {
namespace {

namespace fs = std::filesystem;

std::string Format(const char* format, double value) {
  char buffer[64];
  std::snprintf(buffer, sizeof(buffer), format, value);
  return buffer;
}

double SpanSeconds(const std::vector<int64_t>& t) {
  return t.size() < 2 ? 0.0 : (t.back() - t.front()) * 1e-9;
}

void AddSeries(const std::string& name,
               const TimeSeries& series,
               InspectSummary* summary) {
  const double span = SpanSeconds(series.timestamps_ns);
  summary->facts.push_back(
      {name,
       std::to_string(series.size()) + " samples, " +
           Format("%.1f Hz", span > 0 ? (series.size() - 1) / span : 0)});
}

void InspectRun(const std::string& path, InspectSummary* summary) {
  summary->kind = "recorded-run";
  const RecordedRun run = ReadRecordedRun(path, /*read_groundtruth=*/true);
  const double span = SpanSeconds([&] {
    std::vector<int64_t> t;
    for (const auto& f : run.frames) t.push_back(f.timestamp_ns);
    return t;
  }());
  summary->facts.push_back({"name", run.config.name});
  summary->facts.push_back({"robot", run.config.robot});
  summary->facts.push_back({"frames", std::to_string(run.frames.size())});
  summary->facts.push_back({"time span", Format("%.2f s", span)});
  summary->facts.push_back(
      {"frames per second",
       Format("%.2f", span > 0 ? (run.frames.size() - 1) / span : 0)});
  summary->facts.push_back({"camera",
                            std::to_string(run.camera.camera.width) + "x" +
                                std::to_string(run.camera.camera.height)});
  std::string joints;
  for (const auto& name : run.config.chain.joint_names()) {
    joints += (joints.empty() ? "" : ", ") + name;
  }
  summary->facts.push_back({"joints", joints});
  AddSeries("joints0", run.joints, summary);
  if (run.ground) AddSeries("ground0", *run.ground, summary);
  if (run.commands) AddSeries("cmd0", *run.commands, summary);
  if (run.odometry) AddSeries("odom0", *run.odometry, summary);
  if (run.groundtruth) AddSeries("groundtruth", *run.groundtruth, summary);
  if (!run.walls.empty()) {
    summary->facts.push_back({"walls", std::to_string(run.walls.size())});
  }
  size_t missing = 0;
  for (size_t i = 0; i < run.frames.size(); ++i) {
    if (!fs::exists(run.ImagePath(i))) {
      if (++missing <= 5) {
        summary->problems.push_back("missing image " + run.ImagePath(i));
      }
    }
  }
  if (missing > 5) {
    summary->problems.push_back(std::to_string(missing) +
                                " images missing in all");
  }
  if (run.joints.timestamps_ns.front() > run.frames.front().timestamp_ns ||
      run.joints.timestamps_ns.back() < run.frames.back().timestamp_ns) {
    summary->problems.push_back(
        "joints0 does not cover every frame: joint values are held at the "
        "ends");
  }
}

bool FactIs(const InspectSummary& summary,
            const std::string& name,
            const std::string& value) {
  for (const auto& [n, v] : summary.facts) {
    if (n == name) return v == value;
  }
  return false;
}

bool FactStartsWith(const InspectSummary& summary,
                    const std::string& name,
                    const std::string& prefix) {
  for (const auto& [n, v] : summary.facts) {
    if (n == name) return v.rfind(prefix, 0) == 0;
  }
  return false;
}

// A whitespace-separated table of numbers (e.g. the Plaza range-only data
// of GTSAM's examples): rows, columns and the first column's span.
bool InspectNumericTable(const std::string& path, InspectSummary* summary) {
  std::ifstream in(path);
  std::string line;
  size_t rows = 0, columns = 0;
  double first = 0, last = 0;
  while (std::getline(in, line)) {
    std::istringstream fields(line);
    std::vector<double> values;
    std::string token;
    while (fields >> token) {
      char* end = nullptr;
      const double v = std::strtod(token.c_str(), &end);
      if (end == token.c_str() || *end != '\0') return false;
      values.push_back(v);
    }
    if (values.empty()) continue;
    if (columns == 0) columns = values.size();
    if (values.size() != columns) return false;
    if (rows == 0) first = values[0];
    last = values[0];
    ++rows;
  }
  if (rows == 0) return false;
  summary->kind = "numeric-table";
  summary->facts = {
      {"rows", std::to_string(rows)},
      {"columns", std::to_string(columns)},
      {"first column", Format("%.6g", first) + " .. " + Format("%.6g", last)}};
  summary->problems.push_back(
      "not a run, log or graph: only summarized (stripeslam does not smooth "
      "numeric tables)");
  return true;
}

// Pose graphs by extension (.g2o, .graph) or by a first tag of theirs;
// everything else is read as a CARMEN log, whose reader says clearly when
// it is not one.
bool LooksLikePoseGraph(const std::string& path) {
  const std::string ext = fs::path(path).extension().string();
  if (ext == ".g2o" || ext == ".graph") return true;
  if (ext == ".gz" || ext == ".bz2" || ext == ".clf" || ext == ".log") {
    return false;
  }
  std::ifstream in(path);
  std::string tag;
  in >> tag;
  return tag.rfind("VERTEX", 0) == 0 || tag.rfind("EDGE", 0) == 0 ||
         tag == "ODOMETRY" || tag == "LANDMARK";
}

}  // namespace

std::string InspectSummary::ToText() const {
  std::ostringstream out;
  out << input << ": " << kind << "\n";
  for (const auto& [name, value] : facts) {
    out << "  " << name << ": " << value << "\n";
  }
  if (problems.empty()) {
    out << "  problems: none\n";
  } else {
    out << "  problems:\n";
    for (const auto& p : problems) out << "    - " << p << "\n";
  }
  return out.str();
}

std::string InspectSummary::ToJson() const {
  nlohmann::json json;
  json["input"] = input;
  json["kind"] = kind;
  for (const auto& [name, value] : facts) json["facts"][name] = value;
  json["problems"] = problems;
  json["fatal"] = fatal;
  return json.dump(2) + "\n";
}

InspectSummary InspectInput(const std::string& path) {
  InspectSummary summary;
  summary.input = path;
  try {
    if (fs::is_directory(path)) {
      InspectRun(path, &summary);
    } else if (!fs::exists(path)) {
      throw InputError(path, 0, "no such file or folder");
    } else if (LooksLikePoseGraph(path)) {
      summary.kind = "pose-graph";
      try {
        summary.facts = InspectPoseGraphFile(path);
      } catch (const InputError& as_g2o) {
        // iSAM files use TORO's tags with square-root information.
        try {
          summary.facts =
              InspectPoseGraphFile(path, PoseGraphFileFormat::kIsam);
          summary.facts.insert(summary.facts.begin(),
                               {"read as", "iSAM (square-root information)"});
        } catch (const InputError&) {
          throw as_g2o;
        }
      }
      if (FactIs(summary, "vertices", "0") && FactIs(summary, "edges", "0")) {
        throw InputError(
            path, 0, "no VERTEX/EDGE lines: not a g2o or TORO graph");
      }
    } else if (InspectNumericTable(path, &summary)) {
    } else {
      summary.kind = "carmen-log";
      summary.facts = InspectCarmenLog(path);
      if (FactStartsWith(summary, "problems", "no laser messages")) {
        throw InputError(path,
                         0,
                         "no laser messages (FLASER, RLASER, ROBOTLASER1): "
                         "not a CARMEN log?");
      }
    }
  } catch (const InputError& e) {
    summary.problems.push_back(e.what());
    summary.fatal = true;
  }
  return summary;
}

}  // namespace stripeslam
