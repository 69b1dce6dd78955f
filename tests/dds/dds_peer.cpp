// holdfast_dds_peer: one side of the multi-process DDS tests (tests/dds/*.sh). It publishes or
// subscribes with holdfast::dds on the loopback-only configuration and checks every received
// field against sample_values.hpp. Exit 0 when everything expected arrived intact, 1 otherwise,
// 2 on bad arguments.
//
//   holdfast_dds_peer publish [--plans N] [--states M] [--state-readers R] [--hold-s S]
//   holdfast_dds_peer subscribe-plans --plans N [--timeout-s T]
//   holdfast_dds_peer subscribe-states --states M [--timeout-s T]
// Common: [--domain D]. Plans are "plan-0".."plan-<N-1>", states stream under "stream".

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <iostream>
#include <map>
#include <set>
#include <string>
#include <thread>

#include "holdfast/dds/participant.hpp"
#include "holdfast/dds/topics.hpp"
#include "sample_messages.hpp"

namespace hd = holdfast::dds;
using namespace std::chrono_literals;

namespace {

struct Options {
  std::string mode;
  int plans = 0;
  long states = 0;
  int state_readers = 1;
  double hold_s = 0.0;
  double timeout_s = 20.0;
  unsigned domain = 0;
};

Options parse(int argc, char** argv) {
  Options o;
  if (argc < 2) throw std::invalid_argument("missing mode");
  o.mode = argv[1];
  for (int i = 2; i < argc; i += 2) {
    const std::string key = argv[i];
    if (i + 1 >= argc) throw std::invalid_argument("missing value after " + key);
    const std::string value = argv[i + 1];
    if (key == "--plans") o.plans = std::stoi(value);
    else if (key == "--states") o.states = std::stol(value);
    else if (key == "--state-readers") o.state_readers = std::stoi(value);
    else if (key == "--hold-s") o.hold_s = std::stod(value);
    else if (key == "--timeout-s") o.timeout_s = std::stod(value);
    else if (key == "--domain") o.domain = static_cast<unsigned>(std::stoul(value));
    else throw std::invalid_argument("unknown option " + key);
  }
  return o;
}

std::chrono::milliseconds ms(double seconds) {
  return std::chrono::milliseconds(static_cast<long long>(seconds * 1000.0));
}

int publish(hd::Participant& participant, const Options& o) {
  hd::Writer<hd::PlanMessage> plans(participant);
  for (int p = 0; p < o.plans; ++p) {
    if (plans.write(holdfast_test::make_plan(p)) != hd::WriteStatus::kOk) {
      std::cerr << "peer: writing plan " << p << " timed out\n";
      return 1;
    }
  }
  std::cout << "plans published: " << o.plans << std::endl;

  if (o.states > 0) {
    hd::Writer<hd::ExecutionStateMessage> states(participant);
    if (states.wait_for_readers(static_cast<std::uint32_t>(o.state_readers), ms(o.timeout_s)) !=
        hd::WaitStatus::kOk) {
      std::cerr << "peer: no state reader matched within " << o.timeout_s << " s (matched "
                << states.status().matched << ", incompatible QoS "
                << states.status().incompatible_qos << ")\n";
      return 1;
    }
    const auto start = std::chrono::steady_clock::now();
    hd::ExecutionStateMessage sample;
    for (long i = 0; i < o.states; ++i) {
      sample = holdfast_test::make_state(static_cast<std::uint64_t>(i), "stream");
      if (states.write(sample) != hd::WriteStatus::kOk) {
        std::cerr << "peer: state " << i << " blocked longer than the writer's max blocking time\n";
        return 1;
      }
    }
    if (states.wait_for_acks(ms(o.timeout_s)) != hd::WaitStatus::kOk) {
      std::cerr << "peer: state readers did not acknowledge within " << o.timeout_s << " s\n";
      return 1;
    }
    const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    std::cout << "states published and acknowledged: " << o.states << " in " << s << " s"
              << std::endl;
  }
  std::this_thread::sleep_for(ms(o.hold_s));
  return 0;
}

int subscribe_plans(hd::Participant& participant, const Options& o) {
  hd::Reader<hd::PlanMessage> reader(participant);
  const auto deadline = std::chrono::steady_clock::now() + ms(o.timeout_s);
  std::set<int> received;
  hd::PlanMessage plan;
  while (static_cast<int>(received.size()) < o.plans) {
    const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(
        deadline - std::chrono::steady_clock::now());
    if (left.count() <= 0 || reader.take(plan, left) != hd::TakeStatus::kSample) {
      std::cerr << "peer: got " << received.size() << " of " << o.plans << " plans (matched "
                << reader.status().matched << " writers, incompatible QoS "
                << reader.status().incompatible_qos << ")\n";
      return 1;
    }
    const int p = std::stoi(plan.request_id.substr(5));
    const std::string diff = holdfast_test::compare(plan, holdfast_test::make_plan(p));
    if (!diff.empty()) {
      std::cerr << "peer: plan " << plan.request_id << " differs: " << diff << "\n";
      return 1;
    }
    received.insert(p);
    std::cout << "plan " << plan.request_id << " ok (" << plan.configurations.size()
              << " configurations)" << std::endl;
  }
  return 0;
}

int subscribe_states(hd::Participant& participant, const Options& o) {
  hd::Reader<hd::ExecutionStateMessage> reader(participant);
  std::cout << "ready" << std::endl;
  const auto deadline = std::chrono::steady_clock::now() + ms(o.timeout_s);
  hd::ExecutionStateMessage state;
  for (long i = 0; i < o.states; ++i) {
    const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(
        deadline - std::chrono::steady_clock::now());
    if (left.count() <= 0 || reader.take(state, left) != hd::TakeStatus::kSample) {
      std::cerr << "peer: got " << i << " of " << o.states << " states\n";
      return 1;
    }
    const std::string diff =
        holdfast_test::compare(state, holdfast_test::make_state(static_cast<std::uint64_t>(i), "stream"));
    if (!diff.empty()) {
      std::cerr << "peer: state " << i << " (in order) differs: " << diff << "\n";
      return 1;
    }
  }
  std::cout << "states received complete and in order: " << o.states << std::endl;
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  Options o;
  try {
    o = parse(argc, argv);
  } catch (const std::exception& e) {
    std::cerr << "holdfast_dds_peer: " << e.what() << "\n";
    return 2;
  }
  hd::ParticipantSettings settings;
  settings.domain_id = o.domain;
  settings.loopback_only = true;
  hd::Participant participant(settings);
  if (o.mode == "publish") return publish(participant, o);
  if (o.mode == "subscribe-plans") return subscribe_plans(participant, o);
  if (o.mode == "subscribe-states") return subscribe_states(participant, o);
  std::cerr << "holdfast_dds_peer: unknown mode " << o.mode << "\n";
  return 2;
}
