#pragma once
// holdfast::dds messages built from sample_values.hpp, and a field-by-field comparison that
// names the first differing field. Shared by the unit tests and the test peer program.

#include <cmath>
#include <sstream>
#include <string>

#include "holdfast/dds/messages.hpp"
#include "plan_dump.hpp"
#include "sample_values.hpp"

namespace holdfast_test {

namespace hd = holdfast::dds;

inline holdfast::Pose pose_about_z(const Eigen::Vector3d& position_m, double angle_rad) {
  holdfast::Pose T = holdfast::Pose::Identity();
  T.linear() = Eigen::AngleAxisd(angle_rad, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  T.translation() = position_m;
  return T;
}

inline hd::ExecutionStateMessage make_state(std::uint64_t i, const std::string& request_id) {
  hd::ExecutionStateMessage s;
  s.request_id = request_id;
  s.sample_index = i;
  s.sim_time_s = state_time_s(i);
  for (int j = 0; j < 7; ++j) {
    s.left_position_rad[j] = state_joint(i, 0, 0, j);
    s.left_velocity_radps[j] = state_joint(i, 0, 1, j);
    s.right_position_rad[j] = state_joint(i, 1, 0, j);
    s.right_velocity_radps[j] = state_joint(i, 1, 1, j);
  }
  s.left_gripper_opening_m = state_gripper_m(i, 0);
  s.right_gripper_opening_m = state_gripper_m(i, 1);
  const Eigen::Quaterniond q(state_object_quaternion(i, 3), state_object_quaternion(i, 0),
                             state_object_quaternion(i, 1), state_object_quaternion(i, 2));
  s.T_world_object = holdfast::Pose::Identity();
  s.T_world_object.linear() = q.toRotationMatrix();
  s.T_world_object.translation() = Eigen::Vector3d(
      state_object_position_m(i, 0), state_object_position_m(i, 1), state_object_position_m(i, 2));
  for (int a = 0; a < 3; ++a) {
    s.twist_world_object.linear_mps[a] = state_twist(i, 1, a);
    s.twist_world_object.angular_radps[a] = state_twist(i, 0, a);
  }
  s.configuration = state_configuration(i);
  s.operation = state_operation(i);
  s.drift_translation_m = state_drift_m(i);
  s.drift_rotation_rad = state_drift_rad(i);
  s.verdict = static_cast<hd::Verdict>(state_verdict(i));
  return s;
}

inline holdfast::RobotContact make_robot_contact(int c, int k) {
  holdfast::RobotContact r;
  r.arm = k % 2 == 0 ? holdfast::Arm::left : holdfast::Arm::right;
  r.kind = k % 2 == 0 ? holdfast::RobotContactKind::grasp : holdfast::RobotContactKind::press;
  r.site = 10 * c + k;
  for (int n = 0; n < 2 + k; ++n) {
    holdfast::PointContact point;
    point.position_m = {plan_vertex_m(c, k, n, 0), plan_vertex_m(c, k, n, 1), plan_vertex_m(c, k, n, 2)};
    point.normal = Eigen::Vector3d(0.1 * n, 0.2, 1.0).normalized();
    point.mu = 0.3 + 0.01 * n;
    if (n % 2 == 0) point.max_normal_force_N = 20.0 + n;
    r.points_object.push_back(point);
  }
  r.max_normal_force_N = 30.0 + c;
  r.mu = 0.8 - 0.01 * k;
  return r;
}

/// A hand-built holdfast::Plan (plan/plan.hpp) under request id "plan-<p>", every field set
/// to a value that depends on p and its position.
inline hd::PlanMessage make_plan(int p) {
  hd::PlanMessage message;
  message.request_id = plan_request_id(p);
  holdfast::Plan& plan = message.plan;
  plan.schema_version = 1;
  plan.scene_file = plan_scene(p);
  plan.scene_name = "task" + std::to_string(p % 4 + 1);
  plan.settings.strategy = p % 2 == 0 ? "containment" : "naive";
  plan.settings.resolution = p % 3 == 0 ? "coarse" : "medium";
  plan.settings.target_count = 100 * static_cast<std::size_t>(p);
  plan.settings.seed = 42 + static_cast<std::uint64_t>(p);
  plan.settings.friction_model = p % 2 == 0 ? "pressure" : "corners";
  plan.settings.required_margin = 1.0 + 0.05 * p;
  if (p % 2 == 1) plan.settings.carry_margin = 1.1 + 0.01 * p;  // and none: older plans
  const int n_ops = plan_operations(p);
  for (int o = 0; o < n_ops; ++o) {
    holdfast::Operation op;
    op.kind = static_cast<holdfast::OperationKind>(o % 4);
    op.label = plan_operation_label(o) + " (cut " + std::to_string(o) + ")";
    op.wrench_tool.force_N = {plan_force_N(o, 0), plan_force_N(o, 1), plan_force_N(o, 2)};
    op.wrench_tool.torque_Nm = {0.0, 0.0, 0.1 * o};
    op.T_object_tool = pose_about_z({0.01 * o, 0.02, 0.03}, 0.2 * o);
    op.tool_length_m = 0.05 + 0.001 * o;
    op.tool_radius_m = 0.002;
    plan.operations.push_back(op);
  }
  const int n_config = plan_configurations(p);
  for (int c = 0; c < n_config; ++c) {
    holdfast::PlannedConfiguration config;
    config.candidate = c == 0 ? -1 : 100 * p + c;
    for (int k = 0; k < plan_contacts(c); ++k) {
      holdfast::EnvironmentContact e;
      e.support_face = k;
      e.object_face = 5 - k;
      for (int v = 0; v < plan_region_vertices(k); ++v)
        e.region_face_m.emplace_back(plan_vertex_m(c, k, v, 0), plan_vertex_m(c, k, v, 1));
      e.mu = 0.4 + 0.1 * k;
      e.material = "wood/foam_board-" + std::to_string(k);
      config.q.profile.environment.push_back(e);
    }
    for (int k = 0; k < c % 3; ++k) config.q.profile.robot.push_back(make_robot_contact(c, k));
    config.q.profile.gravity_dir_object = Eigen::Vector3d(0.0, std::sin(0.1 * c), -std::cos(0.1 * c));
    config.q.T_world_object = pose_about_z(
        {plan_object_position_m(p, c, 0), plan_object_position_m(p, c, 1), plan_object_position_m(p, c, 2)},
        0.1 * c);
    for (int j = 0; j < 7; ++j) {
      config.q.q_left[j] = plan_joint(p, c, 0, j);
      config.q.q_right[j] = plan_joint(p, c, 1, j);
    }
    config.q.gripper_left_m = 0.01 * c;
    config.q.gripper_right_m = 0.02 + 0.001 * c;
    plan.configurations.push_back(config);
  }
  // Configurations 1..n-1 share the operations in order.
  for (int g = 1; g < n_config; ++g) {
    holdfast::PlanSegment segment;
    segment.configuration = g;
    segment.first_operation = (g - 1) * n_ops / (n_config - 1);
    segment.last_operation = g * n_ops / (n_config - 1) - 1;
    for (int k = 0; k <= segment.last_operation - segment.first_operation; ++k)
      segment.margins.push_back(plan_margin(g, k));
    plan.segments.push_back(segment);
  }
  for (int t = 0; t + 1 < n_config; ++t) {
    holdfast::Trajectory trajectory;
    trajectory.from = t;
    trajectory.to = t + 1;
    for (int s = 0; s < 5; ++s) {
      holdfast::TrajectoryStep step;
      step.kind = static_cast<holdfast::StepKind>(s);
      step.arm = s % 2 == 0 ? holdfast::Arm::right : holdfast::Arm::left;
      if (s == 4) step.holding.push_back(make_robot_contact(t, 1));
      for (int k = 0; k < plan_points(t, s); ++k) {
        holdfast::TrajectoryPoint point;
        point.t_s = plan_point_time_s(t, s, k);
        for (int j = 0; j < 7; ++j) {
          point.q_left[j] = plan_joint(p, t, 0, j) + 0.001 * k;
          point.q_right[j] = plan_joint(p, t, 1, j) - 0.001 * k;
        }
        point.gripper_left_m = 0.04 - 0.001 * s;
        point.gripper_right_m = 0.03;
        point.T_world_object = pose_about_z({0.5 + 0.001 * k, 0.1 * t, 0.7}, 0.01 * k);
        step.points.push_back(point);
      }
      trajectory.steps.push_back(step);
    }
    plan.trajectories.push_back(trajectory);
  }
  plan.statistics.candidates = 1172 + p;
  plan.statistics.operations = n_ops;
  plan.statistics.configuration_changes = n_config - 1;
  plan.statistics.baseline_changes = n_config + 2;
  plan.statistics.stability_solves = 100000 + p;
  plan.statistics.removed_links = p % 2;
  plan.statistics.searches = 1 + p % 2;
  plan.statistics.motions = 5 * (n_config - 1);
  plan.statistics.trajectory_duration_s = 12.5 + p;
  plan.statistics.total_s = 3.25;
  plan.statistics.stage_times = {{"sample", 0.5}, {"graph", 0.25}, {"search", 0.125}, {"motion", 1.5}};
  plan.complete = p % 2 == 0;
  plan.incomplete_reason = plan.complete ? "" : "motion budget of 1 s ran out";
  return message;
}

// ---- comparison: "" when equal, else the first differing field ----

class Diff {
 public:
  template <class T>
  void eq(const std::string& field, const T& a, const T& b) {
    if (!text_.empty() || a == b) return;
    std::ostringstream s;
    s << field << ": " << a << " != " << b;
    text_ = s.str();
  }
  void near(const std::string& field, double a, double b, double tol = 1e-12) {
    if (!text_.empty() || std::abs(a - b) <= tol) return;
    std::ostringstream s;
    s.precision(17);
    s << field << ": " << a << " != " << b;
    text_ = s.str();
  }
  void pose(const std::string& field, const holdfast::Pose& a, const holdfast::Pose& b) {
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 4; ++c)
        near(field + "(" + std::to_string(r) + "," + std::to_string(c) + ")", a.matrix()(r, c),
             b.matrix()(r, c));
  }
  void joints(const std::string& field, const hd::JointVector& a, const hd::JointVector& b) {
    for (int j = 0; j < 7; ++j) eq(field + "[" + std::to_string(j) + "]", a[j], b[j]);
  }
  void vec(const std::string& field, const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
    for (int k = 0; k < 3; ++k) eq(field + "[" + std::to_string(k) + "]", a[k], b[k]);
  }
  const std::string& text() const { return text_; }

 private:
  std::string text_;
};

inline int as_int(hd::Verdict v) { return static_cast<int>(v); }

inline std::string compare(const hd::ExecutionStateMessage& a, const hd::ExecutionStateMessage& b) {
  Diff d;
  d.eq("request_id", a.request_id, b.request_id);
  d.eq("sample_index", a.sample_index, b.sample_index);
  d.eq("sim_time_s", a.sim_time_s, b.sim_time_s);
  d.joints("left_position_rad", a.left_position_rad, b.left_position_rad);
  d.joints("left_velocity_radps", a.left_velocity_radps, b.left_velocity_radps);
  d.joints("right_position_rad", a.right_position_rad, b.right_position_rad);
  d.joints("right_velocity_radps", a.right_velocity_radps, b.right_velocity_radps);
  d.eq("left_gripper_opening_m", a.left_gripper_opening_m, b.left_gripper_opening_m);
  d.eq("right_gripper_opening_m", a.right_gripper_opening_m, b.right_gripper_opening_m);
  d.pose("T_world_object", a.T_world_object, b.T_world_object);
  d.vec("twist.linear_mps", a.twist_world_object.linear_mps, b.twist_world_object.linear_mps);
  d.vec("twist.angular_radps", a.twist_world_object.angular_radps, b.twist_world_object.angular_radps);
  d.eq("configuration", a.configuration, b.configuration);
  d.eq("operation", a.operation, b.operation);
  d.eq("drift_translation_m", a.drift_translation_m, b.drift_translation_m);
  d.eq("drift_rotation_rad", a.drift_rotation_rad, b.drift_rotation_rad);
  d.eq("verdict", as_int(a.verdict), as_int(b.verdict));
  return d.text();
}

/// "" when equal (poses and numbers to 1e-12), else the first differing field's path.
inline std::string compare(const hd::PlanMessage& a, const hd::PlanMessage& b) {
  return compare_dumps(dump_plan(a.request_id, a.plan), dump_plan(b.request_id, b.plan), 1e-12);
}

}  // namespace holdfast_test
