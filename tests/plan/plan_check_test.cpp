// check_plan (plan_check.cpp): a hand-made valid plan on a small scene passes, and each kind of
// defect is caught: a waypoint in the table, a joint beyond its limit, a too-fast step, a lift
// without its holding grasp, a segment gap, a wrong margin, a step that does not join the
// previous one.
//
// The valid plan: a light board (16 x 12 x 1 cm, 30 g) on rectangle_cut's table, a sampled
// candidate whose one grasp holds it alone; the grasping arm lifts it 3 cm and puts it back
// (two transfers, straight in joint space), then the other arm waves (a transit out and back).

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <limits>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include <gtest/gtest.h>

#include "holdfast/model/inverse_kinematics.hpp"
#include "holdfast/model/kinematics.hpp"
#include "holdfast/model/scene_collision.hpp"
#include "holdfast/model/scene_loader.hpp"
#include "holdfast/plan/manipulation.hpp"
#include "holdfast/plan/planner.hpp"
#include "holdfast/plan/plan_check.hpp"
#include "holdfast/plan/plan_io.hpp"
#include "holdfast/plan/sampler.hpp"
#include "holdfast/plan/stability.hpp"

namespace holdfast {
namespace {

struct World {
  explicit World(Scene s) : scene(std::move(s)) {}
  Scene scene;
  RobotModel robot;
  Plan plan;
  Arm carrier = Arm::left;
  double upper_s0 = 0.0;
};

TrajectoryPoint point_of(const Candidate& c) {
  TrajectoryPoint p;
  p.q_left = c.q_left;
  p.q_right = c.q_right;
  p.gripper_left_m = c.gripper_left_m;
  p.gripper_right_m = c.gripper_right_m;
  p.T_world_object = c.T_world_object;
  return p;
}

// Duration of a straight piece at half the slowest joint's velocity limit.
double piece_time_s(const RobotModel& robot, const TrajectoryPoint& a, const TrajectoryPoint& b) {
  double t = 0.0;
  for (int arm = 0; arm < 2; ++arm) {
    const ArmChain& chain = robot.arms()[static_cast<std::size_t>(arm)];
    const ArmVector dq = arm == 0 ? ArmVector(b.q_left - a.q_left) : ArmVector(b.q_right - a.q_right);
    for (int i = 0; i < 7; ++i) {
      const double v = robot.joint(chain.joints[static_cast<std::size_t>(i)]).limits.velocity;
      if (v > 0) t = std::max(t, 2.0 * std::abs(dq[i]) / v);  // half the limit
    }
  }
  return t;
}

// Points from `a` to `b` linearly in joint space (n pieces); a carried object follows the tip.
void add_line(const RobotModel& robot, TrajectoryStep& step, const TrajectoryPoint& a,
              const TrajectoryPoint& b, int n, const ArmChain* carrier, const Pose& T_tip_object) {
  double t = step.points.empty() ? 0.0 : step.points.back().t_s;
  for (int k = step.points.empty() ? 0 : 1; k <= n; ++k) {
    const double u = static_cast<double>(k) / n;
    TrajectoryPoint p = a;
    p.q_left = a.q_left + u * (b.q_left - a.q_left);
    p.q_right = a.q_right + u * (b.q_right - a.q_right);
    if (k == n) p = b;
    if (carrier != nullptr) {
      const ArmVector& q = carrier->name == "left" ? p.q_left : p.q_right;
      p.T_world_object = arm_tip_pose(*carrier, q) * T_tip_object;
    }
    if (!step.points.empty()) t += piece_time_s(robot, step.points.back(), p);
    p.t_s = t;
    step.points.push_back(p);
  }
}

std::unique_ptr<World> build_world() {
  Scene scene =
      load_scene(std::string(HOLDFAST_SOURCE_DIR) + "/examples/scenes/rectangle_cut.yaml");
  PlacedShape board;
  board.name = "board";
  board.shape = BoxShape{Eigen::Vector3d(0.16, 0.12, 0.01)};
  scene.object = ObjectModel::from_mass("board", {board}, 0.03, scene.object.material());
  // Light work for the light board, so that a grasp holds every operation (a planned
  // configuration's margins are >= settings.stability.required_margin, checked).
  for (Operation& op : scene.task.operations) {
    op.wrench_tool.force_N *= 0.05;
    op.wrench_tool.torque_Nm *= 0.05;
  }
  auto w = std::make_unique<World>(std::move(scene));
  w->robot = load_urdf_file(w->scene.urdf_path.string());

  CandidateSamplerSettings ss;
  ss.resolution = SamplerResolution::coarse;
  ss.target_count = 40;
  ss.seed = 1;
  ss.threads = 2;
  const SampledCandidates sampled = sample_candidates(
      SamplerInputs{w->scene.object, w->scene.environment, w->scene.task, &w->robot}, ss);
  const double g = w->scene.environment.gravity_world_m_s2().norm();

  for (std::size_t ci = 0; ci < sampled.candidates.size(); ++ci) {
    const Candidate& c = sampled.candidates[ci];
    if (c.profile.robot.size() != 1 || c.profile.robot[0].kind != RobotContactKind::grasp) continue;
    // The grasp alone must hold the board in the air.
    ContactProfile air;
    air.robot = c.profile.robot;
    air.gravity_dir_object = c.profile.gravity_dir_object;
    if (!check_stability(build_stability_problem(air, w->scene.object, g, Operation{})).stable())
      continue;
    const Arm carrier = c.profile.robot[0].arm;
    const ArmChain& chain = w->robot.arm(to_string(carrier));
    const ArmChain& other = w->robot.arm(carrier == Arm::left ? "right" : "left");
    const ArmVector q_grasp = carrier == Arm::left ? c.q_left : c.q_right;
    const Pose T_tip = arm_tip_pose(chain, q_grasp);
    const Pose T_tip_object = T_tip.inverse() * c.T_world_object;
    Pose T_lift = T_tip;
    T_lift.translation().z() += 0.03;
    const IkResult ik = solve_ik(chain, T_lift, IkSettings{}, q_grasp);
    if (!ik.solved() || (ik.q - q_grasp).cwiseAbs().maxCoeff() > 0.5) continue;

    Plan plan;
    plan.scene_file = "rectangle_cut.yaml (light board)";
    plan.scene_name = "rectangle_cut";
    plan.settings.resolution = "coarse";
    plan.operations = w->scene.task.operations;
    plan.configurations.push_back({-1, c});
    plan.configurations.push_back({static_cast<int>(ci), c});
    PlanSegment seg;
    seg.configuration = 1;
    seg.first_operation = 0;
    seg.last_operation = static_cast<int>(plan.operations.size()) - 1;
    for (const Operation& op : plan.operations)
      seg.margins.push_back(
          check_stability(build_stability_problem(c.profile, w->scene.object, g, op), {},
                          StabilityQuery{false, true})
              .margin);
    plan.segments.push_back(seg);

    const TrajectoryPoint rest = point_of(c);
    TrajectoryPoint lifted = rest;
    (carrier == Arm::left ? lifted.q_left : lifted.q_right) = ik.q;
    lifted.T_world_object = arm_tip_pose(chain, ik.q) * T_tip_object;
    Trajectory traj;
    TrajectoryStep up;
    up.kind = StepKind::transfer;
    up.arm = carrier;
    up.holding = c.profile.robot;
    add_line(w->robot, up, rest, lifted, 4, &chain, T_tip_object);
    TrajectoryStep down = up;
    down.points.clear();
    add_line(w->robot, down, up.points.back(), rest, 4, &chain, T_tip_object);
    down.points.back().T_world_object = c.T_world_object;
    // The free arm waves: s0 and e1 move out and back.
    TrajectoryStep wave;
    wave.kind = StepKind::transit;
    wave.arm = carrier == Arm::left ? Arm::right : Arm::left;
    wave.holding = c.profile.robot;
    TrajectoryPoint out = rest;
    ArmVector& q_out = carrier == Arm::left ? out.q_right : out.q_left;
    q_out[0] += carrier == Arm::left ? -0.3 : 0.3;
    q_out[3] += 0.2;
    add_line(w->robot, wave, rest, out, 3, nullptr, Pose::Identity());
    add_line(w->robot, wave, out, rest, 3, nullptr, Pose::Identity());
    traj.steps = {up, down, wave};
    plan.trajectories.push_back(traj);
    plan.statistics.operations = static_cast<int>(plan.operations.size());
    plan.statistics.configuration_changes = 1;
    for (const TrajectoryStep& s : traj.steps)
      plan.statistics.trajectory_duration_s += step_duration_s(s);

    if (!check_plan(plan, w->scene, w->robot).ok()) continue;
    w->plan = plan;
    w->carrier = carrier;
    w->upper_s0 = other.upper[0];
    return w;
  }
  return nullptr;
}

class PlanCheck : public ::testing::Test {
 protected:
  static void SetUpTestSuite() { world_ = build_world().release(); }
  static void TearDownTestSuite() {
    delete world_;
    world_ = nullptr;
  }
  static World* world_;

