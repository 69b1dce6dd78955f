#pragma once
// A plan as "path value" lines, one per field, in the IDL's member order (the Fast DDS
// subscriber prints the same lines from what it decoded, fastdds_subscriber.cpp). Poses are
// printed as position + quaternion (x, y, z, w) with w >= 0, as they travel.

#include <sstream>
#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "dump_compare.hpp"
#include "holdfast/plan/plan.hpp"

namespace holdfast_test {

class PlanDumper {
 public:
  void value(const std::string& path, double x) { out_ << path << ' ' << dump_number(x) << '\n'; }
  void text(const std::string& path, const std::string& s) { out_ << path << ' ' << s << '\n'; }
  void vec(const std::string& path, const Eigen::Vector3d& v) {
    for (int a = 0; a < 3; ++a) value(path + "[" + std::to_string(a) + "]", v[a]);
  }
  void pose(const std::string& path, const holdfast::Pose& T) {
    vec(path + ".p", T.translation());
    Eigen::Quaterniond q(T.linear());
    if (q.w() < 0.0) q.coeffs() = -q.coeffs();
    value(path + ".q[0]", q.x());
    value(path + ".q[1]", q.y());
    value(path + ".q[2]", q.z());
    value(path + ".q[3]", q.w());
  }
  template <class Joints>
  void joints(const std::string& path, const Joints& q) {
    for (int j = 0; j < 7; ++j) value(path + "[" + std::to_string(j) + "]", q[j]);
  }
  void robot(const std::string& path, const std::vector<holdfast::RobotContact>& contacts) {
    value(path + ".size", static_cast<double>(contacts.size()));
    for (std::size_t i = 0; i < contacts.size(); ++i) {
      const holdfast::RobotContact& c = contacts[i];
      const std::string f = path + "[" + std::to_string(i) + "].";
      value(f + "arm", static_cast<int>(c.arm));
      value(f + "kind", static_cast<int>(c.kind));
      value(f + "site", c.site);
      value(f + "points.size", static_cast<double>(c.points_object.size()));
      for (std::size_t k = 0; k < c.points_object.size(); ++k) {
        const holdfast::PointContact& p = c.points_object[k];
        const std::string g = f + "points[" + std::to_string(k) + "].";
        vec(g + "position_m", p.position_m);
        vec(g + "normal", p.normal);
        value(g + "limit_group", p.limit_group);
        if (point_limits_) {  // plan.json takes them from the contact (its mu and force limit)
          value(g + "mu", p.mu);
          value(g + "max_normal_force_given", p.max_normal_force_N.has_value() ? 1 : 0);
          value(g + "max_normal_force_N", p.max_normal_force_N.value_or(0.0));
        }
      }
      value(f + "max_normal_force_N", c.max_normal_force_N);
      value(f + "mu", c.mu);
    }
  }
  std::string str() const { return out_.str(); }
  bool point_limits_ = true;

