#include "holdfast/execute/operation_check.hpp"

#include <cstdio>

#include <gtest/gtest.h>

#include "execute/hand_statics_scenes.hpp"

namespace holdfast {
namespace {

using namespace holdfast::test;  // NOLINT

Pose at(const Eigen::Vector3d& p_object_m) {
  Pose T = Pose::Identity();
  T.translation() = p_object_m;
  return T;
}

Wrench force(const Eigen::Vector3d& f_N) {
  Wrench w;
  w.force_N = f_N;
  return w;
}

void print(const char* what, const OperationCheckResult& r) {
  std::printf("    %s: stable %d, drift %.3g m, rotation %.3g rad, speed %.3g m/s, rhs %ld, wall %.1f ms\n",
              what, r.stable, r.drift_m, r.rotation_rad, r.final_speed_mps,
              r.counts.rhs_evaluations, 1e3 * r.counts.wall_time_s);
}

TEST(OperationCheck, PushBelowTheFrictionLimitIsStableAboveItIsNot) {
  const Pose tool = at({-kBoardHalfX, 0.0, 0.0});
  const double limit_N = kMuS * kMass * kG;
  const OperationCheckResult below = check_operation(
      table_scene(0.0), tool, force({0.97 * limit_N, 0.0, 0.0}), OperationCheckSettings{}, IntegratorSettings{});
  const OperationCheckResult above = check_operation(
      table_scene(0.0), tool, force({1.03 * limit_N, 0.0, 0.0}), OperationCheckSettings{}, IntegratorSettings{});
  print("push 0.97", below);
  print("push 1.03", above);
  EXPECT_TRUE(below.stable);
  EXPECT_LT(below.final_speed_mps, 1e-3);
  EXPECT_FALSE(above.stable);
  EXPECT_GT(above.drift_m, 2e-3);
}

TEST(OperationCheck, PressOnTheOverhangTipsAboveTheLimit) {
  const Pose tool = at({kBoardHalfX, 0.0, kBoardHalfZ});
  const double limit_N = kMass * kG * 0.05 / 0.15;
  for (double ratio : {0.97, 1.03}) {
    const OperationCheckResult r =
        check_operation(table_scene(kTableHalf - 0.05), tool, force({0.0, 0.0, -ratio * limit_N}),
                        OperationCheckSettings{}, IntegratorSettings{});
    print(ratio < 1.0 ? "press 0.97" : "press 1.03", r);
    EXPECT_EQ(r.stable, ratio < 1.0);
  }
}

TEST(OperationCheck, DriftIsMeasuredFromTheSettledPose) {
  // Dropped from 3 mm above the table: the fall happens while settling and does not count.
  PhysicsScene scene = table_scene(0.0);
  scene.object.T_world_object.translation().z() += 3e-3;
  OperationCheckSettings check;
  check.settle_s = 0.3;
  const OperationCheckResult r = check_operation(scene, at({-kBoardHalfX, 0.0, 0.0}),
                                                 force({1.0, 0.0, 0.0}), check, IntegratorSettings{});
  print("dropped, then 1 N push", r);
  EXPECT_TRUE(r.stable);
  EXPECT_LT(r.drift_m, 1e-4);
  EXPECT_NEAR(r.T_world_object_settled.translation().z(), kBoardHalfZ, 1e-6);
}

// A push of 3x the friction limit slides the board off: past lost_drift_m the simulation
// stops there (unstable, saying so); with the limit off it runs to the end, unstable alike.
TEST(OperationCheck, ALostObjectIsUnstableAndNotSimulatedFurther) {
  const Pose tool = at({-kBoardHalfX, 0.0, 0.0});
  const Wrench shove = force({3.0 * kMuS * kMass * kG, 0.0, 0.0});
  const OperationCheckResult stopped =
      check_operation(table_scene(0.0), tool, shove, OperationCheckSettings{}, IntegratorSettings{});
  OperationCheckSettings to_the_end;
  to_the_end.lost_drift_m = 0.0;
  const OperationCheckResult full =
      check_operation(table_scene(0.0), tool, shove, to_the_end, IntegratorSettings{});
  print("shove, stopped when lost", stopped);
  print("shove, to the end", full);
  EXPECT_FALSE(stopped.stable);
  EXPECT_EQ(stopped.status, SimulationStatus::Stopped);
  EXPECT_NE(stopped.message.find("object lost"), std::string::npos) << stopped.message;
  EXPECT_GT(stopped.drift_m, 0.05);
  EXPECT_LT(stopped.drift_m, 0.06);
  EXPECT_FALSE(full.stable);
  EXPECT_EQ(full.status, SimulationStatus::Completed);
  EXPECT_GT(full.drift_m, stopped.drift_m);
  EXPECT_LT(stopped.counts.rhs_evaluations, full.counts.rhs_evaluations);
}

TEST(OperationCheck, InvalidSettingsNameTheField) {
  OperationCheckSettings check;
  check.hold_s = 0.0;
  try {
    (void)check_operation(table_scene(0.0), Pose::Identity(), Wrench{}, check, IntegratorSettings{});
    FAIL() << "expected std::invalid_argument";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("hold_s = 0"), std::string::npos) << e.what();
  }
  check = OperationCheckSettings{};
  check.lost_drift_m = 1e-3;  // inside the 2 mm tolerance
  try {
    (void)check_operation(table_scene(0.0), Pose::Identity(), Wrench{}, check, IntegratorSettings{});
    FAIL() << "expected std::invalid_argument";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("lost_drift_m = 0.001"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace holdfast