  void SetUp() override { ASSERT_NE(world_, nullptr) << "no candidate gave a valid plan"; }

  PlanCheckReport check(const Plan& plan) const {
    return check_plan(plan, world_->scene, world_->robot);
  }

  // Some issue's text contains `what` (and its location `where`, when given).
  static void expect_issue(const PlanCheckReport& r, const std::string& what,
                           const std::string& where = "") {
    bool found = false;
    std::string all;
    for (const PlanIssue& i : r.issues) {
      all += i.where + ": " + i.what + "\n";
      found = found || (i.what.find(what) != std::string::npos &&
                        i.where.find(where) != std::string::npos);
    }
    EXPECT_TRUE(found) << "no issue with \"" << what << "\" at \"" << where << "\"; issues:\n"
                       << all;
  }
};
World* PlanCheck::world_ = nullptr;

TEST_F(PlanCheck, TheHandMadePlanPasses) {
  const PlanCheckReport r = check(world_->plan);
  EXPECT_TRUE(r.ok());
  EXPECT_FALSE(r.truncated);
  long long points = 0;
  for (const TrajectoryStep& s : world_->plan.trajectories[0].steps)
    points += static_cast<long long>(s.points.size());
  EXPECT_EQ(r.waypoints_checked, points);
  EXPECT_GT(r.states_checked, 3 * points);  // dense: several sub-steps per piece
  EXPECT_EQ(r.margins_checked, static_cast<long long>(world_->plan.operations.size()));
  // The lift really leaves the table: the object is 3 cm up at the top of the first step.
  const auto& up = world_->plan.trajectories[0].steps[0].points;
  EXPECT_NEAR(up.back().T_world_object.translation().z() -
                  up.front().T_world_object.translation().z(),
              0.03, 1e-4);
}

TEST_F(PlanCheck, ThePlanFileRoundTripStillPasses) {
  const std::filesystem::path path =
      std::filesystem::path(::testing::TempDir()) / "holdfast_plan_check.json";
  write_plan_file(world_->plan, path);
  EXPECT_TRUE(check(read_plan_file(path)).ok());
}

TEST_F(PlanCheck, CatchesAWaypointInTheTable) {
  Plan plan = world_->plan;
  Trajectory& t = plan.trajectories[0];
  // The top of the lift goes 2 cm down instead: the board is pushed into the table.
  const ArmChain& chain = world_->robot.arm(to_string(world_->carrier));
  const TrajectoryPoint& rest = t.steps[0].points.front();
  const ArmVector q_rest = world_->carrier == Arm::left ? rest.q_left : rest.q_right;
  Pose T_low = arm_tip_pose(chain, q_rest);
  T_low.translation().z() -= 0.02;
  const IkResult ik = solve_ik(chain, T_low, IkSettings{}, q_rest);
  ASSERT_TRUE(ik.solved());
  const Pose T_tip_object = arm_tip_pose(chain, q_rest).inverse() * rest.T_world_object;
  for (TrajectoryPoint* p : {&t.steps[0].points.back(), &t.steps[1].points.front()}) {
    (world_->carrier == Arm::left ? p->q_left : p->q_right) = ik.q;
    p->T_world_object = arm_tip_pose(chain, ik.q) * T_tip_object;
  }
  const PlanCheckReport r = check(plan);
  EXPECT_FALSE(r.ok());
  expect_issue(r, "environment/table", "trajectories[0].steps[0]");
}

TEST_F(PlanCheck, CatchesAJointBeyondItsLimit) {
  Plan plan = world_->plan;
  TrajectoryPoint& p = plan.trajectories[0].steps[2].points[3];  // the wave's far point
  ArmVector& q = world_->carrier == Arm::left ? p.q_right : p.q_left;
  q[0] = world_->upper_s0 + 0.05;
  const PlanCheckReport r = check(plan);
  expect_issue(r, "outside its limits", "trajectories[0].steps[2].points[3]");
}

TEST_F(PlanCheck, CatchesATooFastStep) {
  Plan plan = world_->plan;
  for (TrajectoryPoint& p : plan.trajectories[0].steps[2].points) p.t_s /= 3.0;  // 1.5x the limit
  const PlanCheckReport r = check(plan);
  expect_issue(r, "above its velocity limit", "trajectories[0].steps[2]");
  // The unchanged steps stay clean.
  for (const PlanIssue& i : r.issues) EXPECT_NE(i.where.find("steps[2]"), std::string::npos);
}

TEST_F(PlanCheck, CatchesALiftWithoutItsHoldingGrasp) {
  Plan plan = world_->plan;
  plan.trajectories[0].steps[0].holding.clear();
  const PlanCheckReport r = check(plan);
  // At the top of the lift the board has no support at all: the whole weight is left over.
  expect_issue(r, "with 0 environment and 0 robot contacts", "trajectories[0].steps[0].points[4]");
  // The other steps keep their grasp: no stability issue there.
  for (const PlanIssue& i : r.issues)
    if (i.what.find("not stable") != std::string::npos)
      EXPECT_NE(i.where.find("steps[0]"), std::string::npos) << i.where << ": " << i.what;
}

// Lifted off its supports, in a plan that records its carry margin, the grasps must hold that
// margin times the object's effective weight m (g - a): the hand-made lift holds its board at
// a margin of 1 and of 2, not at 1000 (or without the grasp's force limit, no weight is too
// much); the lowest point, resting on the table, is checked under the weight alone.
TEST_F(PlanCheck, LiftedWaypointsHoldTheRecordedCarryMargin) {
  Plan plan = world_->plan;
  for (const double margin : {1.0, 2.0}) {
    plan.settings.carry_margin = margin;
    const PlanCheckReport r = check(plan);
    EXPECT_TRUE(r.ok()) << margin << ": " << (r.issues.empty() ? "" : r.issues.front().what);
  }
  plan.settings.carry_margin = 1000.0;
  const PlanCheckReport r = check(plan);
  expect_issue(r, "carry margin 1000 times the effective weight",
               "trajectories[0].steps[0].points[4]");
  for (const PlanIssue& i : r.issues)
    EXPECT_EQ(i.where.find("steps[0].points[0]"), std::string::npos) << i.where << ": " << i.what;
  // The same lift at margin 1 but 100 times faster (its joint speeds too fast as well): with one
  // grasp the carry's inertia pulls the board out of it.
  ASSERT_EQ(plan.trajectories[0].steps[0].holding.size(), 1u);
  plan.settings.carry_margin = 1.0;
  for (TrajectoryPoint& p : plan.trajectories[0].steps[0].points) p.t_s /= 100.0;
  expect_issue(check(plan), "carry margin 1 times the effective weight, acceleration ",
               "trajectories[0].steps[0].points[");
}

TEST_F(PlanCheck, CatchesASegmentGap) {
  Plan plan = world_->plan;
  plan.segments[0].first_operation = 1;
  plan.segments[0].margins.erase(plan.segments[0].margins.begin());
  const PlanCheckReport r = check(plan);
  expect_issue(r, "expected 0", "segments[0]");
}

// The plan's operations against the scene's task (verify_plan refuses a plan with any).
TEST_F(PlanCheck, CatchesOperationsThatAreNotTheScenes) {
  EXPECT_TRUE(operation_differences(world_->plan, world_->scene).empty());
  Plan plan = world_->plan;
  ASSERT_GE(plan.operations.size(), 3u);
  plan.operations[2].wrench_tool.force_N.x() += 1e-3;  // 1 mN: above the 1e-6 tolerance
  std::vector<PlanIssue> d = operation_differences(plan, world_->scene);
  ASSERT_EQ(d.size(), 1u);
  EXPECT_EQ(d[0].where, "operations[2]");
  EXPECT_NE(d[0].what.find("deviation 0.001"), std::string::npos) << d[0].what;
  EXPECT_TRUE(operation_differences(plan, world_->scene, 2e-3).empty());
  expect_issue(check(plan), "differs from the scene's operation 2", "operations[2]");

  plan = world_->plan;
  plan.operations[0].kind = plan.operations[0].kind == OperationKind::drill ? OperationKind::cut
                                                                             : OperationKind::drill;
  d = operation_differences(plan, world_->scene);
  ASSERT_EQ(d.size(), 1u);
  EXPECT_EQ(d[0].where, "operations[0]");

  plan = world_->plan;
  plan.operations.pop_back();
  d = operation_differences(plan, world_->scene);
  ASSERT_EQ(d.size(), 1u);
  EXPECT_EQ(d[0].where, "operations");
  EXPECT_NE(d[0].what.find("the plan has " + std::to_string(plan.operations.size()) +
                           " operations, the scene's task " +
                           std::to_string(world_->scene.task.operations.size())),
            std::string::npos)
      << d[0].what;
}

TEST_F(PlanCheck, CatchesAWrongMargin) {
  Plan plan = world_->plan;
  double& m = plan.segments[0].margins[3];
  m = std::isfinite(m) ? m + 0.25 : 1.0;
  const PlanCheckReport r = check(plan);
  ASSERT_EQ(r.issues.size(), 1u);
  EXPECT_EQ(r.issues[0].where, "segments[0].margins[3]");
  EXPECT_NE(r.issues[0].what.find("planned margin"), std::string::npos) << r.issues[0].what;
}

// settings.required_margin: every re-solved margin must reach it (the columns' verdict).
TEST_F(PlanCheck, CatchesAMarginBelowTheRequiredOne) {
  Plan plan = world_->plan;
  double lowest = std::numeric_limits<double>::infinity();
  for (const PlanSegment& s : plan.segments)
    for (double m : s.margins) lowest = std::min(lowest, m);
  ASSERT_TRUE(std::isfinite(lowest));
  plan.settings.required_margin = std::max(1.0, lowest * 0.99);
  EXPECT_TRUE(check(plan).ok());
  plan.settings.required_margin = lowest * 1.01;
  const PlanCheckReport r = check(plan);
  ASSERT_FALSE(r.issues.empty());
  for (const PlanIssue& i : r.issues)
    EXPECT_NE(i.what.find("below the required"), std::string::npos) << i.where << ": " << i.what;
}

// The margins are re-solved with the scene's own stability settings, as the planner solved
// them: a scene with a 4-edge pyramid and the pressure friction model gets its plan's margins
// back, and the same plan checked against the default settings does not (before, the re-check
// always used the defaults, so a plan of such a scene failed it).
TEST_F(PlanCheck, MarginsAreReSolvedWithTheScenesStabilitySettings) {
  Scene scene = world_->scene;
  scene.settings.stability.friction_edges = 4;
  scene.settings.stability.friction_model = FrictionModel::pressure;
  Plan plan = world_->plan;
  const Candidate& c = plan.configurations[1].q;
  const double g = scene.environment.gravity_world_m_s2().norm();
  int differ = 0;
  for (std::size_t k = 0; k < plan.operations.size(); ++k) {
    double& m = plan.segments[0].margins[k];
    const double before = m;
    m = check_stability(build_stability_problem(c.profile, scene.object, g, plan.operations[k]),
                        scene.settings.stability, StabilityQuery{false, true})
            .margin;
    if (!(std::abs(m - before) <= 1e-6 * std::max(1.0, std::abs(m)))) ++differ;
  }
  ASSERT_GT(differ, 0);  // the settings matter for this plan
  const PlanCheckReport own = check_plan(plan, scene, world_->robot);
  EXPECT_TRUE(own.ok()) << (own.issues.empty() ? "" : own.issues[0].where + ": " + own.issues[0].what);
  const PlanCheckReport defaults = check_plan(plan, world_->scene, world_->robot);
  EXPECT_FALSE(defaults.ok());
  int margin_issues = 0;
  for (const PlanIssue& i : defaults.issues) margin_issues += i.what.find("planned margin") != std::string::npos;
  EXPECT_EQ(margin_issues, differ);
}

TEST_F(PlanCheck, CatchesStepsThatDoNotJoinOrEndElsewhere) {
  Plan plan = world_->plan;
  // The wave no longer returns to configuration 1.
  TrajectoryPoint& last = plan.trajectories[0].steps[2].points.back();
  (world_->carrier == Arm::left ? last.q_right : last.q_left)[3] += 0.05;
  PlanCheckReport r = check(plan);
  expect_issue(r, "does not match configuration 1", "trajectories[0].steps[2]");
  plan = world_->plan;
  plan.trajectories[0].steps[1].points.front().gripper_left_m += 0.01;
  r = check(plan);
  expect_issue(r, "previous step's last point", "trajectories[0].steps[1].points[0]");
}

TEST_F(PlanCheck, CatchesAnObjectMovedWithoutATransfer) {
  Plan plan = world_->plan;
  plan.trajectories[0].steps[2].points[2].T_world_object.translation().y() += 0.01;
  const PlanCheckReport r = check(plan);
  expect_issue(r, "only a transfer moves it", "trajectories[0].steps[2].points[2]");
}

// The structural pairs: the planner's rule re-implemented with its parameters gives the same
// set, so the check neither hides collisions the planner avoids nor flags pairs the planner
// was told to ignore. (With another seed, pairs near the 30 % threshold flip.)
TEST_F(PlanCheck, StructuralPairsAgreeWithThePlannersCollisionRule) {
  const PlanCheckReport r = check(world_->plan);
  ASSERT_FALSE(r.structural_pairs.empty());
  bool shoulder_elbow = false;
  for (const std::string& p : r.structural_pairs)
    shoulder_elbow = shoulder_elbow || (p.find("upper_shoulder") != std::string::npos &&
                                        p.find("upper_elbow") != std::string::npos);
  EXPECT_TRUE(shoulder_elbow);
  const CollisionModel plain =
      make_scene_collision_model(world_->robot, world_->scene.object, world_->scene.environment);
  const CollisionModel planner = make_manipulation_collision_model(
      world_->robot, world_->scene.object, world_->scene.environment);
  std::vector<std::string> planner_extra;
  for (int a = 0; a < plain.num_bodies(); ++a)
    for (int b = a + 1; b < plain.num_bodies(); ++b)
      if (plain.rule(a, b) == PairRule::kCheck && planner.rule(a, b) == PairRule::kIgnore)
        planner_extra.push_back(plain.body(a).name + " / " + plain.body(b).name);
  std::vector<std::string> ours = r.structural_pairs;
  std::sort(ours.begin(), ours.end());
  std::sort(planner_extra.begin(), planner_extra.end());
  EXPECT_EQ(ours, planner_extra);
}

// A plan made by the planner itself (plan_task, Alg. 1) passes the independent re-check, also
// after a trip through plan.json: the stool task on a narrow stand (examples/scenes/
// stool_on_stand.yaml: presses, grasps, slides), and, once it plans (issue 6), the paper's first
// task (skipped until then, saying why).
void expect_planned_plan_passes(const std::string& scene_name, std::size_t candidates,
                                std::optional<FrictionModel> model = std::nullopt,
                                double required_margin = 1.0) {
  Scene scene =
      load_scene(std::string(HOLDFAST_SOURCE_DIR) + "/examples/scenes/" + scene_name + ".yaml");
  if (model) scene.settings.stability.friction_model = *model;
  scene.settings.stability.required_margin = required_margin;
  const RobotModel robot = load_urdf_file(scene.urdf_path.string());
  PlannerOptions options;
  options.seed = 1;
  options.target_count = candidates;
  options.run_baseline = false;
  const PlanResult result = plan_task(scene, robot, options);
  ASSERT_TRUE(result.ok()) << to_string(result.status) << ": " << result.message;
  ASSERT_GE(result.plan.trajectories.size(), 1u);
  const Plan plan = parse_plan(plan_to_json(result.plan), "planned.json");
  EXPECT_EQ(plan.settings.required_margin, required_margin);
  const PlanCheckReport r = check_plan(plan, scene, robot);
  std::string all;
  for (const PlanIssue& i : r.issues) all += i.where + ": " + i.what + "\n";
  EXPECT_TRUE(r.ok()) << r.issues.size() << " issues:\n" << all;
  EXPECT_GT(r.waypoints_checked, 0);
  EXPECT_EQ(r.margins_checked, static_cast<long long>(scene.task.operations.size()));
  std::fprintf(stderr, "planned: %zu configurations, %lld waypoints, %lld dense states\n",
               plan.configurations.size(), r.waypoints_checked, r.states_checked);
}

// Under the scene's default friction model, pressure. The margins are re-solved from the
// scene's operations, the planner's inputs bit for bit: the plan file gives the tool rotations
// back within a few ulp (docs/plan-format.md), and under the pressure model an ulp of input can
// move a margin by 0.5 % (stability.cpp). Re-solved from the plan's operations, 4 of this plan's
// 28 margins failed (9.68292 -> 9.67809 and three more).
TEST(PlanCheckPlanner, APlannedStoolOnAStandPasses) {
  expect_planned_plan_passes("stool_on_stand", 200);
}

TEST(PlanCheckPlanner, APlannedStoolOnAStandPassesUnderThePapersCornerModel) {
  expect_planned_plan_passes("stool_on_stand", 200, FrictionModel::corners);
}

TEST(PlanCheckPlanner, APlannedRectangleCutPasses) {
  expect_planned_plan_passes("rectangle_cut", 1172);  // the fine size (Table I)
}

// With a safety factor (settings.stability.required_margin) every segment's re-solved margin
// reaches it: check_plan reports any that does not.
TEST(PlanCheckPlanner, APlannedRectangleCutWithARequiredMarginPasses) {
  expect_planned_plan_passes("rectangle_cut", 1172, std::nullopt, 1.1);
}

TEST_F(PlanCheck, RejectsBadSettings) {
  PlanCheckSettings s;
  s.max_link_step_m = 0.0;
  EXPECT_THROW((void)check_plan(world_->plan, world_->scene, world_->robot, s),
               std::invalid_argument);
}

// Slides held by one press: a turn, a drag off the line through the centre of mass and a push
// are listed; a pull through the centre of mass (also with the object turned, so frames matter),
// a drag with the press above the centre of mass, a grasp slide, a two-press slide and a turn
// within the threshold are not.
TEST(RiskyPressSlides, ListsTurnsAndDragsOffTheLineThroughTheCentreOfMass) {
  const double deg = M_PI / 180.0;
  const auto at = [](double x_m, double y_m, double yaw_rad) {
    return pose_from_xyz_rpy({x_m, y_m, 0.0}, {0.0, 0.0, yaw_rad});
  };
  const auto press_at = [](double x_m, double y_m) {
    RobotContact press;
    press.kind = RobotContactKind::press;
    PointContact point;
    point.position_m = {x_m, y_m, 0.01};
    point.normal = -Eigen::Vector3d::UnitZ();
    press.points_object = {point};
    return press;
  };
  // From `T_start` through `T_middle` to `T_end`, held by `holding`.
  const auto slide = [](std::vector<RobotContact> holding, const Pose& T_start,
                        const Pose& T_middle, const Pose& T_end) {
    TrajectoryStep step;
    step.kind = StepKind::transfer;
    step.holding = std::move(holding);
    TrajectoryPoint start;
    start.T_world_object = T_start;
    TrajectoryPoint middle = start;
    middle.t_s = 1.0;
    middle.T_world_object = T_middle;
    TrajectoryPoint end = start;
    end.t_s = 2.0;
    end.T_world_object = T_end;
    step.points = {start, middle, end};
    return step;
  };
  const Eigen::Vector3d com_object_m(0.02, 0.0, 0.0);
  const RobotContact ahead = press_at(0.12, 0.0);  // 0.1 m ahead of the centre of mass along x
  Plan plan;
  plan.trajectories.resize(2);
  plan.trajectories[0].steps = {
      slide({ahead}, at(0.6, 0.0, 0.0), at(0.65, 0.0, 0.0), at(0.7, 0.0, 0.0)),    // pull: fine
      slide({ahead}, at(0.6, 0.0, 0.0), at(0.6, 0.05, 0.0), at(0.6, 0.1, 0.0)),    // 90 deg off
      slide({ahead}, at(0.6, 0.0, 0.0), at(0.55, 0.0, 0.0), at(0.5, 0.0, 0.0)),    // a push
      slide({press_at(0.02, 0.0)}, at(0.6, 0.0, 0.0), at(0.6, 0.05, 0.0),          // above the
            at(0.6, 0.1, 0.0)),                                                    // com: fine
      slide({ahead}, at(0.6, 0.0, 90 * deg), at(0.6, 0.05, 90 * deg),              // turned
            at(0.6, 0.1, 90 * deg))};                                              // pull: fine
  RobotContact grasp;
  grasp.kind = RobotContactKind::grasp;
  plan.trajectories[1].steps = {
      slide({ahead}, at(0.6, 0.0, 0.3), at(0.6, 0.0, 0.3 + 30 * deg), at(0.6, 0.0, 0.3)),
      slide({grasp}, at(0.6, 0.0, 0.3), at(0.6, 0.0, 1.0), at(0.6, 0.0, 0.3)),
      slide({ahead, press_at(-0.1, 0.0)}, at(0.6, 0.0, 0.3), at(0.6, 0.0, 1.0),
            at(0.6, 0.0, 0.3)),
      slide({ahead}, at(0.6, 0.0, 0.3), at(0.6, 0.0, 0.3 + 0.5 * deg), at(0.6, 0.0, 0.3))};

  const std::vector<RiskyPressSlide> risky = risky_press_slides(plan, com_object_m);
  ASSERT_EQ(risky.size(), 3u);
  EXPECT_EQ(risky[0].trajectory, 0);
  EXPECT_EQ(risky[0].step, 1);
  EXPECT_NEAR(risky[0].off_line_rad, 90 * deg, 1e-9);
  EXPECT_NEAR(risky[0].turn_rad, 0.0, 1e-9);
  EXPECT_EQ(risky[1].step, 2);
  EXPECT_NEAR(risky[1].off_line_rad, 180 * deg, 1e-6);
  // The turn that comes back counts at its largest; the object does not translate.
  EXPECT_EQ(risky[2].trajectory, 1);
  EXPECT_EQ(risky[2].step, 0);
  EXPECT_NEAR(risky[2].turn_rad, 30 * deg, 1e-9);
  EXPECT_TRUE(std::isnan(risky[2].off_line_rad));
  EXPECT_EQ(describe(risky[0]),
            "turns 0.0 deg, drags 90.0 deg off the line through the centre of mass");
  EXPECT_EQ(describe(risky[2]), "turns 30.0 deg");
  // Without thresholds the half-degree turn counts too (the pulls stay fine: exactly on the
  // line); bad limits are refused.
  PressSlideLimits strict;
  strict.max_turn_rad = 0.0;
  strict.max_off_line_rad = 1e-6;
  EXPECT_EQ(risky_press_slides(plan, com_object_m, strict).size(), 4u);
  PressSlideLimits bad;
  bad.max_off_line_rad = -1.0;
  EXPECT_THROW((void)risky_press_slides(plan, com_object_m, bad), std::invalid_argument);
  bad = {};
  bad.min_translation_m = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW((void)risky_press_slides(plan, com_object_m, bad), std::invalid_argument);
}

}  // namespace
}  // namespace holdfast
