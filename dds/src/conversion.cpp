// The single conversion layer between holdfast's DDS messages and the idlc-generated C structs
// (issue 7). Writing points the C structs at the messages' own strings and arrays and at a
// writer-owned scratch for nested sequences, so nothing is copied twice and nothing allocates
// once the scratch has grown; reading copies into the message, reusing its storage.

#include "conversion.hpp"

#include <algorithm>
#include <cstring>
#include <string>

#include "holdfast/execute/plan_verify.hpp"
#include "holdfast/model/input_error.hpp"

namespace holdfast::dds::detail {
namespace {

// ---- small values ----

void copy_request_id(const std::string& id, char (&out)[kMaxRequestIdLength + 1]) {
  if (id.size() > kMaxRequestIdLength) {
    throw InputError("", "request_id",
                     "'" + id.substr(0, 80) + (id.size() > 80 ? "...'" : "'") + " has " +
                         std::to_string(id.size()) + " characters, at most " +
                         std::to_string(kMaxRequestIdLength) + " are allowed");
  }
  std::memcpy(out, id.data(), id.size());
  out[id.size()] = '\0';
}

// Cyclone only reads the string during dds_write(); the const_cast never leads to a write.
char* borrow(const std::string& s) { return const_cast<char*>(s.c_str()); }

void assign(const char* s, std::string& out) { out.assign(s != nullptr ? s : ""); }

holdfast_Vector3 to_idl_vector(const Eigen::Vector3d& v) { return {v.x(), v.y(), v.z()}; }
Eigen::Vector3d from_idl_vector(const holdfast_Vector3& v) { return {v.x, v.y, v.z}; }

holdfast_Transform to_idl_transform(const Pose& T) {
  const Eigen::Quaterniond q(T.linear());
  holdfast_Transform out;
  out.position_m = to_idl_vector(T.translation());
  out.orientation = {q.x(), q.y(), q.z(), q.w()};
  return out;
}

// A zero quaternion from a peer maps to the identity rotation; others are normalized.
Pose from_idl_transform(const holdfast_Transform& in) {
  Eigen::Quaterniond q(in.orientation.w, in.orientation.x, in.orientation.y, in.orientation.z);
  const double norm = q.norm();
  q = norm > 1e-12 ? Eigen::Quaterniond(q.coeffs() / norm) : Eigen::Quaterniond::Identity();
  Pose T = Pose::Identity();
  T.linear() = q.toRotationMatrix();
  T.translation() = from_idl_vector(in.position_m);
  return T;
}

void to_idl_joints(const JointVector& in, double (&out)[7]) { std::copy(in.begin(), in.end(), out); }
void from_idl_joints(const double (&in)[7], JointVector& out) { std::copy(in, in + 7, out.begin()); }

// A sequence viewing `count` elements at `data`, not owned (Cyclone frees nothing on write).
template <class Seq, class T>
Seq view(T* data, std::size_t count) {
  Seq seq;
  seq._maximum = static_cast<uint32_t>(count);
  seq._length = static_cast<uint32_t>(count);
  seq._buffer = count > 0 ? data : nullptr;
  seq._release = false;
  return seq;
}

template <class Enum, class IdlEnum>
Enum from_idl_enum(IdlEnum value) {
  return static_cast<Enum>(static_cast<int>(value));
}
template <class IdlEnum, class Enum>
IdlEnum to_idl_enum(Enum value) {
  return static_cast<IdlEnum>(static_cast<int>(value));
}

holdfast_RequestSettings to_idl_settings(const PlanSettingsMessage& in) {
  holdfast_RequestSettings out;
  out.strategy = to_idl_enum<holdfast_Strategy>(in.strategy);
  out.resolution = borrow(in.resolution);
  out.target_count = in.target_count;
  out.seed_given = in.seed.has_value();
  out.seed = in.seed.value_or(0);
  out.verify = in.verify;
  out.state_rate_hz = in.state_rate_hz;
  out.force_scale = in.force_scale;
  out.required_margin_given = in.required_margin.has_value();
  out.required_margin = in.required_margin.value_or(0.0);
  out.carry_margin_given = in.carry_margin.has_value();
  out.carry_margin = in.carry_margin.value_or(0.0);
  out.max_removed_links_given = in.max_removed_links.has_value();
  out.max_removed_links = in.max_removed_links.value_or(0);
  out.time_budget_given = in.time_budget_s.has_value();
  out.time_budget_s = in.time_budget_s.value_or(0.0);
  return out;
}

void from_idl_settings(const holdfast_RequestSettings& in, PlanSettingsMessage& out) {
  out.strategy = from_idl_enum<Strategy>(in.strategy);
  assign(in.resolution, out.resolution);
  out.target_count = in.target_count;
  out.seed = in.seed_given ? std::optional<std::uint64_t>(in.seed) : std::nullopt;
  out.verify = in.verify;
  out.state_rate_hz = in.state_rate_hz;
  out.force_scale = in.force_scale;
  out.required_margin =
      in.required_margin_given ? std::optional<double>(in.required_margin) : std::nullopt;
  out.carry_margin = in.carry_margin_given ? std::optional<double>(in.carry_margin) : std::nullopt;
  out.max_removed_links = in.max_removed_links_given
                              ? std::optional<std::uint32_t>(in.max_removed_links)
                              : std::nullopt;
  out.time_budget_s = in.time_budget_given ? std::optional<double>(in.time_budget_s) : std::nullopt;
}

void to_idl_joints(const ArmVector& in, double (&out)[7]) {
  for (int j = 0; j < 7; ++j) out[j] = in[j];
}
void from_idl_joints(const double (&in)[7], ArmVector& out) {
  for (int j = 0; j < 7; ++j) out[j] = in[j];
}

holdfast_TrajectoryPoint to_idl_point(const TrajectoryPoint& in) {
  holdfast_TrajectoryPoint out;
  out.t_s = in.t_s;
  to_idl_joints(in.q_left, out.left_rad);
  to_idl_joints(in.q_right, out.right_rad);
  out.left_gripper_opening_m = in.gripper_left_m;
  out.right_gripper_opening_m = in.gripper_right_m;
  out.T_world_object = to_idl_transform(in.T_world_object);
  return out;
}

void from_idl_point(const holdfast_TrajectoryPoint& in, TrajectoryPoint& out) {
  out.t_s = in.t_s;
  from_idl_joints(in.left_rad, out.q_left);
  from_idl_joints(in.right_rad, out.q_right);
  out.gripper_left_m = in.left_gripper_opening_m;
  out.gripper_right_m = in.right_gripper_opening_m;
  out.T_world_object = from_idl_transform(in.T_world_object);
}

// Robot contacts live in one flattened scratch (configurations' first, then the steps'
// holding sets); `next` is the first free slot and advances.
std::size_t count_points(const std::vector<RobotContact>& contacts) {
  std::size_t n = 0;
  for (const RobotContact& c : contacts) n += c.points_object.size();
  return n;
}

dds_sequence_holdfast_RobotContact to_idl_robot(const std::vector<RobotContact>& in,
                                                Scratch<PlanMessage>& s, std::size_t& next,
                                                std::size_t& next_point) {
  const auto seq = view<dds_sequence_holdfast_RobotContact>(s.robot.data() + next, in.size());
  for (const RobotContact& c : in) {
    holdfast_RobotContact& o = s.robot[next++];
    o.arm = to_idl_enum<holdfast_Arm>(c.arm);
    o.kind = to_idl_enum<holdfast_RobotContactKind>(c.kind);
    o.site = c.site;
    o.points_object = view<dds_sequence_holdfast_PointContact>(s.points_object.data() + next_point,
                                                               c.points_object.size());
    for (const PointContact& p : c.points_object) {
      holdfast_PointContact& po = s.points_object[next_point++];
      po.position_m = to_idl_vector(p.position_m);
      po.normal = to_idl_vector(p.normal);
      po.mu = p.mu;
      po.max_normal_force_given = p.max_normal_force_N.has_value();
      po.max_normal_force_N = p.max_normal_force_N.value_or(0.0);
      po.limit_group = p.limit_group;
    }
    o.max_normal_force_N = c.max_normal_force_N;
    o.mu = c.mu;
  }
  return seq;
}

void from_idl_robot(const dds_sequence_holdfast_RobotContact& in, std::vector<RobotContact>& out) {
  out.resize(in._length);
  for (uint32_t i = 0; i < in._length; ++i) {
    const holdfast_RobotContact& c = in._buffer[i];
    RobotContact& o = out[i];
    o.arm = from_idl_enum<Arm>(c.arm);
    o.kind = from_idl_enum<RobotContactKind>(c.kind);
    o.site = c.site;
    o.points_object.resize(c.points_object._length);
    for (uint32_t k = 0; k < c.points_object._length; ++k) {
      const holdfast_PointContact& p = c.points_object._buffer[k];
      PointContact& po = o.points_object[k];
      po.position_m = from_idl_vector(p.position_m);
      po.normal = from_idl_vector(p.normal);
      po.mu = p.mu;
      po.max_normal_force_N =
          p.max_normal_force_given ? std::optional<double>(p.max_normal_force_N) : std::nullopt;
      po.limit_group = p.limit_group;
    }
    o.max_normal_force_N = c.max_normal_force_N;
    o.mu = c.mu;
  }
}

// The scalar counters of PlanStatistics, the same field names on both sides
// (stage_times is a sequence and is converted separately in each direction).
template <class From, class To>
void copy_statistics_scalars(const From& st, To& so) {
  so.candidates = st.candidates;
  so.operations = st.operations;
  so.configuration_changes = st.configuration_changes;
  so.baseline_changes = st.baseline_changes;
  so.stability_solves = st.stability_solves;
  so.removed_links = st.removed_links;
  so.searches = st.searches;
  so.motions = st.motions;
  so.trajectory_duration_s = st.trajectory_duration_s;
  so.total_s = st.total_s;
}

}  // namespace

// ---- Plan ----

void to_idl(const PlanMessage& msg, Scratch<PlanMessage>& s, holdfast_Plan& out) {
  copy_request_id(msg.request_id, out.request_id);
  const Plan& in = msg.plan;
  out.schema_version = in.schema_version;
  out.scene_file = borrow(in.scene_file);
  out.scene_name = borrow(in.scene_name);
  out.settings.strategy = borrow(in.settings.strategy);
  out.settings.resolution = borrow(in.settings.resolution);
  out.settings.target_count = in.settings.target_count;
  out.settings.seed = in.settings.seed;
  out.settings.friction_model = borrow(in.settings.friction_model);
  out.settings.required_margin = in.settings.required_margin;
  out.settings.carry_margin_given = in.settings.carry_margin.has_value();
  out.settings.carry_margin = in.settings.carry_margin.value_or(0.0);

  // Size the flattened scratch first so that pointers into it stay valid while filling.
  std::size_t n_env = 0, n_vertices = 0, n_robot = 0, n_contact_points = 0, n_steps = 0,
              n_points = 0;
  for (const PlannedConfiguration& c : in.configurations) {
    n_env += c.q.profile.environment.size();
    for (const EnvironmentContact& e : c.q.profile.environment) n_vertices += e.region_face_m.size();
    n_robot += c.q.profile.robot.size();
    n_contact_points += count_points(c.q.profile.robot);
  }
  for (const Trajectory& t : in.trajectories) {
    n_steps += t.steps.size();
    for (const TrajectoryStep& st : t.steps) {
      n_points += st.points.size();
      n_robot += st.holding.size();
      n_contact_points += count_points(st.holding);
    }
  }
  s.operations.resize(in.operations.size());
  s.configurations.resize(in.configurations.size());
  s.environment.resize(n_env);
  s.vertices.resize(n_vertices);
  s.robot.resize(n_robot);
  s.points_object.resize(n_contact_points);
  s.segments.resize(in.segments.size());
  s.trajectories.resize(in.trajectories.size());
  s.steps.resize(n_steps);
  s.points.resize(n_points);
  s.stage_times.resize(in.statistics.stage_times.size());

  for (std::size_t i = 0; i < in.operations.size(); ++i) {
    const Operation& op = in.operations[i];
    holdfast_Operation& o = s.operations[i];
    o.kind = to_idl_enum<holdfast_OperationKind>(op.kind);
    o.label = borrow(op.label);
    o.wrench_tool.force_N = to_idl_vector(op.wrench_tool.force_N);
    o.wrench_tool.torque_Nm = to_idl_vector(op.wrench_tool.torque_Nm);
    o.T_object_tool = to_idl_transform(op.T_object_tool);
    o.tool_length_m = op.tool_length_m;
    o.tool_radius_m = op.tool_radius_m;
  }
  out.operations = view<dds_sequence_holdfast_Operation>(s.operations.data(), s.operations.size());

  std::size_t env = 0, vertex = 0, robot = 0, contact_point = 0;
  for (std::size_t i = 0; i < in.configurations.size(); ++i) {
    const PlannedConfiguration& c = in.configurations[i];
    holdfast_Configuration& o = s.configurations[i];
    o.candidate = c.candidate;
    o.environment_contacts = view<dds_sequence_holdfast_EnvironmentContact>(
        s.environment.data() + env, c.q.profile.environment.size());
    for (const EnvironmentContact& e : c.q.profile.environment) {
      holdfast_EnvironmentContact& eo = s.environment[env++];
      eo.support_face = e.support_face;
      eo.object_face = e.object_face;
      eo.region_face_m =
          view<dds_sequence_holdfast_Vector2>(s.vertices.data() + vertex, e.region_face_m.size());
      for (const Eigen::Vector2d& v : e.region_face_m) s.vertices[vertex++] = {v.x(), v.y()};
      eo.mu = e.mu;
      eo.material = borrow(e.material);
    }
    o.robot_contacts = to_idl_robot(c.q.profile.robot, s, robot, contact_point);
    o.gravity_dir_object = to_idl_vector(c.q.profile.gravity_dir_object);
    o.T_world_object = to_idl_transform(c.q.T_world_object);
    to_idl_joints(c.q.q_left, o.left_rad);
    to_idl_joints(c.q.q_right, o.right_rad);
    o.left_gripper_opening_m = c.q.gripper_left_m;
    o.right_gripper_opening_m = c.q.gripper_right_m;
  }
  out.configurations =
      view<dds_sequence_holdfast_Configuration>(s.configurations.data(), s.configurations.size());

  for (std::size_t i = 0; i < in.segments.size(); ++i) {
    const PlanSegment& g = in.segments[i];
    holdfast_Segment& o = s.segments[i];
    o.configuration = g.configuration;
    o.first_operation = g.first_operation;
    o.last_operation = g.last_operation;
    o.margins = view<dds_sequence_double>(const_cast<double*>(g.margins.data()), g.margins.size());
  }
  out.segments = view<dds_sequence_holdfast_Segment>(s.segments.data(), s.segments.size());

  std::size_t step = 0, point = 0;
  for (std::size_t i = 0; i < in.trajectories.size(); ++i) {
    const Trajectory& t = in.trajectories[i];
    holdfast_Trajectory& o = s.trajectories[i];
    o.from_configuration = t.from;
    o.to_configuration = t.to;
    o.steps = view<dds_sequence_holdfast_Step>(s.steps.data() + step, t.steps.size());
    for (const TrajectoryStep& st : t.steps) {
      holdfast_Step& so = s.steps[step++];
      so.kind = to_idl_enum<holdfast_StepKind>(st.kind);
      so.arm = to_idl_enum<holdfast_Arm>(st.arm);
      so.holding = to_idl_robot(st.holding, s, robot, contact_point);
      so.points = view<dds_sequence_holdfast_TrajectoryPoint>(s.points.data() + point,
                                                              st.points.size());
      for (const TrajectoryPoint& p : st.points) s.points[point++] = to_idl_point(p);
    }
  }
  out.trajectories =
      view<dds_sequence_holdfast_Trajectory>(s.trajectories.data(), s.trajectories.size());

  const PlanStatistics& st = in.statistics;
  holdfast_PlanStatistics& so = out.statistics;
  copy_statistics_scalars(st, so);
  for (std::size_t i = 0; i < st.stage_times.size(); ++i) {
    s.stage_times[i].stage = borrow(st.stage_times[i].stage);
    s.stage_times[i].seconds = st.stage_times[i].seconds;
  }
  so.stage_times = view<dds_sequence_holdfast_StageTime>(s.stage_times.data(), s.stage_times.size());
  out.complete = in.complete;
  out.incomplete_reason = borrow(in.incomplete_reason);
}

void from_idl(const holdfast_Plan& in, PlanMessage& msg) {
  assign(in.request_id, msg.request_id);
  Plan& out = msg.plan;
  out.schema_version = in.schema_version;
  assign(in.scene_file, out.scene_file);
  assign(in.scene_name, out.scene_name);
  assign(in.settings.strategy, out.settings.strategy);
  assign(in.settings.resolution, out.settings.resolution);
  out.settings.target_count = static_cast<std::size_t>(in.settings.target_count);
  out.settings.seed = in.settings.seed;
  assign(in.settings.friction_model, out.settings.friction_model);
  out.settings.required_margin = in.settings.required_margin;
  out.settings.carry_margin = in.settings.carry_margin_given
                                  ? std::optional<double>(in.settings.carry_margin)
                                  : std::nullopt;

  out.operations.resize(in.operations._length);
  for (uint32_t i = 0; i < in.operations._length; ++i) {
    const holdfast_Operation& op = in.operations._buffer[i];
    Operation& o = out.operations[i];
    o.kind = from_idl_enum<OperationKind>(op.kind);
    assign(op.label, o.label);
    o.wrench_tool.force_N = from_idl_vector(op.wrench_tool.force_N);
    o.wrench_tool.torque_Nm = from_idl_vector(op.wrench_tool.torque_Nm);
    o.T_object_tool = from_idl_transform(op.T_object_tool);
    o.tool_length_m = op.tool_length_m;
    o.tool_radius_m = op.tool_radius_m;
  }

  out.configurations.resize(in.configurations._length);
  for (uint32_t i = 0; i < in.configurations._length; ++i) {
    const holdfast_Configuration& c = in.configurations._buffer[i];
    PlannedConfiguration& o = out.configurations[i];
    o.candidate = c.candidate;
    o.q.profile.environment.resize(c.environment_contacts._length);
    for (uint32_t j = 0; j < c.environment_contacts._length; ++j) {
      const holdfast_EnvironmentContact& e = c.environment_contacts._buffer[j];
      EnvironmentContact& eo = o.q.profile.environment[j];
      eo.support_face = e.support_face;
      eo.object_face = e.object_face;
      eo.region_face_m.resize(e.region_face_m._length);
      for (uint32_t v = 0; v < e.region_face_m._length; ++v)
        eo.region_face_m[v] = {e.region_face_m._buffer[v].u, e.region_face_m._buffer[v].v};
      eo.mu = e.mu;
      assign(e.material, eo.material);
    }
    from_idl_robot(c.robot_contacts, o.q.profile.robot);
    o.q.profile.gravity_dir_object = from_idl_vector(c.gravity_dir_object);
    o.q.T_world_object = from_idl_transform(c.T_world_object);
    from_idl_joints(c.left_rad, o.q.q_left);
    from_idl_joints(c.right_rad, o.q.q_right);
    o.q.gripper_left_m = c.left_gripper_opening_m;
    o.q.gripper_right_m = c.right_gripper_opening_m;
  }

  out.segments.resize(in.segments._length);
  for (uint32_t i = 0; i < in.segments._length; ++i) {
    const holdfast_Segment& g = in.segments._buffer[i];
    PlanSegment& o = out.segments[i];
    o.configuration = g.configuration;
    o.first_operation = g.first_operation;
    o.last_operation = g.last_operation;
    o.margins.assign(g.margins._buffer, g.margins._buffer + g.margins._length);
  }

  out.trajectories.resize(in.trajectories._length);
  for (uint32_t i = 0; i < in.trajectories._length; ++i) {
    const holdfast_Trajectory& t = in.trajectories._buffer[i];
    Trajectory& o = out.trajectories[i];
    o.from = t.from_configuration;
    o.to = t.to_configuration;
    o.steps.resize(t.steps._length);
    for (uint32_t j = 0; j < t.steps._length; ++j) {
      const holdfast_Step& st = t.steps._buffer[j];
      TrajectoryStep& so = o.steps[j];
      so.kind = from_idl_enum<StepKind>(st.kind);
      so.arm = from_idl_enum<Arm>(st.arm);
      from_idl_robot(st.holding, so.holding);
      so.points.resize(st.points._length);
      for (uint32_t p = 0; p < st.points._length; ++p) from_idl_point(st.points._buffer[p], so.points[p]);
    }
  }

  const holdfast_PlanStatistics& st = in.statistics;
  PlanStatistics& so = out.statistics;
  copy_statistics_scalars(st, so);
  so.stage_times.resize(st.stage_times._length);
  for (uint32_t i = 0; i < st.stage_times._length; ++i) {
    assign(st.stage_times._buffer[i].stage, so.stage_times[i].stage);
    so.stage_times[i].seconds = st.stage_times._buffer[i].seconds;
  }
  out.complete = in.complete;
  assign(in.incomplete_reason, out.incomplete_reason);
}

// ---- ExecutionState ----

void to_idl(const ExecutionStateMessage& in, Scratch<ExecutionStateMessage>&,
            holdfast_ExecutionState& out) {
  copy_request_id(in.request_id, out.request_id);
  out.sample_index = in.sample_index;
  out.sim_time_s = in.sim_time_s;
  to_idl_joints(in.left_position_rad, out.left_position_rad);
  to_idl_joints(in.left_velocity_radps, out.left_velocity_radps);
  to_idl_joints(in.right_position_rad, out.right_position_rad);
  to_idl_joints(in.right_velocity_radps, out.right_velocity_radps);
  out.left_gripper_opening_m = in.left_gripper_opening_m;
  out.right_gripper_opening_m = in.right_gripper_opening_m;
  out.T_world_object = to_idl_transform(in.T_world_object);
  out.twist_world_object.linear_mps = to_idl_vector(in.twist_world_object.linear_mps);
  out.twist_world_object.angular_radps = to_idl_vector(in.twist_world_object.angular_radps);
  out.configuration = in.configuration;
  out.operation = in.operation;
  out.drift_translation_m = in.drift_translation_m;
  out.drift_rotation_rad = in.drift_rotation_rad;
  out.verdict = to_idl_enum<holdfast_Verdict>(in.verdict);
}

void from_idl(const holdfast_ExecutionState& in, ExecutionStateMessage& out) {
  assign(in.request_id, out.request_id);
  out.sample_index = in.sample_index;
  out.sim_time_s = in.sim_time_s;
  from_idl_joints(in.left_position_rad, out.left_position_rad);
  from_idl_joints(in.left_velocity_radps, out.left_velocity_radps);
  from_idl_joints(in.right_position_rad, out.right_position_rad);
  from_idl_joints(in.right_velocity_radps, out.right_velocity_radps);
  out.left_gripper_opening_m = in.left_gripper_opening_m;
  out.right_gripper_opening_m = in.right_gripper_opening_m;
  out.T_world_object = from_idl_transform(in.T_world_object);
  out.twist_world_object.linear_mps = from_idl_vector(in.twist_world_object.linear_mps);
  out.twist_world_object.angular_radps = from_idl_vector(in.twist_world_object.angular_radps);
  out.configuration = in.configuration;
  out.operation = in.operation;
  out.drift_translation_m = in.drift_translation_m;
  out.drift_rotation_rad = in.drift_rotation_rad;
  out.verdict = from_idl_enum<Verdict>(in.verdict);
}

// ---- PlanRequest ----

void to_idl(const PlanRequestMessage& in, Scratch<PlanRequestMessage>&, holdfast_PlanRequest& out) {
  copy_request_id(in.request_id, out.request_id);
  out.scene_name = borrow(in.scene_name);
  out.scene_yaml = borrow(in.scene_yaml);
  out.settings = to_idl_settings(in.settings);
}

void from_idl(const holdfast_PlanRequest& in, PlanRequestMessage& out) {
  assign(in.request_id, out.request_id);
  assign(in.scene_name, out.scene_name);
  assign(in.scene_yaml, out.scene_yaml);
  from_idl_settings(in.settings, out.settings);
}

// ---- PlanStatus ----

void to_idl(const PlanStatusMessage& in, Scratch<PlanStatusMessage>&, holdfast_PlanStatus& out) {
  copy_request_id(in.request_id, out.request_id);
  out.stage = borrow(in.stage);
  out.progress = in.progress;
  out.state = to_idl_enum<holdfast_PlanState>(in.state);
  out.message = borrow(in.message);
}

void from_idl(const holdfast_PlanStatus& in, PlanStatusMessage& out) {
  assign(in.request_id, out.request_id);
  assign(in.stage, out.stage);
  out.progress = in.progress;
  out.state = from_idl_enum<PlanState>(in.state);
  assign(in.message, out.message);
}

}  // namespace holdfast::dds::detail

