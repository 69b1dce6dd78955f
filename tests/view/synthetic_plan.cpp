#include "view/synthetic_plan.hpp"

#include <filesystem>

#include "holdfast/model/scene_loader.hpp"

namespace holdfast::test {
namespace {

RobotContact press_at(Arm arm, const Eigen::Vector3d& p_object) {
  RobotContact c;
  c.arm = arm;
  c.kind = RobotContactKind::press;
  c.site = 3;
  PointContact point;
  point.position_m = p_object;
  point.normal = -Eigen::Vector3d::UnitZ();
  c.points_object = {point};
  c.max_normal_force_N = 20.0;
  c.mu = 0.8;
  return c;
}

EnvironmentContact bottom_region(double u0, double u1) {
  EnvironmentContact e;
  e.support_face = 0;
  e.object_face = 5;  // box 0, -z (faces: +x, -x, +y, -y, +z, -z)
  e.region_face_m = {{u0, -0.2}, {u1, -0.2}, {u1, 0.2}, {u0, 0.2}};
  e.mu = 0.4;
  e.material = "foam_board/plywood";
  return e;
}

TrajectoryStep step(StepKind kind, Arm arm, int points, const Candidate& a, const Candidate& b) {
  TrajectoryStep s;
  s.kind = kind;
  s.arm = arm;
  for (int i = 0; i < points; ++i) {
    const double f = points > 1 ? static_cast<double>(i) / (points - 1) : 0.0;
    TrajectoryPoint p;
    p.t_s = 0.5 * i;
    p.q_left = (1 - f) * a.q_left + f * b.q_left;
    p.q_right = (1 - f) * a.q_right + f * b.q_right;
    p.gripper_left_m = (1 - f) * a.gripper_left_m + f * b.gripper_left_m;
    p.gripper_right_m = (1 - f) * a.gripper_right_m + f * b.gripper_right_m;
    p.T_world_object = a.T_world_object;
    p.T_world_object.translation() = (1 - f) * a.T_world_object.translation() + f * b.T_world_object.translation();
    s.points.push_back(p);
  }
  return s;
}

}  // namespace

Scene stool_scene() {
  return load_scene(std::filesystem::path(HOLDFAST_SOURCE_DIR) / "examples/scenes/stool.yaml");
}

Plan synthetic_plan(const Scene& scene, const RobotModel& robot) {
  Plan plan;
  plan.scene_file = (std::filesystem::path(HOLDFAST_SOURCE_DIR) / "examples/scenes/stool.yaml").string();
  plan.scene_name = "stool";
  plan.operations = scene.task.operations;
  const ArmChain& left = robot.arm("left");
  const ArmChain& right = robot.arm("right");

  PlannedConfiguration q0;
  q0.q.T_world_object = scene.initial.T_world_object;
  q0.q.q_left = left.neutral;
  q0.q.q_right = right.neutral;
  plan.configurations.push_back(q0);

  PlannedConfiguration q1 = q0;
  q1.candidate = 7;
  q1.q.profile.environment = {bottom_region(-0.25, 0.25)};
  q1.q.profile.robot = {press_at(Arm::left, {0.1, 0.1, 0.005})};
  q1.q.q_left(1) += 0.3;
  plan.configurations.push_back(q1);

  PlannedConfiguration q2 = q1;
  q2.candidate = 12;
  q2.q.T_world_object.translation().x() += 0.05;
  q2.q.profile.environment = {bottom_region(-0.25, 0.0), bottom_region(0.02, 0.25)};
  RobotContact grasp;
  grasp.arm = Arm::left;
  grasp.kind = RobotContactKind::grasp;
  grasp.site = 1;
  PointContact top, bottom;
  top.position_m = {0.24, 0.0, 0.005};
  top.normal = -Eigen::Vector3d::UnitZ();
  bottom.position_m = {0.24, 0.0, -0.005};
  bottom.normal = Eigen::Vector3d::UnitZ();
  grasp.points_object = {top, bottom};
  grasp.max_normal_force_N = 35.0;
  grasp.mu = 0.8;
  q2.q.profile.robot = {grasp, press_at(Arm::right, {-0.1, -0.1, 0.005})};
  q2.q.q_right(1) += 0.2;
  q2.q.gripper_left_m = 0.01;
  plan.configurations.push_back(q2);

  const int n = static_cast<int>(plan.operations.size());
  PlanSegment s1{1, 0, n / 2 - 1, {}};
  PlanSegment s2{2, n / 2, n - 1, {}};
  for (int j = s1.first_operation; j <= s1.last_operation; ++j) s1.margins.push_back(1.0 + 0.1 * j);
  for (int j = s2.first_operation; j <= s2.last_operation; ++j) s2.margins.push_back(1.0 + 0.1 * j);
  plan.segments = {s1, s2};

  Trajectory t0;
  t0.from = 0;
  t0.to = 1;
  t0.steps = {step(StepKind::transit, Arm::left, 7, q0.q, q1.q)};
  Trajectory t1;
  t1.from = 1;
  t1.to = 2;
  t1.steps = {step(StepKind::release, Arm::left, 3, q1.q, q1.q),
              step(StepKind::transfer, Arm::left, 40, q1.q, q2.q)};
  plan.trajectories = {t0, t1};
  plan.statistics.operations = n;
  plan.statistics.configuration_changes = 2;
  return plan;
}

}  // namespace holdfast::test
