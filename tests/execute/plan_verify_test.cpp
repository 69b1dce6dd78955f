#include "holdfast/execute/plan_verify.hpp"

#include <cmath>
#include <cstdio>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include <gtest/gtest.h>

#include "execute/board_cases.hpp"
#include "test_shapes.hpp"

#include "holdfast/model/scene_loader.hpp"
#include "holdfast/plan/sampler.hpp"
#include "holdfast/plan/stability.hpp"

namespace holdfast {
namespace {

using test::box;

int face_of(const ObjectModel& object, BoxSide side) {
  for (std::size_t f = 0; f < object.faces().size(); ++f) {
    if (object.faces()[f].side == side) return static_cast<int>(f);
  }
  return -1;
}

// The board of rectangle_cut (0.50 x 0.40 x 0.01 m, 0.25 kg) overhanging the table's +x edge
// (x = 1.20 m) by 0.10 m; a fingertip presses its top face 0.35 m inside the edge (20 N) and a
// 40 N push down lands on the overhang 0.08 m beyond the edge. Tipping about the edge: margin
// about 2.3 with the press, about 0.11 without (tests/execute/candidate_check_test.cpp).
Scene overhang_scene() {
  Structure table;
  table.name = "table";
  table.material = Material{"wood", 0.4};
  table.boxes.push_back(box("top", {0.75, 1.40, 0.05}, {0.825, 0.0, -0.125}));
  return Scene{{},
               {},
               ObjectModel::from_mass("board", {box("board", {0.50, 0.40, 0.01}, Eigen::Vector3d::Zero())},
                                      0.25, Material{"foam_board", 0.5}),
               EnvironmentModel{std::vector<Structure>{table}},
               {},
               {},
               {}};
}

struct OverhangPlan {
  Scene scene = overhang_scene();
  Plan plan;
  RobotModel robot;

  OverhangPlan() {

    Candidate c;
    c.T_world_object.translation() = Eigen::Vector3d(1.05, 0.0, -0.095);
    c.profile.environment = environment_contacts_at(scene.object, scene.environment, c.T_world_object);
    PlannedConfiguration q0;
    q0.q = c;
    PressSite site;
    site.face = face_of(scene.object, BoxSide::pos_z);
    site.point_object_m = Eigen::Vector3d(-0.20, 0.0, 0.005);  // world x = 0.85
    c.profile.robot.push_back(press_contact(site, 0, Arm::left, scene.object, GripperGeometry{}));
    PlannedConfiguration q1;
    q1.candidate = 0;
    q1.q = c;

    Operation push;
    push.kind = OperationKind::custom;
    push.label = "push down";
    push.T_object_tool.translation() = Eigen::Vector3d(0.23, 0.0, 0.005);  // world x = 1.28
    push.T_object_tool.linear() = rotation_from_rpy({M_PI, 0.0, 0.0});     // tool z = -z
    push.wrench_tool.force_N = Eigen::Vector3d(0.0, 0.0, 40.0);
    scene.task.operations = {push};

    plan.operations = scene.task.operations;
    plan.configurations = {q0, q1};
    PlanSegment segment;
    segment.configuration = 1;
    segment.first_operation = 0;
    segment.last_operation = 0;
    segment.margins = {margin(q1.q)};
    plan.segments = {segment};
  }

  double margin(const Candidate& c) const {
    StabilityQuery q;
    q.want_margin = true;
    return check_stability(build_stability_problem(c.profile, scene.object, 9.81, scene.task.operations[0]), {}, q)
        .margin;
  }

  // A pinch of the board's top and bottom faces at object (x, 0).
  RobotContact grasp(Arm arm, double x_m = 0.23) const {
    return grasp_contact(test::end_pinch_site(scene.object, x_m), 0, arm, scene.object,
                         GripperGeometry{});
  }

