// plan.json writer and reader (schema: docs/plan-format.md).
//
// Writer: the document is built as an nlohmann::ordered_json (fixed key order) and printed by
// a small deterministic pretty-printer; numbers use nlohmann's round-trip formatting (every
// double reads back bit for bit). Reader: every key is checked (presence, type, finiteness,
// ranges), unknown keys are rejected, and cross-references (indices, segment coverage,
// trajectory endpoints) are validated; errors are InputError(file, key path, message).

#include <cmath>
#include <fstream>
#include <initializer_list>
#include <limits>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Geometry>
#include <nlohmann/json.hpp>

#include "holdfast/model/input_error.hpp"
#include "holdfast/model/output_file.hpp"
#include "holdfast/plan/plan_io.hpp"
#include "json_input.hpp"

namespace holdfast {
namespace {

using ojson = nlohmann::ordered_json;
using json = nlohmann::json;

// ---- writing -------------------------------------------------------------------------------

ojson number_array(const double* values, int count) {
  ojson a = ojson::array();
  for (int i = 0; i < count; ++i) a.push_back(values[i]);
  return a;
}

ojson vec3_json(const Eigen::Vector3d& v) { return number_array(v.data(), 3); }
ojson arm_json(const ArmVector& q) { return number_array(q.data(), ArmVector::RowsAtCompileTime); }

Eigen::Quaterniond canonical_quaternion(const Eigen::Matrix3d& R) {
  Eigen::Quaterniond q(R);
  if (q.w() < 0.0) q.coeffs() = -q.coeffs();
  return q;
}

/// {"position": [x, y, z], "quaternion": [x, y, z, w]} with w >= 0. The reader turns the
/// normalised quaternion back into a matrix: equal to the original within a few ulp (a
/// rotation matrix has no exact quaternion in floating point), so a pose is the one value that
/// does not round-trip bit for bit (docs/plan-format.md).
ojson pose_json(const Pose& T) {
  const Eigen::Quaterniond q = canonical_quaternion(T.linear());
  ojson o;
  o["position"] = vec3_json(T.translation());
  o["quaternion"] = ojson::array({q.x(), q.y(), q.z(), q.w()});
  return o;
}

/// Margins may be +-infinity (unbounded / none) or NaN (not computed): written as strings.
ojson margin_json(double m) {
  if (std::isnan(m)) return "nan";
  if (std::isinf(m)) return m > 0 ? "inf" : "-inf";
  return m;
}

ojson robot_contact_json(const RobotContact& c) {
  ojson o;
  o["kind"] = to_string(c.kind);
  o["arm"] = to_string(c.arm);
  o["site"] = c.site;
  ojson points = ojson::array();
  for (const PointContact& p : c.points_object) {
    ojson pj;
    pj["position"] = vec3_json(p.position_m);
    pj["normal"] = vec3_json(p.normal);
    if (p.limit_group >= 0) pj["limit_group"] = p.limit_group;
    points.push_back(std::move(pj));
  }
  o["points"] = std::move(points);
  o["mu"] = c.mu;
  o["max_normal_force_N"] = c.max_normal_force_N;
  return o;
}

ojson environment_contact_json(const EnvironmentContact& c) {
  ojson o;
  o["kind"] = "environment";
  o["support_face"] = c.support_face;
  o["object_face"] = c.object_face;
  ojson region = ojson::array();
  for (const Eigen::Vector2d& p : c.region_face_m) region.push_back(number_array(p.data(), 2));
  o["region"] = std::move(region);
  o["mu"] = c.mu;
  o["material"] = c.material;
  return o;
}

const char* gripper_mode(const ContactProfile& profile, Arm arm) {
  const RobotContact* c = robot_contact(profile, arm);
  if (c == nullptr) return "open";
  return to_string(c->kind);
}

ojson configuration_json(const PlannedConfiguration& pc) {
  const Candidate& q = pc.q;
  ojson o;
  o["candidate"] = pc.candidate;
  o["left"] = arm_json(q.q_left);
  o["right"] = arm_json(q.q_right);
  o["left_gripper"] = ojson{{"opening_m", q.gripper_left_m},
                            {"mode", gripper_mode(q.profile, Arm::left)}};
  o["right_gripper"] = ojson{{"opening_m", q.gripper_right_m},
                             {"mode", gripper_mode(q.profile, Arm::right)}};
  o["object_pose"] = pose_json(q.T_world_object);
  o["gravity_direction_object"] = vec3_json(q.profile.gravity_dir_object);
  ojson contacts = ojson::array();
  for (const EnvironmentContact& c : q.profile.environment)
    contacts.push_back(environment_contact_json(c));
  for (const RobotContact& c : q.profile.robot) contacts.push_back(robot_contact_json(c));
  o["contacts"] = std::move(contacts);
  return o;
}

ojson operation_json(const Operation& op) {
  ojson o;
  o["kind"] = std::string(to_string(op.kind));
  o["label"] = op.label;
  o["force_N"] = vec3_json(op.wrench_tool.force_N);
  o["torque_Nm"] = vec3_json(op.wrench_tool.torque_Nm);
  o["tool_pose"] = pose_json(op.T_object_tool);
  o["tool_length_m"] = op.tool_length_m;
  o["tool_radius_m"] = op.tool_radius_m;
  return o;
}

ojson point_json(const TrajectoryPoint& p) {
  ojson o;
  o["t"] = p.t_s;
  o["left"] = arm_json(p.q_left);
  o["right"] = arm_json(p.q_right);
  o["left_gripper"] = p.gripper_left_m;
  o["right_gripper"] = p.gripper_right_m;
  o["object_pose"] = pose_json(p.T_world_object);
  return o;
}

ojson plan_json(const Plan& plan) {
  ojson root;
  root["schema_version"] = plan.schema_version;
  root["scene"] = plan.scene_file;
  root["scene_name"] = plan.scene_name;
  root["settings"] = ojson{{"strategy", plan.settings.strategy},
                           {"resolution", plan.settings.resolution},
                           {"target_count", static_cast<std::uint64_t>(plan.settings.target_count)},
                           {"seed", plan.settings.seed}};
  if (!plan.settings.friction_model.empty())  // empty: not recorded (a plan read from before it)
    root["settings"]["friction_model"] = plan.settings.friction_model;
  root["settings"]["required_margin"] = plan.settings.required_margin;
  if (plan.settings.carry_margin) root["settings"]["carry_margin"] = *plan.settings.carry_margin;
  root["complete"] = plan.complete;
  root["incomplete_reason"] = plan.incomplete_reason;
  ojson ops = ojson::array();
  for (const Operation& op : plan.operations) ops.push_back(operation_json(op));
  root["operations"] = std::move(ops);
  ojson configs = ojson::array();
  for (const PlannedConfiguration& c : plan.configurations) configs.push_back(configuration_json(c));
  root["configurations"] = std::move(configs);
  ojson segments = ojson::array();
  for (const PlanSegment& s : plan.segments) {
    ojson o;
    o["configuration"] = s.configuration;
    o["first_operation"] = s.first_operation;
    o["last_operation"] = s.last_operation;
    ojson margins = ojson::array();
    for (double m : s.margins) margins.push_back(margin_json(m));
    o["margins"] = std::move(margins);
    segments.push_back(std::move(o));
  }
  root["segments"] = std::move(segments);
  ojson trajectories = ojson::array();
  for (const Trajectory& t : plan.trajectories) {
    ojson o;
    o["from"] = t.from;
    o["to"] = t.to;
    ojson steps = ojson::array();
    for (const TrajectoryStep& step : t.steps) {
      ojson s;
      s["kind"] = to_string(step.kind);
      s["arm"] = to_string(step.arm);
      ojson holding = ojson::array();
      for (const RobotContact& c : step.holding) holding.push_back(robot_contact_json(c));
      s["holding"] = std::move(holding);
      ojson points = ojson::array();
      for (const TrajectoryPoint& p : step.points) points.push_back(point_json(p));
      s["points"] = std::move(points);
      steps.push_back(std::move(s));
    }
    o["steps"] = std::move(steps);
    trajectories.push_back(std::move(o));
  }
  root["trajectories"] = std::move(trajectories);
  // Counts only: wall-clock figures (total_s, stage_times) are not stored (determinism, issue 9).
  const PlanStatistics& st = plan.statistics;
  root["statistics"] = ojson{{"candidates", st.candidates},
                             {"operations", st.operations},
                             {"configuration_changes", st.configuration_changes},
                             {"baseline_changes", st.baseline_changes},
                             {"stability_solves", st.stability_solves},
                             {"removed_links", st.removed_links},
                             {"searches", st.searches},
                             {"motions", st.motions},
                             {"trajectory_duration_s", st.trajectory_duration_s}};
  return root;
}

// Deterministic layout: arrays of scalars and small objects on one line, the rest indented.
bool is_scalar(const ojson& v) { return !v.is_array() && !v.is_object(); }

void print_inline(const ojson& v, std::string& out) {
  if (v.is_array()) {
    out += '[';
    bool first = true;
    for (const ojson& e : v) {
      if (!first) out += ", ";
      first = false;
      print_inline(e, out);
    }
    out += ']';
  } else if (v.is_object()) {
    out += '{';
    bool first = true;
    for (auto it = v.begin(); it != v.end(); ++it) {
      if (!first) out += ", ";
      first = false;
      out += ojson(it.key()).dump(-1, ' ', false, ojson::error_handler_t::replace);
      out += ": ";
      print_inline(it.value(), out);
    }
    out += '}';
  } else {
    // Invalid UTF-8 in a string (a label from a hand-edited file) becomes U+FFFD rather than
    // an exception.
    out += v.dump(-1, ' ', false, ojson::error_handler_t::replace);
  }
}

bool fits_inline(const ojson& v) {
  if (is_scalar(v)) return true;
  if (v.is_array()) {
    bool scalars = true;
    for (const ojson& e : v) scalars = scalars && is_scalar(e);
    if (scalars) return true;
  }
  std::string text;
  print_inline(v, text);
  return text.size() <= 96 && text.find('\n') == std::string::npos;
}

void print_pretty(const ojson& v, int indent, std::string& out) {
  if (fits_inline(v) || v.empty()) {
    print_inline(v, out);
    return;
  }
  const std::string pad(static_cast<std::size_t>(indent + 2), ' ');
  if (v.is_array()) {
    out += "[\n";
    bool first = true;
    for (const ojson& e : v) {
      if (!first) out += ",\n";
      first = false;
      out += pad;
      print_pretty(e, indent + 2, out);
    }
    out += '\n' + std::string(static_cast<std::size_t>(indent), ' ') + ']';
  } else {
    out += "{\n";
    bool first = true;
    for (auto it = v.begin(); it != v.end(); ++it) {
      if (!first) out += ",\n";
      first = false;
      out += pad + ojson(it.key()).dump(-1, ' ', false, ojson::error_handler_t::replace) + ": ";
      print_pretty(it.value(), indent + 2, out);
    }
    out += '\n' + std::string(static_cast<std::size_t>(indent), ' ') + '}';
  }
}

// ---- reading -------------------------------------------------------------------------------

using detail::child_key;
using detail::index_key;

class Reader : public detail::JsonInput {
 public:
  explicit Reader(std::string file) : JsonInput(std::move(file)) {}

