// Speed of the stripe smoother (issue 6: a 1,000-frame run in <= 30 s on
// one core): the loop scene simulated once, then smoothed with the
// defaults (floor search, submap SLAM, joint rounds, covariance).
#include "backend/stripe_slam/stripe_smoother.h"
#include "simulation/simulate_run.h"

#include <benchmark/benchmark.h>

#include <filesystem>

namespace stripeslam {
namespace {

void BM_SmoothThousandFrameLoopRun(benchmark::State& state) {
  const std::string folder =
      (std::filesystem::temp_directory_path() / "stripeslam-bench-loop")
          .string();
  SimulationOptions simulation;
  simulation.scene = "loop";
  simulation.seed = 41;
  simulation.frames = 1000;
  SimulateRun(simulation, folder);
  for (auto _ : state) {
    const SmoothingResult result =
        SmoothRecordedRun(folder, StripeSmoothingOptions{});
    benchmark::DoNotOptimize(result.trajectory.data());
    state.counters["frames"] = static_cast<double>(result.trajectory.size());
    state.counters["loop_closures"] =
        result.report["submap_slam"]["constraints"]["loop_closure"]
            .get<double>();
  }
}
BENCHMARK(BM_SmoothThousandFrameLoopRun)
    ->Unit(benchmark::kSecond)
    ->Iterations(1);

}  // namespace
}  // namespace stripeslam

BENCHMARK_MAIN();
