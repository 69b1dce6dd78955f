// Graph building (FindStableConfigs over a 28-operation task: naive Alg. 2 vs containment Alg. 3),
// containment graph build, operation graph search, baseline, on the synthetic board candidates
// (tests/plan/synthetic_board.hpp) at ~1172 and ~20,000 candidates, and the containment graph
// build on the sampled candidates of rectangle_cut and stool at 20,000 (sampled once, 2 threads,
// seed 1: the sets `holdfast bench --sizes 20000` uses). Single-threaded.
//
// Counters: solves (stability checks over all operations), stable (column entries), changes
// (configuration changes of the plan), weight (total contact changes).

#include <benchmark/benchmark.h>

#include <chrono>
#include <map>
#include <memory>

#include "holdfast/model/robot_model.hpp"
#include "holdfast/model/scene_loader.hpp"
#include "holdfast/plan/baseline.hpp"
#include "holdfast/plan/containment.hpp"
#include "holdfast/plan/find_stable.hpp"
#include "holdfast/plan/operation_graph.hpp"
#include "holdfast/plan/sampler.hpp"
#include "plan/synthetic_board.hpp"

namespace {

using namespace holdfast;

const testing::SyntheticBoard& board_of(int target) {
  static std::map<int, std::unique_ptr<testing::SyntheticBoard>> boards;  // bench-local cache
  auto& slot = boards[target];
  if (!slot) {
    slot = std::make_unique<testing::SyntheticBoard>(
        testing::make_synthetic_board(testing::synthetic_spec_for(target)));
  }
  return *slot;
}

std::vector<std::vector<int>> columns_of(const std::vector<StableSet>& sets) {
  std::vector<std::vector<int>> columns;
  for (const StableSet& s : sets) columns.push_back(s.indices);
  return columns;
}

Candidate q0_of(const testing::SyntheticBoard& board) {
  Candidate q0 = board.candidates.front();
  q0.profile.robot.clear();
  return q0;
}

void BM_ContainmentGraphBuild(benchmark::State& state) {
  const auto& board = board_of(static_cast<int>(state.range(0)));
  ContainmentStats stats;
  std::int64_t relations = 0;
  for (auto _ : state) {
    const ContainmentGraph g = ContainmentGraph::build(board.candidates);
    stats = g.stats();
    benchmark::DoNotOptimize(stats.build_s);
    state.PauseTiming();
    relations = g.count_relations();
    state.ResumeTiming();
  }
  state.counters["candidates"] = static_cast<double>(board.candidates.size());
  state.counters["env_profiles"] = stats.environment_profiles;
  state.counters["robot_profiles"] = stats.robot_profiles;
  state.counters["relations"] = static_cast<double>(relations);
}

const char* const kScenes[] = {"rectangle_cut", "stool"};

// range(0): index into kScenes; range(1): candidates target.
void BM_ContainmentGraphBuildScene(benchmark::State& state) {
  const std::string name = kScenes[state.range(0)];
  const Scene scene =
      load_scene(std::string(HOLDFAST_SOURCE_DIR) + "/examples/scenes/" + name + ".yaml");
  const RobotModel robot = load_urdf_file(scene.urdf_path.string());
  CandidateSamplerSettings sampler;
  sampler.resolution = SamplerResolution::fine;  // as `holdfast bench --sizes N`
  sampler.target_count = static_cast<std::size_t>(state.range(1));
  sampler.seed = 1;
  sampler.threads = 2;
  sampler.friction_edges = scene.settings.stability.friction_edges;
  const SampledCandidates sampled = sample_candidates(
      SamplerInputs{scene.object, scene.environment, scene.task, &robot}, sampler);
  ContainmentStats stats;
  for (auto _ : state) {
    const ContainmentGraph g = ContainmentGraph::build(sampled.candidates);
    stats = g.stats();
    benchmark::DoNotOptimize(stats.build_s);
  }
  state.SetLabel(name);
  state.counters["candidates"] = static_cast<double>(sampled.candidates.size());
  state.counters["env_profiles"] = stats.environment_profiles;
  state.counters["env_pair_tests"] = static_cast<double>(stats.environment_pair_tests);
}

// range(0): candidates target; range(1): 0 naive, 1 containment random, 2 containment middle,
// 3 containment walk.
void BM_GraphBuild(benchmark::State& state) {
  const auto& board = board_of(static_cast<int>(state.range(0)));
  const int n = static_cast<int>(board.candidates.size());
  const int m = static_cast<int>(board.operations.size());
  FindStableSettings settings;
  settings.method = state.range(1) == 0 ? FindStableMethod::naive : FindStableMethod::containment;
  const PickOrder picks[] = {PickOrder::walk, PickOrder::random, PickOrder::middle,
                             PickOrder::walk};
  settings.pick = picks[state.range(1)];
  const ContainmentGraph graph = ContainmentGraph::build(board.candidates);
  const OperationVerdictFn verdict = make_stability_verdict(
      board.candidates, board.faces, board.mass, board.operations, StabilitySettings{});
  int solves = 0, stable = 0;
  for (auto _ : state) {
    const std::vector<StableSet> sets =
        find_stable_columns(n, m, verdict, &graph, board.accessible, settings);
    solves = stable = 0;
    for (const StableSet& s : sets) {
      solves += s.solves;
      stable += static_cast<int>(s.indices.size());
    }
  }
  state.SetLabel(settings.method == FindStableMethod::naive
                     ? std::string("naive")
                     : std::string("containment/") + to_string(settings.pick));
  state.counters["candidates"] = n;
  state.counters["solves"] = solves;
  state.counters["stable"] = stable;
}

void BM_Search(benchmark::State& state) {
  const auto& board = board_of(static_cast<int>(state.range(0)));
  const int n = static_cast<int>(board.candidates.size());
  const ContainmentGraph graph = ContainmentGraph::build(board.candidates);
  const OperationVerdictFn verdict = make_stability_verdict(
      board.candidates, board.faces, board.mass, board.operations, StabilitySettings{});
  const auto sets = find_stable_columns(n, static_cast<int>(board.operations.size()), verdict,
                                        &graph, board.accessible, FindStableSettings{});
  const auto columns = columns_of(sets);
  SearchResult result;
  for (auto _ : state) {
    const OperationGraph og(board.candidates, q0_of(board), columns);
    result = og.search();
    benchmark::DoNotOptimize(result.total_weight);
  }
  const OperationGraph og(board.candidates, q0_of(board), columns);
  const SearchResult base = plan_baseline(og);
  state.counters["candidates"] = n;
  state.counters["changes"] = result.configuration_changes;
  state.counters["weight"] = result.total_weight;
  state.counters["baseline_changes"] = base.configuration_changes;
  state.counters["baseline_weight"] = base.total_weight;
  state.counters["found"] = result.found() ? 1 : 0;
}

// Everything after sampling: containment graph + columns (containment, middle) + search.
void BM_TotalPlanning(benchmark::State& state) {
  const auto& board = board_of(static_cast<int>(state.range(0)));
  const int n = static_cast<int>(board.candidates.size());
  const int m = static_cast<int>(board.operations.size());
  double containment_s = 0, columns_s = 0, search_s = 0;
  int solves = 0;
  for (auto _ : state) {
    const auto t0 = std::chrono::steady_clock::now();
    const ContainmentGraph graph = ContainmentGraph::build(board.candidates);
    const auto t1 = std::chrono::steady_clock::now();
    const OperationVerdictFn verdict = make_stability_verdict(
        board.candidates, board.faces, board.mass, board.operations, StabilitySettings{});
    const auto sets =
        find_stable_columns(n, m, verdict, &graph, board.accessible, FindStableSettings{});
    const auto t2 = std::chrono::steady_clock::now();
    const OperationGraph og(board.candidates, q0_of(board), columns_of(sets));
    const SearchResult r = og.search();
    benchmark::DoNotOptimize(r.total_weight);
    const auto t3 = std::chrono::steady_clock::now();
    containment_s = std::chrono::duration<double>(t1 - t0).count();
    columns_s = std::chrono::duration<double>(t2 - t1).count();
    search_s = std::chrono::duration<double>(t3 - t2).count();
    solves = 0;
    for (const auto& s : sets) solves += s.solves;
  }
  state.counters["candidates"] = n;
  state.counters["containment_s"] = containment_s;
  state.counters["columns_s"] = columns_s;
  state.counters["search_s"] = search_s;
  state.counters["solves"] = solves;
}

BENCHMARK(BM_ContainmentGraphBuild)->Arg(1172)->Arg(20000)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_ContainmentGraphBuildScene)
    ->Args({0, 20000})->Args({1, 20000})->Unit(benchmark::kMillisecond);
BENCHMARK(BM_GraphBuild)
    ->Args({1172, 0})->Args({1172, 1})->Args({1172, 2})->Args({1172, 3})
    ->Args({20000, 0})->Args({20000, 1})->Args({20000, 2})->Args({20000, 3})
    ->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Search)->Arg(1172)->Arg(20000)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_TotalPlanning)->Arg(1172)->Arg(20000)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