  const json& object(const json& v, const std::string& key,
                     std::initializer_list<const char*> allowed) const {
    if (!v.is_object()) fail(key.empty() ? "(document)" : key, "expected an object, got " + show(v));
    check_known_keys(v, key, allowed);
    return v;
  }

  const json& field(const json& obj, const std::string& where, const char* key) const {
    auto it = obj.find(key);
    if (it == obj.end()) fail(child_key(where, key), "missing required key");
    return *it;
  }

  const json& array(const json& v, const std::string& key) const {
    if (!v.is_array()) fail(key, "expected an array, got " + show(v));
    return v;
  }

  long long integer(const json& v, const std::string& key, long long lo, long long hi) const {
    if (!v.is_number_integer())
      fail(key, "expected an integer, got " + show(v));
    if (v.is_number_unsigned()) {
      const auto u = v.get<std::uint64_t>();
      if (u > static_cast<std::uint64_t>(hi))
        fail(key, "expected an integer in [" + std::to_string(lo) + ", " + std::to_string(hi) +
                      "], got " + show(v));
      return static_cast<long long>(u);
    }
    const auto i = v.get<long long>();
    if (i < lo || i > hi)
      fail(key, "expected an integer in [" + std::to_string(lo) + ", " + std::to_string(hi) +
                    "], got " + show(v));
    return i;
  }