  // Configuration 2: q1's pose with the robot contacts `robot`, reached from q1 by `steps`.
  void add_change(std::vector<RobotContact> robot, std::vector<TrajectoryStep> steps) {
    PlannedConfiguration q2 = plan.configurations[1];
    q2.q.profile.robot = std::move(robot);
    plan.configurations.push_back(q2);
    Trajectory tr;
    tr.from = 1;
    tr.to = 2;
    tr.steps = std::move(steps);
    plan.trajectories = {tr};
  }
};

TrajectoryStep step_of(StepKind kind, Arm arm, const Pose& T_from, const Pose& T_to, double duration_s) {
  TrajectoryStep step;
  step.kind = kind;
  step.arm = arm;
  TrajectoryPoint a;
  a.T_world_object = T_from;
  TrajectoryPoint b = a;
  b.t_s = duration_s;
  b.T_world_object = T_to;
  b.q_left[0] = 0.5;  // the arm moves
  step.points = {a, b};
  return step;
}

TEST(PlanVerify, MarginAbove1_3IsStableAndTwiceTheMarginIsNot) {
  const OverhangPlan c;
  const double margin = c.plan.segments[0].margins[0];
  ASSERT_GE(margin, 1.3);
  const PlanVerifyReport held = verify_plan(c.plan, c.scene, c.robot);
  ASSERT_EQ(held.operations.size(), 1u);
  EXPECT_TRUE(held.operations[0].stable) << held.operations[0].message;
  EXPECT_LT(held.operations[0].drift_m, 1e-4);
  EXPECT_DOUBLE_EQ(held.operations[0].planned_margin, margin);
  EXPECT_TRUE(held.all_stable());
  EXPECT_GT(held.counts.rhs_evaluations, 0);
  EXPECT_NEAR(held.simulated_s, 0.2 + 0.1 + 0.5 + 0.1 + 0.05, 1e-9);

  PlanVerifySettings stress;
  stress.force_scale = 2.0 * margin;
  const PlanVerifyReport tipped = verify_plan(c.plan, c.scene, c.robot, stress);
  EXPECT_FALSE(tipped.operations[0].stable);
  EXPECT_GT(tipped.operations[0].rotation_rad, 5.0 * M_PI / 180.0);
  EXPECT_FALSE(tipped.all_stable());
  EXPECT_FALSE(tipped.operations[0].message.empty());
}

// verify_plan's presses push with the robust force of candidate_check.hpp by default: a press
// beyond the table edge (world x = 1.28) holding a light push down inside the edge holds; the
// limit (20 N) tips the board about the edge.
TEST(PlanVerify, AnObjectLostUnderAnOperationLeavesTheLaterOnesUnreached) {
  // Three times the push's margin tips the board off the table's edge; a 1 N push follows.
  OverhangPlan c;
  const double margin = c.plan.segments[0].margins[0];
  c.plan.operations[0].wrench_tool.force_N *= 3.0 * margin;
  Operation nudge = c.plan.operations[0];
  nudge.label = "nudge";
  nudge.wrench_tool.force_N = Eigen::Vector3d(0.0, 0.0, 1.0);
  c.plan.operations.push_back(nudge);
  c.scene.task.operations = c.plan.operations;
  c.plan.segments[0].last_operation = 1;
  c.plan.segments[0].margins = {margin / (3.0 * margin), 10.0};
  const PlanVerifyReport lost = verify_plan(c.plan, c.scene, c.robot);
  ASSERT_EQ(lost.operations.size(), 2u);
  EXPECT_FALSE(lost.operations[0].stable);
  EXPECT_NE(lost.operations[0].message.find("object lost"), std::string::npos)
      << lost.operations[0].message;
  EXPECT_FALSE(lost.operations[1].stable);
  EXPECT_NE(lost.operations[1].message.find("not reached"), std::string::npos)
      << lost.operations[1].message;
  const double window_s = 0.1 + 0.5 + 0.1 + 0.05;
  EXPECT_LT(lost.simulated_s, 0.2 + window_s);  // stopped within the first window

  PlanVerifySettings to_the_end;
  to_the_end.lost_drift_m = 0.0;
  const PlanVerifyReport whole = verify_plan(c.plan, c.scene, c.robot, to_the_end);
  EXPECT_FALSE(whole.operations[0].stable);
  EXPECT_NEAR(whole.simulated_s, 0.2 + 2.0 * window_s, 1e-9);
  EXPECT_EQ(whole.operations[1].message.find("not reached"), std::string::npos);
  std::printf("    lost: operation 0 %s | operation 1 %s | without the stop, operation 1: %s %s\n",
              lost.operations[0].message.c_str(), lost.operations[1].message.c_str(),
              whole.operations[1].stable ? "stable" : "unstable", whole.operations[1].message.c_str());
}

TEST(PlanVerify, RobustPressBeyondTheEdgeHoldsWhereTheLimitTips) {
  OverhangPlan c;
  PressSite site;
  site.face = face_of(c.scene.object, BoxSide::pos_z);
  site.point_object_m = Eigen::Vector3d(0.23, 0.0, 0.005);
  c.plan.configurations[1].q.profile.robot = {
      press_contact(site, 0, Arm::left, c.scene.object, GripperGeometry{})};
  Operation light = c.plan.operations[0];
  light.T_object_tool.translation() = Eigen::Vector3d(0.0, 0.0, 0.005);  // at the COM, 1 N down
  light.wrench_tool.force_N = Eigen::Vector3d(0.0, 0.0, 1.0);
  c.plan.operations = {light};
  c.scene.task.operations = {light};
  c.plan.segments[0].margins = {c.margin(c.plan.configurations[1].q)};
  ASSERT_GT(c.plan.segments[0].margins[0], 1.3);
  PlanVerifySettings settings;
  settings.replay_trajectories = false;
  const PlanVerifyReport robust = verify_plan(c.plan, c.scene, c.robot, settings);
  ASSERT_EQ(robust.operations.size(), 1u);
  EXPECT_TRUE(robust.operations[0].stable) << robust.operations[0].message;
  settings.pads.press_force = PressForce::limit;
  const PlanVerifyReport limit = verify_plan(c.plan, c.scene, c.robot, settings);
  EXPECT_FALSE(limit.operations[0].stable);
  // The full press beyond the edge tips the board before the push begins.
  EXPECT_NE(limit.operations[0].message.find("lost at t = "), std::string::npos)
      << limit.operations[0].message;
  EXPECT_NE(limit.operations[0].message.find("while settling"), std::string::npos)
      << limit.operations[0].message;
  settings.lost_drift_m = 0.0;
  const PlanVerifyReport tipped = verify_plan(c.plan, c.scene, c.robot, settings);
  EXPECT_FALSE(tipped.operations[0].stable);
  EXPECT_GT(tipped.operations[0].rotation_rad, 5.0 * M_PI / 180.0);
}

TEST(PlanVerify, RemovingTheNeededPressMakesItUnstable) {
  OverhangPlan c;
  c.plan.configurations[1].q.profile.robot.clear();
  EXPECT_LT(c.margin(c.plan.configurations[1].q), 1.0);
  const PlanVerifyReport r = verify_plan(c.plan, c.scene, c.robot);
  EXPECT_FALSE(r.operations[0].stable);
  EXPECT_GT(r.operations[0].rotation_rad, 5.0 * M_PI / 180.0);
}

// The board fully on the table, pinched at its +x end (object x = 0.23), pulled straight up
// there with P. Lifting about the -x edge: P 0.48 <= F 0.48 + W 0.25 with the top finger's push F
// capped at the 20 N limit (QP: each grasp point <= 20 N), P_max = 21.3 N. Uncapped, the finger
// held its place like a rigid clamp and held any P.
TEST(PlanVerify, AGraspFingerPushesNoHarderThanItsLimit) {
  OverhangPlan c;
  Candidate& q1 = c.plan.configurations[1].q;
  q1.T_world_object.translation() = Eigen::Vector3d(0.70, 0.0, -0.095);
  q1.profile.environment = environment_contacts_at(c.scene.object, c.scene.environment, q1.T_world_object);
  q1.profile.robot = {c.grasp(Arm::right)};
  Operation pull;
  pull.label = "pull up";
  pull.T_object_tool.translation() = Eigen::Vector3d(0.23, 0.0, 0.005);  // tool z = +z (up)
  pull.wrench_tool.force_N = Eigen::Vector3d(0.0, 0.0, 1.0);
  c.scene.task.operations = {pull};
  c.plan.operations = {pull};
  const double p_max = 20.0 + 0.25 * 9.81 * 0.25 / 0.48;
  StabilityQuery q;
  q.want_margin = true;
  const double qp_limit =
      check_stability(build_stability_problem(q1.profile, c.scene.object, 9.81, pull), {}, q).margin;
  EXPECT_NEAR(qp_limit, p_max, 0.05 * p_max);
  c.plan.segments[0].margins = {qp_limit};
  PlanVerifySettings s;
  s.force_scale = 0.8 * p_max;
  EXPECT_TRUE(verify_plan(c.plan, c.scene, c.robot, s).operations[0].stable);
  s.force_scale = 1.3 * p_max;
  const PlanVerifyReport lifted = verify_plan(c.plan, c.scene, c.robot, s);
  EXPECT_FALSE(lifted.operations[0].stable);
  s.pads.cap_grasp_at_limit = false;  // the earlier model: a rigid clamp
  EXPECT_TRUE(verify_plan(c.plan, c.scene, c.robot, s).operations[0].stable);
}

// The wall squeeze of execute/board_cases.hpp as a one-configuration plan: at QP margin
// 1.2 (the pinch alone: 0.95) the commanded grasp squeezes the board into the wall and holds,
// the held grasp (GraspForce::held) drops it.
TEST(PlanVerify, ACommandedGraspSqueezesTheBoardAgainstAWall) {
  const test::WallSqueezeCase c;
  OverhangPlan p;
  p.scene.object = c.board;
  p.scene.environment = c.environment;
  p.scene.task.operations = {c.push};
  p.plan.operations = {c.push};
  p.plan.configurations[0].q = c.candidate;
  p.plan.configurations[0].q.profile.robot.clear();
  p.plan.configurations[1].q = c.candidate;
  const double margin_1N = c.margin(c.candidate.profile);
  p.plan.segments[0].margins = {margin_1N};
  PlanVerifySettings s;
  s.replay_trajectories = false;
  s.force_scale = margin_1N / 1.2;
  const PlanVerifyReport commanded = verify_plan(p.plan, p.scene, p.robot, s);
  ASSERT_EQ(commanded.operations.size(), 1u);
  EXPECT_TRUE(commanded.operations[0].stable) << commanded.operations[0].message;
  s.pads.grasp_force = GraspForce::held;
  const PlanVerifyReport held = verify_plan(p.plan, p.scene, p.robot, s);
  EXPECT_FALSE(held.operations[0].stable);
  EXPECT_GT(held.operations[0].drift_m, 10e-3);
}

TEST(PlanVerify, ATransferHoldsWithItsGraspAndDropsWithout) {
  OverhangPlan c;
  // Lift the board 0.10 m and carry it 0.10 m towards -y in 1 s, turning it 10 degrees.
  const Pose T0 = c.plan.configurations[1].q.T_world_object;
  Pose T1 = T0;
  T1.translation() += Eigen::Vector3d(0.0, -0.10, 0.10);
  T1.linear() = rotation_from_rpy({0.0, 0.0, 10.0 * M_PI / 180.0}) * T0.linear();
  TrajectoryStep carry = step_of(StepKind::transfer, Arm::right, T0, T1, 1.0);
  // Pinched 0.02 m from the COM: gravity's 0.05 N m about the pinch stays within the couple of
  // the two pads' friction across the board's thickness (0.01 m x 0.5 x 20 N = 0.1 N m).
  carry.holding = {c.grasp(Arm::right, 0.02)};
  Trajectory tr;
  tr.from = 1;
  tr.to = 1;
  tr.steps = {carry};
  c.plan.trajectories = {tr};
  PlanVerifySettings only_motions;
  c.plan.segments.clear();
  const PlanVerifyReport held = verify_plan(c.plan, c.scene, c.robot, only_motions);
  ASSERT_EQ(held.motions.size(), 1u);
  EXPECT_EQ(held.motions[0].kind, StepKind::transfer);
  EXPECT_TRUE(held.motions[0].stable) << held.motions[0].message;
  EXPECT_LT(held.motions[0].drift_m, 1e-3);

  c.plan.trajectories[0].steps[0].holding.clear();  // the grasp is missing
  const PlanVerifyReport dropped = verify_plan(c.plan, c.scene, c.robot, only_motions);
  EXPECT_FALSE(dropped.motions[0].stable);
  EXPECT_NE(dropped.motions[0].message.find("relative to the gripper"), std::string::npos);
  // Given up once 5 cm away (lost_drift_m): about 0.1 s of the 1.05 s simulated.
  EXPECT_NE(dropped.motions[0].message.find("object lost"), std::string::npos)
      << dropped.motions[0].message;
  EXPECT_LT(dropped.motions[0].simulated_s, 0.2);
  EXPECT_GT(dropped.motions[0].drift_m, only_motions.motion_drift_tolerance_m);

  PlanVerifySettings to_the_end = only_motions;
  to_the_end.lost_drift_m = 0.0;
  const PlanVerifyReport fallen = verify_plan(c.plan, c.scene, c.robot, to_the_end);
  EXPECT_FALSE(fallen.motions[0].stable);
  EXPECT_GT(fallen.motions[0].drift_m, 0.5);  // free fall for 1 s: about 4.9 m
  EXPECT_EQ(fallen.motions[0].message.find("object lost"), std::string::npos);
}

TEST(PlanVerify, ReleaseTransitAndGraspStepsLeaveTheRestingBoardInPlace) {
  OverhangPlan c;
  // The press of q1 is released, the arm moves away, the right arm grasps the overhang: q2.
  const Pose T = c.plan.configurations[1].q.T_world_object;
  c.add_change({c.grasp(Arm::right)}, {step_of(StepKind::release, Arm::left, T, T, 0.3),
                                       step_of(StepKind::transit, Arm::left, T, T, 0.3),
                                       step_of(StepKind::grasp, Arm::right, T, T, 0.3)});
  int samples = 0;
  double last_t = -1.0;
  bool monotonic = true;
  const PlanVerifyReport r = verify_plan(c.plan, c.scene, c.robot, {}, [&](const ExecutionSample& s) {
    ++samples;
    monotonic &= s.sim_time_s > last_t;
    last_t = s.sim_time_s;
  });
  ASSERT_EQ(r.motions.size(), 3u);
  for (const MotionVerdict& m : r.motions) {
    EXPECT_TRUE(m.stable) << to_string(m.kind) << ": " << m.message;
    EXPECT_LT(m.drift_m, 5e-4) << to_string(m.kind);
  }
  // 100 Hz over everything simulated.
  EXPECT_TRUE(monotonic);
  EXPECT_NEAR(samples, 100.0 * r.simulated_s, 5.0);
  EXPECT_NEAR(r.simulated_s, 0.95 + 3 * (0.05 + 0.3), 1e-9);
}

// A change may make contacts on its way that the target configuration does not have (the press
// of a slide): a press step makes the contact the next step holds with that arm, and only the
// last one the target's. Here the right fingertip first presses 0.30 m inside the table's edge
// (the next step holds it), is released, and then presses the target's site on the overhang,
// 0.08 m beyond the edge, where its full 20 N (PressForce::limit) tips the board (stool plan,
// 2026-12-24: three press steps drifted 13-20 mm while the target's site was simulated in place
// of the slide's); by default (h0) that press holds it.
TEST(PlanVerify, APressStepMakesTheContactTheNextStepHolds) {
  OverhangPlan c;
  const auto press_at = [&](double x_m) {
    PressSite site;
    site.face = face_of(c.scene.object, BoxSide::pos_z);
    site.point_object_m = Eigen::Vector3d(x_m, 0.0, 0.005);
    return press_contact(site, 0, Arm::right, c.scene.object, GripperGeometry{});
  };
  const RobotContact inside = press_at(-0.15);  // world x = 0.90
  const RobotContact beyond = press_at(0.23);   // world x = 1.28
  Operation light = c.plan.operations[0];       // the board resting alone holds it
  light.T_object_tool.translation() = Eigen::Vector3d(0.0, 0.0, 0.005);
  light.wrench_tool.force_N = Eigen::Vector3d(0.0, 0.0, 1.0);
  c.plan.operations = {light};
  c.scene.task.operations = {light};
  c.plan.configurations[1].q.profile.robot.clear();
  c.plan.segments[0].margins = {c.margin(c.plan.configurations[1].q)};
  const Pose T = c.plan.configurations[1].q.T_world_object;
  std::vector<TrajectoryStep> steps = {step_of(StepKind::press, Arm::right, T, T, 0.3),
                                       step_of(StepKind::transit, Arm::left, T, T, 0.3),
                                       step_of(StepKind::release, Arm::right, T, T, 0.3),
                                       step_of(StepKind::transit, Arm::right, T, T, 0.3),
                                       step_of(StepKind::press, Arm::right, T, T, 0.3)};
  steps[1].holding = {inside};
  c.add_change({beyond}, std::move(steps));
  PlanVerifySettings at_limit;  // every press pushes with its limit (not h0) in every step
  at_limit.pads.press_force = PressForce::limit;
  const PlanVerifyReport r = verify_plan(c.plan, c.scene, c.robot, at_limit);
  ASSERT_EQ(r.motions.size(), 5u);
  for (std::size_t k = 0; k < 4; ++k) {
    EXPECT_TRUE(r.motions[k].stable) << k << " " << to_string(r.motions[k].kind) << ": "
                                     << r.motions[k].message;
    EXPECT_LT(r.motions[k].drift_m, 5e-4) << k;
  }
  EXPECT_FALSE(r.motions[4].stable);  // the target's press, beyond the edge, tips the board
  EXPECT_GT(r.motions[4].rotation_rad, 2.0 * M_PI / 180.0);
  // By default a press on a resting object pushes with h0 of the step's contacts (the
  // most-interior distribution under gravity): the same press beyond the edge holds the board.
  const PlanVerifyReport robust = verify_plan(c.plan, c.scene, c.robot);
  ASSERT_EQ(robust.motions.size(), 5u);
  for (const MotionVerdict& m : robust.motions) {
    EXPECT_TRUE(m.stable) << to_string(m.kind) << ": " << m.message;
    EXPECT_LT(m.drift_m, 5e-4) << to_string(m.kind);
  }
}

TEST(PlanVerify, SamplesCarryTheConfigurationOperationAndVerdict) {
  const OverhangPlan c;
  int with_operation = 0, stable_verdicts = 0;
  const PlanVerifyReport r = verify_plan(c.plan, c.scene, c.robot, {}, [&](const ExecutionSample& s) {
    EXPECT_EQ(s.configuration, 1);
    with_operation += s.operation == 0;
    stable_verdicts += s.verdict == ExecutionVerdict::stable;
    EXPECT_LT(s.drift_m, 1e-3);
  });
  EXPECT_TRUE(r.all_stable());
  EXPECT_GE(with_operation, 70);  // the 0.75 s window at 100 Hz
  EXPECT_GE(stable_verdicts, 1);
}

TEST(PlanVerify, RejectsBadSettingsAndPlansThatDoNotFit) {
  OverhangPlan c;
  PlanVerifySettings bad;
  bad.force_scale = -1.0;
  try {
    (void)verify_plan(c.plan, c.scene, c.robot, bad);
    FAIL() << "no exception";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("force_scale = -1"), std::string::npos) << e.what();
  }
  bad = {};
  bad.operation.hold_s = 0.0;
  EXPECT_THROW((void)verify_plan(c.plan, c.scene, c.robot, bad), std::invalid_argument);
  bad = {};
  bad.lost_drift_m = 0.5 * bad.motion_drift_tolerance_m;  // lost before it is even unstable
  try {
    (void)verify_plan(c.plan, c.scene, c.robot, bad);
    FAIL() << "no exception";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("lost_drift_m = 0.0025"), std::string::npos) << e.what();
  }

