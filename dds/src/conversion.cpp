// The single conversion layer between holdfast's DDS messages and the idlc-generated C structs
// (issue 7). Writing points the C structs at the messages' own strings and arrays and at a
// writer-owned scratch for nested sequences, so nothing is copied twice and nothing allocates
// once the scratch has grown; reading copies into the message, reusing its storage.

#include "conversion.hpp"

#include <algorithm>
#include <cstring>
#include <string>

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

holdfast_PlanSettings to_idl_settings(const PlanSettingsMessage& in) {
  holdfast_PlanSettings out;
  out.strategy = to_idl_enum<holdfast_Strategy>(in.strategy);
  out.resolution = in.resolution;
  out.seed = in.seed;
  out.verify = in.verify;
  out.state_rate_hz = in.state_rate_hz;
  return out;
}

PlanSettingsMessage from_idl_settings(const holdfast_PlanSettings& in) {
  PlanSettingsMessage out;
  out.strategy = from_idl_enum<Strategy>(in.strategy);
  out.resolution = in.resolution;
  out.seed = in.seed;
  out.verify = in.verify;
  out.state_rate_hz = in.state_rate_hz;
  return out;
}

holdfast_TrajectoryPoint to_idl_point(const TrajectoryPointMessage& in) {
  holdfast_TrajectoryPoint out;
  out.t_s = in.t_s;
  to_idl_joints(in.left_rad, out.left_rad);
  to_idl_joints(in.right_rad, out.right_rad);
  out.left_gripper_opening_m = in.left_gripper_opening_m;
  out.right_gripper_opening_m = in.right_gripper_opening_m;
  out.T_world_object = to_idl_transform(in.T_world_object);
  return out;
}

void from_idl_point(const holdfast_TrajectoryPoint& in, TrajectoryPointMessage& out) {
  out.t_s = in.t_s;
  from_idl_joints(in.left_rad, out.left_rad);
  from_idl_joints(in.right_rad, out.right_rad);
  out.left_gripper_opening_m = in.left_gripper_opening_m;
  out.right_gripper_opening_m = in.right_gripper_opening_m;
  out.T_world_object = from_idl_transform(in.T_world_object);
}

}  // namespace

// ---- Plan ----

