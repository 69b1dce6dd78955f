#pragma once
// holdfast::dds messages built from sample_values.hpp, and a field-by-field comparison that
// names the first differing field. Shared by the unit tests and the test peer program.

#include <cmath>
#include <sstream>
#include <string>

#include "holdfast/dds/messages.hpp"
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

inline hd::PlanMessage make_plan(int p) {
  hd::PlanMessage plan;
  plan.request_id = plan_request_id(p);
  plan.schema_version = 1;
  plan.scene = plan_scene(p);
  plan.settings.strategy = p % 2 == 0 ? hd::Strategy::kContainment : hd::Strategy::kNaive;
  plan.settings.resolution = 0.01 * (p + 1);
  plan.settings.seed = 42 + static_cast<std::uint64_t>(p);
  plan.settings.verify = p % 2 == 0;
  plan.settings.state_rate_hz = 100.0;
  const int n_config = plan_configurations(p);
  for (int c = 0; c < n_config; ++c) {
    hd::ConfigurationMessage config;
    for (int j = 0; j < 7; ++j) {
      config.left_rad[j] = plan_joint(p, c, 0, j);
      config.right_rad[j] = plan_joint(p, c, 1, j);
    }
    config.left_gripper = c % 2 == 1 ? hd::GripperMode::kGrasp : hd::GripperMode::kOpen;
    config.right_gripper = c % 3 == 2 ? hd::GripperMode::kPress : hd::GripperMode::kOpen;
    config.T_world_object = pose_about_z(
        {plan_object_position_m(p, c, 0), plan_object_position_m(p, c, 1), plan_object_position_m(p, c, 2)},
        0.1 * c);
    for (int k = 0; k < plan_contacts(c); ++k) {
      hd::ContactMessage contact;
      contact.kind = static_cast<hd::ContactKind>(k);  // environment, grasp, press
      contact.arm = static_cast<hd::Arm>(k);           // none, left, right
      contact.site = plan_site(c, k);
      for (int v = 0; v < plan_region_vertices(k); ++v) {
        contact.region_object_m.emplace_back(plan_vertex_m(c, k, v, 0), plan_vertex_m(c, k, v, 1),
                                             plan_vertex_m(c, k, v, 2));
      }
      config.contacts.push_back(std::move(contact));
    }
    plan.configurations.push_back(std::move(config));
  }
  const int n_ops = plan_operations(p);
  for (int o = 0; o < n_ops; ++o) {
    hd::OperationMessage op;
    op.kind = static_cast<hd::OperationKind>(o % 3);
    op.label = plan_operation_label(o);
    op.wrench_tool.force_N = {plan_force_N(o, 0), plan_force_N(o, 1), plan_force_N(o, 2)};
    op.wrench_tool.torque_Nm = {0.0, 0.0, 0.1 * o};
    op.T_object_tool = pose_about_z({0.01 * o, 0.02, 0.03}, 0.0);
    plan.operations.push_back(std::move(op));
  }
  for (int g = 0; g < n_config; ++g) {
    hd::SegmentMessage segment;
    segment.configuration = static_cast<std::uint32_t>(g);
    segment.first_operation = static_cast<std::uint32_t>(g * n_ops / n_config);
    segment.last_operation = static_cast<std::uint32_t>((g + 1) * n_ops / n_config - 1);
    for (std::uint32_t k = 0; k <= segment.last_operation - segment.first_operation; ++k)
      segment.margins.push_back(plan_margin(g, static_cast<int>(k)));
    plan.segments.push_back(std::move(segment));
  }
  for (int t = 0; t + 1 < n_config; ++t) {
    hd::TrajectoryMessage trajectory;
    trajectory.from_configuration = static_cast<std::uint32_t>(t);
    trajectory.to_configuration = static_cast<std::uint32_t>(t + 1);
    for (int s = 0; s < 5; ++s) {
      hd::StepMessage step;
      step.kind = static_cast<hd::StepKind>(s);
      for (int k = 0; k < plan_points(t, s); ++k) {
        hd::TrajectoryPointMessage point;
        point.t_s = plan_point_time_s(t, s, k);
        for (int j = 0; j < 7; ++j) {
          point.left_rad[j] = plan_joint(p, t, 0, j) + 0.001 * k;
          point.right_rad[j] = plan_joint(p, t, 1, j) - 0.001 * k;
        }
        point.left_gripper_opening_m = 0.04 - 0.001 * s;
        point.right_gripper_opening_m = 0.03;
        point.T_world_object = pose_about_z({0.5 + 0.001 * k, 0.1 * t, 0.7}, 0.0);
        step.points.push_back(point);
      }
      trajectory.steps.push_back(std::move(step));
    }
    plan.trajectories.push_back(std::move(trajectory));
  }
  plan.statistics.candidates = 1172 + static_cast<std::uint64_t>(p);
  plan.statistics.configuration_changes = static_cast<std::uint64_t>(n_config - 1);
  plan.statistics.stability_solves = 100000 + static_cast<std::uint64_t>(p);
  plan.statistics.removed_edges = static_cast<std::uint64_t>(p % 2);
  plan.statistics.stage_times = {{"sample", 0.5}, {"graph", 0.25}, {"search", 0.125}, {"motion", 1.5}};
  return plan;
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

inline std::string compare(const hd::PlanMessage& a, const hd::PlanMessage& b) {
  Diff d;
  d.eq("request_id", a.request_id, b.request_id);
  d.eq("schema_version", a.schema_version, b.schema_version);
  d.eq("scene", a.scene, b.scene);
  d.eq("settings.strategy", static_cast<int>(a.settings.strategy), static_cast<int>(b.settings.strategy));
  d.eq("settings.resolution", a.settings.resolution, b.settings.resolution);
  d.eq("settings.seed", a.settings.seed, b.settings.seed);
  d.eq("settings.verify", a.settings.verify, b.settings.verify);
  d.eq("settings.state_rate_hz", a.settings.state_rate_hz, b.settings.state_rate_hz);
  d.eq("configurations.size", a.configurations.size(), b.configurations.size());
  for (std::size_t c = 0; c < a.configurations.size() && d.text().empty(); ++c) {
    const auto &x = a.configurations[c], &y = b.configurations[c];
    const std::string f = "configurations[" + std::to_string(c) + "].";
    d.joints(f + "left_rad", x.left_rad, y.left_rad);
    d.joints(f + "right_rad", x.right_rad, y.right_rad);
    d.eq(f + "left_gripper", static_cast<int>(x.left_gripper), static_cast<int>(y.left_gripper));
    d.eq(f + "right_gripper", static_cast<int>(x.right_gripper), static_cast<int>(y.right_gripper));
    d.pose(f + "T_world_object", x.T_world_object, y.T_world_object);
    d.eq(f + "contacts.size", x.contacts.size(), y.contacts.size());
    for (std::size_t k = 0; k < x.contacts.size() && d.text().empty(); ++k) {
      const auto &u = x.contacts[k], &v = y.contacts[k];
      const std::string g = f + "contacts[" + std::to_string(k) + "].";
      d.eq(g + "kind", static_cast<int>(u.kind), static_cast<int>(v.kind));
      d.eq(g + "arm", static_cast<int>(u.arm), static_cast<int>(v.arm));
      d.eq(g + "site", u.site, v.site);
      d.eq(g + "region.size", u.region_object_m.size(), v.region_object_m.size());
      for (std::size_t r = 0; r < u.region_object_m.size() && d.text().empty(); ++r)
        d.vec(g + "region[" + std::to_string(r) + "]", u.region_object_m[r], v.region_object_m[r]);
    }
  }
  d.eq("segments.size", a.segments.size(), b.segments.size());
  for (std::size_t g = 0; g < a.segments.size() && d.text().empty(); ++g) {
    const auto &x = a.segments[g], &y = b.segments[g];
    const std::string f = "segments[" + std::to_string(g) + "].";
    d.eq(f + "configuration", x.configuration, y.configuration);
    d.eq(f + "first_operation", x.first_operation, y.first_operation);
    d.eq(f + "last_operation", x.last_operation, y.last_operation);
    d.eq(f + "margins.size", x.margins.size(), y.margins.size());
    for (std::size_t k = 0; k < x.margins.size(); ++k)
      d.eq(f + "margins[" + std::to_string(k) + "]", x.margins[k], y.margins[k]);
  }
  d.eq("trajectories.size", a.trajectories.size(), b.trajectories.size());
  for (std::size_t t = 0; t < a.trajectories.size() && d.text().empty(); ++t) {
    const auto &x = a.trajectories[t], &y = b.trajectories[t];
    const std::string f = "trajectories[" + std::to_string(t) + "].";
    d.eq(f + "from", x.from_configuration, y.from_configuration);
    d.eq(f + "to", x.to_configuration, y.to_configuration);
    d.eq(f + "steps.size", x.steps.size(), y.steps.size());
    for (std::size_t s = 0; s < x.steps.size() && d.text().empty(); ++s) {
      const auto &u = x.steps[s], &v = y.steps[s];
      const std::string g = f + "steps[" + std::to_string(s) + "].";
      d.eq(g + "kind", static_cast<int>(u.kind), static_cast<int>(v.kind));
      d.eq(g + "points.size", u.points.size(), v.points.size());
      for (std::size_t k = 0; k < u.points.size() && d.text().empty(); ++k) {
        const auto &m = u.points[k], &n = v.points[k];
        const std::string h = g + "points[" + std::to_string(k) + "].";
        d.eq(h + "t_s", m.t_s, n.t_s);
        d.joints(h + "left_rad", m.left_rad, n.left_rad);
        d.joints(h + "right_rad", m.right_rad, n.right_rad);
        d.eq(h + "left_gripper_opening_m", m.left_gripper_opening_m, n.left_gripper_opening_m);
        d.eq(h + "right_gripper_opening_m", m.right_gripper_opening_m, n.right_gripper_opening_m);
        d.pose(h + "T_world_object", m.T_world_object, n.T_world_object);
      }
    }
  }
  d.eq("operations.size", a.operations.size(), b.operations.size());
  for (std::size_t o = 0; o < a.operations.size() && d.text().empty(); ++o) {
    const auto &x = a.operations[o], &y = b.operations[o];
    const std::string f = "operations[" + std::to_string(o) + "].";
    d.eq(f + "kind", static_cast<int>(x.kind), static_cast<int>(y.kind));
    d.eq(f + "label", x.label, y.label);
    d.vec(f + "force_N", x.wrench_tool.force_N, y.wrench_tool.force_N);
    d.vec(f + "torque_Nm", x.wrench_tool.torque_Nm, y.wrench_tool.torque_Nm);
    d.pose(f + "T_object_tool", x.T_object_tool, y.T_object_tool);
  }
  const auto &x = a.statistics, &y = b.statistics;
  d.eq("statistics.candidates", x.candidates, y.candidates);
  d.eq("statistics.configuration_changes", x.configuration_changes, y.configuration_changes);
  d.eq("statistics.stability_solves", x.stability_solves, y.stability_solves);
  d.eq("statistics.removed_edges", x.removed_edges, y.removed_edges);
  d.eq("statistics.stage_times.size", x.stage_times.size(), y.stage_times.size());
  for (std::size_t k = 0; k < x.stage_times.size() && d.text().empty(); ++k) {
    d.eq("statistics.stage_times[" + std::to_string(k) + "].stage", x.stage_times[k].stage, y.stage_times[k].stage);
    d.eq("statistics.stage_times[" + std::to_string(k) + "].seconds", x.stage_times[k].seconds, y.stage_times[k].seconds);
  }
  return d.text();
}

}  // namespace holdfast_test