  Plan wrong = c.plan;
  wrong.segments[0].configuration = 5;
  try {
    (void)verify_plan(wrong, c.scene, c.robot);
    FAIL() << "no exception";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("segments[0].configuration = 5"), std::string::npos) << e.what();
  }
  wrong = c.plan;
  wrong.configurations[1].q.profile.environment[0].object_face = 40;
  try {
    (void)verify_plan(wrong, c.scene, c.robot);
    FAIL() << "no exception";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("object_face = 40"), std::string::npos) << e.what();
  }
  wrong = c.plan;
  wrong.segments[0].margins = {1.0, 2.0};
  EXPECT_THROW((void)verify_plan(wrong, c.scene, c.robot), std::invalid_argument);
  // The plan's push is not the scene's: another scene, or this one edited after planning.
  Scene edited = c.scene;
  edited.task.operations[0].wrench_tool.force_N.z() = 60.0;
  try {
    (void)verify_plan(c.plan, edited, c.robot);
    FAIL() << "no exception";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("operations[0]: differs from the scene's operation 0 "
                                         "(push down; wrench/pose deviation 20)"),
              std::string::npos)
        << e.what();
  }
}

// Sampled candidates of a real scene (rectangle_cut, coarse): configurations whose QP margin is
// >= 1.3 come out stable, the same at 2x their margin unstable; a grasp-needing configuration
// without its grasp unstable.
class SampledPlanVerify : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    scene_ = new Scene(load_scene(std::string(HOLDFAST_SOURCE_DIR) + "/examples/scenes/rectangle_cut.yaml"));
    robot_ = new RobotModel(load_urdf_file(scene_->urdf_path.string()));
    CandidateSamplerSettings ss;
    ss.resolution = SamplerResolution::coarse;
    ss.seed = 1;
    ss.threads = 2;
    sampled_ = new SampledCandidates(
        sample_candidates({scene_->object, scene_->environment, scene_->task, robot_}, ss));
  }
  static void TearDownTestSuite() {
    delete sampled_;
    delete robot_;
    delete scene_;
  }
  static double margin(const Candidate& c, std::size_t op,
                       FrictionModel model = FrictionModel::corners) {
    StabilityQuery q;
    q.want_margin = true;
    StabilitySettings stability = scene_->settings.stability;
    stability.friction_model = model;
    return check_stability(build_stability_problem(c.profile, scene_->object, 9.81, scene_->task.operations[op]),
                           stability, q)
        .margin;
  }
  // A plan of q0 + the given (candidate, operation) pairs, one segment each.
  static Plan plan_of(const std::vector<std::pair<std::size_t, std::size_t>>& pairs) {
    Plan plan;
    plan.operations = scene_->task.operations;
    PlannedConfiguration q0;
    q0.q = sampled_->candidates.at(pairs.at(0).first);
    q0.q.profile.robot.clear();
    plan.configurations.push_back(q0);
    for (const auto& [c, op] : pairs) {
      PlannedConfiguration q;
      q.candidate = static_cast<int>(c);
      q.q = sampled_->candidates[c];
      plan.configurations.push_back(q);
      PlanSegment s;
      s.configuration = static_cast<int>(plan.configurations.size()) - 1;
      s.first_operation = s.last_operation = static_cast<int>(op);
      s.margins = {margin(q.q, op)};
      plan.segments.push_back(s);
    }
    return plan;
  }
  static Scene* scene_;
  static RobotModel* robot_;
  static SampledCandidates* sampled_;
};
Scene* SampledPlanVerify::scene_ = nullptr;
RobotModel* SampledPlanVerify::robot_ = nullptr;
SampledCandidates* SampledPlanVerify::sampled_ = nullptr;

