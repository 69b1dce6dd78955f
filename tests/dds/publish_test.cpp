// apps/holdfast/publish.cpp (`holdfast plan --publish`): the options it adds, the bounded waits
// and the acknowledgement report, against a reader in the same process. Runs inside netns.sh.

#include <gtest/gtest.h>

#include <cmath>
#include <sstream>

#include "holdfast/dds/participant.hpp"
#include "holdfast/dds/topics.hpp"
#include "holdfast/model/input_error.hpp"
#include "holdfast/publish.hpp"
#include "sample_messages.hpp"

namespace hd = holdfast::dds;
using holdfast::app::PublishOptions;
using namespace std::chrono_literals;

namespace {

TEST(DdsPublish, OptionsParse) {
  CLI::App app;
  PublishOptions options;
  holdfast::app::add_publish_options(app, options);
  app.parse("--publish --publish-wait 2.5 --publish-subscribers 3 --publish-id run-7 "
            "--dds-domain 7 --dds-loopback", false);
  EXPECT_TRUE(options.enabled);
  EXPECT_EQ(options.wait_s, 2.5);
  EXPECT_EQ(options.subscribers, 3u);
  EXPECT_EQ(options.request_id, "run-7");
  EXPECT_EQ(options.domain, 7u);
  EXPECT_TRUE(options.loopback);
  PublishOptions defaults;
  CLI::App plain;
  holdfast::app::add_publish_options(plain, defaults);
  plain.parse("", false);
  EXPECT_FALSE(defaults.enabled);
  EXPECT_EQ(defaults.subscribers, 1u);
}

TEST(DdsPublish, SubscriberGetsThePlanAndAcknowledges) {
  hd::ParticipantSettings settings;
  settings.domain_id = 41;
  settings.loopback_only = true;
  hd::Participant participant(settings);
  hd::Reader<hd::PlanMessage> reader(participant);

  const hd::PlanMessage sent = holdfast_test::make_plan(2);
  PublishOptions options;
  options.enabled = true;
  options.domain = 41;
  options.loopback = true;
  options.wait_s = 10.0;
  std::ostringstream out;
  EXPECT_EQ(holdfast::app::publish_plan(sent.plan, options, out), 0) << out.str();
  EXPECT_NE(out.str().find("published plan 'task3' on domain 41: 1 subscriber(s) matched, 1 of 1 acknowledged"),
            std::string::npos)
      << out.str();
  hd::PlanMessage got;
  ASSERT_EQ(reader.take(got, 2000ms), hd::TakeStatus::kSample);
  EXPECT_EQ(got.request_id, "task3");  // the scene name when no --publish-id
  hd::PlanMessage expected = sent;
  expected.request_id = "task3";
  EXPECT_EQ(holdfast_test::compare(got, expected), "");
}

TEST(DdsPublish, NoSubscriberIsAFailedWaitWithinTheBound) {
  PublishOptions options;
  options.domain = 42;
  options.loopback = true;
  options.wait_s = 0.3;
  options.request_id = "lonely";
  std::ostringstream out;
  const auto start = std::chrono::steady_clock::now();
  EXPECT_EQ(holdfast::app::publish_plan(holdfast_test::make_plan(0).plan, options, out), 1);
  EXPECT_LT(std::chrono::steady_clock::now() - start, 3s);
  EXPECT_NE(out.str().find("0 subscriber(s) matched"), std::string::npos) << out.str();
  EXPECT_NE(out.str().find("fewer than the 1 awaited"), std::string::npos) << out.str();
}

TEST(DdsPublish, BadOptionsNameTheFlag) {
  const holdfast::Plan plan = holdfast_test::make_plan(0).plan;
  std::ostringstream out;
  PublishOptions options;
  options.loopback = true;
  options.wait_s = std::nan("");
  try {
    (void)holdfast::app::publish_plan(plan, options, out);
    FAIL();
  } catch (const holdfast::InputError& e) {
    EXPECT_EQ(e.key(), "--publish-wait");
  }
  options.wait_s = 1.0;
  options.request_id = std::string(70, 'r');
  try {
    (void)holdfast::app::publish_plan(plan, options, out);
    FAIL();
  } catch (const holdfast::InputError& e) {
    EXPECT_EQ(e.key(), "--publish-id");
    EXPECT_NE(std::string(e.what()).find("has 70 characters"), std::string::npos);
  }
  options.request_id.clear();
  options.domain = 231;
  try {
    (void)holdfast::app::publish_plan(plan, options, out);
    FAIL();
  } catch (const holdfast::InputError& e) {
    EXPECT_EQ(e.key(), "--dds-domain");
  }
}

}  // namespace
