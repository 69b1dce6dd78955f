// holdfast_fastdds_subscriber: an independent DDS peer (eProsima Fast DDS 2.9, types generated
// from dds/idl/holdfast.idl by `fastddsgen -cs` at build time) for the interop test. It joins
// late, receives the latched Plans and a reliable ExecutionState stream from holdfast's
// publisher, and checks the decoded field values against tests/dds/sample_values.hpp. It links
// no Cyclone and no holdfast code.
//
//   holdfast_fastdds_subscriber PROFILE.xml PLANS STATES [TIMEOUT_S]
// Exit 0 when PLANS plans and STATES states arrived with the expected values, 1 otherwise.

#include <chrono>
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

std::string check_plan(const holdfast::Plan& plan, int p) {
  Check c;
  c.eq("request_id", plan.request_id().to_string(), ht::plan_request_id(p));
  c.eq("schema_version", plan.schema_version(), 1);
  c.eq("scene", plan.scene(), ht::plan_scene(p));
  c.eq("settings.strategy", static_cast<int>(plan.settings().strategy()), p % 2);
  c.eq("settings.resolution", plan.settings().resolution(), 0.01 * (p + 1));
  c.eq("settings.seed", static_cast<double>(plan.settings().seed()), 42.0 + p);
  c.eq("settings.verify", plan.settings().verify() ? 1 : 0, p % 2 == 0 ? 1 : 0);
  const int n_config = ht::plan_configurations(p);
  c.eq("configurations.size", plan.configurations().size(), n_config);
  for (int k = 0; k < n_config && c.first().empty(); ++k) {
    const holdfast::Configuration& q = plan.configurations()[k];
    const std::string f = "configurations[" + std::to_string(k) + "].";
    for (int j = 0; j < 7; ++j) {
      c.eq(f + "left_rad", q.left_rad()[j], ht::plan_joint(p, k, 0, j));
      c.eq(f + "right_rad", q.right_rad()[j], ht::plan_joint(p, k, 1, j));
    }
    c.eq(f + "left_gripper", static_cast<int>(q.left_gripper()), k % 2 == 1 ? 1 : 0);
    c.eq(f + "right_gripper", static_cast<int>(q.right_gripper()), k % 3 == 2 ? 2 : 0);
    c.eq(f + "position_m.x", q.T_world_object().position_m().x(), ht::plan_object_position_m(p, k, 0));
    c.eq(f + "position_m.z", q.T_world_object().position_m().z(), ht::plan_object_position_m(p, k, 2));
    c.eq(f + "orientation.z", q.T_world_object().orientation().z(), std::sin(0.05 * k), 1e-12);
    c.eq(f + "orientation.w", q.T_world_object().orientation().w(), std::cos(0.05 * k), 1e-12);
    c.eq(f + "contacts.size", q.contacts().size(), ht::plan_contacts(k));
    for (int n = 0; n < ht::plan_contacts(k) && c.first().empty(); ++n) {
      const holdfast::Contact& contact = q.contacts()[n];
      const std::string g = f + "contacts[" + std::to_string(n) + "].";
      c.eq(g + "kind", static_cast<int>(contact.kind()), n);
      c.eq(g + "arm", static_cast<int>(contact.arm()), n);
      c.eq(g + "site", contact.site(), ht::plan_site(k, n));
      c.eq(g + "region.size", contact.region_object_m().size(), ht::plan_region_vertices(n));
      for (int v = 0; v < ht::plan_region_vertices(n) && c.first().empty(); ++v) {
        const holdfast::Vector3& x = contact.region_object_m()[v];
        c.eq(g + "region.x", x.x(), ht::plan_vertex_m(k, n, v, 0));
        c.eq(g + "region.y", x.y(), ht::plan_vertex_m(k, n, v, 1));
        c.eq(g + "region.z", x.z(), ht::plan_vertex_m(k, n, v, 2));
      }
    }
  }
  const int n_ops = ht::plan_operations(p);
  c.eq("segments.size", plan.segments().size(), n_config);
  for (int g = 0; g < n_config && c.first().empty(); ++g) {
    const holdfast::Segment& s = plan.segments()[g];
    const int first = g * n_ops / n_config, last = (g + 1) * n_ops / n_config - 1;
    c.eq("segment.configuration", s.configuration(), g);
    c.eq("segment.first_operation", s.first_operation(), first);
    c.eq("segment.last_operation", s.last_operation(), last);
    c.eq("segment.margins.size", s.margins().size(), last - first + 1);
    for (int k = 0; k <= last - first && c.first().empty(); ++k)
      c.eq("segment.margins", s.margins()[k], ht::plan_margin(g, k));
  }
  c.eq("trajectories.size", plan.trajectories().size(), n_config - 1);
  for (int t = 0; t + 1 < n_config && c.first().empty(); ++t) {
    const holdfast::Trajectory& tr = plan.trajectories()[t];
    c.eq("trajectory.from", tr.from_configuration(), t);
    c.eq("trajectory.to", tr.to_configuration(), t + 1);
    c.eq("trajectory.steps.size", tr.steps().size(), 5);
    for (int s = 0; s < 5 && c.first().empty(); ++s) {
      const holdfast::Step& st = tr.steps()[s];
      c.eq("step.kind", static_cast<int>(st.kind()), s);
      c.eq("step.points.size", st.points().size(), ht::plan_points(t, s));
      for (int k = 0; k < ht::plan_points(t, s) && c.first().empty(); ++k) {
        const holdfast::TrajectoryPoint& pt = st.points()[k];
        c.eq("point.t_s", pt.t_s(), ht::plan_point_time_s(t, s, k));
        for (int j = 0; j < 7; ++j) {
          c.eq("point.left_rad", pt.left_rad()[j], ht::plan_joint(p, t, 0, j) + 0.001 * k);
          c.eq("point.right_rad", pt.right_rad()[j], ht::plan_joint(p, t, 1, j) - 0.001 * k);
        }
        c.eq("point.left_gripper_opening_m", pt.left_gripper_opening_m(), 0.04 - 0.001 * s);
        c.eq("point.position_m.x", pt.T_world_object().position_m().x(), 0.5 + 0.001 * k);
        c.eq("point.orientation.w", pt.T_world_object().orientation().w(), 1.0, 1e-12);
      }
    }
  }
  c.eq("operations.size", plan.operations().size(), n_ops);
  for (int o = 0; o < n_ops && c.first().empty(); ++o) {
    const holdfast::Operation& op = plan.operations()[o];
    c.eq("operation.kind", static_cast<int>(op.kind()), o % 3);
    c.eq("operation.label", op.label(), ht::plan_operation_label(o));
    c.eq("operation.force_N.x", op.wrench_tool().force_N().x(), ht::plan_force_N(o, 0));
    c.eq("operation.force_N.z", op.wrench_tool().force_N().z(), ht::plan_force_N(o, 2));
    c.eq("operation.torque_Nm.z", op.wrench_tool().torque_Nm().z(), 0.1 * o);
    c.eq("operation.T_object_tool.x", op.T_object_tool().position_m().x(), 0.01 * o);
  }
  const holdfast::PlanStatistics& st = plan.statistics();
  c.eq("statistics.candidates", static_cast<double>(st.candidates()), 1172.0 + p);
  c.eq("statistics.configuration_changes", static_cast<double>(st.configuration_changes()), n_config - 1);
  c.eq("statistics.stability_solves", static_cast<double>(st.stability_solves()), 100000.0 + p);
  c.eq("statistics.removed_edges", static_cast<double>(st.removed_edges()), p % 2);
  c.eq("statistics.stage_times.size", st.stage_times().size(), 4);
  if (st.stage_times().size() == 4) {
    c.eq("statistics.stage_times[1].stage", st.stage_times()[1].stage(), "graph");
    c.eq("statistics.stage_times[3].seconds", st.stage_times()[3].seconds(), 1.5);
  }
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

int main(int argc, char** argv) {
  if (argc < 4) {
    std::cerr << "usage: holdfast_fastdds_subscriber PROFILE.xml PLANS STATES [TIMEOUT_S]\n";
    return 2;
  }
  const std::string profile = argv[1];
  const int plans = std::stoi(argv[2]);
  const long states = std::stol(argv[3]);
  const double timeout_s = argc > 4 ? std::stod(argv[4]) : 30.0;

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
  const auto wait_budget = [&] {
    const double left = std::chrono::duration<double>(deadline - std::chrono::steady_clock::now()).count();
    return eprosima::fastrtps::Duration_t(left > 0.0 ? left : 0.0);
  };
  int status = 0;
  std::set<int> got_plans;
  long got_states = 0;
  holdfast::Plan plan;
  holdfast::ExecutionState state;
  fdds::SampleInfo info;
  while ((static_cast<int>(got_plans.size()) < plans || got_states < states) && status == 0) {
    if (std::chrono::steady_clock::now() >= deadline) {
      std::cerr << "fastdds: timeout with " << got_plans.size() << "/" << plans << " plans and "
                << got_states << "/" << states << " states\n";
      status = 1;
      break;
    }
    bool progressed = false;
    while (plan_reader->take_next_sample(&plan, &info) == ReturnCode_t::RETCODE_OK) {
      progressed = true;
      if (!info.valid_data) continue;
      const std::string id = plan.request_id().to_string();
      const int p = id.rfind("plan-", 0) == 0 ? std::stoi(id.substr(5)) : -1;
      const std::string bad = p < 0 ? "unexpected request id " + id : check_plan(plan, p);
      if (!bad.empty()) {
        std::cerr << "fastdds: plan " << id << ": " << bad << "\n";
        status = 1;
        break;
      }
      if (got_plans.insert(p).second) std::cout << "fastdds: plan " << id << " ok" << std::endl;
    }
    while (status == 0 && state_reader->take_next_sample(&state, &info) == ReturnCode_t::RETCODE_OK) {
      progressed = true;
      if (!info.valid_data) continue;
      const std::string bad = check_state(state, static_cast<std::uint64_t>(got_states));
      if (!bad.empty()) {
        std::cerr << "fastdds: state " << got_states << " (in order): " << bad << "\n";
        status = 1;
        break;
      }
      ++got_states;
    }
    if (!progressed) {
      eprosima::fastrtps::Duration_t budget = wait_budget();
      if (budget > eprosima::fastrtps::Duration_t(0, 50000000)) budget = eprosima::fastrtps::Duration_t(0, 50000000);
      (void)state_reader->wait_for_unread_message(budget);
    }
  }
  if (status == 0) {
    std::cout << "fastdds: " << got_plans.size() << " plans and " << got_states
              << " states received, every field as expected" << std::endl;
  }
  participant->delete_contained_entities();
  factory->delete_participant(participant);
  return status;
}