  int int_value(const json& v, const std::string& key, long long lo,
                long long hi = std::numeric_limits<int>::max()) const {
    return static_cast<int>(integer(v, key, lo, hi));
  }

  std::uint64_t uint64(const json& v, const std::string& key) const {
    if (!v.is_number_unsigned()) fail(key, "expected an integer >= 0, got " + show(v));
    return v.get<std::uint64_t>();
  }

  const std::string& text(const json& v, const std::string& key) const {
    if (!v.is_string()) fail(key, "expected a string, got " + show(v));
    return v.get_ref<const std::string&>();
  }

  bool boolean(const json& v, const std::string& key) const {
    if (!v.is_boolean()) fail(key, "expected true or false, got " + show(v));
    return v.get<bool>();
  }


  Eigen::Vector3d unit_vector(const json& v, const std::string& key) const {
    const Eigen::Vector3d n = vector<3>(v, key);
    if (std::abs(n.norm() - 1.0) > 1e-6) {
      std::ostringstream msg;
      msg.precision(9);
      msg << "expected a unit vector (|n| = 1 within 1e-6), got " << show(v) << " with norm "
          << n.norm();
      fail(key, msg.str());
    }
    return n;
  }

  Pose pose(const json& v, const std::string& key) const {
    object(v, key, {"position", "quaternion"});
    Pose T = Pose::Identity();
    T.translation() = vector<3>(field(v, key, "position"), key + ".position");
    const Eigen::Vector4d xyzw = vector<4>(field(v, key, "quaternion"), key + ".quaternion");
    const double norm = xyzw.norm();
    if (!(norm > 1e-9) || !std::isfinite(norm))
      fail(key + ".quaternion", "expected a non-zero quaternion [x, y, z, w], got " +
                                    show(v.at("quaternion")));
    Eigen::Quaterniond q(xyzw[3], xyzw[0], xyzw[1], xyzw[2]);
    q.normalize();
    T.linear() = q.toRotationMatrix();
    return T;
  }

