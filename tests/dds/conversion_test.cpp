// dds/src/conversion.cpp, exercised end to end: every message goes message -> IDL struct ->
// CDR (Cyclone serializes even between endpoints of one process) -> IDL struct -> message, and
// must come back field for field. Runs inside tests/dds/netns.sh (loopback only).

#include <gtest/gtest.h>

#include "holdfast/dds/participant.hpp"
#include "holdfast/execute/plan_verify.hpp"
#include "holdfast/dds/topics.hpp"
#include "holdfast/model/input_error.hpp"
#include "sample_messages.hpp"

namespace hd = holdfast::dds;
using namespace std::chrono_literals;

namespace {

hd::Participant loopback_participant() {
  hd::ParticipantSettings settings;
  settings.domain_id = 11;
  settings.loopback_only = true;
  return hd::Participant(settings);
}

template <class Message>
Message round_trip(hd::Participant& participant, const Message& sent) {
  hd::Writer<Message> writer(participant);
  hd::Reader<Message> reader(participant);
  EXPECT_EQ(writer.wait_for_readers(1, 5000ms), hd::WaitStatus::kOk);
  EXPECT_EQ(writer.write(sent), hd::WriteStatus::kOk);
  Message received;
  EXPECT_EQ(reader.take(received, 5000ms), hd::TakeStatus::kSample);
  return received;
}

TEST(DdsConversion, PlanRoundTripsEveryField) {
  hd::Participant participant = loopback_participant();
  const hd::PlanMessage sent = holdfast_test::make_plan(2);
  ASSERT_EQ(sent.plan.configurations.size(), 4u);
  ASSERT_EQ(sent.plan.trajectories.size(), 3u);
  const hd::PlanMessage received = round_trip(participant, sent);
  EXPECT_EQ(holdfast_test::compare(received, sent), "");
  // Spot checks that the comparison is not vacuous.
  const holdfast::Plan& plan = received.plan;
  EXPECT_EQ(received.request_id, "plan-2");
  EXPECT_EQ(plan.configurations[0].candidate, -1);
  EXPECT_EQ(plan.configurations[3].q.profile.environment[0].material, "wood/foam_board-0");
  EXPECT_EQ(plan.configurations[2].q.profile.robot.size(), 2u);
  EXPECT_EQ(plan.configurations[2].q.profile.robot[1].arm, holdfast::Arm::right);
  EXPECT_EQ(plan.configurations[2].q.profile.robot[1].kind, holdfast::RobotContactKind::press);
  EXPECT_FALSE(plan.configurations[2].q.profile.robot[1].points_object[1].max_normal_force_N);
  EXPECT_EQ(*plan.configurations[2].q.profile.robot[1].points_object[2].max_normal_force_N, 22.0);
  EXPECT_EQ(plan.trajectories[2].steps[4].points.size(), 5u + 3u * 2u + 4u);
  EXPECT_EQ(plan.trajectories[2].steps[4].kind, holdfast::StepKind::transfer);
  EXPECT_EQ(plan.trajectories[2].steps[4].holding.size(), 1u);
  EXPECT_DOUBLE_EQ(plan.operations[5].wrench_tool.force_N.z(), -15.0);
  EXPECT_EQ(plan.operations[3].kind, holdfast::OperationKind::custom);
  EXPECT_EQ(plan.operations[3].label, "op-3 (cut 3)");
  EXPECT_NEAR(Eigen::AngleAxisd(plan.configurations[3].q.T_world_object.linear()).angle(), 0.3,
              1e-12);
  EXPECT_EQ(plan.segments[2].margins.size(),
            static_cast<std::size_t>(plan.segments[2].last_operation - plan.segments[2].first_operation + 1));
  EXPECT_EQ(plan.statistics.baseline_changes, 6);
  EXPECT_EQ(plan.statistics.stage_times[3].stage, "motion");
  EXPECT_TRUE(plan.complete);
  EXPECT_EQ(plan.settings.target_count, 200u);

  const hd::PlanMessage odd = round_trip(participant, holdfast_test::make_plan(1));
  EXPECT_FALSE(odd.plan.complete);
  EXPECT_EQ(odd.plan.incomplete_reason, "motion budget of 1 s ran out");
  EXPECT_EQ(odd.plan.settings.strategy, "naive");
}

TEST(DdsConversion, ComparisonNamesTheFirstDifferingField) {
  hd::PlanMessage a = holdfast_test::make_plan(1);
  hd::PlanMessage b = a;
  b.plan.trajectories[0].steps[2].points[3].q_left[4] += 1e-9;
  EXPECT_NE(holdfast_test::compare(a, b).find("trajectories[0].steps[2].points[3].left_rad[4]"),
            std::string::npos)
      << holdfast_test::compare(a, b);
  b = a;
  b.plan.configurations[1].q.profile.robot[0].points_object[1].max_normal_force_N = 3.0;
  EXPECT_NE(holdfast_test::compare(a, b).find("configurations[1].robot[0].points[1].max_normal_force_given"),
            std::string::npos)
      << holdfast_test::compare(a, b);
}

TEST(DdsConversion, ExecutionStateRoundTripsEveryField) {
  hd::Participant participant = loopback_participant();
  const hd::ExecutionStateMessage sent = holdfast_test::make_state(12347, "request-7");
  const hd::ExecutionStateMessage received = round_trip(participant, sent);
  EXPECT_EQ(holdfast_test::compare(received, sent), "");
  EXPECT_EQ(received.verdict, hd::Verdict::kUnstable);  // 12347 % 3 == 2
  EXPECT_EQ(received.sample_index, 12347u);
}

TEST(DdsConversion, ExecutionSampleConvertsBothWays) {
  holdfast::ExecutionSample sample;
  sample.sim_time_s = 1.25;
  for (int j = 0; j < 7; ++j) {
    sample.q_left[j] = 0.1 * j;
    sample.qd_left[j] = -0.2 * j;
    sample.q_right[j] = 0.3 + j;
    sample.qd_right[j] = 0.05 * j;
  }
  sample.gripper_left_m = 0.031;
  sample.gripper_right_m = 0.0;
  sample.T_world_object = holdfast_test::pose_about_z({0.7, -0.1, 0.05}, 0.4);
  sample.linear_velocity_world_mps = {1e-3, 2e-3, -3e-3};
  sample.angular_velocity_world_radps = {0.01, 0.0, -0.02};
  sample.configuration = 3;
  sample.operation = 11;
  sample.drift_m = 4e-4;
  sample.drift_rad = 2e-3;
  sample.verdict = holdfast::ExecutionVerdict::unstable;

  hd::ExecutionStateMessage message;
  message.request_id = "r";
  message.sample_index = 99;
  hd::to_message(sample, message);
  EXPECT_EQ(message.request_id, "r");  // left to the caller
  EXPECT_EQ(message.sample_index, 99u);
  EXPECT_EQ(message.left_velocity_radps[6], -0.2 * 6);
  EXPECT_EQ(message.right_position_rad[2], 0.3 + 2);
  EXPECT_EQ(message.twist_world_object.angular_radps.z(), -0.02);
  EXPECT_EQ(message.verdict, hd::Verdict::kUnstable);

  hd::Participant participant = loopback_participant();
  const hd::ExecutionStateMessage received = round_trip(participant, message);
  holdfast::ExecutionSample back;
  hd::to_sample(received, back);
  EXPECT_EQ(back.sim_time_s, 1.25);
  EXPECT_EQ(back.q_left, sample.q_left);
  EXPECT_EQ(back.qd_left, sample.qd_left);
  EXPECT_EQ(back.q_right, sample.q_right);
  EXPECT_EQ(back.qd_right, sample.qd_right);
  EXPECT_EQ(back.gripper_left_m, 0.031);
  EXPECT_TRUE(back.T_world_object.isApprox(sample.T_world_object, 1e-14));
  EXPECT_EQ(back.linear_velocity_world_mps, sample.linear_velocity_world_mps);
  EXPECT_EQ(back.angular_velocity_world_radps, sample.angular_velocity_world_radps);
  EXPECT_EQ(back.configuration, 3);
  EXPECT_EQ(back.operation, 11);
  EXPECT_EQ(back.drift_m, 4e-4);
  EXPECT_EQ(back.drift_rad, 2e-3);
  EXPECT_EQ(back.verdict, holdfast::ExecutionVerdict::unstable);
}

TEST(DdsConversion, RequestAndStatusRoundTrip) {
  hd::Participant participant = loopback_participant();
  hd::PlanRequestMessage request;
  request.request_id = "client-1/42";
  request.scene_yaml = "object:\n  name: board\n";
  request.settings.strategy = hd::Strategy::kNaive;
  request.settings.resolution = "coarse";
  request.settings.target_count = 100;
  request.settings.seed = 7;
  request.settings.verify = true;
  request.settings.state_rate_hz = 50.0;
  request.settings.force_scale = 1.5;
  request.settings.required_margin = 1.2;
  request.settings.carry_margin = 1.3;
  request.settings.max_removed_links = 0;  // 0 is a value (give up at the first failure)
  request.settings.time_budget_s = 12.5;
  const hd::PlanRequestMessage got = round_trip(participant, request);
  EXPECT_EQ(got.request_id, request.request_id);
  EXPECT_EQ(got.scene_name, "");
  EXPECT_EQ(got.scene_yaml, request.scene_yaml);
  EXPECT_EQ(got.settings.strategy, hd::Strategy::kNaive);
  EXPECT_EQ(got.settings.resolution, "coarse");
  EXPECT_EQ(got.settings.target_count, 100u);
  EXPECT_EQ(got.settings.seed, std::optional<std::uint64_t>(7));
  EXPECT_TRUE(got.settings.verify);
  EXPECT_EQ(got.settings.state_rate_hz, 50.0);
  EXPECT_EQ(got.settings.force_scale, 1.5);
  EXPECT_EQ(got.settings.required_margin, std::optional<double>(1.2));
  EXPECT_EQ(got.settings.carry_margin, std::optional<double>(1.3));
  EXPECT_EQ(got.settings.max_removed_links, std::optional<std::uint32_t>(0));
  EXPECT_EQ(got.settings.time_budget_s, std::optional<double>(12.5));
  request.settings.seed.reset();
  request.settings.required_margin.reset();
  request.settings.carry_margin.reset();
  request.settings.max_removed_links.reset();
  request.settings.time_budget_s.reset();
  const hd::PlanRequestMessage defaults = round_trip(participant, request);
  EXPECT_FALSE(defaults.settings.seed.has_value());
  EXPECT_FALSE(defaults.settings.required_margin.has_value());
  EXPECT_FALSE(defaults.settings.carry_margin.has_value());
  EXPECT_FALSE(defaults.settings.max_removed_links.has_value());
  EXPECT_FALSE(defaults.settings.time_budget_s.has_value());

  hd::PlanStatusMessage status;
  status.request_id = "client-1/42";
  status.stage = "graph";
  status.progress = 0.75;
  status.state = hd::PlanState::kFailed;
  status.message = "scene.yaml:3: object.mass_kg: -1 must be positive";
  const hd::PlanStatusMessage st = round_trip(participant, status);
  EXPECT_EQ(st.request_id, status.request_id);
  EXPECT_EQ(st.stage, "graph");
  EXPECT_EQ(st.progress, 0.75);
  EXPECT_EQ(st.state, hd::PlanState::kFailed);
  EXPECT_EQ(st.message, status.message);
}

TEST(DdsConversion, OverlongRequestIdIsBadInputNamingTheKey) {
  hd::Participant participant = loopback_participant();
  hd::Writer<hd::PlanStatusMessage> writer(participant);
  hd::PlanStatusMessage status;
  status.request_id = std::string(65, 'x');
  try {
    (void)writer.write(status);
    FAIL() << "expected InputError";
  } catch (const holdfast::InputError& e) {
    EXPECT_EQ(e.key(), "request_id");
    EXPECT_NE(std::string(e.what()).find("has 65 characters, at most 64"), std::string::npos)
        << e.what();
  }
  status.request_id = std::string(64, 'x');  // the longest allowed
  EXPECT_EQ(writer.write(status), hd::WriteStatus::kOk);
}

}  // namespace
