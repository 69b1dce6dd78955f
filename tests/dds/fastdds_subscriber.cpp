// holdfast_fastdds_subscriber: an independent DDS peer (eProsima Fast DDS 2.9, types generated
// from dds/idl/holdfast.idl by `fastddsgen -cs` at build time) for the interop test. It links
// no Cyclone and no holdfast code. It joins (possibly late), receives Plans (reliable,
// transient-local) and a reliable ExecutionState stream from holdfast's publisher, and checks
// what it decoded:
//  - every Plan is printed as "path value" lines (the same lines tests/dds/plan_dump.hpp prints
//    from a holdfast::Plan) and compared with EXPECT_DIR/<request id>.txt, which the test writes
//    from the plan holdfast published (a synthetic plan, or the plan.json of the same run);
//  - states: --synthetic checks every field against tests/dds/sample_values.hpp; otherwise the
//    stream of --state-id is checked in order (sample_index 0, 1, ...), finite, unit
//    quaternions, configuration and operation indices within the received plan's sizes.
//
//   holdfast_fastdds_subscriber PROFILE.xml --plans N --expect-dir DIR [--states M]
//       [--synthetic] [--state-id ID] [--timeout S] [--idle-s S] [--no-wall-clock]
// Every received plan's dump is also written to DIR/<id>.fastdds.txt. When DIR/<id>.txt does not
// exist yet, the plan is not compared here (the test compares the written dump later).
// --idle-s S: once the plans arrived, stop when no state came for S seconds (a real stream's
// length is known only to the server) and print the count.
// Exit 0 when N plans and M states arrived as expected, 1 otherwise, 2 on bad arguments.

#include <array>
#include <chrono>
#include <fstream>
#include <map>
#include <cmath>
#include <iostream>
#include <set>
#include <sstream>
#include <string>

#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <fastdds/dds/subscriber/qos/DataReaderQos.hpp>
#include <fastdds/dds/topic/TypeSupport.hpp>

#include "holdfast.h"
#include "holdfastPubSubTypes.h"
#include "dump_compare.hpp"
#include "sample_values.hpp"

namespace fdds = eprosima::fastdds::dds;
namespace ht = holdfast_test;

namespace {

// Collects the first mismatch.
class Check {
 public:
  void eq(const std::string& field, double got, double want, double tol = 0.0) {
    if (!first_.empty() || std::abs(got - want) <= tol) return;
    std::ostringstream s;
    s.precision(17);
    s << field << ": got " << got << ", want " << want;
    first_ = s.str();
  }
  void eq(const std::string& field, const std::string& got, const std::string& want) {
    if (first_.empty() && got != want) first_ = field + ": got '" + got + "', want '" + want + "'";
  }
  const std::string& first() const { return first_; }

 private:
  std::string first_;
};

// ---- the plan dump (the same lines as tests/dds/plan_dump.hpp) ----

class Dumper {
 public:
  void value(const std::string& path, double x) { out_ << path << ' ' << ht::dump_number(x) << '\n'; }
  void text(const std::string& path, const std::string& s) { out_ << path << ' ' << s << '\n'; }
  void vec(const std::string& path, const holdfast::Vector3& v) {
    value(path + "[0]", v.x());
    value(path + "[1]", v.y());
    value(path + "[2]", v.z());
  }
  void pose(const std::string& path, const holdfast::Transform& T) {
    vec(path + ".p", T.position_m());
    const holdfast::Quaternion& q = T.orientation();
    const double sign = q.w() < 0.0 ? -1.0 : 1.0;
    value(path + ".q[0]", sign * q.x());
    value(path + ".q[1]", sign * q.y());
    value(path + ".q[2]", sign * q.z());
    value(path + ".q[3]", sign * q.w());
  }
  void joints(const std::string& path, const std::array<double, 7>& q) {
    for (int j = 0; j < 7; ++j) value(path + "[" + std::to_string(j) + "]", q[static_cast<std::size_t>(j)]);
  }
  void robot(const std::string& path, const std::vector<holdfast::RobotContact>& contacts) {
    value(path + ".size", static_cast<double>(contacts.size()));
    for (std::size_t i = 0; i < contacts.size(); ++i) {
      const holdfast::RobotContact& c = contacts[i];
      const std::string f = path + "[" + std::to_string(i) + "].";
      value(f + "arm", static_cast<int>(c.arm()));
      value(f + "kind", static_cast<int>(c.kind()));
      value(f + "site", c.site());
      value(f + "points.size", static_cast<double>(c.points_object().size()));
      for (std::size_t k = 0; k < c.points_object().size(); ++k) {
        const holdfast::PointContact& p = c.points_object()[k];
        const std::string g = f + "points[" + std::to_string(k) + "].";
        vec(g + "position_m", p.position_m());
        vec(g + "normal", p.normal());
        value(g + "limit_group", p.limit_group());
        if (point_limits_) {  // plan.json takes them from the contact (its mu and force limit)
          value(g + "mu", p.mu());
          value(g + "max_normal_force_given", p.max_normal_force_given() ? 1 : 0);
          value(g + "max_normal_force_N", p.max_normal_force_N());
        }
      }
      value(f + "max_normal_force_N", c.max_normal_force_N());
      value(f + "mu", c.mu());
    }
  }
  std::string str() const { return out_.str(); }
  bool point_limits_ = true;

