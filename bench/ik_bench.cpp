// IK benchmark on the project's Baxter (robots/baxter/baxter.urdf): 1,000 reachable targets per
// arm, each the FK of a joint vector drawn uniformly within the limits (seeded), solved from the
// default start (middle of the joint ranges) with default IkSettings.
// Counters: success_rate (solved / 1,000), median_us / p95_us / mean_us per solve (wall clock)
// and cpu_median_us / cpu_p95_us / cpu_mean_us (this thread's CPU time, robust to a loaded
// machine), mean attempts and iterations per solve. Run: build-xxx/bench/holdfast_bench_ik

#include <algorithm>
#include <chrono>
#include <random>
#include <string>
#include <vector>

#include <time.h>

#include <benchmark/benchmark.h>

#include "holdfast/model/inverse_kinematics.hpp"
#include "holdfast/model/kinematics.hpp"
#include "holdfast/model/robot_model.hpp"

namespace {

using holdfast::ArmChain;
using holdfast::ArmVector;
using holdfast::Pose;

constexpr int kTargets = 1000;

// CPU time of this thread (us): per-solve figures that do not depend on the machine's load.
double thread_cpu_us() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) * 1e6 + static_cast<double>(ts.tv_nsec) * 1e-3;
}

const holdfast::RobotModel& baxter() {
  static const holdfast::RobotModel model =
      holdfast::load_urdf_file(std::string(HOLDFAST_SOURCE_DIR) + "/robots/baxter/baxter.urdf");
  return model;
}

std::vector<Pose, Eigen::aligned_allocator<Pose>> make_targets(const ArmChain& arm,
                                                                std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::vector<Pose, Eigen::aligned_allocator<Pose>> targets;
  for (int k = 0; k < kTargets; ++k) {
    ArmVector q;
    for (int i = 0; i < ArmChain::kDof; ++i) {
      std::uniform_real_distribution<double> dist(arm.lower(i), arm.upper(i));
      q(i) = dist(rng);
    }
    targets.push_back(holdfast::arm_tip_pose(arm, q));
  }
  return targets;
}

// One iteration = the 1,000 targets; per-solve times measured individually for the median.
void BM_IkSuccessRate(benchmark::State& state) {
  const ArmChain& arm = baxter().arm(state.range(0) == 0 ? "left" : "right");
  const auto targets = make_targets(arm, 2026);
  const holdfast::IkSettings settings;
  std::vector<double> times_us, cpu_us;
  int solved = 0;
  long attempts = 0, iterations = 0;
  for (auto _ : state) {
    times_us.clear();
    cpu_us.clear();
    solved = 0;
    attempts = iterations = 0;
    for (const Pose& target : targets) {
      const auto t0 = std::chrono::steady_clock::now();
      const double c0 = thread_cpu_us();
      const holdfast::IkResult result = holdfast::solve_ik(arm, target, settings);
      const double c1 = thread_cpu_us();
      const auto t1 = std::chrono::steady_clock::now();
      times_us.push_back(std::chrono::duration<double, std::micro>(t1 - t0).count());
      cpu_us.push_back(c1 - c0);
      solved += result.solved() ? 1 : 0;
      attempts += result.attempts;
      iterations += result.iterations;
      benchmark::DoNotOptimize(result.q);
    }
  }
  std::vector<double> sorted = times_us;
  std::sort(sorted.begin(), sorted.end());
  double sum = 0.0;
  for (double t : sorted) sum += t;
  std::vector<double> cpu_sorted = cpu_us;
  std::sort(cpu_sorted.begin(), cpu_sorted.end());
  double cpu_sum = 0.0;
  for (double t : cpu_sorted) cpu_sum += t;
  state.counters["cpu_median_us"] = cpu_sorted[cpu_sorted.size() / 2];
  state.counters["cpu_p95_us"] = cpu_sorted[cpu_sorted.size() * 95 / 100];
  state.counters["cpu_mean_us"] = cpu_sum / static_cast<double>(cpu_sorted.size());
  state.counters["success_rate"] = static_cast<double>(solved) / kTargets;
  state.counters["median_us"] = sorted[sorted.size() / 2];
  state.counters["p95_us"] = sorted[sorted.size() * 95 / 100];
  state.counters["max_us"] = sorted.back();
  state.counters["mean_us"] = sum / static_cast<double>(sorted.size());
  state.counters["attempts_per_solve"] = static_cast<double>(attempts) / kTargets;
  state.counters["iterations_per_solve"] = static_cast<double>(iterations) / kTargets;
  state.SetLabel(arm.name + " arm, " + std::to_string(kTargets) + " targets");
}
BENCHMARK(BM_IkSuccessRate)->Arg(0)->Arg(1)->Iterations(1)->Unit(benchmark::kMillisecond);

// Throughput: one solve per iteration, cycling through the targets.
void BM_IkSolve(benchmark::State& state) {
  const ArmChain& arm = baxter().arm("left");
  const auto targets = make_targets(arm, 7);
  std::size_t k = 0;
  for (auto _ : state) {
    const holdfast::IkResult result = holdfast::solve_ik(arm, targets[k], holdfast::IkSettings{});
    benchmark::DoNotOptimize(result.q);
    k = (k + 1) % targets.size();
  }
}
BENCHMARK(BM_IkSolve)->Unit(benchmark::kMicrosecond);

// The fast FK + Jacobian of one arm (the inner step of IK).
void BM_ArmTipPoseAndJacobian(benchmark::State& state) {
  const ArmChain& arm = baxter().arm("left");
  ArmVector q;
  q << 0.1, -0.5, 0.2, 1.0, -0.3, 0.9, 0.4;
  Pose T;
  holdfast::ArmJacobian J;
  for (auto _ : state) {
    holdfast::arm_tip_pose_and_jacobian(arm, q, T, J);
    benchmark::DoNotOptimize(J);
    q(0) += 1e-9;
  }
}
BENCHMARK(BM_ArmTipPoseAndJacobian);

// Whole-tree FK of the 41-link robot.
void BM_ForwardKinematicsTree(benchmark::State& state) {
  const holdfast::RobotModel& model = baxter();
  holdfast::KinematicsWorkspace ws(model);
  Eigen::VectorXd q = model.zero_configuration();
  for (auto _ : state) {
    holdfast::forward_kinematics(model, ws, q);
    benchmark::DoNotOptimize(ws.T_world_link.data());
    q(0) += 1e-9;
  }
}
BENCHMARK(BM_ForwardKinematicsTree);

}  // namespace

BENCHMARK_MAIN();
