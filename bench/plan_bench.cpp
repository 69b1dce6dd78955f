// Total planning time (plan_task, Alg. 1: sampling + operation graph + search + every
// configuration change's arm motions) for the example tasks at the fine (~1172) size, with
// the per-stage split as counters (seconds), and the plan's figures (candidates, changes,
// removed links, motions). The target is <= 2 s per task on this machine; the paper
// reports 115-138 s total planning. Speed is reported here, never asserted in tests.
//
//   holdfast_bench_plan [--benchmark_repetitions=3] [--benchmark_filter=stool]
// Each iteration is one whole plan_task run (seconds long), so one iteration per run.

#include <benchmark/benchmark.h>

#include <string>

#include "holdfast/model/robot_model.hpp"
#include "holdfast/model/scene_loader.hpp"
#include "holdfast/plan/planner.hpp"

namespace {

using namespace holdfast;

const char* const kTasks[] = {"rectangle_cut", "stool", "chair_assembly", "wave_cut", "stool_on_stand"};

double stage_s(const PlanStatistics& stats, const char* stage) {
  double seconds = 0.0;
  for (const StageTime& t : stats.stage_times) {
    if (t.stage == stage) seconds += t.seconds;
  }
  return seconds;
}

void BM_PlanTask(benchmark::State& state) {
  const std::string task = kTasks[state.range(0)];
  const Scene scene =
      load_scene(std::string(HOLDFAST_SOURCE_DIR) + "/examples/scenes/" + task + ".yaml");
  const RobotModel robot = load_urdf_file(scene.urdf_path.string());
  PlannerOptions options;
  options.resolution = SamplerResolution::fine;
  options.threads = static_cast<int>(state.range(1));
  PlanResult result;
  for (auto _ : state) {
    result = plan_task(scene, robot, options);
    benchmark::DoNotOptimize(result.plan.configurations.data());
  }
  const PlanStatistics& s = result.plan.statistics;
  state.counters["planned"] = result.ok() ? 1 : 0;
  state.counters["candidates"] = s.candidates;
  state.counters["changes"] = s.configuration_changes;
  state.counters["baseline"] = s.baseline_changes;
  state.counters["removed_links"] = s.removed_links;
  state.counters["motions"] = s.motions;
  state.counters["solves"] = static_cast<double>(s.stability_solves);
  state.counters["sample_s"] = stage_s(s, "sample");
  state.counters["graph_s"] = stage_s(s, "graph");
  state.counters["search_s"] = stage_s(s, "search");
  state.counters["motion_s"] = stage_s(s, "motion");
  state.counters["total_s"] = s.total_s;
  state.SetLabel(task + (result.ok() ? "" : std::string(" (") + to_string(result.status) + ")"));
}
// Arguments: task index, threads.
BENCHMARK(BM_PlanTask)
    ->ArgsProduct({{0, 1, 2, 3, 4}, {2}})
    ->Iterations(1)
    ->Unit(benchmark::kSecond)
    ->UseRealTime();

}  // namespace

BENCHMARK_MAIN();
