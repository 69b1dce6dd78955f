// holdfast_dds_peer: one side of the multi-process DDS tests (tests/dds/*.sh). It publishes or
// subscribes with holdfast::dds on the loopback-only configuration and checks every received
// field against sample_values.hpp. Exit 0 when everything expected arrived intact, 1 otherwise,
// 2 on bad arguments.
//
//   holdfast_dds_peer publish [--plans N] [--states M] [--state-readers R] [--hold-s S]
//   holdfast_dds_peer subscribe-plans --plans N [--timeout-s T]
//   holdfast_dds_peer subscribe-states --states M [--timeout-s T]
//   holdfast_dds_peer expect-synthetic --plans N --dir DIR     (DIR/plan-<p>.txt dumps)
//   holdfast_dds_peer expect-plan-json --file plan.json --id ID --dir DIR   (DIR/ID.txt)
//   holdfast_dds_peer serve-fake --dir SCENES --plans-dir DIR [--states M]
//       (holdfast::dds::PlanServer, as `holdfast serve --loopback --plans-dir DIR --scenes
//       SCENES` runs it, with a hand-built planner: make_plan(1) for every scene but
//       wave_cut, which is "impossible"; with verify, M synthetic states from sample_values.hpp)
//   holdfast_dds_peer compare-dumps --file GOT --expect WANT
//   holdfast_dds_peer await-plan --id ID --expect DIR/ID.txt [--timeout-s T]
//       (a reader joining now gets the latched plan of ID; its dump must match)
// Common: [--domain D]. Plans are "plan-0".."plan-<N-1>", states stream under "stream".
// Dumps are plan_dump.hpp's "path value" lines.

#include <atomic>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <iostream>
#include <map>
#include <set>
#include <string>
#include <thread>

#include "holdfast/dds/participant.hpp"
#include "holdfast/dds/service.hpp"
#include "holdfast/dds/topics.hpp"
#include "holdfast/execute/plan_verify.hpp"
#include "holdfast/plan/plan_io.hpp"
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
  std::string id, dir, file, expect;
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
    else if (key == "--id") o.id = value;
    else if (key == "--dir") o.dir = value;
    else if (key == "--file") o.file = value;
    else if (key == "--expect") o.expect = value;
    else if (key == "--plans-dir") o.file = value;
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
    std::cout << "plan " << plan.request_id << " ok (" << plan.plan.configurations.size()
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

bool write_text(const std::string& path, const std::string& text) {
  std::ofstream out(path);
  out << text;
  return static_cast<bool>(out);
}

