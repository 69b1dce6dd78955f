// holdfast_bench_dds: ExecutionState stream throughput and latency between two processes over
// loopback (holdfast::dds, the shipped loopback-only configuration, default ExecutionState QoS:
// reliable, keep-all). Not a Google Benchmark: the measurement needs two processes. Run it in a
// private network namespace:   tests/dds/netns.sh build-*/bench/holdfast_bench_dds [N] [RATE_HZ]
//
// The process forks before any DDS entity exists; the child subscribes, the parent publishes.
//  1. throughput: N samples (default 100,000) written back to back; the writer's rate counts
//     from the first write until every sample is acknowledged, the reader's from the first to
//     the last sample received (complete and in order is checked).
//  2. latency: 5,000 samples paced at RATE_HZ (default 1,000); each carries its send time
//     (CLOCK_MONOTONIC, shared by both processes) in sim_time_s; the reader reports one-way
//     latency percentiles.
//  3. plan: one large Plan (20 configurations, 19 trajectories of 5 steps x 200 points, 60
//     operations), written once and taken by the reader (reliable, transient-local); the
//     reader reports the time from write to a complete decoded plan.

#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <string>
#include <thread>
#include <vector>

#include "holdfast/dds/participant.hpp"
#include "holdfast/dds/topics.hpp"

namespace hd = holdfast::dds;
using Clock = std::chrono::steady_clock;
using namespace std::chrono_literals;