 private:
  std::ostringstream out_;
};

// with_wall_clock false: only what plan.json holds (as tests/dds/plan_dump.hpp).
std::string dump_plan(const holdfast::Plan& plan, bool with_wall_clock) {
  Dumper d;
  d.point_limits_ = with_wall_clock;
  d.text("request_id", plan.request_id().to_string());
  d.value("schema_version", plan.schema_version());
  d.text("scene_file", plan.scene_file());
  d.text("scene_name", plan.scene_name());
  d.text("settings.strategy", plan.settings().strategy());
  d.text("settings.resolution", plan.settings().resolution());
  d.value("settings.target_count", static_cast<double>(plan.settings().target_count()));
  d.text("settings.seed", std::to_string(plan.settings().seed()));
  d.text("settings.friction_model", plan.settings().friction_model());
  d.value("settings.required_margin", plan.settings().required_margin());
  d.value("settings.carry_margin_given", plan.settings().carry_margin_given() ? 1 : 0);
  d.value("settings.carry_margin", plan.settings().carry_margin());
  d.value("operations.size", static_cast<double>(plan.operations().size()));
  for (std::size_t i = 0; i < plan.operations().size(); ++i) {
    const holdfast::Operation& op = plan.operations()[i];
    const std::string f = "operations[" + std::to_string(i) + "].";
    d.value(f + "kind", static_cast<int>(op.kind()));
    d.text(f + "label", op.label());
    d.vec(f + "force_N", op.wrench_tool().force_N());
    d.vec(f + "torque_Nm", op.wrench_tool().torque_Nm());
    d.pose(f + "T_object_tool", op.T_object_tool());
    d.value(f + "tool_length_m", op.tool_length_m());
    d.value(f + "tool_radius_m", op.tool_radius_m());
  }
  d.value("configurations.size", static_cast<double>(plan.configurations().size()));
  for (std::size_t i = 0; i < plan.configurations().size(); ++i) {
    const holdfast::Configuration& c = plan.configurations()[i];
    const std::string f = "configurations[" + std::to_string(i) + "].";
    d.value(f + "candidate", c.candidate());
    d.value(f + "environment.size", static_cast<double>(c.environment_contacts().size()));
    for (std::size_t j = 0; j < c.environment_contacts().size(); ++j) {
      const holdfast::EnvironmentContact& e = c.environment_contacts()[j];
      const std::string g = f + "environment[" + std::to_string(j) + "].";
      d.value(g + "support_face", e.support_face());
      d.value(g + "object_face", e.object_face());
      d.value(g + "region.size", static_cast<double>(e.region_face_m().size()));
      for (std::size_t v = 0; v < e.region_face_m().size(); ++v) {
        d.value(g + "region[" + std::to_string(v) + "].u", e.region_face_m()[v].u());
        d.value(g + "region[" + std::to_string(v) + "].v", e.region_face_m()[v].v());
      }
      d.value(g + "mu", e.mu());
      d.text(g + "material", e.material());
    }
    d.robot(f + "robot", c.robot_contacts());
    d.vec(f + "gravity_dir_object", c.gravity_dir_object());
    d.pose(f + "T_world_object", c.T_world_object());
    d.joints(f + "left_rad", c.left_rad());
    d.joints(f + "right_rad", c.right_rad());
    d.value(f + "left_gripper_opening_m", c.left_gripper_opening_m());
    d.value(f + "right_gripper_opening_m", c.right_gripper_opening_m());
  }
  d.value("segments.size", static_cast<double>(plan.segments().size()));
  for (std::size_t i = 0; i < plan.segments().size(); ++i) {
    const holdfast::Segment& g = plan.segments()[i];
    const std::string f = "segments[" + std::to_string(i) + "].";
    d.value(f + "configuration", g.configuration());
    d.value(f + "first_operation", g.first_operation());
    d.value(f + "last_operation", g.last_operation());
    d.value(f + "margins.size", static_cast<double>(g.margins().size()));
    for (std::size_t k = 0; k < g.margins().size(); ++k)
      d.value(f + "margins[" + std::to_string(k) + "]", g.margins()[k]);
  }
  d.value("trajectories.size", static_cast<double>(plan.trajectories().size()));
  for (std::size_t i = 0; i < plan.trajectories().size(); ++i) {
    const holdfast::Trajectory& t = plan.trajectories()[i];
    const std::string f = "trajectories[" + std::to_string(i) + "].";
    d.value(f + "from", t.from_configuration());
    d.value(f + "to", t.to_configuration());
    d.value(f + "steps.size", static_cast<double>(t.steps().size()));
    for (std::size_t j = 0; j < t.steps().size(); ++j) {
      const holdfast::Step& st = t.steps()[j];
      const std::string g = f + "steps[" + std::to_string(j) + "].";
      d.value(g + "kind", static_cast<int>(st.kind()));
      d.value(g + "arm", static_cast<int>(st.arm()));
      d.robot(g + "holding", st.holding());
      d.value(g + "points.size", static_cast<double>(st.points().size()));
      for (std::size_t k = 0; k < st.points().size(); ++k) {
        const holdfast::TrajectoryPoint& p = st.points()[k];
        const std::string h = g + "points[" + std::to_string(k) + "].";
        d.value(h + "t_s", p.t_s());
        d.joints(h + "left_rad", p.left_rad());
        d.joints(h + "right_rad", p.right_rad());
        d.value(h + "left_gripper_opening_m", p.left_gripper_opening_m());
        d.value(h + "right_gripper_opening_m", p.right_gripper_opening_m());
        d.pose(h + "T_world_object", p.T_world_object());
      }
    }
  }
  const holdfast::PlanStatistics& s = plan.statistics();
  d.value("statistics.candidates", s.candidates());
  d.value("statistics.operations", s.operations());
  d.value("statistics.configuration_changes", s.configuration_changes());
  d.value("statistics.baseline_changes", s.baseline_changes());
  d.value("statistics.stability_solves", static_cast<double>(s.stability_solves()));
  d.value("statistics.removed_links", s.removed_links());
  d.value("statistics.searches", s.searches());
  d.value("statistics.motions", s.motions());
  d.value("statistics.trajectory_duration_s", s.trajectory_duration_s());
  if (with_wall_clock) {
    d.value("statistics.total_s", s.total_s());
    d.value("statistics.stage_times.size", static_cast<double>(s.stage_times().size()));
    for (std::size_t i = 0; i < s.stage_times().size(); ++i) {
      d.text("statistics.stage_times[" + std::to_string(i) + "].stage", s.stage_times()[i].stage());
      d.value("statistics.stage_times[" + std::to_string(i) + "].seconds", s.stage_times()[i].seconds());
    }
  }
  d.value("complete", plan.complete() ? 1 : 0);
  d.text("incomplete_reason", plan.incomplete_reason());
  return d.str();
}

// Structural checks of a real state stream (values come from the simulation).
std::string check_real_state(const holdfast::ExecutionState& s, std::uint64_t i, int n_configs,
                             int n_ops) {
  Check c;
  c.eq("sample_index", static_cast<double>(s.sample_index()), static_cast<double>(i));
  const holdfast::Quaternion& q = s.T_world_object().orientation();
  c.eq("|orientation|", std::sqrt(q.x() * q.x() + q.y() * q.y() + q.z() * q.z() + q.w() * q.w()), 1.0, 1e-9);
  double sum = s.sim_time_s() + s.drift_translation_m() + s.drift_rotation_rad() +
               s.left_gripper_opening_m() + s.right_gripper_opening_m();
  for (int j = 0; j < 7; ++j) {
    sum += s.left_position_rad()[static_cast<std::size_t>(j)] + s.right_position_rad()[static_cast<std::size_t>(j)] +
           s.left_velocity_radps()[static_cast<std::size_t>(j)] + s.right_velocity_radps()[static_cast<std::size_t>(j)];
  }
  if (!std::isfinite(sum)) c.eq("finite values", 0.0, 1.0);
  if (s.configuration() < -1 || s.configuration() >= n_configs) c.eq("configuration", s.configuration(), -1);
  if (s.operation() < -1 || s.operation() >= n_ops) c.eq("operation", s.operation(), -1);
  return c.first();
}

std::string check_state(const holdfast::ExecutionState& s, std::uint64_t i) {
  Check c;
  c.eq("request_id", s.request_id().to_string(), "stream");
  c.eq("sample_index", static_cast<double>(s.sample_index()), static_cast<double>(i));
  c.eq("sim_time_s", s.sim_time_s(), ht::state_time_s(i));
  for (int j = 0; j < 7; ++j) {
    c.eq("left_position_rad", s.left_position_rad()[j], ht::state_joint(i, 0, 0, j));
    c.eq("left_velocity_radps", s.left_velocity_radps()[j], ht::state_joint(i, 0, 1, j));
    c.eq("right_position_rad", s.right_position_rad()[j], ht::state_joint(i, 1, 0, j));
    c.eq("right_velocity_radps", s.right_velocity_radps()[j], ht::state_joint(i, 1, 1, j));
  }
  c.eq("left_gripper_opening_m", s.left_gripper_opening_m(), ht::state_gripper_m(i, 0));
  c.eq("right_gripper_opening_m", s.right_gripper_opening_m(), ht::state_gripper_m(i, 1));
  const holdfast::Transform& T = s.T_world_object();
  c.eq("position_m.x", T.position_m().x(), ht::state_object_position_m(i, 0));
  c.eq("position_m.y", T.position_m().y(), ht::state_object_position_m(i, 1));
  c.eq("position_m.z", T.position_m().z(), ht::state_object_position_m(i, 2));
  c.eq("orientation.x", T.orientation().x(), ht::state_object_quaternion(i, 0), 1e-12);
  c.eq("orientation.y", T.orientation().y(), ht::state_object_quaternion(i, 1), 1e-12);
  c.eq("orientation.z", T.orientation().z(), ht::state_object_quaternion(i, 2), 1e-12);
  c.eq("orientation.w", T.orientation().w(), ht::state_object_quaternion(i, 3), 1e-12);
  c.eq("twist.linear_mps.y", s.twist_world_object().linear_mps().y(), ht::state_twist(i, 1, 1));
  c.eq("twist.angular_radps.z", s.twist_world_object().angular_radps().z(), ht::state_twist(i, 0, 2));
  c.eq("configuration", s.configuration(), ht::state_configuration(i));
  c.eq("operation", s.operation(), ht::state_operation(i));
  c.eq("drift_translation_m", s.drift_translation_m(), ht::state_drift_m(i));
  c.eq("drift_rotation_rad", s.drift_rotation_rad(), ht::state_drift_rad(i));
  c.eq("verdict", static_cast<int>(s.verdict()), ht::state_verdict(i));
  return c.first();
}

fdds::DataReader* make_reader(fdds::DomainParticipant* participant, fdds::Subscriber* subscriber,
                              fdds::TypeSupport& type, const char* topic_name, bool latched) {
  type.register_type(participant);
  fdds::Topic* topic =
      participant->create_topic(topic_name, type.get_type_name(), fdds::TOPIC_QOS_DEFAULT);
  if (topic == nullptr) return nullptr;
  fdds::DataReaderQos qos = fdds::DATAREADER_QOS_DEFAULT;
  qos.reliability().kind = fdds::RELIABLE_RELIABILITY_QOS;
  qos.durability().kind =
      latched ? fdds::TRANSIENT_LOCAL_DURABILITY_QOS : fdds::VOLATILE_DURABILITY_QOS;
  qos.history().kind = latched ? fdds::KEEP_LAST_HISTORY_QOS : fdds::KEEP_ALL_HISTORY_QOS;
  qos.history().depth = 1;
  // Plans: up to 100 request ids, the current plan of each. States: one stream, complete.
  qos.resource_limits().max_instances = latched ? 100 : 1;
  qos.resource_limits().max_samples_per_instance = latched ? 1 : 200000;
  qos.resource_limits().max_samples = latched ? 100 : 200000;
  qos.resource_limits().allocated_samples = 16;
  // The generated types' maximum size assumes 100 elements per unbounded sequence (hundreds of
  // MB for a nested Plan): allocate each sample as it arrives instead of preallocating.
  qos.endpoint().history_memory_policy = eprosima::fastrtps::rtps::DYNAMIC_RESERVE_MEMORY_MODE;
  return subscriber->create_datareader(topic, qos);
}

}  // namespace

