// Full-robot collision checks against the stool scene (examples/scenes/stool.yaml): the
// project's Baxter, the stool board resting where the scene puts it, the table and the L
// structure. Random in-limit arm configurations (both arms, fingers random, fixed seed).
//
//   BM_FullCheck      forward kinematics + body poses + in_collision (what a validity checker does)
//   BM_FullCheckNearNeutral  the same at neutral +- 0.4 rad (mostly collision-free states)
//   BM_ForwardKinematics  forward kinematics + body poses only
//   BM_CollisionQuery in_collision only, on precomputed poses
//   BM_MinDistance    min_distance over the non-allowed pairs, on precomputed poses
// Counters: checks/s (items_per_second), the colliding share of the configurations, and heap
// allocations per query (operator new is counted in this program).

#include <algorithm>
#include <atomic>
#include <cstdio>
#include <cstdlib>
#include <new>
#include <random>
#include <string>
#include <vector>

#include <benchmark/benchmark.h>

#include "holdfast/model/collision.hpp"
#include "holdfast/model/kinematics.hpp"
#include "holdfast/model/robot_model.hpp"
#include "holdfast/model/scene_collision.hpp"
#include "holdfast/model/scene_loader.hpp"

namespace {
std::atomic<long> g_allocations{0};
}  // namespace

void* operator new(std::size_t size) {
  g_allocations.fetch_add(1, std::memory_order_relaxed);
  if (void* p = std::malloc(size == 0 ? 1 : size)) return p;
  throw std::bad_alloc();
}
void operator delete(void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }

namespace holdfast {
namespace {

struct StoolFixture {
  Scene scene;
  RobotModel robot;
  CollisionModel model;
  std::vector<AllowedPair> resting;  // the board on its supports: intended contacts
  std::vector<Eigen::VectorXd> configurations;
  std::vector<std::vector<Pose>> poses;  // per configuration
  // Neutral +- 0.4 rad per arm joint (clamped to the limits): mostly collision-free, like the
  // states a motion planner checks around working poses.
  std::vector<Eigen::VectorXd> near_neutral;

