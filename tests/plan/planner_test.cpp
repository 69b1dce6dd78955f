// plan_task (Alg. 1) on real scenes at small sizes: the plan's structure (segments cover the
// operations, trajectories chain q0 -> ... -> last), the independent re-check (plan_check.hpp),
// determinism across runs and thread counts (issue 9), budgets, an impossible operation, and a
// scene where a configuration change is impossible (issue 6: a walled-off placement).

#include "holdfast/plan/planner.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <memory>
#include <optional>
#include <string>

#include "holdfast/model/robot_model.hpp"
#include "holdfast/model/scene_loader.hpp"
#include "holdfast/plan/plan_check.hpp"
#include "holdfast/plan/plan_io.hpp"
#include "holdfast/plan/candidate.hpp"
#include "holdfast/plan/stability.hpp"

namespace holdfast {
namespace {

const Scene& example_scene(const std::string& name) {
  static std::map<std::string, std::unique_ptr<Scene>> scenes;
  auto& slot = scenes[name];
  if (!slot) {
    const std::string path =
        name.find('/') == std::string::npos
            ? std::string(HOLDFAST_SOURCE_DIR) + "/examples/scenes/" + name + ".yaml"
            : std::string(HOLDFAST_TEST_DATA_DIR) + "/" + name + ".yaml";
    slot = std::make_unique<Scene>(load_scene(path));
  }
  return *slot;
}

const RobotModel& baxter() {
  static const RobotModel robot =
      load_urdf_file(std::string(HOLDFAST_SOURCE_DIR) + "/robots/baxter/baxter.urdf");
  return robot;
}

PlannerOptions small(std::size_t candidates, int threads = 2) {
  PlannerOptions options;
  options.resolution = SamplerResolution::coarse;
  options.target_count = candidates;
  options.threads = threads;
  return options;
}

// The walled-off scene at the medium size (coarse keeps too few stop-block placements for the
// scenario to be robust against changes of the sampler).
PlannerOptions walled_options(int threads = 2) {
  PlannerOptions options = small(0, threads);
  options.resolution = SamplerResolution::medium;
  return options;
}

bool same_joints(const ArmVector& a, const Eigen::Matrix<double, 7, 1>& b, double tol = 1e-9) {
  return (a - b).cwiseAbs().maxCoeff() <= tol;
}

bool same_pose(const Pose& a, const Pose& b, double tol = 1e-9) {
  return (a.matrix() - b.matrix()).cwiseAbs().maxCoeff() <= tol;
}

// The structure every complete plan must have (each problem is a test failure).
void expect_well_formed(const Plan& plan, const Scene& scene) {
  const int m = static_cast<int>(scene.task.operations.size());
  ASSERT_TRUE(plan.complete) << plan.incomplete_reason;
  ASSERT_GE(plan.configurations.size(), 2u);
  EXPECT_EQ(plan.configurations[0].candidate, -1);
  EXPECT_EQ(plan.operations.size(), scene.task.operations.size());
  EXPECT_EQ(plan.settings.friction_model, to_string(scene.settings.stability.friction_model));
  // Segments: configuration j + 1 holds segment j; every operation once, in order.
  ASSERT_EQ(plan.segments.size(), plan.configurations.size() - 1);
  int next_operation = 0;
  for (std::size_t j = 0; j < plan.segments.size(); ++j) {
    const PlanSegment& s = plan.segments[j];
    EXPECT_EQ(s.configuration, static_cast<int>(j) + 1);
    EXPECT_EQ(s.first_operation, next_operation);
    EXPECT_GE(s.last_operation, s.first_operation);
    ASSERT_EQ(s.margins.size(), static_cast<std::size_t>(s.last_operation - s.first_operation + 1));
    for (double margin : s.margins) EXPECT_GE(margin, 1.0 - 1e-6) << "segment " << j;
    next_operation = s.last_operation + 1;
    const int candidate = plan.configurations[j + 1].candidate;
    EXPECT_GE(candidate, 0);
    EXPECT_LT(candidate, plan.statistics.candidates);
  }
  EXPECT_EQ(next_operation, m);
  // Trajectories chain q0 -> q1 -> ... -> q_k, each step starting where the last one ended.
  ASSERT_EQ(plan.trajectories.size(), plan.configurations.size() - 1);
  for (std::size_t j = 0; j < plan.trajectories.size(); ++j) {
    const Trajectory& t = plan.trajectories[j];
    EXPECT_EQ(t.from, static_cast<int>(j));
    EXPECT_EQ(t.to, static_cast<int>(j) + 1);
    const Candidate& a = plan.configurations[j].q;
    const Candidate& b = plan.configurations[j + 1].q;
    if (t.steps.empty()) {
      EXPECT_TRUE(same_pose(a.T_world_object, b.T_world_object)) << "trajectory " << j;
      EXPECT_TRUE(same_joints(a.q_left, b.q_left) && same_joints(a.q_right, b.q_right));
      continue;
    }
    const TrajectoryPoint& first = t.steps.front().points.front();
    const TrajectoryPoint& last = t.steps.back().points.back();
    EXPECT_TRUE(same_joints(first.q_left, a.q_left, 1e-6)) << "trajectory " << j;
    EXPECT_TRUE(same_joints(first.q_right, a.q_right, 1e-6)) << "trajectory " << j;
    EXPECT_TRUE(same_pose(first.T_world_object, a.T_world_object, 1e-6)) << "trajectory " << j;
    EXPECT_TRUE(same_joints(last.q_left, b.q_left, 1e-6)) << "trajectory " << j;
    EXPECT_TRUE(same_joints(last.q_right, b.q_right, 1e-6)) << "trajectory " << j;
    EXPECT_TRUE(same_pose(last.T_world_object, b.T_world_object, 1e-6)) << "trajectory " << j;
    for (std::size_t k = 0; k + 1 < t.steps.size(); ++k) {
      const TrajectoryPoint& end = t.steps[k].points.back();
      const TrajectoryPoint& start = t.steps[k + 1].points.front();
      EXPECT_TRUE(same_joints(end.q_left, start.q_left, 1e-9) &&
                  same_joints(end.q_right, start.q_right, 1e-9) &&
                  same_pose(end.T_world_object, start.T_world_object, 1e-9))
          << "trajectory " << j << " step " << k;
    }
  }
  const PlanStatistics& s = plan.statistics;
  EXPECT_EQ(s.operations, m);
  EXPECT_EQ(s.configuration_changes, static_cast<int>(plan.segments.size()));
  EXPECT_GT(s.motions, 0);
  EXPECT_GT(s.trajectory_duration_s, 0.0);
  EXPECT_GT(s.stability_solves, 0);
  EXPECT_GE(s.searches, 1);
  if (s.removed_links == 0) EXPECT_EQ(s.searches, 1);
  EXPECT_LE(s.searches, s.removed_links + 1);
}

void expect_check_plan_ok(const Plan& plan, const Scene& scene) {
  const PlanCheckReport report = check_plan(plan, scene, baxter());
  std::string issues;
  for (std::size_t i = 0; i < report.issues.size() && i < 10; ++i) {
    issues += report.issues[i].where + ": " + report.issues[i].what + "\n";
  }
  EXPECT_TRUE(report.ok()) << report.issues.size() << " issues, e.g.\n" << issues;
  EXPECT_GT(report.states_checked, 0);
  EXPECT_GT(report.waypoints_checked, 0);
}

// The stool task plans at the fine size (20-45 s in Release; left out of the sanitizer
// suite, scripts/test-sanitizers.sh). At the coarse size it ends no_feasible_sequence: the few
// placements there all need lifts the arms cannot reach.
TEST(PlanTask, StoolPlansAtTheFineSizeAndEveryTrajectoryPassesTheIndependentCheck) {
  const Scene& scene = example_scene("stool");
  PlannerOptions options = small(0);
  options.resolution = SamplerResolution::fine;
  const PlanResult result = plan_task(scene, baxter(), options);
  ASSERT_EQ(result.status, PlanStatus::planned) << result.message;
  EXPECT_TRUE(result.ok());
  EXPECT_EQ(result.plan.statistics.operations, 28);
  EXPECT_LE(result.plan.statistics.configuration_changes, result.plan.statistics.baseline_changes);
  EXPECT_EQ(result.plan.scene_name, "stool");
  EXPECT_EQ(result.plan.settings.resolution, "fine");
  EXPECT_EQ(result.plan.settings.strategy, "containment");
  expect_well_formed(result.plan, scene);
  expect_check_plan_ok(result.plan, scene);
  // Wall-clock figures are there for the command, per stage.
  for (const char* stage : {"sample", "graph", "search", "motion"}) {
    bool found = false;
    for (const StageTime& t : result.plan.statistics.stage_times) found = found || t.stage == stage;
    EXPECT_TRUE(found) << stage;
  }
}

TEST(PlanTask, ThePlanFileIsIdenticalAcrossRunsAndThreadCounts) {
  const Scene& scene = example_scene("chair_assembly");
  // Whatever the outcome (planned, or no feasible sequence while motion planning fails on this
  // task), it is the same, byte for byte.
  const PlanResult one = plan_task(scene, baxter(), small(60, 1));
  const PlanResult two = plan_task(scene, baxter(), small(60, 2));
  const PlanResult again = plan_task(scene, baxter(), small(60, 2));
  const std::string text = plan_to_json(one.plan);
  EXPECT_EQ(text, plan_to_json(two.plan));
  EXPECT_EQ(text, plan_to_json(again.plan));
  EXPECT_EQ(one.message, two.message);
  EXPECT_EQ(one.plan.statistics.removed_links, two.plan.statistics.removed_links);
  EXPECT_GT(text.size(), 1000u);

  // A plan with removed links and re-searches (the walled-off scene): the same too.
  const Scene& walled = example_scene("plan_scenes/walled_off");
  const PlanResult w1 = plan_task(walled, baxter(), walled_options(1));
  const PlanResult w2 = plan_task(walled, baxter(), walled_options(2));
  EXPECT_TRUE(w1.ok()) << w1.message;
  EXPECT_GT(w1.plan.statistics.removed_links, 0);
  EXPECT_FALSE(w1.plan.trajectories.empty());
  EXPECT_EQ(plan_to_json(w1.plan), plan_to_json(w2.plan));
  // One change per sequence leaves a worker idle, which plans ahead (w2); without it, the same
  // plan and statistics (a change planned ahead and never asked for must not be counted).
  PlannerOptions no_ahead = walled_options(2);
  no_ahead.plan_ahead = false;
  EXPECT_EQ(plan_to_json(w2.plan), plan_to_json(plan_task(walled, baxter(), no_ahead).plan));
}

TEST(PlanTask, NaiveAndContainmentGiveTheSameSequence) {
  const Scene& scene = example_scene("plan_scenes/walled_off");
  PlannerOptions naive = walled_options();
  naive.strategy = FindStableMethod::naive;
  const PlanResult a = plan_task(scene, baxter(), walled_options());
  const PlanResult b = plan_task(scene, baxter(), naive);
  ASSERT_TRUE(a.ok() && b.ok()) << a.message << " / " << b.message;
  ASSERT_EQ(a.plan.configurations.size(), b.plan.configurations.size());
  for (std::size_t j = 0; j < a.plan.configurations.size(); ++j) {
    EXPECT_EQ(a.plan.configurations[j].candidate, b.plan.configurations[j].candidate);
  }
  EXPECT_EQ(b.plan.settings.strategy, "naive");
  EXPECT_GE(b.plan.statistics.stability_solves, a.plan.statistics.stability_solves);
}

TEST(PlanTask, ATinyTotalBudgetStopsCleanlyWithAnIncompletePlan) {
  const Scene& scene = example_scene("stool");
  PlannerOptions options = small(0);
  options.budgets.total_s = 0.001;
  const PlanResult result = plan_task(scene, baxter(), options);
  EXPECT_EQ(result.status, PlanStatus::budget_exhausted);
  EXPECT_FALSE(result.plan.complete);
  EXPECT_NE(result.plan.incomplete_reason.find("total budget"), std::string::npos)
      << result.plan.incomplete_reason;
  EXPECT_NE(result.message.find("stage sample"), std::string::npos) << result.message;
  // The sampler cannot be interrupted: the run stops right after it (well under 10 s here).
  EXPECT_LT(result.plan.statistics.total_s, 10.0);
  ASSERT_EQ(result.plan.configurations.size(), 1u);  // q0 only
  EXPECT_EQ(result.plan.configurations[0].candidate, -1);
}

TEST(PlanTask, AMotionBudgetKeepsTheSequenceFoundSoFar) {
  const Scene& scene = example_scene("stool");
  PlannerOptions options = small(0);
  options.budgets.motion_s = 1e-6;
  const PlanResult result = plan_task(scene, baxter(), options);
  EXPECT_EQ(result.status, PlanStatus::budget_exhausted);
  EXPECT_FALSE(result.plan.complete);
  EXPECT_NE(result.message.find("stage motion"), std::string::npos) << result.message;
  EXPECT_NE(result.plan.incomplete_reason.find("motion budget"), std::string::npos)
      << result.plan.incomplete_reason;
  // The sequence is there, its trajectories are not.
  EXPECT_GE(result.plan.configurations.size(), 2u);
  EXPECT_EQ(result.plan.segments.size(), result.plan.configurations.size() - 1);
  EXPECT_LT(result.plan.trajectories.size(), result.plan.configurations.size() - 1);
}

TEST(PlanTask, AnImpossibleOperationIsNamedWithItsBestMargin) {
  Scene scene = example_scene("stool");
  // Hole 1 (operation 21, index 20) with a drag torque no candidate can resist.
  Operation& hole = scene.task.operations[20];
  ASSERT_EQ(hole.label, "hole 1");
  hole.wrench_tool.torque_Nm = Eigen::Vector3d(0.0, 0.0, 1e4);
  const PlanResult result = plan_task(scene, baxter(), small(0));
  ASSERT_EQ(result.status, PlanStatus::operation_impossible) << result.message;
  EXPECT_EQ(result.impossible_operation, 20);
  EXPECT_TRUE(std::isfinite(result.best_margin));
  EXPECT_GE(result.best_margin, 0.0);
  // 0.2 N m was resisted, 1e4 N m is not: two grasps' friction (4 pads x mu 0.5 x 20 N) on a
  // board under 1 m across resists well under 100 N m, a margin below 0.01.
  EXPECT_LT(result.best_margin, 0.01);
  for (const char* part : {"operation 21 of 28", "'hole 1'", "0-based index 20", "margin",
                           "(1.1 is needed: the required margin)"}) {
    EXPECT_NE(result.message.find(part), std::string::npos) << part << ": " << result.message;
  }
  EXPECT_FALSE(result.plan.complete);
  EXPECT_EQ(result.plan.configurations.size(), 1u);
}

// Issue 6: the first sequences need a configuration change into a roofed cage the block cannot
// be carried into (tests/data/plan_scenes/walled_off.yaml); the planner removes those links and
// finds the stop block on the side table instead.
TEST(PlanTask, AWalledOffPlacementIsRemovedAndAnotherSequenceFound) {
  const Scene& scene = example_scene("plan_scenes/walled_off");
  const PlanResult result = plan_task(scene, baxter(), walled_options());
  ASSERT_EQ(result.status, PlanStatus::planned) << result.message;
  const PlanStatistics& s = result.plan.statistics;
  EXPECT_GT(s.removed_links, 0);
  EXPECT_EQ(s.searches, s.removed_links + 1);  // one change per sequence: one removal a search
  // Each removed link with why it failed: a change from q0 into the cage.
  ASSERT_EQ(result.removed_links.size(), static_cast<std::size_t>(s.removed_links));
  for (const RemovedLink& link : result.removed_links) {
    EXPECT_EQ(link.from_candidate, -1);
    EXPECT_GE(link.to_candidate, 0);
    EXPECT_FALSE(link.message.empty());
    EXPECT_NE(link.status, ConfigChangeStatus::planned);
    EXPECT_EQ(link.placement_pair, link.status == ConfigChangeStatus::no_transfer_grasp);
  }
  ASSERT_EQ(result.plan.configurations.size(), 2u);
  // The chosen placement is on the side table (y > 0.1 m), not in the cage (y < -0.05 m).
  EXPECT_GT(result.plan.configurations[1].q.T_world_object.translation().y(), 0.1);
  expect_well_formed(result.plan, scene);
}

TEST(PlanTask, TheWalledOffPlanPassesTheIndependentCheck) {
  const Scene& scene = example_scene("plan_scenes/walled_off");
  const PlanResult result = plan_task(scene, baxter(), walled_options());
  ASSERT_TRUE(result.ok()) << result.message;
  expect_check_plan_ok(result.plan, scene);
}

// The same cage without the stop block (walled_in.yaml): every change into the cage fails, its
// link is removed, and the planner fails with a message listing the changes.
TEST(PlanTask, AWalledInTaskFailsWithTheChangesThatCouldNotBePlanned) {
  const Scene& scene = example_scene("plan_scenes/walled_in");
  const PlanResult result = plan_task(scene, baxter(), small(0));
  ASSERT_EQ(result.status, PlanStatus::no_feasible_sequence) << result.message;
  const PlanStatistics& s = result.plan.statistics;
  EXPECT_GT(s.removed_links, 0);
  EXPECT_EQ(s.searches, s.removed_links + 1);  // one change per sequence: one removal a search
  EXPECT_NE(result.message.find("no feasible sequence"), std::string::npos) << result.message;
  EXPECT_NE(result.message.find(std::to_string(s.removed_links) + " removed links"),
            std::string::npos)
      << result.message;
  // One line per failed change: "q0 -> candidate N: <status>: <why>".
  std::size_t lines = 0;
  for (std::size_t at = result.message.find("\n  q0 -> candidate "); at != std::string::npos;
       at = result.message.find("\n  q0 -> candidate ", at + 1)) {
    ++lines;
  }
  EXPECT_EQ(lines, static_cast<std::size_t>(std::min(s.removed_links, 30)));
  // A no_transfer_grasp failure depends on the two placements alone: each forbids its
  // placement pair (q0's placement -> the candidate's), counted in the message.
  ASSERT_LE(s.removed_links, 30);
  std::size_t placement_failures = 0;
  for (std::size_t at = result.message.find(": no_transfer_grasp: "); at != std::string::npos;
       at = result.message.find(": no_transfer_grasp: ", at + 1)) {
    ++placement_failures;
  }
  EXPECT_GT(placement_failures, 0u);
  std::size_t placement_pairs = 0;
  for (const RemovedLink& link : result.removed_links) placement_pairs += link.placement_pair;
  EXPECT_EQ(placement_pairs, placement_failures);
  EXPECT_NE(result.message.find(std::to_string(placement_failures) + " of them placement pairs"),
            std::string::npos)
      << result.message;
  EXPECT_FALSE(result.plan.complete);
  EXPECT_EQ(result.plan.configurations.size(), 1u);
  EXPECT_TRUE(result.plan.trajectories.empty());
}

// Plans an example task and checks the plan: planned, well formed, every trajectory through the
// independent re-check.
PlanResult plan_and_check(const char* task, SamplerResolution resolution) {
  const Scene& scene = example_scene(task);
  PlannerOptions options = small(0);
  options.resolution = resolution;
  PlanResult result = plan_task(scene, baxter(), options);
  EXPECT_EQ(result.status, PlanStatus::planned) << result.message;
  if (result.status == PlanStatus::planned) {
    expect_well_formed(result.plan, scene);
    expect_check_plan_ok(result.plan, scene);
  }
  return result;
}

// The paper's first task plans at the fine size (Table I: it needs the fine set): long slides
// go through rest placements in legs, the arms taking turns.
TEST(PlanTask, RectangleCutPlansAndEveryTrajectoryPassesTheIndependentCheck) {
  const PlanResult result = plan_and_check("rectangle_cut", SamplerResolution::fine);
  EXPECT_LE(result.plan.statistics.configuration_changes, result.plan.statistics.baseline_changes);
}

// wave_cut: the board across the U's two wall tops (the support polygon spans the gap) is in
// Q_s, and the cuts are made there. At the fine size: at medium, since one press no longer
// slides the board where that would turn it, every sequence needs a change that cannot be
// planned.
TEST(PlanTask, TheWaveCutTaskPlansAndPassesTheIndependentCheck) {
  const PlanResult result = plan_and_check("wave_cut", SamplerResolution::fine);
  EXPECT_LT(result.plan.statistics.configuration_changes, result.plan.statistics.baseline_changes);
}

// chair_assembly: the seat starts underside up and plans at the fine size (at coarse and
// medium no sequence's changes can all be planned).
TEST(PlanTask, TheChairTaskPlansAndPassesTheIndependentCheck) {
  const PlanResult result = plan_and_check("chair_assembly", SamplerResolution::fine);
  EXPECT_LT(result.plan.statistics.configuration_changes, result.plan.statistics.baseline_changes);
}

// Do `presses`, pushing together with their full forces, tip the object at T off the supports
// its pose makes? Eq. 2 with those supports alone and the presses' pushes as the wrench (about
// the object frame's origin; built here, apart from the planner's own check).
bool presses_tip(const Scene& scene, const std::vector<RobotContact>& presses,
                 const Pose& T_world_object) {
  ContactProfile supports;
  supports.environment = environment_contacts_at(scene.object, scene.environment, T_world_object);
  const Eigen::Vector3d g = scene.environment.gravity_world_m_s2();
  supports.gravity_dir_object = T_world_object.linear().transpose() * g.normalized();
  Wrench push;
  for (const RobotContact& press : presses) {
    const PointContact& tip = press.points_object.front();
    const Eigen::Vector3d force_N = press.max_normal_force_N * tip.normal;
    push.force_N += force_N;
    push.torque_Nm += tip.position_m.cross(force_N);
  }
  const ObjectMass mass{scene.object.mass_kg(), scene.object.com_object_m(), g.norm()};
  StabilityProblem problem;
  build_stability_problem(supports, scene.object.faces(), mass, push, Pose::Identity(), problem);
  return !check_stability(problem, scene.settings.stability).stable();
}

// A slide by fingertips needs their full force to drag the object (the planner's drag rule),
// so every press the planner makes for a slide, and the slide's every waypoint, must keep the
// object on its supports with that push (before the planner checked it, on 2026-12-24, the
// stool plan pressed its overhang at 20 N and holdfast verify saw the board tip 12.7 degrees;
// the stool-on-stand plan had five such press and release steps). A slide by two presses:
// both pushing along it, and each alone where it is made and let go (at its ends). Fails
// without the checks. On rectangle_cut, whose plan slides the board with two presses (the
// stool-on-stand plan no longer slides with presses).
TEST(PlanTask, APlannedPressPushingWithItsFullForceDoesNotTipTheObject) {
  const Scene& scene = example_scene("rectangle_cut");
  PlannerOptions options = small(0);
  options.resolution = SamplerResolution::fine;
  options.run_baseline = false;
  const PlanResult result = plan_task(scene, baxter(), options);
  ASSERT_EQ(result.status, PlanStatus::planned) << result.message;
  int checked = 0;
  for (const Trajectory& trajectory : result.plan.trajectories) {
    for (std::size_t k = 0; k < trajectory.steps.size(); ++k) {
      const TrajectoryStep& step = trajectory.steps[k];
      const std::vector<RobotContact>& holding = step.holding;
      const bool presses_only =
          !holding.empty() && std::all_of(holding.begin(), holding.end(), [](const RobotContact& c) {
            return c.kind == RobotContactKind::press;
          });
      if (step.kind == StepKind::transfer && presses_only) {
        for (std::size_t i = 0; i < step.points.size(); ++i) {
          EXPECT_FALSE(presses_tip(scene, holding, step.points[i].T_world_object))
              << "trajectory " << trajectory.from << " step " << k << " waypoint " << i;
          ++checked;
        }
        for (const RobotContact& c : holding) {
          for (const TrajectoryPoint* p : {&step.points.front(), &step.points.back()}) {
            EXPECT_FALSE(presses_tip(scene, {c}, p->T_world_object))
                << "trajectory " << trajectory.from << " step " << k << ", " << to_string(c.arm) << " press alone";
            ++checked;
          }
        }
      }
      // The press a press step makes, as the next step holds it, where it is made.
      if (step.kind == StepKind::press && k + 1 < trajectory.steps.size()) {
        for (const RobotContact& c : trajectory.steps[k + 1].holding) {
          if (c.arm != step.arm || trajectory.steps[k + 1].kind != StepKind::transfer) continue;
          EXPECT_FALSE(presses_tip(scene, {c}, step.points.back().T_world_object))
              << "trajectory " << trajectory.from << " press step " << k;
          ++checked;
        }
      }
    }
  }
  EXPECT_GT(checked, 0);  // the plan slides with presses
}

TEST(PlanTask, ProgressReportsEveryStageInOrder) {
  const Scene& scene = example_scene("plan_scenes/walled_off");
  std::vector<std::string> stages;
  const PlanResult result = plan_task(scene, baxter(), walled_options(), [&](const PlanProgress& p) {
    EXPECT_GE(p.fraction, 0.0);
    EXPECT_LE(p.fraction, 1.0);
    if (stages.empty() || stages.back() != p.stage) stages.push_back(p.stage);
  });
  ASSERT_TRUE(result.ok()) << result.message;
  ASSERT_GE(stages.size(), 3u);
  EXPECT_EQ(stages[0], "sample");
  EXPECT_EQ(stages[1], "graph");
  EXPECT_EQ(stages[2], "motion");
  // Links were removed: the graph was searched again between motion attempts.
  EXPECT_NE(std::find(stages.begin(), stages.end(), "search"), stages.end());
  EXPECT_EQ(stages.back(), "motion");
}

TEST(PlanTask, InvalidOptionsThrowNamingTheField) {
  const Scene& scene = example_scene("chair_assembly");
  const auto expect_invalid = [&](const PlannerOptions& options, const std::string& field) {
    try {
      (void)plan_task(scene, baxter(), options);
      FAIL() << "expected std::invalid_argument naming " << field;
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find(field), std::string::npos) << e.what();
    }
  };
  PlannerOptions options = small(60);
  options.threads = 0;
  expect_invalid(options, "threads");
  options = small(60);
  options.budgets.graph_s = -1.0;
  expect_invalid(options, "graph_s");
  options = small(60);
  options.required_margin = 0.5;
  expect_invalid(options, "required_margin");
  options = small(60);
  options.carry_margin = std::numeric_limits<double>::infinity();
  expect_invalid(options, "PlannerOptions::carry_margin");
  options = small(60);
  options.manipulation.carry_margin = 1.3;  // plan_task's to set: named, not ignored
  expect_invalid(options, "PlannerOptions::manipulation.carry_margin");
}

// The carries' safety factor: the scene's settings.stability.carry_margin unless
// PlannerOptions::carry_margin overrides it; the plan records it, and its independent re-check
// loads every lifted waypoint with it (check_plan).
TEST(PlanTask, TheCarryMarginIsTheScenesUnlessTheOptionsGiveOne) {
  Scene scene = example_scene("plan_scenes/walled_off");
  scene.settings.stability.carry_margin = 1.3;
  PlannerOptions options = walled_options();
  const PlanResult from_scene = plan_task(scene, baxter(), options);
  ASSERT_TRUE(from_scene.ok()) << from_scene.message;
  EXPECT_EQ(from_scene.plan.settings.carry_margin, std::optional<double>(1.3));
  expect_check_plan_ok(from_scene.plan, scene);
  options.carry_margin = 1.0;
  const PlanResult from_options = plan_task(scene, baxter(), options);
  ASSERT_TRUE(from_options.ok()) << from_options.message;
  EXPECT_EQ(from_options.plan.settings.carry_margin, std::optional<double>(1.0));
}

// PlannerOptions::required_margin in place of the scene's: the plan records it and every
// segment's margin reaches it.
TEST(PlanTask, ARequiredMarginOptionIsRecordedAndHeld) {
  const Scene& scene = example_scene("plan_scenes/walled_off");
  PlannerOptions options = walled_options();
  options.required_margin = 1.3;
  const PlanResult result = plan_task(scene, baxter(), options);
  ASSERT_TRUE(result.ok()) << result.message;
  EXPECT_EQ(result.plan.settings.required_margin, 1.3);
  for (const PlanSegment& segment : result.plan.segments)
    for (double margin : segment.margins) EXPECT_GE(margin, 1.3);
  expect_check_plan_ok(result.plan, scene);
}

TEST(PlanTask, InitialConfigurationIsTheScenesQ0) {
  const Scene& scene = example_scene("stool");
  const Candidate q0 = initial_configuration(scene, baxter());
  EXPECT_TRUE(same_pose(q0.T_world_object, scene.initial.T_world_object));
  EXPECT_TRUE(same_joints(q0.q_left, baxter().arm("left").neutral));
  EXPECT_TRUE(same_joints(q0.q_right, baxter().arm("right").neutral));
  EXPECT_TRUE(q0.profile.environment.empty());
  EXPECT_TRUE(q0.profile.robot.empty());
  // Gravity in the object frame: the board is turned about z only, so it points down.
  EXPECT_NEAR(q0.profile.gravity_dir_object.z(), -1.0, 1e-12);
}

}  // namespace
}  // namespace holdfast
