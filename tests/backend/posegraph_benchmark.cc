// Pose-graph optimization on the shared benchmark graphs: our method
// (chordal init + LM on SE-Sync's objective, tight tolerances) against plain
// Ceres LM from odometry, with SE-Sync's published times as labels.
// Graphs that are not present are skipped.
#include "backend/posegraph/pose_graph_optimizer.h"
#include "frontend/io/pose_graph_file.h"
#include "tests/backend/posegraph/synthetic_pose_graph.h"

#include <benchmark/benchmark.h>

#include <filesystem>
#include <string>

namespace stripeslam {
namespace {

struct Dataset {
  const char* name;
  double sesync_seconds;  // Rosen et al. 2019, Table 1 (0 = not listed)
  double sesync_f;        // f* of the same table
};

constexpr Dataset kDatasets[] = {
    {"intel", 0.071, 52.35},
    {"CSAIL", 0.0, 31.70},
    {"manhattan", 0.080, 6432.0},
    {"city10000", 1.58, 638.6},
};

std::string PathOf(const Dataset& dataset) {
  return std::string("../shared/data/posegraph-2d-sesync/") + dataset.name +
         ".g2o";
}

void Run(benchmark::State& state,
         const Dataset& dataset,
         PoseGraphOptions options) {
  const std::string path = PathOf(dataset);
  if (!std::filesystem::exists(path)) {
    state.SkipWithError((path + " not present").c_str());
    return;
  }
  const PoseGraph2D input = ReadPoseGraphFile(path);
  PoseGraphReport report;
  for (auto _ : state) {
    PoseGraph2D graph = input;
    report = OptimizePoseGraph(options, &graph);
    benchmark::DoNotOptimize(graph.vertices.size());
  }
  state.counters["final_chordal"] = report.final_chordal;
  state.counters["final_chi2"] = report.final_chi2;
  state.counters["sesync_f"] = dataset.sesync_f;
  state.counters["iterations"] = report.iterations;
  state.counters["converged"] = report.converged ? 1 : 0;
  state.counters["sesync_seconds"] = dataset.sesync_seconds;
  state.SetLabel("SE-Sync " +
                 (dataset.sesync_seconds > 0
                      ? std::to_string(dataset.sesync_seconds) + " s"
                      : std::string("time n/a")));
}

void RegisterAll() {
  for (const Dataset& dataset : kDatasets) {
    PoseGraphOptions ours;
    ours.objective = PoseGraphObjective::kChordal;
    ours.init = PoseGraphInit::kChordal;
    benchmark::RegisterBenchmark(
        (std::string("ChordalInitLM/") + dataset.name).c_str(),
        [dataset, ours](benchmark::State& state) { Run(state, dataset, ours); })
        ->Unit(benchmark::kMillisecond)
        ->Iterations(3);
    PoseGraphOptions plain = ours;
    plain.init = PoseGraphInit::kOdometry;
    benchmark::RegisterBenchmark(
        (std::string("OdometryInitLM/") + dataset.name).c_str(),
        [dataset, plain](benchmark::State& state) {
          Run(state, dataset, plain);
        })
        ->Unit(benchmark::kMillisecond)
        ->Iterations(3);
    PoseGraphOptions robust;
    robust.robust = true;
    benchmark::RegisterBenchmark(
        (std::string("RobustChi2/") + dataset.name).c_str(),
        [dataset, robust](benchmark::State& state) {
          Run(state, dataset, robust);
        })
        ->Unit(benchmark::kMillisecond)
        ->Iterations(1);
  }
}

}  // namespace
}  // namespace stripeslam

int main(int argc, char** argv) {
  stripeslam::RegisterAll();
  benchmark::Initialize(&argc, argv);
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
