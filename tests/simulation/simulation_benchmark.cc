// Simulator speed. Target (issue 3): a 1,000-frame 208x160 run renders in
// <= 60 s on one core, i.e. <= 60 ms per frame including blur sub-frames,
// logs and image encoding.
#include "frontend/geometry/lift.h"
#include "simulation/renderer.h"
#include "simulation/robot_model.h"
#include "simulation/scene.h"
#include "simulation/simulate_run.h"

#include <benchmark/benchmark.h>

#include <filesystem>
#include <string>

namespace stripeslam {
namespace {

// One sub-frame of a built-in scene, from a pose looking down a corridor
// with the stripe on the walls.
void BM_RenderFrame(benchmark::State& state, const std::string& scene_name) {
  const Scene scene = BuiltinScene(scene_name);
  const PinholeCamera camera = Ers7Camera();
  RenderOptions options;
  options.light_level = scene.light_level;
  const Renderer renderer(camera, scene.world, options, 1);
  const RunConfig config = Ers7RunConfig(scene_name);
  const Rigid3d world_from_camera =
      Lift(scene.StartPose()) * BaseFromBody(BodyAttitude<double>{0.18, 0, 0}) *
      config.chain.BodyFromCamera(std::vector<double>{0.3, 0.4, 0.0});
  const LaserPlaned plane = NominalLaserPlane();
  uint64_t seed = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(
        renderer.Render({world_from_camera}, &plane, ++seed));
  }
  state.counters["frames_per_s"] = benchmark::Counter(
      static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
  state.counters["walls"] = static_cast<double>(scene.world.walls().size());
}
BENCHMARK_CAPTURE(BM_RenderFrame, loop, std::string("loop"))
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_RenderFrame, rooms, std::string("rooms"))
    ->Unit(benchmark::kMillisecond);

// A whole run (loop scene, PNG, motion blur on), scaled to 1,000 frames.
void BM_SimulateRun(benchmark::State& state) {
  const int frames = static_cast<int>(state.range(0));
  const std::string out =
      (std::filesystem::temp_directory_path() / "stripeslam-bench-sim")
          .string();
  SimulationOptions options;
  options.scene = "loop";
  options.frames = frames;
  options.quiet = true;
  SimulationTruth truth;
  for (auto _ : state) {
    SimulateRun(options, out, &truth);
  }
  state.counters["s_per_1000_frames_target_60"] = benchmark::Counter(
      frames / 1000.0 * static_cast<double>(state.iterations()),
      benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
  state.counters["subframes_per_frame"] =
      static_cast<double>(truth.subframes_total) / frames;
  std::filesystem::remove_all(out);
  std::filesystem::remove(TruthFilePath(out));
}
BENCHMARK(BM_SimulateRun)->Arg(150)->Unit(benchmark::kSecond)->Iterations(1);

}  // namespace
}  // namespace stripeslam

BENCHMARK_MAIN();