namespace {

constexpr std::uint32_t kDomain = 42;
constexpr long kLatencySamples = 5000;

double now_s() { return std::chrono::duration<double>(Clock::now().time_since_epoch()).count(); }

hd::Participant loopback() {
  hd::ParticipantSettings settings;
  settings.domain_id = kDomain;
  settings.loopback_only = true;
  return hd::Participant(settings);
}

constexpr int kPlanPoints = 200;

// A holdfast::Plan of the size of a long task; statistics.total_s carries the send time.
hd::PlanMessage big_plan() {
  hd::PlanMessage message;
  message.request_id = "bench-plan";
  holdfast::Plan& plan = message.plan;
  plan.scene_name = "bench";
  for (int c = 0; c < 20; ++c) {
    holdfast::PlannedConfiguration config;
    config.q.q_left.fill(0.1 * c);
    config.q.q_right.fill(-0.1 * c);
    for (int k = 0; k < 2; ++k) {
      holdfast::EnvironmentContact contact;
      contact.material = "wood/foam";
      contact.region_face_m.assign(4, Eigen::Vector2d(0.1, 0.2));
      config.q.profile.environment.push_back(contact);
    }
    holdfast::RobotContact grasp;
    grasp.points_object.resize(4);
    config.q.profile.robot.push_back(grasp);
    plan.configurations.push_back(config);
    holdfast::PlanSegment segment;
    segment.configuration = c;
    segment.first_operation = 3 * c;
    segment.last_operation = 3 * c + 2;
    segment.margins = {1.5, 1.25, 2.0};
    plan.segments.push_back(segment);
  }
  for (int t = 0; t < 19; ++t) {
    holdfast::Trajectory trajectory;
    trajectory.from = t;
    trajectory.to = t + 1;
    for (int st = 0; st < 5; ++st) {
      holdfast::TrajectoryStep step;
      step.kind = static_cast<holdfast::StepKind>(st);
      step.points.resize(kPlanPoints);
      for (int k = 0; k < kPlanPoints; ++k) step.points[k].t_s = 0.01 * k;
      trajectory.steps.push_back(step);
    }
    plan.trajectories.push_back(trajectory);
  }
  plan.operations.resize(60);
  return message;
}

int subscriber(long n) {
  hd::Participant participant = loopback();
  hd::Reader<hd::ExecutionStateMessage> reader(participant);
  hd::Reader<hd::PlanMessage> plans(participant);
  hd::ExecutionStateMessage s;
  long throughput_got = 0;
  bool in_order = true;
  double first = 0.0, last = 0.0;
  std::vector<double> latency_us;
  latency_us.reserve(kLatencySamples);
  while (throughput_got < n || static_cast<long>(latency_us.size()) < kLatencySamples) {
    if (reader.take(s, 30s) != hd::TakeStatus::kSample) {
      std::printf("subscriber: timeout (%ld/%ld throughput, %zu/%ld latency samples)\n",
                  throughput_got, n, latency_us.size(), kLatencySamples);
      return 1;
    }
    const double t = now_s();
    if (s.request_id == "throughput") {
      if (throughput_got == 0) first = t;
      last = t;
      in_order = in_order && s.sample_index == static_cast<std::uint64_t>(throughput_got);
      ++throughput_got;
    } else {
      latency_us.push_back((t - s.sim_time_s) * 1e6);
    }
  }
  std::printf("reader    : %ld samples in %.3f s = %.0f samples/s (%s)\n", n, last - first,
              (n - 1) / (last - first), in_order ? "complete, in order" : "OUT OF ORDER");
  std::sort(latency_us.begin(), latency_us.end());
  const auto pct = [&](double p) {
    return latency_us[static_cast<std::size_t>(p * static_cast<double>(latency_us.size() - 1))];
  };
  std::printf("latency   : %ld samples one-way: min %.1f us, median %.1f us, p90 %.1f us, "
              "p99 %.1f us, max %.1f us\n",
              kLatencySamples, latency_us.front(), pct(0.5), pct(0.9), pct(0.99), latency_us.back());
  hd::PlanMessage plan;
  if (plans.take(plan, 30s) != hd::TakeStatus::kSample) {
    std::printf("subscriber: no plan\n");
    return 1;
  }
  const double plan_latency_s = now_s() - plan.plan.statistics.total_s;
  std::size_t points = 0;
  for (const auto& t : plan.plan.trajectories)
    for (const auto& st : t.steps) points += st.points.size();
  std::printf("plan      : %zu configurations, %zu trajectory points (about %.1f MB of CDR) "
              "written to decoded in %.1f ms\n",
              plan.plan.configurations.size(), points, points * 192.0 / 1e6, plan_latency_s * 1e3);
  return in_order ? 0 : 1;
}

int publisher(long n, double rate_hz) {
  hd::Participant participant = loopback();
  hd::Writer<hd::ExecutionStateMessage> writer(participant);
  if (writer.wait_for_readers(1, 20s) != hd::WaitStatus::kOk) {
    std::printf("publisher: no reader\n");
    return 1;
  }
  std::this_thread::sleep_for(200ms);  // let discovery settle (both directions)
  hd::ExecutionStateMessage s;
  s.request_id = "throughput";
  const double start = now_s();
  for (long i = 0; i < n; ++i) {
    s.sample_index = static_cast<std::uint64_t>(i);
    s.sim_time_s = 0.001 * static_cast<double>(i);
    if (writer.write(s) != hd::WriteStatus::kOk) {
      std::printf("publisher: write blocked\n");
      return 1;
    }
  }
  const double written = now_s();
  if (writer.wait_for_acks(60s) != hd::WaitStatus::kOk) return 1;
  const double acked = now_s();
  std::printf("writer    : %ld samples written in %.3f s, all acknowledged after %.3f s = %.0f "
              "samples/s (%.1f MB/s of samples)\n",
              n, written - start, acked - start, n / (acked - start),
              n * 408.0 / (acked - start) / 1e6);

  s.request_id = "latency";
  const auto period = std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(1.0 / rate_hz));
  auto next = Clock::now();
  for (long i = 0; i < kLatencySamples; ++i) {
    std::this_thread::sleep_until(next);
    next += period;
    s.sample_index = static_cast<std::uint64_t>(i);
    s.sim_time_s = now_s();
    if (writer.write(s) != hd::WriteStatus::kOk) return 1;
  }
  if (writer.wait_for_acks(30s) != hd::WaitStatus::kOk) return 1;

  hd::Writer<hd::PlanMessage> plans(participant);
  if (plans.wait_for_readers(1, 20s) != hd::WaitStatus::kOk) return 1;
  hd::PlanMessage plan = big_plan();
  plan.plan.statistics.total_s = now_s();
  if (plans.write(plan) != hd::WriteStatus::kOk) return 1;
  return plans.wait_for_acks(30s) == hd::WaitStatus::kOk ? 0 : 1;
}

}  // namespace

int main(int argc, char** argv) {
  const long n = argc > 1 ? std::stol(argv[1]) : 100000;
  const double rate_hz = argc > 2 ? std::stod(argv[2]) : 1000.0;
  std::printf("holdfast_bench_dds: ExecutionState (%zu-byte message, 408 bytes of CDR with its header), "
              "reliable keep-all, loopback, 2 processes\n", sizeof(hd::ExecutionStateMessage));
  std::fflush(stdout);
  const pid_t child = fork();
  if (child < 0) return 3;
  if (child == 0) return subscriber(n);
  const int pub = publisher(n, rate_hz);
  int status = 0;
  waitpid(child, &status, 0);
  const int sub = WIFEXITED(status) ? WEXITSTATUS(status) : 1;
  return pub != 0 || sub != 0 ? 1 : 0;
}