void to_idl(const PlanMessage& in, Scratch<PlanMessage>& s, holdfast_Plan& out) {
  copy_request_id(in.request_id, out.request_id);
  out.schema_version = in.schema_version;
  out.scene = borrow(in.scene);
  out.settings = to_idl_settings(in.settings);

  // Size the flattened scratch first so that pointers into it stay valid while filling.
  std::size_t n_contacts = 0, n_vertices = 0, n_steps = 0, n_points = 0;
  for (const ConfigurationMessage& c : in.configurations) {
    n_contacts += c.contacts.size();
    for (const ContactMessage& k : c.contacts) n_vertices += k.region_object_m.size();
  }
  for (const TrajectoryMessage& t : in.trajectories) {
    n_steps += t.steps.size();
    for (const StepMessage& st : t.steps) n_points += st.points.size();
  }
  s.configurations.resize(in.configurations.size());
  s.contacts.resize(n_contacts);
  s.vertices.resize(n_vertices);
  s.segments.resize(in.segments.size());
  s.trajectories.resize(in.trajectories.size());
  s.steps.resize(n_steps);
  s.points.resize(n_points);
  s.operations.resize(in.operations.size());
  s.stage_times.resize(in.statistics.stage_times.size());

  std::size_t contact = 0, vertex = 0;
  for (std::size_t i = 0; i < in.configurations.size(); ++i) {
    const ConfigurationMessage& c = in.configurations[i];
    holdfast_Configuration& o = s.configurations[i];
    to_idl_joints(c.left_rad, o.left_rad);
    to_idl_joints(c.right_rad, o.right_rad);
    o.left_gripper = to_idl_enum<holdfast_GripperMode>(c.left_gripper);
    o.right_gripper = to_idl_enum<holdfast_GripperMode>(c.right_gripper);
    o.T_world_object = to_idl_transform(c.T_world_object);
    o.contacts = view<dds_sequence_holdfast_Contact>(s.contacts.data() + contact, c.contacts.size());
    for (const ContactMessage& k : c.contacts) {
      holdfast_Contact& ko = s.contacts[contact++];
      ko.kind = to_idl_enum<holdfast_ContactKind>(k.kind);
      ko.arm = to_idl_enum<holdfast_Arm>(k.arm);
      ko.site = borrow(k.site);
      ko.region_object_m = view<dds_sequence_holdfast_Vector3>(s.vertices.data() + vertex,
                                                               k.region_object_m.size());
      for (const Eigen::Vector3d& v : k.region_object_m) s.vertices[vertex++] = to_idl_vector(v);
    }
  }
  out.configurations =
      view<dds_sequence_holdfast_Configuration>(s.configurations.data(), s.configurations.size());

  for (std::size_t i = 0; i < in.segments.size(); ++i) {
    const SegmentMessage& g = in.segments[i];
    holdfast_Segment& o = s.segments[i];
    o.configuration = g.configuration;
    o.first_operation = g.first_operation;
    o.last_operation = g.last_operation;
    o.margins = view<dds_sequence_double>(const_cast<double*>(g.margins.data()), g.margins.size());
  }
  out.segments = view<dds_sequence_holdfast_Segment>(s.segments.data(), s.segments.size());

  std::size_t step = 0, point = 0;
  for (std::size_t i = 0; i < in.trajectories.size(); ++i) {
    const TrajectoryMessage& t = in.trajectories[i];
    holdfast_Trajectory& o = s.trajectories[i];
    o.from_configuration = t.from_configuration;
    o.to_configuration = t.to_configuration;
    o.steps = view<dds_sequence_holdfast_Step>(s.steps.data() + step, t.steps.size());
    for (const StepMessage& st : t.steps) {
      holdfast_Step& so = s.steps[step++];
      so.kind = to_idl_enum<holdfast_StepKind>(st.kind);
      so.points = view<dds_sequence_holdfast_TrajectoryPoint>(s.points.data() + point,
                                                              st.points.size());
      for (const TrajectoryPointMessage& p : st.points) s.points[point++] = to_idl_point(p);
    }
  }
  out.trajectories =
      view<dds_sequence_holdfast_Trajectory>(s.trajectories.data(), s.trajectories.size());

  for (std::size_t i = 0; i < in.operations.size(); ++i) {
    const OperationMessage& op = in.operations[i];
    holdfast_Operation& o = s.operations[i];
    o.kind = to_idl_enum<holdfast_OperationKind>(op.kind);
    o.label = borrow(op.label);
    o.wrench_tool.force_N = to_idl_vector(op.wrench_tool.force_N);
    o.wrench_tool.torque_Nm = to_idl_vector(op.wrench_tool.torque_Nm);
    o.T_object_tool = to_idl_transform(op.T_object_tool);
  }
  out.operations = view<dds_sequence_holdfast_Operation>(s.operations.data(), s.operations.size());

  const PlanStatisticsMessage& st = in.statistics;
  out.statistics.candidates = st.candidates;
  out.statistics.configuration_changes = st.configuration_changes;
  out.statistics.stability_solves = st.stability_solves;
  out.statistics.removed_edges = st.removed_edges;
  for (std::size_t i = 0; i < st.stage_times.size(); ++i) {
    s.stage_times[i].stage = borrow(st.stage_times[i].stage);
    s.stage_times[i].seconds = st.stage_times[i].seconds;
  }
  out.statistics.stage_times =
      view<dds_sequence_holdfast_StageTime>(s.stage_times.data(), s.stage_times.size());
}