TEST_F(SampledPlanVerify, MarginAbove1_3StableAndTwiceTheMarginUnstable) {
  // The first three candidates (sampler order) with a robot contact and a finite margin in
  // [1.3, 10] for some accessible operation, each with its first such operation. The margin
  // must be >= 1.3 under both friction models (corners, the paper's and the planner's; patch,
  // the twisting of a compliant patch): under the corner model alone the third one is candidate
  // 47 (margin 1.60, a 0.17 x 0.40 m strip on the table's front edge and one press), which
  // twists away in simulation already at half the operation; under the patch model its margin
  // is 0.51 (the QP's twisting friction of a strip, issue 10's measured disagreements).
  std::vector<std::pair<std::size_t, std::size_t>> pairs;
  for (std::size_t c = 0; c < sampled_->candidates.size() && pairs.size() < 3; ++c) {
    if (sampled_->candidates[c].profile.robot.empty()) continue;
    for (std::size_t op = 0; op < scene_->task.operations.size(); ++op) {
      if (!sampled_->access[c].test(op)) continue;
      const double m = std::min(margin(sampled_->candidates[c], op),
                                margin(sampled_->candidates[c], op, FrictionModel::patch));
      if (std::isfinite(m) && m >= 1.3 && m <= 10.0) {
        pairs.emplace_back(c, op);
        break;
      }
    }
  }
  ASSERT_EQ(pairs.size(), 3u);
  const Plan plan = plan_of(pairs);
  const PlanVerifyReport held = verify_plan(plan, *scene_, *robot_);
  ASSERT_EQ(held.operations.size(), 3u);
  for (const OperationVerdict& v : held.operations) {
    EXPECT_TRUE(v.stable) << "configuration " << v.configuration << " margin " << v.planned_margin << ": "
                          << v.message;
  }
  for (std::size_t j = 0; j < pairs.size(); ++j) {
    Plan one = plan_of({pairs[j]});
    PlanVerifySettings stress;
    stress.force_scale = 2.0 * one.segments[0].margins[0];
    const PlanVerifyReport r = verify_plan(one, *scene_, *robot_, stress);
    std::string robot;
    for (const RobotContact& rc : sampled_->candidates[pairs[j].first].profile.robot) robot += std::string(to_string(rc.kind)) + " ";
    EXPECT_FALSE(r.operations[0].stable) << "candidate " << pairs[j].first << " op " << pairs[j].second << " (" << robot << ") at 2x margin "
                                         << one.segments[0].margins[0] << ": drift "
                                         << r.operations[0].drift_m;
  }
}

