// dds/src/topics.cpp: QoS behaviour that callers rely on (latched plans per request id,
// complete keep-all streams, bounded waits). Runs inside tests/dds/netns.sh (loopback only).

#include <gtest/gtest.h>

#include <set>

#include "holdfast/dds/participant.hpp"
#include "holdfast/dds/topics.hpp"
#include "sample_messages.hpp"

namespace hd = holdfast::dds;
using namespace std::chrono_literals;

namespace {

hd::Participant loopback_participant(std::uint32_t domain) {
  hd::ParticipantSettings settings;
  settings.domain_id = domain;
  settings.loopback_only = true;
  return hd::Participant(settings);
}

TEST(DdsTopics, DefaultQosMatchesTheDocumentedTable) {
  const hd::TopicQos plan = hd::plan_qos();
  EXPECT_TRUE(plan.reliable);
  EXPECT_TRUE(plan.transient_local);
  EXPECT_EQ(plan.history, hd::History::kKeepLast);
  EXPECT_EQ(plan.depth, 1);
  EXPECT_EQ(plan.durability_service_depth, 1);
  const hd::TopicQos state = hd::execution_state_qos();
  EXPECT_TRUE(state.reliable);
  EXPECT_FALSE(state.transient_local);
  EXPECT_EQ(state.history, hd::History::kKeepAll);
  const hd::TopicQos lossy = hd::execution_state_qos(false, 8);
  EXPECT_EQ(lossy.history, hd::History::kKeepLast);
  EXPECT_EQ(lossy.depth, 8);
  EXPECT_FALSE(hd::plan_request_qos().transient_local);
  EXPECT_TRUE(hd::plan_status_qos().transient_local);
}

TEST(DdsTopics, LateJoinerGetsTheCurrentPlanOfEveryRequest) {
  hd::Participant participant = loopback_participant(21);
  hd::Writer<hd::PlanMessage> writer(participant);
  hd::PlanMessage stale = holdfast_test::make_plan(0);
  stale.plan.scene_name = "superseded";
  ASSERT_EQ(writer.write(stale), hd::WriteStatus::kOk);
  for (int p = 0; p < 3; ++p) ASSERT_EQ(writer.write(holdfast_test::make_plan(p)), hd::WriteStatus::kOk);

  hd::Reader<hd::PlanMessage> late(participant);  // joins after all four writes
  std::set<std::string> ids;
  hd::PlanMessage plan;
  while (late.take(plan, 2000ms) == hd::TakeStatus::kSample) {
    EXPECT_TRUE(ids.insert(plan.request_id).second) << "duplicate " << plan.request_id;
    const int p = std::stoi(plan.request_id.substr(5));
    EXPECT_EQ(holdfast_test::compare(plan, holdfast_test::make_plan(p)), "");
    if (ids.size() == 3) break;
  }
  EXPECT_EQ(ids, (std::set<std::string>{"plan-0", "plan-1", "plan-2"}));
  EXPECT_EQ(late.take(plan, 200ms), hd::TakeStatus::kTimeout);  // not the superseded plan-0
}

TEST(DdsTopics, KeepAllStateStreamIsCompleteAndInOrder) {
  hd::Participant participant = loopback_participant(22);
  hd::Writer<hd::ExecutionStateMessage> writer(participant);
  hd::Reader<hd::ExecutionStateMessage> reader(participant);
  ASSERT_EQ(writer.wait_for_readers(1, 5000ms), hd::WaitStatus::kOk);
  constexpr std::uint64_t kCount = 2000;
  for (std::uint64_t i = 0; i < kCount; ++i)
    ASSERT_EQ(writer.write(holdfast_test::make_state(i, "s")), hd::WriteStatus::kOk);
  hd::ExecutionStateMessage state;
  for (std::uint64_t i = 0; i < kCount; ++i) {
    ASSERT_EQ(reader.take(state, 5000ms), hd::TakeStatus::kSample) << i;
    ASSERT_EQ(state.sample_index, i);
  }
  EXPECT_EQ(holdfast_test::compare(state, holdfast_test::make_state(kCount - 1, "s")), "");
  EXPECT_EQ(writer.wait_for_acks(5000ms), hd::WaitStatus::kOk);
}

TEST(DdsTopics, WaitsAreBoundedAndStatusCountsMatches) {
  hd::Participant participant = loopback_participant(23);
  hd::Writer<hd::PlanRequestMessage> writer(participant);
  EXPECT_EQ(writer.status().matched, 0u);
  const auto start = std::chrono::steady_clock::now();
  EXPECT_EQ(writer.wait_for_readers(1, 100ms), hd::WaitStatus::kTimeout);
  EXPECT_LT(std::chrono::steady_clock::now() - start, 2s);
  hd::Reader<hd::PlanRequestMessage> reader(participant);
  hd::PlanRequestMessage request;
  EXPECT_EQ(reader.take(request, 50ms), hd::TakeStatus::kTimeout);
  EXPECT_EQ(writer.wait_for_readers(1, 5000ms), hd::WaitStatus::kOk);
  EXPECT_EQ(reader.wait_for_writers(1, 5000ms), hd::WaitStatus::kOk);
  EXPECT_EQ(writer.status().matched, 1u);
  EXPECT_EQ(reader.status().matched, 1u);
  EXPECT_EQ(reader.status().incompatible_qos, 0u);
}

TEST(DdsTopics, IncompatibleQosIsReportedNotMatched) {
  hd::Participant participant = loopback_participant(24);
  hd::TopicQos volatile_plan = hd::plan_qos();
  volatile_plan.transient_local = false;
  hd::Writer<hd::PlanMessage> writer(participant, volatile_plan);
  hd::Reader<hd::PlanMessage> reader(participant);  // asks for transient-local
  EXPECT_EQ(reader.wait_for_writers(1, 300ms), hd::WaitStatus::kTimeout);
  EXPECT_GE(reader.status().incompatible_qos, 1u);
}

TEST(DdsTopics, KeepLastDepthMustBePositive) {
  hd::Participant participant = loopback_participant(25);
  hd::TopicQos bad = hd::execution_state_qos(false, 0);
  EXPECT_THROW(hd::Writer<hd::ExecutionStateMessage>(participant, bad), std::invalid_argument);
}

}  // namespace
