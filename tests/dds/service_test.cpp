// dds/src/service.cpp: request validation (every malformed request names its key and value)
// and the serve loop with a hand-built planner, in one process. Runs inside netns.sh.

#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <fstream>
#include <sstream>
#include <thread>

#include "holdfast/dds/participant.hpp"
#include "holdfast/dds/service.hpp"
#include "holdfast/dds/topics.hpp"
#include "holdfast/execute/plan_verify.hpp"
#include "holdfast/model/input_error.hpp"
#include "holdfast/plan/planner.hpp"
#include "sample_messages.hpp"

namespace hd = holdfast::dds;
using namespace std::chrono_literals;

namespace {

hd::SceneLookup source_scenes() {
  const std::filesystem::path dir = std::filesystem::path(HOLDFAST_SOURCE_DIR) / "examples" / "scenes";
  return {{"/nonexistent/holdfast-scenes", dir}, dir};
}

hd::PlanRequestMessage good_request(const std::string& id) {
  hd::PlanRequestMessage r;
  r.request_id = id;
  r.scene_name = "stool";
  r.settings.resolution = "coarse";
  r.settings.target_count = 100;
  r.settings.seed = 3;
  return r;
}

// The InputError's key and what(), or {"", ""} when resolve_request accepted the request.
std::pair<std::string, std::string> error_of(const hd::PlanRequestMessage& r) {
  try {
    (void)hd::resolve_request(r, source_scenes());
  } catch (const holdfast::InputError& e) {
    return {e.key(), e.what()};
  }
  return {"", ""};
}

TEST(DdsService, ResolvesAShippedSceneAndTheSettings) {
  hd::PlanRequestMessage r = good_request("ok-1");
  r.settings.strategy = hd::Strategy::kNaive;
  r.settings.verify = true;
  r.settings.state_rate_hz = 50.0;
  r.settings.force_scale = 2.0;
  r.settings.required_margin = 1.2;
  r.settings.carry_margin = 1.3;
  r.settings.max_removed_links = 7;
  r.settings.time_budget_s = 30.0;
  const hd::ResolvedRequest resolved = hd::resolve_request(r, source_scenes());
  EXPECT_EQ(resolved.scene_label, "stool");
  EXPECT_EQ(resolved.scene.source_file.filename(), "stool.yaml");
  EXPECT_EQ(resolved.planner.strategy, holdfast::FindStableMethod::naive);
  ASSERT_TRUE(resolved.planner.resolution.has_value());
  EXPECT_EQ(*resolved.planner.resolution, holdfast::SamplerResolution::coarse);
  EXPECT_EQ(resolved.planner.target_count, 100u);
  EXPECT_EQ(resolved.planner.seed, std::optional<std::uint64_t>(3));
  EXPECT_TRUE(resolved.verify);
  EXPECT_EQ(resolved.state_rate_hz, 50.0);
  EXPECT_EQ(resolved.force_scale, 2.0);
  EXPECT_EQ(resolved.planner.required_margin, std::optional<double>(1.2));
  EXPECT_EQ(resolved.planner.carry_margin, std::optional<double>(1.3));
  EXPECT_EQ(resolved.planner.max_removed_links, 7);
  EXPECT_EQ(resolved.planner.budgets.total_s, 30.0);
  EXPECT_FALSE(resolved.scene.task.operations.empty());

  // Not given: the scene's margins.
  const hd::ResolvedRequest plain = hd::resolve_request(good_request("ok-2"), source_scenes());
  EXPECT_FALSE(plain.planner.required_margin.has_value());
  EXPECT_EQ(plain.planner.max_removed_links, holdfast::PlannerOptions{}.max_removed_links);
  EXPECT_EQ(plain.planner.budgets.total_s, holdfast::PlanBudgets{}.total_s);
  EXPECT_FALSE(plain.planner.carry_margin.has_value());
}

// A request's budget reaches the planner: 1 ns runs out before sampling ends (plan_task checks
// the budget before and after the sampler), and the planner says so.
TEST(DdsService, ARequestsTimeBudgetBoundsThePlanner) {
  hd::PlanRequestMessage r = good_request("budget");
  r.settings.time_budget_s = 1e-9;
  const hd::ResolvedRequest resolved = hd::resolve_request(r, source_scenes());
  const holdfast::PlanResult result = holdfast::plan_task(resolved.scene, resolved.planner);
  EXPECT_EQ(result.status, holdfast::PlanStatus::budget_exhausted) << result.message;
  EXPECT_FALSE(result.plan.complete);
}

TEST(DdsService, ResolvesInlineYamlAgainstTheBaseFolder) {
  std::ifstream file(std::filesystem::path(HOLDFAST_SOURCE_DIR) / "examples/scenes/rectangle_cut.yaml");
  std::stringstream text;
  text << file.rdbuf();
  hd::PlanRequestMessage r = good_request("inline-1");
  r.scene_name.clear();
  r.scene_yaml = text.str();
  const hd::ResolvedRequest resolved = hd::resolve_request(r, source_scenes());
  EXPECT_EQ(resolved.scene_label, "inline");
  EXPECT_EQ(resolved.scene.task.operations.size(), 20u);  // 20 cuts around the rectangle
}

TEST(DdsService, MalformedRequestsNameTheKeyAndValue) {
  hd::PlanRequestMessage r = good_request("");
  EXPECT_EQ(error_of(r).first, "request_id");

  r = good_request(std::string(65, 'i'));
  EXPECT_EQ(error_of(r).first, "request_id");
  EXPECT_NE(error_of(r).second.find("has 65 characters"), std::string::npos);

  r = good_request("a");
  r.scene_name = "no_such_scene";
  EXPECT_EQ(error_of(r).first, "scene_name");
  EXPECT_NE(error_of(r).second.find("'no_such_scene' is not a known scene"), std::string::npos)
      << error_of(r).second;
  EXPECT_NE(error_of(r).second.find("/nonexistent/holdfast-scenes"), std::string::npos);

  r.scene_name = "../scenes/stool";
  EXPECT_EQ(error_of(r).first, "scene_name");
  EXPECT_NE(error_of(r).second.find("no paths"), std::string::npos);

  r = good_request("a");
  r.scene_yaml = "object: {}";
  EXPECT_EQ(error_of(r).first, "scene_yaml");  // both given
  r.scene_name.clear();
  r.scene_yaml.clear();
  EXPECT_EQ(error_of(r).first, "scene_name");  // neither

  r = good_request("a");
  r.scene_name.clear();
  r.scene_yaml = "object: [unclosed";
  const auto yaml = error_of(r);
  EXPECT_NE(yaml.second.find("a.scene_yaml"), std::string::npos) << yaml.second;

  r = good_request("a");
  r.settings.resolution = "ultra";
  EXPECT_EQ(error_of(r).first, "settings.resolution");
  EXPECT_NE(error_of(r).second.find("'ultra' is not one of coarse, medium, fine"), std::string::npos);

  r = good_request("a");
  r.settings.strategy = static_cast<hd::Strategy>(7);
  EXPECT_EQ(error_of(r).first, "settings.strategy");
  EXPECT_NE(error_of(r).second.find("7 is not a strategy"), std::string::npos);

  r = good_request("a");
  r.settings.target_count = 2000000;
  EXPECT_EQ(error_of(r).first, "settings.target_count");

  r = good_request("a");
  r.settings.force_scale = -1.0;
  EXPECT_EQ(error_of(r).first, "settings.force_scale");
  EXPECT_NE(error_of(r).second.find("-1 must be"), std::string::npos);

  for (const double bad : {0.5, 0.0, -2.0, std::nan(""), HUGE_VAL}) {
    r = good_request("a");
    r.settings.required_margin = bad;
    EXPECT_EQ(error_of(r).first, "settings.required_margin") << bad;
    EXPECT_NE(error_of(r).second.find("must be a finite number >= 1"), std::string::npos) << bad;
    r = good_request("a");
    r.settings.carry_margin = bad;
    EXPECT_EQ(error_of(r).first, "settings.carry_margin") << bad;
    r = good_request("a");
    r.settings.time_budget_s = bad - 0.5;  // all <= 0 or not finite
    EXPECT_EQ(error_of(r).first, "settings.time_budget_s") << bad;
    EXPECT_NE(error_of(r).second.find("must be a finite number > 0 (s)"), std::string::npos) << bad;
  }
  r = good_request("a");
  r.settings.max_removed_links = 1000001;
  EXPECT_EQ(error_of(r).first, "settings.max_removed_links");
  EXPECT_NE(error_of(r).second.find("1000001 is more than 1000000"), std::string::npos);
  r.settings.max_removed_links = 1000000;
  EXPECT_EQ(error_of(r).first, "");

  r = good_request("a");
  r.settings.verify = true;
  r.settings.state_rate_hz = 0.0;
  EXPECT_EQ(error_of(r).first, "settings.state_rate_hz");
  r.settings.verify = false;  // the rate only matters when verifying
  EXPECT_EQ(error_of(r).first, "");
}

// A planner that returns hand-built plans (make_plan(1)) and fails for scene "wave_cut".
holdfast::PlanResult fake_plan(const holdfast::Scene& scene, const holdfast::PlannerOptions&,
                               const holdfast::PlanProgressCallback& progress) {
  holdfast::PlanResult result;
  if (scene.source_file.stem() == "wave_cut") {
    result.status = holdfast::PlanStatus::operation_impossible;
    result.message = "operation 3 'cut 4' has no stable candidate (best margin 0.2)";
    return result;
  }
  for (const char* stage : {"sample", "graph", "search", "motion"}) {
    progress({stage, 0.0, ""});
    progress({stage, 1.0, "done"});
  }
  result.status = holdfast::PlanStatus::planned;
  result.plan = holdfast_test::make_plan(1).plan;
  return result;
}

TEST(DdsService, ServerAnswersBadRequestsAndKeepsServing) {
  hd::ParticipantSettings settings;
  settings.domain_id = 31;
  settings.loopback_only = true;
  hd::Participant participant(settings);
  hd::ServerOptions options;
  options.scenes = source_scenes();
  options.max_requests = 5;
  options.poll = 20ms;
  std::ostringstream log;
  options.log = &log;
  const hd::VerifyFunction verify = [](const holdfast::Plan&, const hd::ResolvedRequest& request,
                                       const hd::SampleCallback& on_sample) {
    holdfast::ExecutionSample sample;
    for (int i = 0; i < 50; ++i) {
      sample.sim_time_s = i / request.state_rate_hz;
      sample.configuration = i / 10;
      on_sample(sample);
    }
    return hd::VerifyOutcome{true, "50 samples"};
  };
  hd::PlanServer server(participant, options, fake_plan, verify);
  std::atomic<bool> stop{false};
  std::thread serving([&] { (void)server.run(stop); });

  hd::Writer<hd::PlanRequestMessage> requests(participant);
  hd::Reader<hd::PlanStatusMessage> statuses(participant);
  hd::Reader<hd::PlanMessage> plans(participant);
  hd::Reader<hd::ExecutionStateMessage> states(participant);
  ASSERT_EQ(requests.wait_for_readers(1, 5000ms), hd::WaitStatus::kOk);

  hd::PlanRequestMessage bad_scene = good_request("bad-scene");
  bad_scene.scene_name = "nope";
  hd::PlanRequestMessage bad_yaml = good_request("bad-yaml");
  bad_yaml.scene_name.clear();
  bad_yaml.scene_yaml = "object: [";
  hd::PlanRequestMessage bad_setting = good_request("bad-setting");
  bad_setting.settings.resolution = "ultra";
  hd::PlanRequestMessage impossible = good_request("impossible");
  impossible.scene_name = "wave_cut";
  hd::PlanRequestMessage good = good_request("good");
  good.settings.verify = true;
  for (const auto* r : {&bad_scene, &bad_yaml, &bad_setting, &impossible, &good})
    ASSERT_EQ(requests.write(*r), hd::WriteStatus::kOk);

  std::map<std::string, hd::PlanStatusMessage> final_status;
  std::vector<std::string> order;
  hd::PlanStatusMessage status;
  while (final_status.size() < 5 && statuses.take(status, 10000ms) == hd::TakeStatus::kSample) {
    if (status.state == hd::PlanState::kDone || status.state == hd::PlanState::kFailed) {
      final_status[status.request_id] = status;
      order.push_back(status.request_id);
    }
  }
  ASSERT_EQ(final_status.size(), 5u) << log.str();
  EXPECT_EQ(order, (std::vector<std::string>{"bad-scene", "bad-yaml", "bad-setting", "impossible", "good"}));
  EXPECT_EQ(final_status["bad-scene"].state, hd::PlanState::kFailed);
  EXPECT_NE(final_status["bad-scene"].message.find("scene_name: 'nope' is not a known scene"), std::string::npos)
      << final_status["bad-scene"].message;
  EXPECT_NE(final_status["bad-yaml"].message.find("bad-yaml.scene_yaml"), std::string::npos);
  EXPECT_NE(final_status["bad-setting"].message.find("settings.resolution: 'ultra'"), std::string::npos);
  EXPECT_NE(final_status["impossible"].message.find("operation_impossible: operation 3"), std::string::npos);
  EXPECT_EQ(final_status["good"].state, hd::PlanState::kDone) << final_status["good"].message;
  EXPECT_NE(final_status["good"].message.find("verify: stable, 50 states"), std::string::npos)
      << final_status["good"].message;

  hd::PlanMessage plan;
  ASSERT_EQ(plans.take(plan, 5000ms), hd::TakeStatus::kSample);
  EXPECT_EQ(plan.request_id, "good");
  hd::PlanMessage expected = holdfast_test::make_plan(1);
  expected.request_id = "good";
  EXPECT_EQ(holdfast_test::compare(plan, expected), "");
  hd::ExecutionStateMessage state;
  for (std::uint64_t i = 0; i < 50; ++i) {
    ASSERT_EQ(states.take(state, 5000ms), hd::TakeStatus::kSample) << i;
    EXPECT_EQ(state.request_id, "good");
    EXPECT_EQ(state.sample_index, i);
    EXPECT_EQ(state.configuration, static_cast<std::int32_t>(i / 10));
  }
  serving.join();  // max_requests = 5
  EXPECT_NE(log.str().find("stopped after 5 requests"), std::string::npos) << log.str();
}

TEST(DdsService, StopFlagEndsTheLoop) {
  hd::ParticipantSettings settings;
  settings.domain_id = 32;
  settings.loopback_only = true;
  hd::Participant participant(settings);
  hd::ServerOptions options;
  options.poll = 10ms;
  hd::PlanServer server(participant, options, fake_plan);
  std::atomic<bool> stop{false};
  const auto start = std::chrono::steady_clock::now();
  std::thread serving([&] { EXPECT_EQ(server.run(stop), 0); });
  std::this_thread::sleep_for(50ms);
  stop = true;
  serving.join();
  EXPECT_LT(std::chrono::steady_clock::now() - start, 3s);
}

}  // namespace
