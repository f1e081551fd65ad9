// Occupancy-grid speed: ray insertion rate, and a map the size of the Intel
// Research Lab log (13,631 scans x 180 beams) at 5 cm. Targets (issue 7):
// >= 50 M cells/s on one core; the Intel-sized map in <= 1 s.
#include "backend/map/occupancy_grid.h"
#include "frontend/io/carmen_log.h"

#include <benchmark/benchmark.h>

#include <cmath>
#include <filesystem>
#include <string>
#include <utility>
#include <vector>

namespace stripeslam {
namespace {

constexpr int kIntelScans = 13631;
constexpr int kIntelBeams = 180;

// Scans shaped like an indoor 2D laser's: 180 beams over 180 degrees,
// ranges 1-9 m (mean ~4 m, a few no-returns), along a 25 m x 20 m loop.
std::vector<MapScan> SyntheticIndoorScans(int count, int beams) {
  std::vector<MapScan> scans(count);
  for (int k = 0; k < count; ++k) {
    const double phase = 2 * kPi * k / 900.0;
    MapScan& scan = scans[k];
    scan.world_from_base = SE2d(12.0 * std::cos(phase),
                                9.0 * std::sin(phase),
                                NormalizeAngle(phase + kPi / 2));
    scan.sensor_in_base = Eigen::Vector2d(0.1, 0.0);
    for (int b = 0; b < beams; ++b) {
      const double angle = -kPi / 2 + kPi * (b + 0.5) / beams;
      const double range =
          4.0 + 3.0 * std::sin(0.37 * b + 0.011 * k) * std::cos(0.05 * b);
      const Eigen::Vector2f end_in_base(
          static_cast<float>(0.1 + range * std::cos(angle)),
          static_cast<float>(range * std::sin(angle)));
      if ((b * 7 + k) % 97 == 0) {
        scan.free_ends_in_base.push_back(end_in_base * 2.0f);
      } else {
        scan.hits_in_base.push_back(end_in_base);
      }
    }
  }
  return scans;
}

void BM_RayInsertion(benchmark::State& state) {
  const double resolution = state.range(0) / 100.0;
  const std::vector<MapScan> scans = SyntheticIndoorScans(2000, 180);
  uint64_t cells = 0;
  for (auto _ : state) {
    OccupancyGridOptions options;
    options.resolution_meters = resolution;
    OccupancyGrid grid(options);
    grid.InsertScans(scans);
    cells += grid.cells_visited();
    benchmark::DoNotOptimize(grid.LogOdds(Eigen::Vector2i(10, 10)));
  }
  state.counters["cells_per_s"] = benchmark::Counter(
      static_cast<double>(cells), benchmark::Counter::kIsRate);
  state.counters["target_cells_per_s"] = 50e6;
  state.SetLabel("target >= 50M cells/s");
}
BENCHMARK(BM_RayInsertion)->Arg(5)->Arg(1)->Unit(benchmark::kMillisecond);

void BM_IntelSizedMap(benchmark::State& state) {
  const std::vector<MapScan> scans =
      SyntheticIndoorScans(kIntelScans, kIntelBeams);
  uint64_t cells = 0;
  for (auto _ : state) {
    OccupancyGrid grid;  // 5 cm default
    grid.InsertScans(scans);
    cells = grid.cells_visited();
    benchmark::DoNotOptimize(grid.LogOdds(Eigen::Vector2i(10, 10)));
  }
  state.counters["cells_per_map"] = static_cast<double>(cells);
  state.counters["target_s"] = 1.0;
  state.SetLabel("13631 x 180 beams at 5 cm, target <= 1 s");
}
BENCHMARK(BM_IntelSizedMap)->Unit(benchmark::kMillisecond);

// MapScans of a CARMEN log drawn at the log's own laser poses.
std::vector<MapScan> CarmenScans(const std::string& path, size_t* beams) {
  const CarmenLog log = ReadCarmenLog(path);
  std::vector<MapScan> scans;
  *beams = 0;
  for (const CarmenLaserScan& laser : log.scans) {
    MapScan scan;
    scan.timestamp_ns = laser.timestamp_ns;
    scan.world_from_base = laser.laser_pose;
    for (size_t b = 0; b < laser.ranges_meters.size(); ++b) {
      const double angle =
          laser.start_angle_radians + b * laser.angular_resolution_radians;
      const float range = laser.ranges_meters[b];
      const Eigen::Vector2f direction(static_cast<float>(std::cos(angle)),
                                      static_cast<float>(std::sin(angle)));
      if (range >= laser.max_range_meters || !(range > 0)) {
        scan.free_ends_in_base.push_back(direction * 30.0f);
      } else {
        scan.hits_in_base.push_back(direction * range);
      }
    }
    *beams += laser.ranges_meters.size();
    scans.push_back(std::move(scan));
  }
  return scans;
}

// The real logs, when ../shared/data is there (run from the repo root):
// intel.clf has the 13,631 scans of the target (at its odometry poses,
// which changes nothing for speed); intel-corrected.log has 910.
void BM_CarmenLogMap(benchmark::State& state, const std::string& path) {
  if (!std::filesystem::exists(path)) {
    state.SkipWithError("../shared/data not present (run from the repo root)");
    return;
  }
  size_t beams = 0;
  const std::vector<MapScan> scans = CarmenScans(path, &beams);
  uint64_t cells = 0;
  for (auto _ : state) {
    OccupancyGrid grid;  // 5 cm default
    grid.InsertScans(scans);
    cells = grid.cells_visited();
    benchmark::DoNotOptimize(grid.LogOdds(Eigen::Vector2i(10, 10)));
  }
  state.counters["scans"] = static_cast<double>(scans.size());
  state.counters["beams"] = static_cast<double>(beams);
  state.counters["cells_per_map"] = static_cast<double>(cells);
  state.counters["target_s"] = 1.0;
  state.SetLabel("at 5 cm, target <= 1 s for 13631 scans");
}
BENCHMARK_CAPTURE(BM_CarmenLogMap,
                  intel_clf,
                  "../shared/data/radish-slamevaluation/intel.clf.bz2")
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_CarmenLogMap,
                  intel_corrected,
                  "../shared/data/radish-corrected/intel-corrected.log.gz")
    ->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace stripeslam

BENCHMARK_MAIN();