  StoolFixture()
      : scene(load_scene(std::string(HOLDFAST_SOURCE_DIR) + "/examples/scenes/stool.yaml")),
        robot(load_urdf_file(scene.urdf_path.string())),
        model(make_scene_collision_model(robot, scene.object, scene.environment)) {
    resting = touch_pairs(object_body(model), environment_bodies(model));
    // A robot link that collides with the environment at the neutral pose (e.g. the pedestal
    // with a table placed into it) would make every configuration collide: such pairs are
    // ignored here, and printed, so the benchmark measures real work.
    {
      KinematicsWorkspace kinematics(robot);
      Eigen::VectorXd q = robot.zero_configuration();
      ArmVector neutral;
      neutral << 0.0, -0.55, 0.0, 0.75, 0.0, 1.26, 0.0;
      for (const ArmChain& arm : robot.arms()) set_arm_joint_values(arm, neutral, q);
      forward_kinematics(robot, kinematics, q);
      std::vector<Pose> p;
      scene_body_poses(model, kinematics, scene.initial.T_world_object, p);
      CollisionWorkspace ws(model);
      for (const CollidingPair& c : all_collisions(model, ws, p, resting)) {
        if (model.body(c.body_a).group == CollisionGroup::kRobotLink &&
            model.body(c.body_b).group == CollisionGroup::kEnvironment) {
          std::fprintf(stderr,
                       "collision_bench: %s collides with %s at the neutral pose (%.4f m); "
                       "ignoring that pair\n",
                       c.name_a.c_str(), c.name_b.c_str(), c.signed_distance_m);
          resting.push_back({c.body_a, c.body_b, PairRule::kIgnore});
        }
      }
    }
    std::mt19937_64 rng(2024);
    const Eigen::VectorXd lower = robot.lower_limits(), upper = robot.upper_limits();
    KinematicsWorkspace kinematics(robot);
    for (int k = 0; k < 1000; ++k) {
      Eigen::VectorXd q = robot.zero_configuration();
      for (const ArmChain& arm : robot.arms()) {
        ArmVector q_arm;
        for (int j = 0; j < ArmChain::kDof; ++j) {
          q_arm[j] = std::uniform_real_distribution<double>(arm.lower[j], arm.upper[j])(rng);
        }
        set_arm_joint_values(arm, q_arm, q);
        for (const int f : arm.finger_joints) {
          const Joint& joint = robot.joint(f);
          q[joint.q_index] =
              std::uniform_real_distribution<double>(lower[joint.q_index], upper[joint.q_index])(rng);
        }
      }
      apply_mimic_joints(robot, q);
      configurations.push_back(q);
      forward_kinematics(robot, kinematics, q);
      std::vector<Pose> p;
      scene_body_poses(model, kinematics, scene.initial.T_world_object, p);
      poses.push_back(std::move(p));
    }
    ArmVector neutral;
    neutral << 0.0, -0.55, 0.0, 0.75, 0.0, 1.26, 0.0;
    for (int k = 0; k < 1000; ++k) {
      Eigen::VectorXd q = robot.zero_configuration();
      for (const ArmChain& arm : robot.arms()) {
        ArmVector q_arm;
        for (int j = 0; j < ArmChain::kDof; ++j) {
          q_arm[j] = std::clamp(neutral[j] + std::uniform_real_distribution<double>(-0.4, 0.4)(rng),
                                arm.lower[j], arm.upper[j]);
        }
        set_arm_joint_values(arm, q_arm, q);
      }
      near_neutral.push_back(q);
    }
  }
};

const StoolFixture& fixture() {
  static const StoolFixture f;
  return f;
}

// One full check per iteration (FK, body poses, FCL query) over a cycle of configurations.
void run_full_checks(benchmark::State& state, const std::vector<Eigen::VectorXd>& configurations,
                     const std::vector<AllowedPair>& allowed) {
  const StoolFixture& f = fixture();
  KinematicsWorkspace kinematics(f.robot);
  CollisionWorkspace ws(f.model);
  std::vector<Pose> poses = f.model.default_poses();
  std::size_t k = 0;
  long colliding = 0, checks = 0;
  const long allocations_before = g_allocations.load();
  for (auto _ : state) {
    forward_kinematics(f.robot, kinematics, configurations[k]);
    scene_body_poses(f.model, kinematics, f.scene.initial.T_world_object, poses);
    const CollisionResult r = in_collision(f.model, ws, poses, allowed);
    benchmark::DoNotOptimize(r);
    colliding += r.colliding ? 1 : 0;
    ++checks;
    k = (k + 1) % configurations.size();
  }
  state.SetItemsProcessed(checks);
  state.counters["colliding_share"] = static_cast<double>(colliding) / static_cast<double>(checks);
  state.counters["allocs_per_check"] =
      static_cast<double>(g_allocations.load() - allocations_before) / static_cast<double>(checks);
}

void BM_FullCheck(benchmark::State& state) {
  run_full_checks(state, fixture().configurations, fixture().resting);
}
BENCHMARK(BM_FullCheck);

void BM_FullCheckNearNeutral(benchmark::State& state) {
  run_full_checks(state, fixture().near_neutral, fixture().resting);
}
BENCHMARK(BM_FullCheckNearNeutral);

// The same without the resting board's intended contact being measured: the board removed
// from the query by ignoring its pairs with the supports (what FCL costs for the robot alone).
void BM_FullCheckNearNeutralBoardIgnored(benchmark::State& state) {
  std::vector<AllowedPair> ignored = fixture().resting;
  for (AllowedPair& p : ignored) p.rule = PairRule::kIgnore;
  run_full_checks(state, fixture().near_neutral, ignored);
}
BENCHMARK(BM_FullCheckNearNeutralBoardIgnored);

void BM_ForwardKinematics(benchmark::State& state) {
  const StoolFixture& f = fixture();
  KinematicsWorkspace kinematics(f.robot);
  std::vector<Pose> poses = f.model.default_poses();
  std::size_t k = 0;
  long n = 0;
  for (auto _ : state) {
    forward_kinematics(f.robot, kinematics, f.configurations[k]);
    scene_body_poses(f.model, kinematics, f.scene.initial.T_world_object, poses);
    benchmark::DoNotOptimize(poses.data());
    ++n;
    k = (k + 1) % f.configurations.size();
  }
  state.SetItemsProcessed(n);
}
BENCHMARK(BM_ForwardKinematics);

void BM_CollisionQuery(benchmark::State& state) {
  const StoolFixture& f = fixture();
  CollisionWorkspace ws(f.model);
  std::size_t k = 0;
  long n = 0;
  const long allocations_before = g_allocations.load();
  for (auto _ : state) {
    const CollisionResult r = in_collision(f.model, ws, f.poses[k], f.resting);
    benchmark::DoNotOptimize(r);
    ++n;
    k = (k + 1) % f.poses.size();
  }
  state.SetItemsProcessed(n);
  state.counters["allocs_per_check"] =
      static_cast<double>(g_allocations.load() - allocations_before) / static_cast<double>(n);
}
BENCHMARK(BM_CollisionQuery);

// Only the collision-free configurations: the query must look at every candidate pair.
void BM_CollisionQueryFreeOnly(benchmark::State& state) {
  const StoolFixture& f = fixture();
  CollisionWorkspace ws(f.model);
  std::vector<std::size_t> free;
  for (std::size_t k = 0; k < f.poses.size(); ++k) {
    if (!in_collision(f.model, ws, f.poses[k], f.resting).colliding) free.push_back(k);
  }
  if (free.empty()) {
    state.SkipWithError("no collision-free configuration");
    return;
  }
  std::size_t i = 0;
  long n = 0;
  for (auto _ : state) {
    const CollisionResult r = in_collision(f.model, ws, f.poses[free[i]], f.resting);
    benchmark::DoNotOptimize(r);
    ++n;
    i = (i + 1) % free.size();
  }
  state.SetItemsProcessed(n);
  state.counters["free_configurations"] = static_cast<double>(free.size());
}
BENCHMARK(BM_CollisionQueryFreeOnly);

void BM_MinDistance(benchmark::State& state) {
  const StoolFixture& f = fixture();
  CollisionWorkspace ws(f.model);
  std::size_t k = 0;
  long n = 0;
  for (auto _ : state) {
    const DistanceResult r = min_distance(f.model, ws, f.poses[k], f.resting);
    benchmark::DoNotOptimize(r);
    ++n;
    k = (k + 1) % f.poses.size();
  }
  state.SetItemsProcessed(n);
}
BENCHMARK(BM_MinDistance);

void BM_BuildSceneModel(benchmark::State& state) {
  const StoolFixture& f = fixture();
  for (auto _ : state) {
    CollisionModel m = make_scene_collision_model(f.robot, f.scene.object, f.scene.environment);
    benchmark::DoNotOptimize(m.num_bodies());
  }
}
BENCHMARK(BM_BuildSceneModel)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace holdfast

BENCHMARK_MAIN();
