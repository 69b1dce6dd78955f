// Example 3: a DDS client of `holdfast serve` (issue 7, docs/dds.md). It sends one PlanRequest,
// prints the server's status lines as they come, receives the Plan (prints a summary) and
// prints the ExecutionState stream (a line per N samples).
//
//   holdfast serve --loopback &
//   03_dds_client --loopback --scene stool --resolution coarse --candidates 100 --verify
//
// Options: --scene NAME (a shipped example) | --yaml FILE (sent inline); --id ID (default
// "client-<pid>"); --domain N; --loopback; --strategy containment|naive; --resolution R;
// --candidates N; --seed S; --verify; --rate HZ (states per simulated second); --time-budget S
// and --max-removed-links N (what the request may cost the server, as holdfast plan's); --every N
// (print every Nth state, default 100); --timeout S (default 120); --plan-only ID: send nothing,
// wait for the latched plan of request ID and print it (a client that joins late or restarts).
// Exit 0 when the request is done (or the plan arrived), 1 when it failed, 2 on bad arguments,
// 3 on timeout.

#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <sstream>
#include <string>
#include <thread>

#include "holdfast/dds/participant.hpp"
#include "holdfast/dds/topics.hpp"

namespace hd = holdfast::dds;
using Clock = std::chrono::steady_clock;
using namespace std::chrono_literals;

namespace {

struct Args {
  hd::PlanRequestMessage request;
  std::string yaml_file;
  std::string plan_only;
  std::uint32_t domain = 0;
  bool loopback = false;
  long every = 100;
  double timeout_s = 120.0;
};

Args parse(int argc, char** argv) {
  Args a;
  a.request.request_id = "client-" + std::to_string(::getpid());
  for (int i = 1; i < argc; ++i) {
    const std::string key = argv[i];
    const auto value = [&]() -> std::string {
      if (i + 1 >= argc) throw std::invalid_argument("missing value after " + key);
      return argv[++i];
    };
    if (key == "--scene") a.request.scene_name = value();
    else if (key == "--yaml") a.yaml_file = value();
    else if (key == "--id") a.request.request_id = value();
    else if (key == "--domain") a.domain = static_cast<std::uint32_t>(std::stoul(value()));
    else if (key == "--loopback") a.loopback = true;
    else if (key == "--strategy") {
      const std::string s = value();
      if (s != "containment" && s != "naive") throw std::invalid_argument("--strategy " + s);
      a.request.settings.strategy = s == "naive" ? hd::Strategy::kNaive : hd::Strategy::kContainment;
    } else if (key == "--resolution") a.request.settings.resolution = value();
    else if (key == "--candidates") a.request.settings.target_count = static_cast<std::uint32_t>(std::stoul(value()));
    else if (key == "--seed") a.request.settings.seed = std::stoull(value());
    else if (key == "--verify") a.request.settings.verify = true;
    else if (key == "--rate") a.request.settings.state_rate_hz = std::stod(value());
    else if (key == "--time-budget") a.request.settings.time_budget_s = std::stod(value());
    else if (key == "--max-removed-links")
      a.request.settings.max_removed_links = static_cast<std::uint32_t>(std::stoul(value()));
    else if (key == "--every") a.every = std::max(1L, std::stol(value()));
    else if (key == "--timeout") a.timeout_s = std::stod(value());
    else if (key == "--plan-only") a.plan_only = value();
    else throw std::invalid_argument("unknown option " + key);
  }
  if (!a.yaml_file.empty()) {
    std::ifstream in(a.yaml_file);
    if (!in) throw std::invalid_argument("cannot read " + a.yaml_file);
    std::stringstream text;
    text << in.rdbuf();
    a.request.scene_yaml = text.str();
  }
  return a;
}

const char* state_name(hd::PlanState s) {
  switch (s) {
    case hd::PlanState::kQueued: return "queued";
    case hd::PlanState::kRunning: return "running";
    case hd::PlanState::kDone: return "done";
    case hd::PlanState::kFailed: return "failed";
  }
  return "?";
}

const char* verdict_name(hd::Verdict v) {
  switch (v) {
    case hd::Verdict::kPending: return "pending";
    case hd::Verdict::kStable: return "stable";
    case hd::Verdict::kUnstable: return "unstable";
  }
  return "?";
}

void print_plan(const hd::PlanMessage& m) {
  std::size_t steps = 0, points = 0;
  for (const holdfast::Trajectory& t : m.plan.trajectories) {
    steps += t.steps.size();
    for (const holdfast::TrajectoryStep& s : t.steps) points += s.points.size();
  }
  std::printf("plan %s: scene %s, %zu configurations, %zu operations, %zu segments, %zu "
              "trajectories (%zu steps, %zu points, %.2f s), %d configuration changes, %d "
              "candidates%s\n",
              m.request_id.c_str(), m.plan.scene_name.c_str(), m.plan.configurations.size(),
              m.plan.operations.size(), m.plan.segments.size(), m.plan.trajectories.size(), steps,
              points, m.plan.statistics.trajectory_duration_s,
              m.plan.statistics.configuration_changes, m.plan.statistics.candidates,
              m.plan.complete ? "" : " (incomplete)");
  std::fflush(stdout);
}

}  // namespace