  Arm arm(const json& v, const std::string& key) const {
    const std::string& s = text(v, key);
    if (s == "left") return Arm::left;
    if (s == "right") return Arm::right;
    fail(key, "expected \"left\" or \"right\", got " + show(v));
  }

  double margin(const json& v, const std::string& key) const {
    if (v.is_string()) {
      const std::string& s = v.get_ref<const std::string&>();
      if (s == "inf") return std::numeric_limits<double>::infinity();
      if (s == "-inf") return -std::numeric_limits<double>::infinity();
      if (s == "nan") return std::numeric_limits<double>::quiet_NaN();
      fail(key, "expected a number, \"inf\", \"-inf\" or \"nan\", got " + show(v));
    }
    return number(v, key);
  }

  RobotContact robot_contact(const json& v, const std::string& key, bool with_kind_key) const {
    if (with_kind_key)
      object(v, key, {"kind", "arm", "site", "points", "mu", "max_normal_force_N"});
    RobotContact c;
    const json& kind = field(v, key, "kind");
    const std::string& k = text(kind, key + ".kind");
    if (k == "grasp") {
      c.kind = RobotContactKind::grasp;
    } else if (k == "press") {
      c.kind = RobotContactKind::press;
    } else {
      fail(key + ".kind", "expected \"grasp\" or \"press\", got " + show(kind));
    }
    c.arm = arm(field(v, key, "arm"), key + ".arm");
    c.site = int_value(field(v, key, "site"), key + ".site", 0);
    c.mu = non_negative(field(v, key, "mu"), key + ".mu");
    c.max_normal_force_N =
        non_negative(field(v, key, "max_normal_force_N"), key + ".max_normal_force_N");
    const std::string pkey = key + ".points";
    const json& points = array(field(v, key, "points"), pkey);
    if (points.empty()) fail(pkey, "expected at least one point contact, got []");
    for (std::size_t i = 0; i < points.size(); ++i) {
      const std::string where = index_key(pkey, i);
      object(points[i], where, {"position", "normal", "limit_group"});
      PointContact p;
      p.position_m = vector<3>(field(points[i], where, "position"), where + ".position");
      p.normal = unit_vector(field(points[i], where, "normal"), where + ".normal");
      p.mu = c.mu;
      p.max_normal_force_N = c.max_normal_force_N;
      if (auto it = points[i].find("limit_group"); it != points[i].end())
        p.limit_group = int_value(*it, where + ".limit_group", 0, 1000000);
      c.points_object.push_back(p);
    }
    return c;
  }