namespace holdfast::dds {

// ---- ExecutionSample (execute/plan_verify.hpp) <-> ExecutionStateMessage ----

namespace {
void copy_joints(const ArmVector& in, JointVector& out) {
  for (int j = 0; j < 7; ++j) out[static_cast<std::size_t>(j)] = in[j];
}
void copy_joints(const JointVector& in, ArmVector& out) {
  for (int j = 0; j < 7; ++j) out[j] = in[static_cast<std::size_t>(j)];
}
}  // namespace

void to_message(const ExecutionSample& in, ExecutionStateMessage& out) {
  out.sim_time_s = in.sim_time_s;
  copy_joints(in.q_left, out.left_position_rad);
  copy_joints(in.qd_left, out.left_velocity_radps);
  copy_joints(in.q_right, out.right_position_rad);
  copy_joints(in.qd_right, out.right_velocity_radps);
  out.left_gripper_opening_m = in.gripper_left_m;
  out.right_gripper_opening_m = in.gripper_right_m;
  out.T_world_object = in.T_world_object;
  out.twist_world_object.linear_mps = in.linear_velocity_world_mps;
  out.twist_world_object.angular_radps = in.angular_velocity_world_radps;
  out.configuration = in.configuration;
  out.operation = in.operation;
  out.drift_translation_m = in.drift_m;
  out.drift_rotation_rad = in.drift_rad;
  switch (in.verdict) {
    case ExecutionVerdict::pending: out.verdict = Verdict::kPending; break;
    case ExecutionVerdict::stable: out.verdict = Verdict::kStable; break;
    case ExecutionVerdict::unstable: out.verdict = Verdict::kUnstable; break;
  }
}

void to_sample(const ExecutionStateMessage& in, ExecutionSample& out) {
  out.sim_time_s = in.sim_time_s;
  copy_joints(in.left_position_rad, out.q_left);
  copy_joints(in.left_velocity_radps, out.qd_left);
  copy_joints(in.right_position_rad, out.q_right);
  copy_joints(in.right_velocity_radps, out.qd_right);
  out.gripper_left_m = in.left_gripper_opening_m;
  out.gripper_right_m = in.right_gripper_opening_m;
  out.T_world_object = in.T_world_object;
  out.linear_velocity_world_mps = in.twist_world_object.linear_mps;
  out.angular_velocity_world_radps = in.twist_world_object.angular_radps;
  out.configuration = in.configuration;
  out.operation = in.operation;
  out.drift_m = in.drift_translation_m;
  out.drift_rad = in.drift_rotation_rad;
  switch (in.verdict) {
    case Verdict::kPending: out.verdict = ExecutionVerdict::pending; break;
    case Verdict::kStable: out.verdict = ExecutionVerdict::stable; break;
    case Verdict::kUnstable: out.verdict = ExecutionVerdict::unstable; break;
  }
}

}  // namespace holdfast::dds