std::string read_text(const std::string& path) {
  std::ifstream in(path);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

int expect_synthetic(const Options& o) {
  for (int p = 0; p < o.plans; ++p) {
    const hd::PlanMessage m = holdfast_test::make_plan(p);
    if (!write_text(o.dir + "/" + m.request_id + ".txt", holdfast_test::dump_plan(m.request_id, m.plan)))
      return 1;
  }
  return 0;
}

int expect_plan_json(const Options& o) {
  const holdfast::Plan plan = holdfast::read_plan_file(o.file);
  const std::string path = o.dir + "/" + o.id + ".txt";
  if (!write_text(path, holdfast_test::dump_plan(o.id, plan, false))) return 1;
  std::cout << "expectation " << path << " from " << o.file << std::endl;
  return 0;
}

int await_plan(hd::Participant& participant, const Options& o) {
  hd::Reader<hd::PlanMessage> reader(participant);
  const auto deadline = std::chrono::steady_clock::now() + ms(o.timeout_s);
  hd::PlanMessage plan;
  while (std::chrono::steady_clock::now() < deadline) {
    if (reader.take(plan, 100ms) != hd::TakeStatus::kSample || plan.request_id != o.id) continue;
    const std::string want = read_text(o.expect);
    const bool wall_clock = want.find("statistics.total_s ") != std::string::npos;
    const std::string diff =
        holdfast_test::compare_dumps(holdfast_test::dump_plan(plan.request_id, plan.plan, wall_clock), want, 1e-9);
    if (!diff.empty()) {
      std::cerr << "peer: plan " << o.id << " differs from " << o.expect << ": " << diff << "\n";
      return 1;
    }
    std::cout << "plan " << o.id << " ok (" << plan.plan.configurations.size()
              << " configurations, as in " << o.expect << ")" << std::endl;
    return 0;
  }
  std::cerr << "peer: no plan '" << o.id << "' within " << o.timeout_s << " s (matched "
            << reader.status().matched << " writers)\n";
  return 1;
}

std::atomic<bool> g_stop{false};  // set by SIGTERM / SIGINT (a handler reaches only a global)
extern "C" void on_signal(int) { g_stop.store(true); }

int serve_fake(hd::Participant& participant, const Options& o) {
  hd::ServerOptions options;
  options.scenes.dirs = {o.dir};
  options.scenes.inline_base_dir = o.dir;
  options.log = &std::cout;
  const std::string plans_dir = o.file;
  options.on_plan = [plans_dir](const std::string& id, const holdfast::Plan& plan) {
    holdfast::write_plan_file(plan, plans_dir + "/" + id + ".json");
  };
  const hd::PlanFunction plan = [](const holdfast::Scene& scene, const holdfast::PlannerOptions&,
                                   const holdfast::PlanProgressCallback& progress) {
    holdfast::PlanResult result;
    if (scene.source_file.stem() == "wave_cut") {
      result.status = holdfast::PlanStatus::operation_impossible;
      result.message = "operation 0 has no stable candidate (hand-built answer)";
      return result;
    }
    for (const char* stage : {"sample", "graph", "search", "motion"}) progress({stage, 1.0, ""});
    result.status = holdfast::PlanStatus::planned;
    result.plan = holdfast_test::make_plan(1).plan;
    result.plan.statistics.total_s = 0.0;  // plan.json holds no wall-clock figures
    result.plan.statistics.stage_times.clear();
    return result;
  };
  const long n_states = o.states > 0 ? o.states : 500;
  const hd::VerifyFunction verify = [n_states](const holdfast::Plan&, const hd::ResolvedRequest&,
                                               const hd::SampleCallback& on_sample) {
    holdfast::ExecutionSample sample;
    for (long i = 0; i < n_states; ++i) {
      hd::to_sample(holdfast_test::make_state(static_cast<std::uint64_t>(i), ""), sample);
      sample.configuration = static_cast<int>(i % 3);  // within make_plan(1)'s 3 configurations
      sample.operation = static_cast<int>(i % 5) - 1;  // and its 5 operations
      on_sample(sample);
    }
    return hd::VerifyOutcome{true, "hand-built stream"};
  };
  hd::PlanServer server(participant, options, plan, verify);
  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);
  (void)server.run(g_stop);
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
  if (o.mode == "expect-synthetic") return expect_synthetic(o);
  if (o.mode == "compare-dumps") {  // --file GOT --expect WANT
    const std::string diff = holdfast_test::compare_dumps(read_text(o.file), read_text(o.expect), 1e-9);
    if (!diff.empty() || read_text(o.expect).empty()) {
      std::cerr << "peer: " << o.file << " differs from " << o.expect << ": " << diff << "\n";
      return 1;
    }
    std::cout << o.file << " matches " << o.expect << std::endl;
    return 0;
  }
  if (o.mode == "expect-plan-json") {
    try {
      return expect_plan_json(o);
    } catch (const std::exception& e) {
      std::cerr << "holdfast_dds_peer: " << e.what() << "\n";
      return 1;
    }
  }
  hd::ParticipantSettings settings;
  settings.domain_id = o.domain;
  settings.loopback_only = true;
  hd::Participant participant(settings);
  if (o.mode == "publish") return publish(participant, o);
  if (o.mode == "subscribe-plans") return subscribe_plans(participant, o);
  if (o.mode == "subscribe-states") return subscribe_states(participant, o);
  if (o.mode == "await-plan") return await_plan(participant, o);
  if (o.mode == "serve-fake") return serve_fake(participant, o);
  std::cerr << "holdfast_dds_peer: unknown mode " << o.mode << "\n";
  return 2;
}