TEST_F(SampledPlanVerify, RemovingANeededGraspIsUnstable) {
  // The first candidate with a grasp whose margin is >= 1.3 with it and < 0.8 without it.
  for (std::size_t c = 0; c < sampled_->candidates.size(); ++c) {
    const Candidate& cand = sampled_->candidates[c];
    bool has_grasp = false;
    for (const RobotContact& r : cand.profile.robot) has_grasp |= r.kind == RobotContactKind::grasp;
    if (!has_grasp) continue;
    for (std::size_t op = 0; op < scene_->task.operations.size(); ++op) {
      if (!sampled_->access[c].test(op)) continue;
      const double m = margin(cand, op);
      Candidate without = cand;
      std::vector<RobotContact> kept;
      for (const RobotContact& r : cand.profile.robot) {
        if (r.kind != RobotContactKind::grasp) kept.push_back(r);
      }
      without.profile.robot = kept;
      const double m0 = margin(without, op);
      if (!(std::isfinite(m) && m >= 1.3 && m <= 10.0 && m0 < 0.8)) continue;
      Plan plan = plan_of({{c, op}});
      const PlanVerifyReport held = verify_plan(plan, *scene_, *robot_);
      EXPECT_TRUE(held.operations[0].stable) << held.operations[0].message;
      plan.configurations[1].q = without;
      const PlanVerifyReport r = verify_plan(plan, *scene_, *robot_);
      EXPECT_FALSE(r.operations[0].stable) << "candidate " << c << " op " << op << " margin without "
                                           << m0 << ": drift " << r.operations[0].drift_m;
      return;
    }
  }
  FAIL() << "no candidate needing its grasp found";
}

}  // namespace
}  // namespace holdfast

