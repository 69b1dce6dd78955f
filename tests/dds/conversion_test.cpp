// dds/src/conversion.cpp, exercised end to end: every message goes message -> IDL struct ->
// CDR (Cyclone serializes even between endpoints of one process) -> IDL struct -> message, and
// must come back field for field. Runs inside tests/dds/netns.sh (loopback only).

#include <gtest/gtest.h>

#include "holdfast/dds/participant.hpp"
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
  ASSERT_EQ(sent.configurations.size(), 4u);
  ASSERT_EQ(sent.trajectories.size(), 3u);
  const hd::PlanMessage received = round_trip(participant, sent);
  EXPECT_EQ(holdfast_test::compare(received, sent), "");
  // Spot checks that the comparison is not vacuous.
  EXPECT_EQ(received.configurations[3].contacts[0].site, "support-3-0");
  EXPECT_EQ(received.trajectories[2].steps[4].points.size(), 5u + 3u * 2u + 4u);
  EXPECT_DOUBLE_EQ(received.operations[5].wrench_tool.force_N.z(), -15.0);
  EXPECT_NEAR(Eigen::AngleAxisd(received.configurations[3].T_world_object.linear()).angle(), 0.3,
              1e-12);
}

TEST(DdsConversion, ComparisonNamesTheFirstDifferingField) {
  hd::PlanMessage a = holdfast_test::make_plan(1);
  hd::PlanMessage b = a;
  b.trajectories[0].steps[2].points[3].left_rad[4] += 1e-9;
  EXPECT_NE(holdfast_test::compare(a, b).find("trajectories[0].steps[2].points[3].left_rad[4]"),
            std::string::npos);
}

TEST(DdsConversion, ExecutionStateRoundTripsEveryField) {
  hd::Participant participant = loopback_participant();
  const hd::ExecutionStateMessage sent = holdfast_test::make_state(12347, "request-7");
  const hd::ExecutionStateMessage received = round_trip(participant, sent);
  EXPECT_EQ(holdfast_test::compare(received, sent), "");
  EXPECT_EQ(received.verdict, hd::Verdict::kUnstable);  // 12347 % 3 == 2
  EXPECT_EQ(received.sample_index, 12347u);
}

TEST(DdsConversion, RequestAndStatusRoundTrip) {
  hd::Participant participant = loopback_participant();
  hd::PlanRequestMessage request;
  request.request_id = "client-1/42";
  request.scene_yaml = "object:\n  name: board\n";
  request.settings.strategy = hd::Strategy::kNaive;
  request.settings.resolution = 0.02;
  request.settings.seed = 7;
  request.settings.verify = true;
  request.settings.state_rate_hz = 50.0;
  const hd::PlanRequestMessage got = round_trip(participant, request);
  EXPECT_EQ(got.request_id, request.request_id);
  EXPECT_EQ(got.scene_name, "");
  EXPECT_EQ(got.scene_yaml, request.scene_yaml);
  EXPECT_EQ(got.settings.strategy, hd::Strategy::kNaive);
  EXPECT_EQ(got.settings.resolution, 0.02);
  EXPECT_EQ(got.settings.seed, 7u);
  EXPECT_TRUE(got.settings.verify);
  EXPECT_EQ(got.settings.state_rate_hz, 50.0);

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
