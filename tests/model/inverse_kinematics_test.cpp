// Tests of model/src/inverse_kinematics.cpp on the project's Baxter: reachable targets are
// solved within tolerance and limits, results are deterministic per seed, unreachable targets
// are failures with their residual, bad settings are programming errors.

#include "holdfast/model/inverse_kinematics.hpp"

#include <random>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include <gtest/gtest.h>

#include "holdfast/model/kinematics.hpp"
#include "holdfast/model/robot_model.hpp"

namespace holdfast {
namespace {

const RobotModel& baxter() {
  static const RobotModel model =
      load_urdf_file(std::string(HOLDFAST_SOURCE_DIR) + "/robots/baxter/baxter.urdf");
  return model;
}

ArmVector random_arm_q(const ArmChain& arm, std::mt19937_64& rng) {
  ArmVector q;
  for (int i = 0; i < ArmChain::kDof; ++i) {
    std::uniform_real_distribution<double> dist(arm.lower(i), arm.upper(i));
    q(i) = dist(rng);
  }
  return q;
}

double rotation_angle(const Eigen::Matrix3d& R) { return Eigen::AngleAxisd(R).angle(); }

TEST(InverseKinematics, SolvesReachableTargetsWithinToleranceAndLimits) {
  const RobotModel& model = baxter();
  const IkSettings settings;
  std::mt19937_64 rng(424242);
  int solved = 0;
  const int kTargets = 100;
  for (const ArmChain& arm : model.arms()) {
    for (int k = 0; k < kTargets; ++k) {
      const ArmVector q_true = random_arm_q(arm, rng);
      const Pose target = arm_tip_pose(arm, q_true);
      const IkResult result = solve_ik(arm, target, settings);
      if (!result.solved()) continue;
      ++solved;
      // The reported residual is the true one, and within tolerance.
      const Pose reached = arm_tip_pose(arm, result.q);
      const double p_err = (reached.translation() - target.translation()).norm();
      const double r_err = rotation_angle(target.linear() * reached.linear().transpose());
      EXPECT_NEAR(p_err, result.position_error_m, 1e-12);
      EXPECT_NEAR(r_err, result.orientation_error_rad, 1e-9);
      EXPECT_LE(p_err, settings.position_tolerance_m);
      EXPECT_LE(r_err, settings.orientation_tolerance_rad);
      EXPECT_TRUE((result.q.array() >= arm.lower.array()).all());
      EXPECT_TRUE((result.q.array() <= arm.upper.array()).all());
      EXPECT_GE(result.attempts, 1);
    }
  }
  // Expect at least 98% here (the benchmark measures the rate on 1,000 targets).
  EXPECT_GE(solved, static_cast<int>(0.98 * 2 * kTargets)) << solved << " of " << 2 * kTargets;
}

TEST(InverseKinematics, StartingAtASolutionReturnsItWithoutIterating) {
  const ArmChain& arm = baxter().arm("right");
  ArmVector q;
  q << 0.1, -0.4, 0.2, 1.0, -0.3, 0.8, 0.5;
  const IkResult result = solve_ik(arm, arm_tip_pose(arm, q), IkSettings{}, q);
  ASSERT_TRUE(result.solved());
  EXPECT_EQ(result.iterations, 0);
  EXPECT_EQ(result.q, q);
}

TEST(InverseKinematics, ToolFrameOffsetIsHonoured) {
  const ArmChain& arm = baxter().arm("left");
  std::mt19937_64 rng(5);
  const Pose T_tip_tool = pose_from_xyz_rpy({0.0, 0.02, 0.05}, {0.3, 0.0, -0.2});
  const ArmVector q_true = random_arm_q(arm, rng);
  const Pose target = arm_tip_pose(arm, q_true) * T_tip_tool;
  const IkResult result = solve_ik(arm, target, IkSettings{}, std::nullopt, T_tip_tool);
  ASSERT_TRUE(result.solved());
  const Pose reached = arm_tip_pose(arm, result.q) * T_tip_tool;
  EXPECT_LE((reached.translation() - target.translation()).norm(), 1e-5);
  EXPECT_LE(rotation_angle(target.linear() * reached.linear().transpose()), 1e-4);
}

TEST(InverseKinematics, SameSeedSameAnswerAlsoAcrossThreads) {
  const ArmChain& arm = baxter().arm("left");
  std::mt19937_64 rng(77);
  std::vector<Pose, Eigen::aligned_allocator<Pose>> targets;
  for (int k = 0; k < 20; ++k) targets.push_back(arm_tip_pose(arm, random_arm_q(arm, rng)));
  IkSettings settings;
  settings.seed = 11;
  std::vector<IkResult> first, second(targets.size()), third(targets.size());
  for (const Pose& t : targets) first.push_back(solve_ik(arm, t, settings));
  // The same calls from two threads at once.
  std::thread a([&] {
    for (std::size_t k = 0; k < targets.size(); ++k) second[k] = solve_ik(arm, targets[k], settings);
  });
  std::thread b([&] {
    for (std::size_t k = 0; k < targets.size(); ++k) third[k] = solve_ik(arm, targets[k], settings);
  });
  a.join();
  b.join();
  for (std::size_t k = 0; k < targets.size(); ++k) {
    EXPECT_EQ(first[k].q, second[k].q) << k;
    EXPECT_EQ(first[k].q, third[k].q) << k;
    EXPECT_EQ(first[k].iterations, second[k].iterations) << k;
    EXPECT_EQ(first[k].status, third[k].status) << k;
  }
}

TEST(InverseKinematics, UnreachableTargetIsAFailureWithItsResidual) {
  const ArmChain& arm = baxter().arm("left");
  // 3 m in front of the robot: the arm reaches ~1.2 m from its shoulder.
  const Pose target = pose_from_xyz_rpy({3.0, 0.3, 0.3}, {0.0, 1.5707963, 0.0});
  IkSettings settings;
  settings.max_restarts = 5;
  const IkResult result = solve_ik(arm, target, settings);
  EXPECT_EQ(result.status, IkStatus::kNotConverged);
  EXPECT_FALSE(result.solved());
  EXPECT_STREQ(to_string(result.status), "not_converged");
  EXPECT_EQ(result.attempts, 6);
  // The shoulder (s0 axis) is at (0.064, 0.259) in x,y: the best reach leaves > 1.5 m.
  EXPECT_GT(result.position_error_m, 1.5);
  EXPECT_LT(result.position_error_m, 2.5);
  const Pose reached = arm_tip_pose(arm, result.q);
  EXPECT_NEAR((reached.translation() - target.translation()).norm(), result.position_error_m, 1e-12);
  EXPECT_TRUE((result.q.array() >= arm.lower.array()).all());
  EXPECT_TRUE((result.q.array() <= arm.upper.array()).all());
}

TEST(InverseKinematics, InvalidSettingsAreProgrammingErrors) {
  const ArmChain& arm = baxter().arm("left");
  IkSettings settings;
  settings.position_tolerance_m = 0.0;
  try {
    (void)solve_ik(arm, Pose::Identity(), settings);
    FAIL() << "expected std::invalid_argument";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("tolerances"), std::string::npos) << e.what();
  }
  settings = IkSettings{};
  settings.max_restarts = -1;
  EXPECT_THROW((void)solve_ik(arm, Pose::Identity(), settings), std::invalid_argument);
}

}  // namespace
}  // namespace holdfast
