// Arm motion planning (plan/arm_motion.hpp) on the stool scene: planning time and success rate
// over 20 random collision-free start/goal pairs per arm (seeded), the other arm at neutral, the
// board at its initial pose resting on its supports. One benchmark iteration plans all 20.
//
// Counters: success (fraction solved), searched (fraction whose straight segment collided, i.e.
// RRTConnect ran), mean/median/max planning time per motion (ms), mean collision checks per
// motion, mean waypoints and trajectory duration (s) of the solved motions.
#include <algorithm>
#include <cmath>
#include <random>
#include <string>
#include <vector>

#include <benchmark/benchmark.h>

#include "holdfast/model/scene_collision.hpp"
#include "holdfast/model/scene_loader.hpp"
#include "holdfast/plan/arm_motion.hpp"

namespace {

using namespace holdfast;

struct StoolMotionFixture {
  Scene scene;
  RobotModel robot;
  CollisionModel model;
  std::vector<AllowedPair> resting;
  Eigen::VectorXd q_neutral;

  StoolMotionFixture()
      : scene(load_scene(std::string(HOLDFAST_SOURCE_DIR) + "/examples/scenes/stool.yaml")),
        robot(load_urdf_file(scene.urdf_path.string())),
        model(make_scene_collision_model(robot, scene.object, scene.environment)) {
    resting = touch_pairs(object_body(model), environment_bodies(model));
    q_neutral = robot.zero_configuration();
    for (const ArmChain& arm : robot.arms()) set_arm_joint_values(arm, arm.neutral, q_neutral);
  }

  // `count` random collision-free (start, goal) pairs for `arm` (seeded, uniform in the
  // limits); with `blocked_only`, only pairs whose straight joint-space segment collides
  // (checked every 0.5 degree of the largest joint step: a selection filter, not a proof).
  std::vector<std::pair<ArmVector, ArmVector>> pairs(Arm arm, int count, std::uint64_t seed,
                                                     bool blocked_only) {
    const ArmChain& chain = robot.arms()[static_cast<std::size_t>(arm)];
    CollisionWorkspace ws(model);
    KinematicsWorkspace kin(robot);
    std::vector<Pose> poses;
    Eigen::VectorXd q = q_neutral;
    std::mt19937_64 rng(seed);
    const auto valid = [&](const ArmVector& c) {
      set_arm_joint_values(chain, c, q);
      forward_kinematics(robot, kin, q);
      scene_body_poses(model, kin, scene.initial.T_world_object, poses);
      return !in_collision(model, ws, poses, resting).colliding;
    };
    const auto sample_valid = [&] {
      for (;;) {
        ArmVector c;
        for (int i = 0; i < 7; ++i) {
          std::uniform_real_distribution<double> u(chain.lower[i], chain.upper[i]);
          c[i] = u(rng);
        }
        if (valid(c)) return c;
      }
    };
    const auto straight_free = [&](const ArmVector& a, const ArmVector& b) {
      const int n = static_cast<int>(std::ceil((b - a).cwiseAbs().maxCoeff() / 0.0087)) + 1;
      for (int k = 1; k < n; ++k) {
        if (!valid(a + (static_cast<double>(k) / n) * (b - a))) return false;
      }
      return true;
    };
    std::vector<std::pair<ArmVector, ArmVector>> out;
    while (static_cast<int>(out.size()) < count) {
      const ArmVector a = sample_valid();
      const ArmVector b = sample_valid();
      if (blocked_only && straight_free(a, b)) continue;
      out.emplace_back(a, b);
    }
    return out;
  }
};

StoolMotionFixture& fixture() {
  static StoolMotionFixture f;
  return f;
}

void BM_ArmMotion20Pairs(benchmark::State& state) {
  StoolMotionFixture& f = fixture();
  const Arm arm = state.range(0) == 0 ? Arm::left : Arm::right;
  ArmMotionSettings settings;
  settings.planning_time_s = 1.0;
  settings.simplify = state.range(1) != 0;
  const auto pairs = f.pairs(arm, 20, 2026, state.range(2) != 0);
  ArmMotionScene scene_state;
  scene_state.q_robot = f.q_neutral;
  scene_state.T_world_object = f.scene.initial.T_world_object;

  std::vector<double> times_ms;
  int solved = 0;
  int searched = 0;
  double checks = 0.0;
  double waypoints = 0.0;
  double duration_s = 0.0;
  int runs = 0;
  for (auto _ : state) {
    for (const auto& [q_start, q_goal] : pairs) {
      settings.seed = static_cast<std::uint64_t>(runs) + 1;
      const ArmMotionResult r = plan_arm_motion(f.robot, f.model, scene_state, arm, q_start,
                                                q_goal, f.resting, settings);
      ++runs;
      times_ms.push_back(1e3 * r.planning_s);
      checks += static_cast<double>(r.checks);
      if (r.solved()) {
        ++solved;
        waypoints += static_cast<double>(r.path.size());
        duration_s += r.duration_s;
        if (r.path.size() > 2) ++searched;
      }
    }
  }
  std::vector<double> sorted = times_ms;
  std::sort(sorted.begin(), sorted.end());
  double sum = 0.0;
  for (double t : sorted) sum += t;
  const double n = static_cast<double>(runs);
  state.counters["success"] = solved / n;
  state.counters["searched"] = searched / n;
  state.counters["mean_ms"] = sum / n;
  state.counters["median_ms"] = sorted[sorted.size() / 2];
  state.counters["max_ms"] = sorted.back();
  state.counters["checks"] = checks / n;
  state.counters["waypoints"] = solved > 0 ? waypoints / solved : 0.0;
  state.counters["traj_s"] = solved > 0 ? duration_s / solved : 0.0;
}
// Args: arm (0 left, 1 right), simplification (1 on, 0 off), pairs (0 any, 1 only pairs whose
// straight segment collides).
BENCHMARK(BM_ArmMotion20Pairs)
    ->ArgNames({"arm", "simplify", "blocked"})
    ->Args({0, 1, 0})
    ->Args({1, 1, 0})
    ->Args({0, 0, 0})
    ->Args({0, 1, 1})
    ->Args({1, 1, 1})
    ->Args({0, 0, 1})
    ->Iterations(1)
    ->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
