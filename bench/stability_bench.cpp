// Stability check (Eq. 2) timings: verdict only for 4, 8 and 16 point contacts (k = 8), the
// margin LP and the min-norm forces. A fixed random set of 512 problems per size (seeded):
// a board on table-patch vertices (half the points), against a wall (a quarter) and pinched by
// bounded gripper pads (a quarter), under a random operation force of 2-400 N (log-uniform, so
// that every size has stable and unstable instances) at a random point.
// Reported: Google Benchmark's mean time per call, and `median_us`, the median of the
// individually timed calls over the run; `stable_share` the fraction of stable verdicts.
// BM_StabilityVerdictFrictionModel/N/M: the same problems with their points grouped into
// patches (table, wall, each pad side), verdict only, under friction model M (0 corners,
// 1 patch, 2 twist, 3 pressure; settings.hpp).

#include <algorithm>
#include <chrono>
#include <cmath>
#include <random>
#include <vector>

#include <benchmark/benchmark.h>

#include "holdfast/plan/stability.hpp"

namespace {

using holdfast::PointContact;
using holdfast::StabilityProblem;

std::vector<StabilityProblem> make_problems(int contacts, int count) {
  std::mt19937_64 rng(1234 + contacts);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::vector<StabilityProblem> out;
  for (int q = 0; q < count; ++q) {
    StabilityProblem p;
    p.mass_kg = 0.5 + u(rng);
    p.com_m = {0.0, 0.0, 0.01};
    for (int i = 0; i < contacts; ++i) {
      PointContact c;
      const int kind = (i % 4 < 2) ? 0 : (i % 4 == 2 ? 1 : 2);
      if (kind == 0) {  // table patch vertex
        c.position_m = {-0.15 + 0.3 * u(rng), -0.1 + 0.2 * u(rng), 0.0};
        c.normal = {0.0, 0.0, 1.0};
        c.mu = 0.3 + 0.3 * u(rng);
      } else if (kind == 1) {  // wall of an L-structure
        c.position_m = {-0.15, -0.1 + 0.2 * u(rng), 0.02 * u(rng)};
        c.normal = {1.0, 0.0, 0.0};
        c.mu = 0.3 + 0.3 * u(rng);
      } else {  // gripper pad
        const double side = (i / 4) % 2 == 0 ? 1.0 : -1.0;
        c.position_m = {0.1 * u(rng), side * 0.1, 0.01};
        c.normal = {0.0, -side, 0.0};
        c.mu = 0.8;
        c.max_normal_force_N = 20.0 + 20.0 * u(rng);
      }
      p.contacts.push_back(c);
    }
    const double magnitude = std::exp(std::log(2.0) + (std::log(400.0) - std::log(2.0)) * u(rng));
    Eigen::Vector3d dir(u(rng) - 0.5, u(rng) - 0.5, -u(rng));
    p.wrench_at_point.force_N = magnitude * dir.normalized();
    p.point_m = {-0.2 + 0.5 * u(rng), -0.1 + 0.2 * u(rng), 0.02};
    out.push_back(p);
  }
  return out;
}

// The problems' points grouped into patches by their normal (one patch per normal).
std::vector<StabilityProblem> with_patches(std::vector<StabilityProblem> problems) {
  for (StabilityProblem& p : problems)
    for (PointContact& c : p.contacts)
      c.patch = c.normal.z() > 0.5 ? 0 : c.normal.x() > 0.5 ? 1 : c.normal.y() > 0.0 ? 2 : 3;
  return problems;
}

void run_checks(benchmark::State& state, holdfast::StabilityQuery query,
                const holdfast::StabilitySettings& settings = {}, bool patches = false) {
  const int contacts = static_cast<int>(state.range(0));
  const std::vector<StabilityProblem> problems =
      patches ? with_patches(make_problems(contacts, 512)) : make_problems(contacts, 512);
  holdfast::StabilityWorkspace workspace(16, 8);
  std::vector<double> times_us;
  times_us.reserve(1 << 20);
  std::size_t i = 0;
  long stable = 0, calls = 0;
  for (auto _ : state) {
    const StabilityProblem& p = problems[i++ % problems.size()];
    const auto t0 = std::chrono::steady_clock::now();
    const holdfast::StabilityResult r = holdfast::check_stability(p, settings, workspace, query);
    const auto t1 = std::chrono::steady_clock::now();
    benchmark::DoNotOptimize(r.status);
    stable += r.stable() ? 1 : 0;
    ++calls;
    if (times_us.size() < times_us.capacity())
      times_us.push_back(std::chrono::duration<double, std::micro>(t1 - t0).count());
  }
  if (!times_us.empty()) {
    std::nth_element(times_us.begin(), times_us.begin() + times_us.size() / 2, times_us.end());
    state.counters["median_us"] = times_us[times_us.size() / 2];
  }
  state.counters["stable_share"] = calls > 0 ? static_cast<double>(stable) / calls : 0.0;
}

void BM_StabilityVerdict(benchmark::State& state) { run_checks(state, {false, false}); }
void BM_StabilityMargin(benchmark::State& state) { run_checks(state, {false, true}); }
void BM_StabilityMinNormForces(benchmark::State& state) { run_checks(state, {true, false}); }
void BM_StabilityVerdictFrictionModel(benchmark::State& state) {
  holdfast::StabilitySettings settings;
  const holdfast::FrictionModel models[] = {holdfast::FrictionModel::corners,
                                            holdfast::FrictionModel::patch,
                                            holdfast::FrictionModel::twist,
                                            holdfast::FrictionModel::pressure};
  settings.friction_model = models[state.range(1)];
  run_checks(state, {false, false}, settings, true);
}

BENCHMARK(BM_StabilityVerdict)->Arg(4)->Arg(8)->Arg(16)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_StabilityMargin)->Arg(4)->Arg(8)->Arg(16)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_StabilityMinNormForces)->Arg(4)->Arg(8)->Arg(16)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_StabilityVerdictFrictionModel)
    ->ArgsProduct({{8, 16}, {0, 1, 2, 3}})
    ->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
