// Candidate sampling (Alg. 1 line 1) on the four example scenes at the three resolutions:
// candidates kept per second of wall time (2 threads) and the share of the workers' time spent
// in IK, collision and torque checks. One run per case (each is seconds long); speed targets
// are reported here, never asserted in tests.

#include <benchmark/benchmark.h>

#include <string>

#include "holdfast/model/robot_model.hpp"
#include "holdfast/model/scene_loader.hpp"
#include "holdfast/plan/sampler.hpp"

namespace {

using namespace holdfast;

const char* const kScenes[] = {"rectangle_cut", "stool", "chair_assembly", "wave_cut"};
const SamplerResolution kResolutions[] = {SamplerResolution::coarse, SamplerResolution::medium,
                                          SamplerResolution::fine};

void BM_Sample(benchmark::State& state) {
  const std::string name = kScenes[state.range(0)];
  const Scene scene = load_scene(std::string(HOLDFAST_SOURCE_DIR) + "/examples/scenes/" + name + ".yaml");
  const RobotModel robot = load_urdf_file(scene.urdf_path.string());
  CandidateSamplerSettings settings;
  settings.resolution = kResolutions[state.range(1)];
  settings.threads = static_cast<int>(state.range(2));
  settings.seed = 1;
  const SamplerInputs inputs{scene.object, scene.environment, scene.task, &robot};
  SamplerCounts counts;
  for (auto _ : state) {
    const SampledCandidates out = sample_candidates(inputs, settings);
    counts = out.counts;
    benchmark::DoNotOptimize(out.candidates.data());
  }
  const double worker_s = counts.geometry_s + counts.ik_s + counts.collision_s + counts.torque_s + counts.access_s;
  state.SetLabel(name + "/" + std::string(to_string(settings.resolution)));
  state.counters["kept"] = static_cast<double>(counts.kept);
  state.counters["evaluated"] = static_cast<double>(counts.evaluated);
  state.counters["cand_per_s"] = counts.kept / counts.wall_s;
  state.counters["wall_s"] = counts.wall_s;
  state.counters["ik_share"] = counts.ik_s / worker_s;
  state.counters["collision_share"] = counts.collision_s / worker_s;
  state.counters["torque_share"] = counts.torque_s / worker_s;
  state.counters["ik_failures"] = static_cast<double>(counts.ik_failures);
  state.counters["collisions"] = static_cast<double>(counts.collisions);
  state.counters["torque_rej"] = static_cast<double>(counts.torque_rejections);
}

BENCHMARK(BM_Sample)
    ->ArgsProduct({{0, 1, 2, 3}, {0, 1, 2}, {2}})
    ->ArgNames({"scene", "resolution", "threads"})
    ->Iterations(1)
    ->Unit(benchmark::kSecond)
    ->UseRealTime();

}  // namespace

BENCHMARK_MAIN();