// ---------------------------------------------------------------------------------------------
// Slides (issue 10: every trajectory replayed): a fingertip press or a grasp drags a box along a
// table, the pads on carriers following the planned tip path (plan_verify.hpp).
namespace holdfast {
namespace {

// A 0.10 x 0.10 x 0.06 m box of 0.5 kg (mu 0.5) resting on a table (mu 0.3; pair mu 0.3) at
// world (0.80, 0, -0.07), its bottom on the table top z = -0.10.
struct SlideCase {
  Scene scene;
  Plan plan;
  RobotModel robot;
  Pose T_start = Pose::Identity();

  SlideCase() : scene(make_scene()) {
    T_start.translation() = Eigen::Vector3d(0.80, 0.0, -0.07);
    Candidate c;
    c.T_world_object = T_start;
    c.profile.environment = environment_contacts_at(scene.object, scene.environment, T_start);
    PlannedConfiguration q0;
    q0.q = c;
    plan.configurations = {q0, q0};
  }

  static Scene make_scene() {
    Structure table;
    table.name = "table";
    table.material = Material{"wood", 0.3};
    table.boxes.push_back(box("top", {0.75, 1.40, 0.05}, {0.825, 0.0, -0.125}));
    return Scene{{},
                 {},
                 ObjectModel::from_mass("block", {box("block", {0.10, 0.10, 0.06}, Eigen::Vector3d::Zero())},
                                        0.5, Material{"wood", 0.5}),
                 EnvironmentModel{std::vector<Structure>{table}},
                 {},
                 {},
                 {}};
  }

