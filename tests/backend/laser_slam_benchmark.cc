// Speed of the CARMEN laser pipeline: the whole Intel log (target: <= 60 s
// on one core, issue 5) and a scan-to-map match on a synthetic room.
#include "backend/laser_slam/carmen_pipeline.h"
#include "backend/scan_matching/scan_matcher.h"
#include "frontend/io/carmen_log.h"

#include <benchmark/benchmark.h>

#include <cmath>
#include <filesystem>

namespace stripeslam {
namespace {

const char kIntel[] = "../shared/data/radish-slamevaluation/intel.clf.bz2";

void BM_SmoothIntelLog(benchmark::State& state) {
  if (!std::filesystem::exists(kIntel)) {
    state.SkipWithError("../shared/data not present");
    return;
  }
  const CarmenLog log = ReadCarmenLog(kIntel);
  LaserSlamOptions options;
  options.quiet = true;
  for (auto _ : state) {
    const SmoothingResult result = SmoothCarmenLog(log, options);
    benchmark::DoNotOptimize(result.trajectory.data());
    state.counters["keyframes"] = result.report["keyframes"].get<double>();
    state.counters["loop_closures"] =
        result.report["constraints"]["loop_closure"].get<double>();
  }
}
BENCHMARK(BM_SmoothIntelLog)->Unit(benchmark::kSecond)->Iterations(1);

void BM_ReadIntelLog(benchmark::State& state) {
  if (!std::filesystem::exists(kIntel)) {
    state.SkipWithError("../shared/data not present");
    return;
  }
  for (auto _ : state) {
    const CarmenLog log = ReadCarmenLog(kIntel);
    benchmark::DoNotOptimize(log.scans.data());
  }
}
BENCHMARK(BM_ReadIntelLog)->Unit(benchmark::kMillisecond)->Iterations(2);

void BM_MatchScanInRoom(benchmark::State& state) {
  WeightedPoints2D room;
  for (int i = 0; i < 1000; ++i) {
    const double a = 2 * kPi * i / 1000;
    // A squashed, bumpy room of radius 3-5 m.
    const double r = 4 + std::cos(3 * a) + 0.3 * std::sin(7 * a);
    room.push_back({Eigen::Vector2d(r * std::cos(a), r * std::sin(a)), 1.0});
  }
  const LikelihoodGrid grid(room, LikelihoodGridOptions{});
  const SE2d truth(0.15, -0.1, 0.08);
  WeightedPoints2D scan;
  for (size_t i = 0; i < room.size(); i += 6) {
    scan.push_back({truth.inverse() * room[i].point, 1.0});
  }
  const ScanMatcherOptions options;
  for (auto _ : state) {
    const ScanMatchResult result = MatchScan(grid, scan, SE2d(), options);
    benchmark::DoNotOptimize(result.score);
  }
}
BENCHMARK(BM_MatchScanInRoom)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace stripeslam

BENCHMARK_MAIN();