  EnvironmentContact environment_contact(const json& v, const std::string& key) const {
    object(v, key, {"kind", "support_face", "object_face", "region", "mu", "material"});
    EnvironmentContact c;
    c.support_face = int_value(field(v, key, "support_face"), key + ".support_face", 0);
    c.object_face = int_value(field(v, key, "object_face"), key + ".object_face", 0);
    const std::string rkey = key + ".region";
    const json& region = array(field(v, key, "region"), rkey);
    if (region.size() < 3)
      fail(rkey, "expected a polygon of at least 3 [u, v] vertices, got " + show(region));
    for (std::size_t i = 0; i < region.size(); ++i)
      c.region_face_m.push_back(vector<2>(region[i], index_key(rkey, i)));
    c.mu = non_negative(field(v, key, "mu"), key + ".mu");
    c.material = text(field(v, key, "material"), key + ".material");
    return c;
  }

  /// A contact of `contacts`: its "kind" decides which of the two forms it has.
  void contact(const json& v, const std::string& key, ContactProfile& profile) const {
    if (!v.is_object()) fail(key, "expected an object, got " + show(v));
    const json& kind = field(v, key, "kind");
    if (kind.is_string() && kind.get_ref<const std::string&>() == "environment") {
      profile.environment.push_back(environment_contact(v, key));
      return;
    }
    if (!kind.is_string() || (kind.get_ref<const std::string&>() != "grasp" &&
                              kind.get_ref<const std::string&>() != "press"))
      fail(key + ".kind", "expected \"environment\", \"grasp\" or \"press\", got " + show(kind));
    RobotContact c = robot_contact(v, key, true);
    if (robot_contact_of(profile, c.arm) != nullptr)
      fail(key + ".arm", std::string("a second robot contact of the ") + to_string(c.arm) +
                             " arm (at most one per arm)");
    profile.robot.push_back(std::move(c));
  }

  static const RobotContact* robot_contact_of(const ContactProfile& profile, Arm arm) {
    for (const RobotContact& c : profile.robot)
      if (c.arm == arm) return &c;
    return nullptr;
  }

  double gripper(const json& v, const std::string& key, const ContactProfile& profile,
                 Arm which) const {
    object(v, key, {"opening_m", "mode"});
    const double opening = number(field(v, key, "opening_m"), key + ".opening_m");
    const json& mode = field(v, key, "mode");
    const std::string& m = text(mode, key + ".mode");
    const RobotContact* c = robot_contact_of(profile, which);
    const std::string expected = c == nullptr ? "open" : to_string(c->kind);
    if (m != "open" && m != "grasp" && m != "press")
      fail(key + ".mode", "expected \"open\", \"grasp\" or \"press\", got " + show(mode));
    if (m != expected)
      fail(key + ".mode", "got " + show(mode) + " but the contacts say \"" + expected + "\"");
    return opening;
  }

  PlannedConfiguration configuration(const json& v, const std::string& key) const {
    object(v, key,
           {"candidate", "left", "right", "left_gripper", "right_gripper", "object_pose",
            "gravity_direction_object", "contacts"});
    PlannedConfiguration pc;
    Candidate& q = pc.q;
    pc.candidate = int_value(field(v, key, "candidate"), key + ".candidate", -1);
    q.q_left = vector<7>(field(v, key, "left"), key + ".left");
    q.q_right = vector<7>(field(v, key, "right"), key + ".right");
    q.T_world_object = pose(field(v, key, "object_pose"), key + ".object_pose");
    q.profile.gravity_dir_object =
        unit_vector(field(v, key, "gravity_direction_object"), key + ".gravity_direction_object");
    const std::string ckey = key + ".contacts";
    const json& contacts = array(field(v, key, "contacts"), ckey);
    for (std::size_t i = 0; i < contacts.size(); ++i)
      contact(contacts[i], index_key(ckey, i), q.profile);
    q.gripper_left_m =
        gripper(field(v, key, "left_gripper"), key + ".left_gripper", q.profile, Arm::left);
    q.gripper_right_m =
        gripper(field(v, key, "right_gripper"), key + ".right_gripper", q.profile, Arm::right);
    return pc;
  }