  // A fingertip pushing down on the top face's centre (20 N, pad mu as given).
  static RobotContact press(double mu) {
    RobotContact rc;
    rc.arm = Arm::right;
    rc.kind = RobotContactKind::press;
    rc.max_normal_force_N = 20.0;
    rc.mu = mu;
    PointContact p;
    p.position_m = Eigen::Vector3d(0.0, 0.0, 0.03);
    p.normal = -Eigen::Vector3d::UnitZ();
    p.mu = mu;
    p.max_normal_force_N = 20.0;
    rc.points_object = {p};
    return rc;
  }

  // Two 16 x 16 mm pads pinching the +y and -y faces at mid-height (20 N each, pad mu as given).
  static RobotContact grasp(double mu) {
    RobotContact rc;
    rc.arm = Arm::right;
    rc.kind = RobotContactKind::grasp;
    rc.max_normal_force_N = 20.0;
    rc.mu = mu;
    for (int pad = 0; pad < 2; ++pad) {
      const double side = pad == 0 ? 1.0 : -1.0;
      for (int corner = 0; corner < 4; ++corner) {
        PointContact p;
        p.position_m = Eigen::Vector3d((corner & 1) ? 0.008 : -0.008, side * 0.05, (corner & 2) ? 0.008 : -0.008);
        p.normal = Eigen::Vector3d(0.0, -side, 0.0);
        p.mu = mu;
        p.max_normal_force_N = 20.0;
        p.limit_group = pad;
        rc.points_object.push_back(p);
      }
    }
    return rc;
  }

  // One transfer step dragging the box `distance_m` along world `direction` in `duration_s`,
  // a smooth (3 s^2 - 2 s^3) profile through 21 waypoints, the object on the table throughout.
  // Turning the box by yaw_rad about the vertical through its centre on the way.
  void slide(const RobotContact& contact, const Eigen::Vector3d& direction, double distance_m,
             double duration_s, double yaw_rad = 0.0) {
    TrajectoryStep step;
    step.kind = StepKind::transfer;
    step.arm = Arm::right;
    step.holding = {contact};
    for (int k = 0; k <= 20; ++k) {
      const double s = k / 20.0;
      TrajectoryPoint p;
      p.t_s = s * duration_s;
      p.T_world_object = T_start;
      const double profile = 3.0 * s * s - 2.0 * s * s * s;
      p.T_world_object.translation() += distance_m * profile * direction;
      p.T_world_object.linear() = rotation_from_rpy({0.0, 0.0, profile * yaw_rad}) * T_start.linear();
      step.points.push_back(p);
    }
    Trajectory tr;
    tr.from = 0;
    tr.to = 1;
    tr.steps = {step};
    plan.trajectories = {tr};
  }

