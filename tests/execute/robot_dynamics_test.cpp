#include "holdfast/execute/robot_dynamics.hpp"

#include <cstdio>

#include <gtest/gtest.h>

#include "holdfast/model/kinematics.hpp"

namespace holdfast {
namespace {

const std::string kBaxter = std::string(HOLDFAST_SOURCE_DIR) + "/robots/baxter/baxter.urdf";
const Eigen::Vector3d kGravity(0.0, 0.0, -9.81);

// Both arms at (s0, s1, e0, e1, w0, w1, w2).
Eigen::VectorXd arms_at(const RobotModel& robot, const ArmVector& q_arm) {
  Eigen::VectorXd q = robot.zero_configuration();
  for (const ArmChain& arm : robot.arms()) set_arm_joint_values(arm, q_arm, q);
  return q;
}

// Baxter's neutral arm pose.
ArmVector neutral_arm() { return (ArmVector() << 0.0, -0.55, 0.0, 0.75, 0.0, 1.26, 0.0).finished(); }
// Arms lowered: the shoulders need about 15 N m of their 50.
ArmVector lowered_arm() { return (ArmVector() << 0.0, 0.7, 0.0, 1.5, 0.0, 0.5, 0.0).finished(); }

IntegratorSettings robot_settings() {
  IntegratorSettings s;
  s.absolute_tolerance_q = 1e-8;
  s.absolute_tolerance_u = 1e-6;
  s.output_interval_s = 0.01;
  return s;
}

void print(const char* what, const RobotHoldResult& r) {
  std::printf("    %s: max error %.3g (q %d), effort ratio %.3f, rhs %ld, steps %ld, wall %.1f ms\n",
              what, r.max_joint_error, r.worst_q_index, r.max_effort_ratio,
              r.counts.rhs_evaluations, r.counts.steps, 1e3 * r.counts.wall_time_s);
}

TEST(RobotDynamics, SimbodyTreeGravityMatchesTheModelKinematics) {
  const RobotModel robot = load_urdf_file(kBaxter);
  KinematicsWorkspace ws(robot);
  for (const ArmVector& q_arm : {neutral_arm(), lowered_arm(),
                                 ArmVector((ArmVector() << 0.4, -0.2, 1.0, 1.2, -0.7, 0.3, 0.9).finished())}) {
    const Eigen::VectorXd q = arms_at(robot, q_arm);
    const Eigen::VectorXd simbody = holding_torques_simbody(robot, Pose::Identity(), q, kGravity);
    const Eigen::VectorXd model = gravity_torques(robot, ws, q, kGravity);
    EXPECT_LT((simbody - model).cwiseAbs().maxCoeff(), 1e-6)
        << "simbody " << simbody.transpose() << "\nmodel   " << model.transpose();
    EXPECT_GT(model.cwiseAbs().maxCoeff(), 10.0);  // the shoulders carry real load
  }
}

TEST(RobotDynamics, BaxterHoldsALoweredPoseUnderGravity) {
  const RobotModel robot = load_urdf_file(kBaxter);
  const RobotHoldResult r = simulate_robot_hold(robot, Pose::Identity(), arms_at(robot, lowered_arm()), arms_at(robot, lowered_arm()),
                                                RobotControlSettings{}, robot_settings(), 1.0);
  print("lowered", r);
  ASSERT_EQ(r.status, SimulationStatus::Completed) << r.message;
  EXPECT_LT(r.max_joint_error, 1e-4);
  EXPECT_GT(r.max_effort_ratio, 0.25);  // s1: ~14.9 of 50 N m
  EXPECT_LT(r.max_effort_ratio, 0.35);
}

TEST(RobotDynamics, PdWithGravityCompensationSettlesOnTheReference) {
  // Start 0.05 rad off on every arm joint; the PD must bring the arms back within 1 s.
  const RobotModel robot = load_urdf_file(kBaxter);
  const Eigen::VectorXd q_ref = arms_at(robot, lowered_arm());
  const Eigen::VectorXd q_start = arms_at(robot, lowered_arm() + ArmVector::Constant(0.05));
  const RobotHoldResult r = simulate_robot_hold(robot, Pose::Identity(), q_start, q_ref,
                                                RobotControlSettings{}, robot_settings(), 1.5);
  print("settle from 0.05 rad", r);
  ASSERT_EQ(r.status, SimulationStatus::Completed) << r.message;
  EXPECT_NEAR(r.max_joint_error, 0.05, 0.03);  // starts 0.05 off, may overshoot a little
  EXPECT_LT(r.final_joint_error, 2e-3);
}

TEST(RobotDynamics, NeutralPoseNeedsJustOverTheShoulderLimit) {
  // This URDF's neutral pose needs 50.2 N m at s1 against a 50 N m effort limit (the real
  // Baxter carries its shoulders with gravity springs). Unsaturated the PD holds it; saturated
  // the shoulders sag.
  const RobotModel robot = load_urdf_file(kBaxter);
  const Eigen::VectorXd q = arms_at(robot, neutral_arm());
  RobotControlSettings unlimited;
  unlimited.saturate_at_effort_limits = false;
  const RobotHoldResult free = simulate_robot_hold(robot, Pose::Identity(), q, q, unlimited, robot_settings(), 1.0);
  print("neutral, unsaturated", free);
  EXPECT_LT(free.max_joint_error, 1e-4);
  EXPECT_NEAR(free.max_effort_ratio, 50.202 / 50.0, 2e-3);
  const RobotHoldResult limited =
      simulate_robot_hold(robot, Pose::Identity(), q, q, RobotControlSettings{}, robot_settings(), 1.0);
  print("neutral, saturated", limited);
  EXPECT_GT(limited.max_joint_error, 1e-4);
  const std::string worst = robot.joint(robot.joint_of_q(limited.worst_q_index)).name;
  EXPECT_TRUE(worst == "left_s1" || worst == "right_s1") << worst;
}

TEST(RobotDynamics, WithoutGravityCompensationTheArmsSag) {
  const RobotModel robot = load_urdf_file(kBaxter);
  RobotControlSettings control;
  control.gravity_compensation = false;
  const RobotHoldResult r = simulate_robot_hold(robot, Pose::Identity(), arms_at(robot, lowered_arm()), arms_at(robot, lowered_arm()),
                                                control, robot_settings(), 1.0);
  print("no gravity compensation", r);
  ASSERT_EQ(r.status, SimulationStatus::Completed) << r.message;
  // s1 alone: 14.9 N m / 300 N m/rad = 0.05 rad of static sag.
  EXPECT_GT(r.max_joint_error, 0.03);
}

TEST(RobotDynamics, RejectsAWrongSizedConfiguration) {
  const RobotModel robot = load_urdf_file(kBaxter);
  try {
    (void)simulate_robot_hold(robot, Pose::Identity(), robot.zero_configuration(), Eigen::VectorXd::Zero(3),
                              RobotControlSettings{}, robot_settings(), 1.0);
    FAIL() << "expected std::invalid_argument";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("q_ref has 3 entries, the robot has " +
                                         std::to_string(robot.num_q())),
              std::string::npos)
        << e.what();
  }
}

}  // namespace
}  // namespace holdfast
