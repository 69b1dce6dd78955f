// Cost of the dynamic execution check's physics core (issue 10): wall time, right-hand-side
// evaluations and steps per simulated second for the hand-statics cases of
// shared/notes/simbody-contact.md, and CVODE against Simbody's own integrators on one case.
// Run: build-*/bench/holdfast_bench_execute --benchmark_counters_tabular=true
#include <benchmark/benchmark.h>

#include "execute/hand_statics_scenes.hpp"
#include "holdfast/execute/simulation.hpp"

namespace {

using namespace holdfast;
using namespace holdfast::test;

void run_case(benchmark::State& st, const PhysicsScene& scene, double duration_s,
              IntegratorKind kind) {
  IntegratorSettings settings;
  settings.kind = kind;
  SimulationResult last;
  for (auto _ : st) {
    last = simulate(scene, settings, duration_s);
    benchmark::DoNotOptimize(last.trajectory.data());
  }
  st.counters["rhs_per_sim_s"] = static_cast<double>(last.counts.rhs_evaluations) / duration_s;
  st.counters["steps_per_sim_s"] = static_cast<double>(last.counts.steps) / duration_s;
  st.counters["wall_ms_per_sim_s"] = 1e3 * last.counts.wall_time_s / duration_s;
  st.counters["drift_mm"] = 1e3 * last.max_translation_drift_m;
  st.counters["rot_deg"] = last.max_rotation_drift_rad * 180.0 / M_PI;
  st.counters["failed"] = last.status == SimulationStatus::Completed ? 0.0 : 1.0;
}

void BM_Resting(benchmark::State& st) { run_case(st, table_scene(0.0), 1.0, IntegratorKind::Cvode); }
void BM_Overhang(benchmark::State& st) {
  run_case(st, table_scene(kTableHalf - 0.05), 1.0, IntegratorKind::Cvode);
}
void BM_ComBeyondEdgeTips(benchmark::State& st) {
  run_case(st, table_scene(kTableHalf + 0.05), 0.5, IntegratorKind::Cvode);
}
void BM_Push(benchmark::State& st) {
  run_case(st, push_scene(st.range(0) / 100.0), 1.0, IntegratorKind::Cvode);
}
void BM_Press(benchmark::State& st) {
  run_case(st, press_scene(st.range(0) / 100.0), 1.0, IntegratorKind::Cvode);
}
void BM_Pinch(benchmark::State& st) {
  run_case(st, pinch_scene(st.range(0) / 100.0), 1.0, IntegratorKind::Cvode);
}
// The cross-check case: the push that slides (1.03), 0.5 s, three integrators.
void BM_IntegratorCrossCheck(benchmark::State& st) {
  const auto kind = static_cast<IntegratorKind>(st.range(0));
  run_case(st, push_scene(1.03), 0.5, kind);
  st.SetLabel(kind == IntegratorKind::Cvode           ? "CVODE"
              : kind == IntegratorKind::SimbodyCPodes ? "Simbody CPodes"
                                                      : "Simbody RungeKuttaMerson");
}

BENCHMARK(BM_Resting)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Overhang)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_ComBeyondEdgeTips)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Push)->Arg(97)->Arg(103)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Press)->Arg(97)->Arg(103)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Pinch)->Arg(97)->Arg(103)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_IntegratorCrossCheck)
    ->Arg(static_cast<int>(IntegratorKind::Cvode))
    ->Arg(static_cast<int>(IntegratorKind::SimbodyCPodes))
    ->Arg(static_cast<int>(IntegratorKind::SimbodyRungeKuttaMerson))
    ->Unit(benchmark::kMillisecond)
    ->Iterations(1);

}  // namespace

BENCHMARK_MAIN();