void from_idl(const holdfast_Plan& in, PlanMessage& out) {
  assign(in.request_id, out.request_id);
  out.schema_version = in.schema_version;
  assign(in.scene, out.scene);
  out.settings = from_idl_settings(in.settings);

  out.configurations.resize(in.configurations._length);
  for (uint32_t i = 0; i < in.configurations._length; ++i) {
    const holdfast_Configuration& c = in.configurations._buffer[i];
    ConfigurationMessage& o = out.configurations[i];
    from_idl_joints(c.left_rad, o.left_rad);
    from_idl_joints(c.right_rad, o.right_rad);
    o.left_gripper = from_idl_enum<GripperMode>(c.left_gripper);
    o.right_gripper = from_idl_enum<GripperMode>(c.right_gripper);
    o.T_world_object = from_idl_transform(c.T_world_object);
    o.contacts.resize(c.contacts._length);
    for (uint32_t j = 0; j < c.contacts._length; ++j) {
      const holdfast_Contact& k = c.contacts._buffer[j];
      ContactMessage& ko = o.contacts[j];
      ko.kind = from_idl_enum<ContactKind>(k.kind);
      ko.arm = from_idl_enum<Arm>(k.arm);
      assign(k.site, ko.site);
      ko.region_object_m.resize(k.region_object_m._length);
      for (uint32_t v = 0; v < k.region_object_m._length; ++v)
        ko.region_object_m[v] = from_idl_vector(k.region_object_m._buffer[v]);
    }
  }

  out.segments.resize(in.segments._length);
  for (uint32_t i = 0; i < in.segments._length; ++i) {
    const holdfast_Segment& g = in.segments._buffer[i];
    SegmentMessage& o = out.segments[i];
    o.configuration = g.configuration;
    o.first_operation = g.first_operation;
    o.last_operation = g.last_operation;
    o.margins.assign(g.margins._buffer, g.margins._buffer + g.margins._length);
  }

  out.trajectories.resize(in.trajectories._length);
  for (uint32_t i = 0; i < in.trajectories._length; ++i) {
    const holdfast_Trajectory& t = in.trajectories._buffer[i];
    TrajectoryMessage& o = out.trajectories[i];
    o.from_configuration = t.from_configuration;
    o.to_configuration = t.to_configuration;
    o.steps.resize(t.steps._length);
    for (uint32_t j = 0; j < t.steps._length; ++j) {
      const holdfast_Step& st = t.steps._buffer[j];
      StepMessage& so = o.steps[j];
      so.kind = from_idl_enum<StepKind>(st.kind);
      so.points.resize(st.points._length);
      for (uint32_t p = 0; p < st.points._length; ++p) from_idl_point(st.points._buffer[p], so.points[p]);
    }
  }

  out.operations.resize(in.operations._length);
  for (uint32_t i = 0; i < in.operations._length; ++i) {
    const holdfast_Operation& op = in.operations._buffer[i];
    OperationMessage& o = out.operations[i];
    o.kind = from_idl_enum<OperationKind>(op.kind);
    assign(op.label, o.label);
    o.wrench_tool.force_N = from_idl_vector(op.wrench_tool.force_N);
    o.wrench_tool.torque_Nm = from_idl_vector(op.wrench_tool.torque_Nm);
    o.T_object_tool = from_idl_transform(op.T_object_tool);
  }

  const holdfast_PlanStatistics& st = in.statistics;
  out.statistics.candidates = st.candidates;
  out.statistics.configuration_changes = st.configuration_changes;
  out.statistics.stability_solves = st.stability_solves;
  out.statistics.removed_edges = st.removed_edges;
  out.statistics.stage_times.resize(st.stage_times._length);
  for (uint32_t i = 0; i < st.stage_times._length; ++i) {
    assign(st.stage_times._buffer[i].stage, out.statistics.stage_times[i].stage);
    out.statistics.stage_times[i].seconds = st.stage_times._buffer[i].seconds;
  }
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
  out.settings = from_idl_settings(in.settings);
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