  Operation operation(const json& v, const std::string& key) const {
    object(v, key,
           {"kind", "label", "force_N", "torque_Nm", "tool_pose", "tool_length_m",
            "tool_radius_m"});
    Operation op;
    const json& kind = field(v, key, "kind");
    const auto k = operation_kind_from_string(text(kind, key + ".kind"));
    if (!k) fail(key + ".kind", "expected drill, cut, insert or custom, got " + show(kind));
    op.kind = *k;
    op.label = text(field(v, key, "label"), key + ".label");
    op.wrench_tool.force_N = vector<3>(field(v, key, "force_N"), key + ".force_N");
    op.wrench_tool.torque_Nm = vector<3>(field(v, key, "torque_Nm"), key + ".torque_Nm");
    op.T_object_tool = pose(field(v, key, "tool_pose"), key + ".tool_pose");
    op.tool_length_m = non_negative(field(v, key, "tool_length_m"), key + ".tool_length_m");
    op.tool_radius_m = non_negative(field(v, key, "tool_radius_m"), key + ".tool_radius_m");
    return op;
  }

  TrajectoryPoint point(const json& v, const std::string& key) const {
    object(v, key, {"t", "left", "right", "left_gripper", "right_gripper", "object_pose"});
    TrajectoryPoint p;
    p.t_s = non_negative(field(v, key, "t"), key + ".t");
    p.q_left = vector<7>(field(v, key, "left"), key + ".left");
    p.q_right = vector<7>(field(v, key, "right"), key + ".right");
    p.gripper_left_m = number(field(v, key, "left_gripper"), key + ".left_gripper");
    p.gripper_right_m = number(field(v, key, "right_gripper"), key + ".right_gripper");
    p.T_world_object = pose(field(v, key, "object_pose"), key + ".object_pose");
    return p;
  }

