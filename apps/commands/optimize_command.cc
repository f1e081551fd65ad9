// stripeslam optimize IN --out OUT.g2o: optimizes a 2D pose graph (g2o,
// TORO or iSAM file) and writes the result as g2o.
#include "apps/command_registry.h"
#include "backend/posegraph/pose_graph_optimizer.h"
#include "frontend/io/pose_graph_file.h"

#include <cstdio>
#include <memory>

namespace stripeslam {
namespace {

struct OptimizeArgs {
  std::string input, output;
  std::string objective = "chi2";
  std::string init = "chordal";
  std::string format = "auto";
  std::string linear_solver = "sparse_normal_cholesky";
  bool robust = false;
  bool json = false;
  int max_iterations = 200;
  double inlier_probability = 0.99;
};

int RunOptimize(const OptimizeArgs& args) {
  PoseGraphOptions options;
  const auto objective = ParsePoseGraphObjective(args.objective);
  const auto init = ParsePoseGraphInit(args.init);
  if (!objective || !init) {
    std::fprintf(stderr, "optimize: unknown --objective or --init\n");
    return kExitUsage;
  }
  options.objective = *objective;
  options.init = *init;
  options.robust = args.robust;
  options.linear_solver = args.linear_solver;
  options.max_iterations = args.max_iterations;
  options.inlier_probability = args.inlier_probability;
  options.num_threads = Globals().threads;
  PoseGraphFileFormat format = PoseGraphFileFormat::kAuto;
  if (args.format == "g2o" || args.format == "toro") {
    format = PoseGraphFileFormat::kG2oOrToro;
  } else if (args.format == "isam") {
    format = PoseGraphFileFormat::kIsam;
  }

  PoseGraphReadStats stats;
  PoseGraph2D graph = ReadPoseGraphFile(args.input, &stats, format);
  if (graph.edges.empty()) {
    std::fprintf(stderr, "optimize: %s has no edges\n", args.input.c_str());
    return kExitBadInput;
  }
  PoseGraphReport report;
  try {
    report = OptimizePoseGraph(options, &graph);
  } catch (const std::invalid_argument& error) {
    std::fprintf(stderr, "optimize: %s\n", error.what());
    return kExitUsage;
  }
  WriteG2oFile(graph, args.output);
  if (args.json) {
    nlohmann::json json = report.ToJson();
    json["input"] = args.input;
    json["output"] = args.output;
    json["format"] = stats.format;
    json["skipped_lines"] = stats.skipped_lines;
    std::printf("%s\n", json.dump(2).c_str());
  } else if (!Globals().quiet) {
    std::printf("%s: %s, %d skipped lines\n%s",
                args.input.c_str(),
                stats.format.c_str(),
                stats.skipped_lines,
                report.ToText().c_str());
    std::printf("wrote %s\n", args.output.c_str());
  }
  return kExitOk;
}

CommandRunner AddOptimize(CLI::App* parent) {
  auto* sub = parent->add_subcommand(
      "optimize",
      "Optimize a 2D pose graph (g2o VERTEX_SE2/EDGE_SE2/FIX, TORO "
      "VERTEX2/EDGE2, or iSAM ODOMETRY/EDGE2 with --format isam) and write "
      "it as g2o. Prints the chi2 and SE-Sync chordal objectives.\n"
      "Example: stripeslam optimize ../shared/data/posegraph-2d-sesync/"
      "intel.g2o --out intel_opt.g2o --objective chordal");
  auto args = std::make_shared<OptimizeArgs>();
  sub->add_option("INPUT", args->input, "Pose graph file")->required();
  sub->add_option("--out", args->output, "Output g2o file")->required();
  sub->add_option("--objective",
                  args->objective,
                  "chi2 (sum e^T info e) or chordal (SE-Sync's f)")
      ->check(CLI::IsMember({"chi2", "chordal"}))
      ->capture_default_str();
  sub->add_option("--init",
                  args->init,
                  "chordal (rotation-first), odometry (spanning tree) or "
                  "file (the file's vertices)")
      ->check(CLI::IsMember({"chordal", "odometry", "file"}))
      ->capture_default_str();
  sub->add_option("--format",
                  args->format,
                  "auto, g2o, toro or isam (square-root information)")
      ->check(CLI::IsMember({"auto", "g2o", "toro", "isam"}))
      ->capture_default_str();
  sub->add_flag("--robust",
                args->robust,
                "Treat loop closures as possible outliers (GNC, rejection, "
                "final solve on the inliers)");
  sub->add_option("--inlier-probability",
                  args->inlier_probability,
                  "Robust mode: chi2(3) quantile of the inlier threshold")
      ->check(CLI::Range(1e-6, 1.0 - 1e-9))
      ->capture_default_str();
  sub->add_option("--linear-solver",
                  args->linear_solver,
                  "Ceres linear solver (sparse_normal_cholesky, dense_qr, "
                  "dense_normal_cholesky, cgnr, ...)")
      ->capture_default_str();
  sub->add_option("--max-iterations",
                  args->max_iterations,
                  "Levenberg-Marquardt iterations per solve")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  sub->add_flag("--json", args->json, "Print the report as JSON");
  return [args]() { return RunOptimize(*args); };
}

const CommandRegistration kRegistration("optimize", AddOptimize);

}  // namespace
}  // namespace stripeslam