std::string read_file(const std::string& path) {
  std::ifstream in(path);
  std::stringstream text;
  text << in.rdbuf();
  return in ? text.str() : std::string();
}

int main(int argc, char** argv) {
  if (argc < 2) {
    std::cerr << "usage: holdfast_fastdds_subscriber PROFILE.xml --plans N --expect-dir DIR "
                 "[--states M] [--synthetic] [--state-id ID] [--timeout S]\n";
    return 2;
  }
  const std::string profile = argv[1];
  int plans = 0;
  long states = 0;
  bool synthetic = false;
  std::string expect_dir, state_id = "stream";
  double timeout_s = 30.0, idle_s = 0.0;
  bool no_wall_clock = false;
  for (int i = 2; i < argc; ++i) {
    const std::string key = argv[i];
    if (key == "--synthetic") { synthetic = true; continue; }
    if (key == "--no-wall-clock") { no_wall_clock = true; continue; }
    if (i + 1 >= argc) { std::cerr << "fastdds: missing value after " << key << "\n"; return 2; }
    const std::string value = argv[++i];
    if (key == "--plans") plans = std::stoi(value);
    else if (key == "--states") states = std::stol(value);
    else if (key == "--expect-dir") expect_dir = value;
    else if (key == "--state-id") state_id = value;
    else if (key == "--timeout") timeout_s = std::stod(value);
    else if (key == "--idle-s") idle_s = std::stod(value);
    else { std::cerr << "fastdds: unknown option " << key << "\n"; return 2; }
  }

  fdds::DomainParticipantFactory* factory = fdds::DomainParticipantFactory::get_instance();
  if (factory->load_XML_profiles_file(profile) != ReturnCode_t::RETCODE_OK) {
    std::cerr << "fastdds: cannot load profile " << profile << "\n";
    return 2;
  }
  fdds::DomainParticipant* participant =
      factory->create_participant_with_profile(0, "holdfast_loopback");
  if (participant == nullptr) {
    std::cerr << "fastdds: cannot create participant\n";
    return 1;
  }
  fdds::Subscriber* subscriber = participant->create_subscriber(fdds::SUBSCRIBER_QOS_DEFAULT);
  fdds::TypeSupport plan_type(new holdfast::PlanPubSubType());
  fdds::TypeSupport state_type(new holdfast::ExecutionStatePubSubType());
  fdds::DataReader* plan_reader = make_reader(participant, subscriber, plan_type, "holdfast_plan", true);
  fdds::DataReader* state_reader =
      make_reader(participant, subscriber, state_type, "holdfast_execution_state", false);
  if (plan_reader == nullptr || state_reader == nullptr) {
    std::cerr << "fastdds: cannot create readers\n";
    return 1;
  }
  std::cout << "fastdds: ready" << std::endl;

  const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
  int status = 0;
  std::map<std::string, std::pair<int, int>> plan_sizes;  // id -> (configurations, operations)
  long got_states = 0;
  holdfast::Plan plan;
  holdfast::ExecutionState state;
  fdds::SampleInfo info;
  auto last_state = std::chrono::steady_clock::now();
  while ((static_cast<int>(plan_sizes.size()) < plans || got_states < states ||
          (idle_s > 0.0 && std::chrono::steady_clock::now() - last_state <
                               std::chrono::duration<double>(idle_s))) &&
         status == 0) {
    if (std::chrono::steady_clock::now() >= deadline) {
      std::cerr << "fastdds: timeout with " << plan_sizes.size() << "/" << plans << " plans and "
                << got_states << "/" << states << " states\n";
      status = 1;
      break;
    }
    bool progressed = false;
    while (plan_reader->take_next_sample(&plan, &info) == ReturnCode_t::RETCODE_OK) {
      progressed = true;
      if (!info.valid_data) continue;
      const std::string id = plan.request_id().to_string();
      const std::string expected_path = expect_dir + "/" + id + ".txt";
      const std::string expected = read_file(expected_path);
      // plan.json has no wall-clock figures: compare without them when the expectation lacks them.
      const bool wall_clock = expected.empty() ? !no_wall_clock
                                               : expected.find("statistics.total_s ") != std::string::npos;
      const std::string got = dump_plan(plan, wall_clock);
      std::ofstream(expect_dir + "/" + id + ".fastdds.txt") << got;
      const std::string bad = expected.empty() ? "" : ht::compare_dumps(got, expected, 1e-9);
      if (!bad.empty()) {
        std::cerr << "fastdds: plan " << id << ": " << bad << "\n";
        status = 1;
        break;
      }
      last_state = std::chrono::steady_clock::now();  // the stream follows its plan
      if (plan_sizes.emplace(id, std::make_pair(static_cast<int>(plan.configurations().size()),
                                                static_cast<int>(plan.operations().size())))
              .second) {
        std::cout << "fastdds: plan " << id << (expected.empty() ? " received (" : " ok (")
                  << ht::dump_lines(got).size()
                  << (expected.empty() ? " fields dumped)" : " fields as expected)") << std::endl;
      }
    }
    while (status == 0 && state_reader->take_next_sample(&state, &info) == ReturnCode_t::RETCODE_OK) {
      progressed = true;
      if (!info.valid_data || state.request_id().to_string() != state_id) continue;
      std::string bad;
      if (synthetic) {
        bad = check_state(state, static_cast<std::uint64_t>(got_states));
      } else {
        // The plan's sizes bound the indices (unbounded while the plan is still on its way).
        const auto it = plan_sizes.find(state_id);
        const int n_configs = it == plan_sizes.end() ? 1 << 30 : it->second.first;
        const int n_ops = it == plan_sizes.end() ? 1 << 30 : it->second.second;
        bad = check_real_state(state, static_cast<std::uint64_t>(got_states), n_configs, n_ops);
      }
      if (!bad.empty()) {
        std::cerr << "fastdds: state " << got_states << " (in order): " << bad << "\n";
        status = 1;
        break;
      }
      ++got_states;
      last_state = std::chrono::steady_clock::now();
    }
    if (!progressed) {
      (void)state_reader->wait_for_unread_message(eprosima::fastrtps::Duration_t(0, 20000000));
    }
  }
  if (status == 0) {
    std::cout << "fastdds: " << plan_sizes.size() << " plans and " << got_states
              << " states received, every field as expected" << std::endl;
  }
  participant->delete_contained_entities();
  factory->delete_participant(participant);
  return status;
}