  TrajectoryStep step(const json& v, const std::string& key) const {
    object(v, key, {"kind", "arm", "holding", "points"});
    TrajectoryStep s;
    const json& kind = field(v, key, "kind");
    const std::string& k = text(kind, key + ".kind");
    bool known = false;
    for (StepKind candidate : {StepKind::release, StepKind::transit, StepKind::grasp,
                               StepKind::press, StepKind::transfer}) {
      if (k == to_string(candidate)) {
        s.kind = candidate;
        known = true;
      }
    }
    if (!known)
      fail(key + ".kind",
           "expected release, transit, grasp, press or transfer, got " + show(kind));
    s.arm = arm(field(v, key, "arm"), key + ".arm");
    const std::string hkey = key + ".holding";
    const json& holding = array(field(v, key, "holding"), hkey);
    for (std::size_t i = 0; i < holding.size(); ++i) {
      const std::string where = index_key(hkey, i);
      object(holding[i], where, {"kind", "arm", "site", "points", "mu", "max_normal_force_N"});
      s.holding.push_back(robot_contact(holding[i], where, false));
    }
    const std::string pkey = key + ".points";
    const json& points = array(field(v, key, "points"), pkey);
    if (points.empty()) fail(pkey, "expected at least one point, got []");
    for (std::size_t i = 0; i < points.size(); ++i) {
      const std::string where = index_key(pkey, i);
      s.points.push_back(point(points[i], where));
      if (i > 0 && s.points[i].t_s < s.points[i - 1].t_s)
        fail(where + ".t", "times must not decrease: " + show(points[i].at("t")) +
                               " after " + show(points[i - 1].at("t")));
    }
    return s;
  }

};

void check_cross_references(const Reader& r, const Plan& plan) {
  const int n_ops = static_cast<int>(plan.operations.size());
  const int n_configs = static_cast<int>(plan.configurations.size());
  if (n_configs < 1) r.fail("configurations", "expected at least q0, got []");
  // Segments: in order, contiguous from operation 0, each operation exactly once.
  int next = 0;
  int last_configuration = 0;
  for (std::size_t j = 0; j < plan.segments.size(); ++j) {
    const PlanSegment& s = plan.segments[j];
    const std::string key = index_key("segments", j);
    if (s.configuration < 1 || s.configuration >= n_configs)
      r.fail(key + ".configuration", "expected a configuration index in [1, " +
                                         std::to_string(n_configs - 1) + "], got " +
                                         std::to_string(s.configuration));
    if (s.configuration <= last_configuration)
      r.fail(key + ".configuration",
             "configurations must appear in visiting order: " + std::to_string(s.configuration) +
                 " after " + std::to_string(last_configuration));
    last_configuration = s.configuration;
    if (s.first_operation != next)
      r.fail(key + ".first_operation",
             "expected " + std::to_string(next) + " (segments cover the operations in order, " +
                 "each exactly once), got " + std::to_string(s.first_operation));
    if (s.last_operation < s.first_operation || s.last_operation >= n_ops)
      r.fail(key + ".last_operation", "expected an operation index in [" +
                                          std::to_string(s.first_operation) + ", " +
                                          std::to_string(n_ops - 1) + "], got " +
                                          std::to_string(s.last_operation));
    const std::size_t count = static_cast<std::size_t>(s.last_operation - s.first_operation + 1);
    if (s.margins.size() != count)
      r.fail(key + ".margins", "expected " + std::to_string(count) +
                                   " margins (one per operation), got " +
                                   std::to_string(s.margins.size()));
    next = s.last_operation + 1;
  }
  if (plan.complete && next != n_ops)
    r.fail("segments", "a complete plan must cover all " + std::to_string(n_ops) +
                           " operations, the segments cover " + std::to_string(next));
  const int expected_trajectories = n_configs - 1;
  if (static_cast<int>(plan.trajectories.size()) > expected_trajectories ||
      (plan.complete && static_cast<int>(plan.trajectories.size()) != expected_trajectories))
    r.fail("trajectories", "expected " + std::to_string(expected_trajectories) +
                               " trajectories (one per configuration change), got " +
                               std::to_string(plan.trajectories.size()));
  for (std::size_t j = 0; j < plan.trajectories.size(); ++j) {
    const Trajectory& t = plan.trajectories[j];
    const std::string key = index_key("trajectories", j);
    if (t.from != static_cast<int>(j))
      r.fail(key + ".from", "expected " + std::to_string(j) + ", got " + std::to_string(t.from));
    if (t.to != static_cast<int>(j) + 1)
      r.fail(key + ".to", "expected " + std::to_string(j + 1) + ", got " + std::to_string(t.to));
  }
}

}  // namespace

std::string plan_to_json(const Plan& plan) {
  std::string out;
  print_pretty(plan_json(plan), 0, out);
  out += '\n';
  return out;
}

void write_plan_file(const Plan& plan, const std::filesystem::path& path) {
  write_file_atomically(path, plan_to_json(plan));
}

Plan parse_plan(const std::string& json_text, const std::string& file_name_for_messages) {
  const std::string& path = file_name_for_messages;
  const json root = detail::parse_json_document(json_text, path);

  const Reader r(path);
  r.object(root, "",
           {"schema_version", "scene", "scene_name", "settings", "complete", "incomplete_reason",
            "operations", "configurations", "segments", "trajectories", "statistics"});
  Plan plan;
  {
    const json& v = r.field(root, "", "schema_version");
    if (!v.is_number_integer() || v.get<long long>() != kPlanSchemaVersion)
      r.fail("schema_version", "this build reads plan.json schema version " +
                                   std::to_string(kPlanSchemaVersion) + ", the file has " +
                                   Reader::show(v));
    plan.schema_version = kPlanSchemaVersion;
  }
  plan.scene_file = r.text(r.field(root, "", "scene"), "scene");
  plan.scene_name = r.text(r.field(root, "", "scene_name"), "scene_name");
  {
    const json& s = r.object(r.field(root, "", "settings"), "settings",
                             {"strategy", "resolution", "target_count", "seed", "friction_model",
                              "required_margin", "carry_margin"});
    const json& strategy = r.field(s, "settings", "strategy");
    plan.settings.strategy = r.text(strategy, "settings.strategy");
    if (plan.settings.strategy != "containment" && plan.settings.strategy != "naive")
      r.fail("settings.strategy", "expected \"containment\" or \"naive\", got " +
                                      Reader::show(strategy));
    const json& resolution = r.field(s, "settings", "resolution");
    plan.settings.resolution = r.text(resolution, "settings.resolution");
    if (!sampler_resolution_from_string(plan.settings.resolution))
      r.fail("settings.resolution",
             "expected \"coarse\", \"medium\" or \"fine\", got " + Reader::show(resolution));
    plan.settings.target_count = static_cast<std::size_t>(
        r.uint64(r.field(s, "settings", "target_count"), "settings.target_count"));
    plan.settings.seed = r.uint64(r.field(s, "settings", "seed"), "settings.seed");
    if (const auto it = s.find("friction_model"); it != s.end()) {  // optional: newer plans
      plan.settings.friction_model = r.text(*it, "settings.friction_model");
      if (!friction_model_from_string(plan.settings.friction_model))
        r.fail("settings.friction_model",
               "expected \"corners\", \"patch\", \"twist\" or \"pressure\", got " +
                   Reader::show(*it));
    }
    if (const auto it = s.find("required_margin"); it != s.end()) {  // optional: newer plans
      plan.settings.required_margin = r.number(*it, "settings.required_margin");
      if (!(plan.settings.required_margin >= 1.0))
        r.fail("settings.required_margin", "must be >= 1, got " + Reader::show(*it));
    }
    if (const auto it = s.find("carry_margin"); it != s.end()) {  // optional: newer plans
      plan.settings.carry_margin = r.number(*it, "settings.carry_margin");
      if (!(*plan.settings.carry_margin >= 1.0))
        r.fail("settings.carry_margin", "must be >= 1, got " + Reader::show(*it));
    }
  }
  plan.complete = r.boolean(r.field(root, "", "complete"), "complete");
  plan.incomplete_reason = r.text(r.field(root, "", "incomplete_reason"), "incomplete_reason");

  const json& ops = r.array(r.field(root, "", "operations"), "operations");
  for (std::size_t i = 0; i < ops.size(); ++i)
    plan.operations.push_back(r.operation(ops[i], index_key("operations", i)));

  const json& configs = r.array(r.field(root, "", "configurations"), "configurations");
  for (std::size_t i = 0; i < configs.size(); ++i)
    plan.configurations.push_back(r.configuration(configs[i], index_key("configurations", i)));

  const json& segments = r.array(r.field(root, "", "segments"), "segments");
  for (std::size_t j = 0; j < segments.size(); ++j) {
    const std::string key = index_key("segments", j);
    const json& v =
        r.object(segments[j], key, {"configuration", "first_operation", "last_operation", "margins"});
    PlanSegment s;
    s.configuration = r.int_value(r.field(v, key, "configuration"), key + ".configuration", 0);
    s.first_operation =
        r.int_value(r.field(v, key, "first_operation"), key + ".first_operation", 0);
    s.last_operation = r.int_value(r.field(v, key, "last_operation"), key + ".last_operation", 0);
    const json& margins = r.array(r.field(v, key, "margins"), key + ".margins");
    for (std::size_t i = 0; i < margins.size(); ++i)
      s.margins.push_back(r.margin(margins[i], index_key(key + ".margins", i)));
    plan.segments.push_back(std::move(s));
  }

  const json& trajectories = r.array(r.field(root, "", "trajectories"), "trajectories");
  for (std::size_t j = 0; j < trajectories.size(); ++j) {
    const std::string key = index_key("trajectories", j);
    const json& v = r.object(trajectories[j], key, {"from", "to", "steps"});
    Trajectory t;
    t.from = r.int_value(r.field(v, key, "from"), key + ".from", 0);
    t.to = r.int_value(r.field(v, key, "to"), key + ".to", 0);
    const json& steps = r.array(r.field(v, key, "steps"), key + ".steps");
    for (std::size_t i = 0; i < steps.size(); ++i)
      t.steps.push_back(r.step(steps[i], index_key(key + ".steps", i)));
    plan.trajectories.push_back(std::move(t));
  }

  {
    const json& s = r.object(r.field(root, "", "statistics"), "statistics",
                             {"candidates", "operations", "configuration_changes",
                              "baseline_changes", "stability_solves", "removed_links", "searches",
                              "motions", "trajectory_duration_s"});
    PlanStatistics& st = plan.statistics;
    const auto count = [&](const char* key, long long lo) {
      return r.int_value(r.field(s, "statistics", key), child_key("statistics", key), lo);
    };
    st.candidates = count("candidates", 0);
    st.operations = count("operations", 0);
    st.configuration_changes = count("configuration_changes", 0);
    st.baseline_changes = count("baseline_changes", -1);
    st.stability_solves = r.integer(r.field(s, "statistics", "stability_solves"),
                                    "statistics.stability_solves", 0,
                                    std::numeric_limits<long long>::max());
    st.removed_links = count("removed_links", 0);
    st.searches = count("searches", 0);
    st.motions = count("motions", 0);
    st.trajectory_duration_s = r.non_negative(r.field(s, "statistics", "trajectory_duration_s"),
                                              "statistics.trajectory_duration_s");
  }
  check_cross_references(r, plan);
  return plan;
}

Plan read_plan_file(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path.string(), "", "cannot open the file for reading");
  std::stringstream buffer;
  buffer << in.rdbuf();
  if (in.bad()) throw InputError(path.string(), "", "cannot read the file");
  return parse_plan(buffer.str(), path.string());
}

}  // namespace holdfast