  MotionVerdict verify(const PlanVerifySettings& s = {}) const {
    const PlanVerifyReport r = verify_plan(plan, scene, robot, s);
    EXPECT_EQ(r.motions.size(), 1u);
    const MotionVerdict& v = r.motions.at(0);
    ::testing::Test::RecordProperty("end_deviation_mm", std::to_string(1e3 * v.drift_m));
    ::testing::Test::RecordProperty("max_deviation_mm", std::to_string(1e3 * v.max_drift_m));
    ::testing::Test::RecordProperty("rhs_evaluations", std::to_string(r.counts.rhs_evaluations));
    ::testing::Test::RecordProperty("steps", std::to_string(r.counts.steps));
    ::testing::Test::RecordProperty("simulated_s", std::to_string(r.simulated_s));
    return v;
  }
};

TEST(PlanVerifySlide, APressDragsTheBoxAlongThePlannedPath) {
  // Fingertip friction 0.5 x 20 N = 10 N beats the table's 0.3 x (4.9 + 20) N = 7.5 N.
  SlideCase c;
  c.slide(SlideCase::press(0.5), Eigen::Vector3d::UnitX(), 0.10, 1.0);
  const MotionVerdict v = c.verify();
  EXPECT_TRUE(v.slide);
  EXPECT_TRUE(v.replayed);
  EXPECT_TRUE(v.stable) << v.message;
  EXPECT_LT(v.drift_m, 1e-3);
  EXPECT_LT(v.rotation_rad, 0.5 * M_PI / 180.0);
  EXPECT_GE(v.max_drift_m, v.drift_m);
  EXPECT_LT(v.max_drift_m, 2e-3);
}

TEST(PlanVerifySlide, AGraspDragsTheBoxAlongThePlannedPath) {
  SlideCase c;
  c.slide(SlideCase::grasp(0.5), -Eigen::Vector3d::UnitX(), 0.10, 1.0);
  const MotionVerdict v = c.verify();
  EXPECT_TRUE(v.slide);
  EXPECT_TRUE(v.stable) << v.message;
  EXPECT_LT(v.drift_m, 1e-3);
  EXPECT_LT(v.rotation_rad, 0.5 * M_PI / 180.0);
  EXPECT_LT(v.max_drift_m, 2e-3);
}

TEST(PlanVerifySlide, AGraspTurnsTheBoxWithItsPath) {
  // The pads' friction couple 2 x 0.5 x 20 N x 0.05 m = 1 N m turns the box 30 degrees.
  SlideCase c;
  c.slide(SlideCase::grasp(0.5), Eigen::Vector3d::UnitY(), 0.05, 1.0, 30.0 * M_PI / 180.0);
  const MotionVerdict v = c.verify();
  EXPECT_TRUE(v.stable) << v.message;
  EXPECT_LT(v.drift_m, 1e-3);
  EXPECT_LT(v.rotation_rad, 0.5 * M_PI / 180.0);
}

TEST(PlanVerifySlide, APressCannotTurnTheBox) {
  // A single fingertip (6 mm pad) has almost no torsional friction: the box does not turn.
  SlideCase c;
  c.slide(SlideCase::press(0.5), Eigen::Vector3d::UnitY(), 0.0, 1.0, 30.0 * M_PI / 180.0);
  const MotionVerdict v = c.verify();
  EXPECT_FALSE(v.stable);
  EXPECT_GT(v.rotation_rad, 20.0 * M_PI / 180.0);
}

TEST(PlanVerifySlide, AFrictionlessFingertipLeavesTheBoxBehind) {
  for (const bool is_press : {true, false}) {
    SlideCase c;
    const RobotContact slippery = is_press ? SlideCase::press(1e-3) : SlideCase::grasp(1e-3);
    c.slide(slippery, Eigen::Vector3d::UnitX(), 0.05, 0.5);
    const MotionVerdict v = c.verify();
    EXPECT_TRUE(v.slide);
    EXPECT_FALSE(v.stable) << (is_press ? "press" : "grasp");
    // The box barely moves: about the whole 0.05 m behind the planned pose.
    EXPECT_GT(v.drift_m, 0.045) << (is_press ? "press" : "grasp");
    EXPECT_NE(v.message.find("from the planned pose"), std::string::npos) << v.message;
  }
}

TEST(PlanVerifySlide, APressTooWeakForTheTableFrictionFails) {
  // 0.5 x F < 0.3 x (4.9 + F) for F < 7.4 N: at 2 N the fingertip slips over the box.
  SlideCase c;
  RobotContact weak = SlideCase::press(0.5);
  weak.max_normal_force_N = 2.0;
  weak.points_object[0].max_normal_force_N = 2.0;
  c.slide(weak, Eigen::Vector3d::UnitX(), 0.10, 1.0);
  const MotionVerdict v = c.verify();
  EXPECT_FALSE(v.stable);
  EXPECT_GT(v.drift_m, 0.05);
}

TEST(PlanVerifySlide, RejectsABlendLongerThanTheSettle) {
  SlideCase c;
  c.slide(SlideCase::press(0.5), Eigen::Vector3d::UnitX(), 0.10, 1.0);
  PlanVerifySettings s;
  s.slide_blend_s = 3.0 * s.motion_settle_s;
  try {
    (void)verify_plan(c.plan, c.scene, c.robot, s);
    FAIL() << "expected std::invalid_argument";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("slide_blend_s = 0.15"), std::string::npos) << e.what();
  }
  s.slide_blend_s = -0.01;
  EXPECT_THROW((void)verify_plan(c.plan, c.scene, c.robot, s), std::invalid_argument);
}

TEST(PlanVerifySlide, MaxMotionSecondsCutsTheSlideAndJudgesItWhereItStops) {
  SlideCase c;
  c.slide(SlideCase::press(0.5), Eigen::Vector3d::UnitX(), 0.10, 1.0);
  PlanVerifySettings s;
  s.max_motion_s = 0.3;
  const PlanVerifyReport r = verify_plan(c.plan, c.scene, c.robot, s);
  ASSERT_EQ(r.motions.size(), 1u);
  EXPECT_TRUE(r.motions[0].stable) << r.motions[0].message;
  EXPECT_NEAR(r.simulated_s, s.motion_settle_s + 0.3, 1e-9);
}

}  // namespace
}  // namespace holdfast