 private:
  std::ostringstream out_;
};

/// `with_wall_clock` false dumps only what plan.json holds: no statistics.total_s and
/// stage_times (wall-clock figures), no per-point mu and force limit of robot contacts (plan.json
/// stores them once per contact).
inline std::string dump_plan(const std::string& request_id, const holdfast::Plan& plan,
                             bool with_wall_clock = true) {
  PlanDumper d;
  d.point_limits_ = with_wall_clock;
  d.text("request_id", request_id);
  d.value("schema_version", plan.schema_version);
  d.text("scene_file", plan.scene_file);
  d.text("scene_name", plan.scene_name);
  d.text("settings.strategy", plan.settings.strategy);
  d.text("settings.resolution", plan.settings.resolution);
  d.value("settings.target_count", static_cast<double>(plan.settings.target_count));
  d.text("settings.seed", std::to_string(plan.settings.seed));
  d.text("settings.friction_model", plan.settings.friction_model);
  d.value("settings.required_margin", plan.settings.required_margin);
  d.value("settings.carry_margin_given", plan.settings.carry_margin.has_value() ? 1 : 0);
  d.value("settings.carry_margin", plan.settings.carry_margin.value_or(0.0));
  d.value("operations.size", static_cast<double>(plan.operations.size()));
  for (std::size_t i = 0; i < plan.operations.size(); ++i) {
    const holdfast::Operation& op = plan.operations[i];
    const std::string f = "operations[" + std::to_string(i) + "].";
    d.value(f + "kind", static_cast<int>(op.kind));
    d.text(f + "label", op.label);
    d.vec(f + "force_N", op.wrench_tool.force_N);
    d.vec(f + "torque_Nm", op.wrench_tool.torque_Nm);
    d.pose(f + "T_object_tool", op.T_object_tool);
    d.value(f + "tool_length_m", op.tool_length_m);
    d.value(f + "tool_radius_m", op.tool_radius_m);
  }
  d.value("configurations.size", static_cast<double>(plan.configurations.size()));
  for (std::size_t i = 0; i < plan.configurations.size(); ++i) {
    const holdfast::PlannedConfiguration& c = plan.configurations[i];
    const std::string f = "configurations[" + std::to_string(i) + "].";
    d.value(f + "candidate", c.candidate);
    d.value(f + "environment.size", static_cast<double>(c.q.profile.environment.size()));
    for (std::size_t j = 0; j < c.q.profile.environment.size(); ++j) {
      const holdfast::EnvironmentContact& e = c.q.profile.environment[j];
      const std::string g = f + "environment[" + std::to_string(j) + "].";
      d.value(g + "support_face", e.support_face);
      d.value(g + "object_face", e.object_face);
      d.value(g + "region.size", static_cast<double>(e.region_face_m.size()));
      for (std::size_t v = 0; v < e.region_face_m.size(); ++v) {
        d.value(g + "region[" + std::to_string(v) + "].u", e.region_face_m[v].x());
        d.value(g + "region[" + std::to_string(v) + "].v", e.region_face_m[v].y());
      }
      d.value(g + "mu", e.mu);
      d.text(g + "material", e.material);
    }
    d.robot(f + "robot", c.q.profile.robot);
    d.vec(f + "gravity_dir_object", c.q.profile.gravity_dir_object);
    d.pose(f + "T_world_object", c.q.T_world_object);
    d.joints(f + "left_rad", c.q.q_left);
    d.joints(f + "right_rad", c.q.q_right);
    d.value(f + "left_gripper_opening_m", c.q.gripper_left_m);
    d.value(f + "right_gripper_opening_m", c.q.gripper_right_m);
  }
  d.value("segments.size", static_cast<double>(plan.segments.size()));
  for (std::size_t i = 0; i < plan.segments.size(); ++i) {
    const holdfast::PlanSegment& g = plan.segments[i];
    const std::string f = "segments[" + std::to_string(i) + "].";
    d.value(f + "configuration", g.configuration);
    d.value(f + "first_operation", g.first_operation);
    d.value(f + "last_operation", g.last_operation);
    d.value(f + "margins.size", static_cast<double>(g.margins.size()));
    for (std::size_t k = 0; k < g.margins.size(); ++k)
      d.value(f + "margins[" + std::to_string(k) + "]", g.margins[k]);
  }
  d.value("trajectories.size", static_cast<double>(plan.trajectories.size()));
  for (std::size_t i = 0; i < plan.trajectories.size(); ++i) {
    const holdfast::Trajectory& t = plan.trajectories[i];
    const std::string f = "trajectories[" + std::to_string(i) + "].";
    d.value(f + "from", t.from);
    d.value(f + "to", t.to);
    d.value(f + "steps.size", static_cast<double>(t.steps.size()));
    for (std::size_t j = 0; j < t.steps.size(); ++j) {
      const holdfast::TrajectoryStep& st = t.steps[j];
      const std::string g = f + "steps[" + std::to_string(j) + "].";
      d.value(g + "kind", static_cast<int>(st.kind));
      d.value(g + "arm", static_cast<int>(st.arm));
      d.robot(g + "holding", st.holding);
      d.value(g + "points.size", static_cast<double>(st.points.size()));
      for (std::size_t k = 0; k < st.points.size(); ++k) {
        const holdfast::TrajectoryPoint& p = st.points[k];
        const std::string h = g + "points[" + std::to_string(k) + "].";
        d.value(h + "t_s", p.t_s);
        d.joints(h + "left_rad", p.q_left);
        d.joints(h + "right_rad", p.q_right);
        d.value(h + "left_gripper_opening_m", p.gripper_left_m);
        d.value(h + "right_gripper_opening_m", p.gripper_right_m);
        d.pose(h + "T_world_object", p.T_world_object);
      }
    }
  }
  const holdfast::PlanStatistics& s = plan.statistics;
  d.value("statistics.candidates", s.candidates);
  d.value("statistics.operations", s.operations);
  d.value("statistics.configuration_changes", s.configuration_changes);
  d.value("statistics.baseline_changes", s.baseline_changes);
  d.value("statistics.stability_solves", static_cast<double>(s.stability_solves));
  d.value("statistics.removed_links", s.removed_links);
  d.value("statistics.searches", s.searches);
  d.value("statistics.motions", s.motions);
  d.value("statistics.trajectory_duration_s", s.trajectory_duration_s);
  if (with_wall_clock) {
    d.value("statistics.total_s", s.total_s);
    d.value("statistics.stage_times.size", static_cast<double>(s.stage_times.size()));
    for (std::size_t i = 0; i < s.stage_times.size(); ++i) {
      d.text("statistics.stage_times[" + std::to_string(i) + "].stage", s.stage_times[i].stage);
      d.value("statistics.stage_times[" + std::to_string(i) + "].seconds", s.stage_times[i].seconds);
    }
  }
  d.value("complete", plan.complete ? 1 : 0);
  d.text("incomplete_reason", plan.incomplete_reason);
  return d.str();
}

}  // namespace holdfast_test