int main(int argc, char** argv) {
  Args a;
  try {
    a = parse(argc, argv);
  } catch (const std::exception& e) {
    std::cerr << "03_dds_client: " << e.what() << "\n";
    return 2;
  }
  hd::ParticipantSettings settings;
  settings.domain_id = a.domain;
  settings.loopback_only = a.loopback;
  hd::Participant participant(settings);
  const auto deadline = Clock::now() + std::chrono::duration_cast<Clock::duration>(
                                           std::chrono::duration<double>(a.timeout_s));
  hd::Reader<hd::PlanMessage> plans(participant);
  hd::PlanMessage plan;

  if (!a.plan_only.empty()) {  // a late or restarted client: the latched plan is waiting
    while (Clock::now() < deadline) {
      if (plans.take(plan, 100ms) == hd::TakeStatus::kSample && plan.request_id == a.plan_only) {
        print_plan(plan);
        return 0;
      }
    }
    std::cerr << "03_dds_client: no plan for '" << a.plan_only << "' (matched writers "
              << plans.status().matched << ")\n";
    return 3;
  }

  // Readers first: the state stream is volatile and must not start before we listen.
  hd::Reader<hd::PlanStatusMessage> statuses(participant);
  hd::Reader<hd::ExecutionStateMessage> states(participant);
  hd::Writer<hd::PlanRequestMessage> requests(participant);
  if (requests.wait_for_readers(1, 10s) != hd::WaitStatus::kOk) {
    std::cerr << "03_dds_client: no server (no PlanRequest reader matched in 10 s)\n";
    return 3;
  }
  // The server's state and status writers, so that no state sample and no status is missed: a
  // status writer matched only after the server's first statuses would hand this reader just
  // its latest (durability-service depth 1), not the progress before it.
  (void)states.wait_for_writers(1, 2s);
  (void)statuses.wait_for_writers(1, 2s);
  if (requests.write(a.request) != hd::WriteStatus::kOk) {
    std::cerr << "03_dds_client: sending the request timed out\n";
    return 3;
  }
  std::printf("request %s sent\n", a.request.request_id.c_str());

  hd::PlanStatusMessage status;
  hd::ExecutionStateMessage state;
  std::uint64_t n_states = 0;
  bool in_order = true, got_plan = false;
  int result = -1;
  auto last_state = Clock::now();
  while (Clock::now() < deadline) {
    bool any = false;
    while (statuses.take(status, 0ms) == hd::TakeStatus::kSample) {
      any = true;
      if (status.request_id != a.request.request_id) continue;
      std::printf("status %s %s %.2f %s\n", state_name(status.state), status.stage.c_str(),
                  status.progress, status.message.c_str());
      if (status.state == hd::PlanState::kDone) result = 0;
      if (status.state == hd::PlanState::kFailed) result = 1;
    }
    while (plans.take(plan, 0ms) == hd::TakeStatus::kSample) {
      any = true;
      if (plan.request_id != a.request.request_id) continue;
      print_plan(plan);
      got_plan = true;
    }
    while (states.take(state, 0ms) == hd::TakeStatus::kSample) {
      any = true;
      last_state = Clock::now();
      if (state.request_id != a.request.request_id) continue;
      in_order = in_order && state.sample_index == n_states;
      if (state.sample_index % static_cast<std::uint64_t>(a.every) == 0) {
        std::printf("state %llu t=%.3f s config %d op %d drift %.3g m %.3g rad %s\n",
                    static_cast<unsigned long long>(state.sample_index), state.sim_time_s,
                    state.configuration, state.operation, state.drift_translation_m,
                    state.drift_rotation_rad, verdict_name(state.verdict));
      }
      ++n_states;
    }
    std::fflush(stdout);
    // Done: wait for the plan (published before the final status) and let the stream drain.
    if ((result == 1 || (result == 0 && got_plan)) && Clock::now() - last_state > 300ms) break;
    if (!any) std::this_thread::sleep_for(5ms);
  }
  if (result < 0 || (result == 0 && !got_plan)) {
    std::cerr << "03_dds_client: timed out\n";
    return 3;
  }
  std::printf("states received: %llu%s\n", static_cast<unsigned long long>(n_states),
              in_order ? " (complete and in order)" : " (OUT OF ORDER)");
  return in_order ? result : 1;
}
