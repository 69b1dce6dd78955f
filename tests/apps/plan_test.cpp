// Runs `holdfast plan` as a user would: exit codes, the plan file and the --stats file, the
// summary and progress lines, bad flags (exit 2 naming the flag and value), and the -o file left
// untouched by a failing run.

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>

#include "apps/program.hpp"

namespace holdfast::test {
namespace {

namespace fs = std::filesystem;

const std::string kStool = std::string("'") + HOLDFAST_SOURCE_DIR + "/examples/scenes/stool.yaml'";
const std::string kChair =
    std::string("'") + HOLDFAST_SOURCE_DIR + "/examples/scenes/chair_assembly.yaml'";
// Plans quickly, after removing the links into a walled-off cage (tests/data/plan_scenes).
const std::string kWalled =
    std::string("'") + HOLDFAST_TEST_DATA_DIR + "/plan_scenes/walled_off.yaml'";
const std::string kImpossible =
    std::string("'") + HOLDFAST_TEST_DATA_DIR + "/plan_scenes/impossible_drill.yaml'";

// A fresh folder per test.
fs::path scratch(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() / ("holdfast_plan_test_" + name);
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

std::string read_text(const fs::path& path) {
  std::ifstream file(path);
  std::stringstream text;
  text << file.rdbuf();
  return text.str();
}

TEST(PlanCommand, PlansWritesThePlanAndPrintsTheSummary) {
  const fs::path dir = scratch("ok");
  const fs::path plan = dir / "walled.json";
  const fs::path stats = dir / "stats.json";
  const ProgramRun r = run_holdfast("plan " + kWalled + " --resolution medium -o '" +
                                    plan.string() + "' --stats '" + stats.string() + "' --explain");
  ASSERT_EQ(r.exit_code, 0) << r.all;
  // --explain: a line per removed link, after the summary's tally by status.
  EXPECT_TRUE(contains(r.out, "removed links (Alg. 1 lines 7-9), in the order removed:\n  1. q0 -> "
                              "candidate "))
      << r.out;
  for (const char* line :
       {"status: planned", "candidates: 502", "operations: 1\n",
        "configuration changes: 1 proposed, baseline ",
        "removed links: ", "motions: ", "trajectory duration: ", "time per stage: sample ",
        "stability solves: ", "sequence:\n  q1 (candidate ", "plan written to "}) {
    EXPECT_TRUE(contains(r.out, line)) << line << "\n" << r.out;
  }
  // Progress: one line per stage update on stderr, not a flood.
  for (const char* stage : {"plan: sample", "plan: graph", "plan: motion"}) {
    EXPECT_TRUE(contains(r.err, stage)) << stage << "\n" << r.err;
  }
  EXPECT_LT(std::count(r.err.begin(), r.err.end(), '\n'), 60) << r.err;

  const nlohmann::json doc = nlohmann::json::parse(read_text(plan));
  EXPECT_EQ(doc.at("schema_version"), 1);
  EXPECT_EQ(doc.at("scene_name"), "walled_off");
  EXPECT_EQ(doc.at("settings").at("carry_margin"), 1.1);  // the scene's (the default)
  EXPECT_TRUE(doc.at("complete").get<bool>());
  EXPECT_EQ(doc.at("operations").size(), 1u);
  EXPECT_EQ(doc.at("trajectories").size() + 1, doc.at("configurations").size());
  EXPECT_FALSE(fs::exists(dir / "walled.incomplete.json"));
  // plan.json holds no wall-clock figures: a second run writes the same bytes.
  const std::string first = read_text(plan);
  const ProgramRun again = run_holdfast(
      "plan " + kWalled + " --resolution medium --threads 1 -o '" + plan.string() + "'");
  ASSERT_EQ(again.exit_code, 0) << again.all;
  EXPECT_EQ(read_text(plan), first);

  const nlohmann::json s = nlohmann::json::parse(read_text(stats));
  EXPECT_EQ(s.at("status"), "planned");
  EXPECT_GT(s.at("total_s").get<double>(), 0.0);
  for (const char* stage : {"sample", "graph", "search", "motion"}) {
    EXPECT_TRUE(s.at("stage_s").contains(stage)) << stage;
  }
  EXPECT_EQ(s.at("candidates"), 502);
  EXPECT_GT(s.at("removed_links").get<int>(), 0);
  ASSERT_EQ(s.at("removed").size(), s.at("removed_links").get<std::size_t>());
  for (const nlohmann::json& link : s.at("removed")) {
    EXPECT_EQ(link.at("from_candidate"), -1);  // every removed link leaves q0 on this scene
    EXPECT_GE(link.at("to_candidate").get<int>(), 0);
    EXPECT_FALSE(link.at("message").get<std::string>().empty());
    EXPECT_TRUE(contains(r.out, ": " + link.at("status").get<std::string>())) << r.out;
  }
  // The summary's tally: the statuses' counts add up to the removed links.
  const std::size_t tally = r.out.find("removed links: ");
  ASSERT_NE(tally, std::string::npos);
  EXPECT_NE(r.out.substr(tally, r.out.find('\n', tally) - tally).find("searches; "),
            std::string::npos)
      << r.out;
  // Without --explain no such list.
  EXPECT_FALSE(contains(again.out, "in the order removed")) << again.out;
  // --carry-margin sets the planner's carry margin, which the plan records.
  const ProgramRun loose = run_holdfast("plan " + kWalled +
                                        " --resolution medium --carry-margin 1 -o '" +
                                        plan.string() + "'");
  ASSERT_EQ(loose.exit_code, 0) << loose.all;
  EXPECT_EQ(nlohmann::json::parse(read_text(plan)).at("settings").at("carry_margin"), 1.0);
  EXPECT_TRUE(contains(loose.out, "friction model, required margin 1.1, carry margin 1\n")) << loose.out;
  // --max-removed-links: the walled-off task needs links removed, so at 0 it gives up (the plan
  // of before kept, the incomplete one beside it).
  const ProgramRun capped = run_holdfast("plan " + kWalled +
                                         " --resolution medium --max-removed-links 0 -o '" +
                                         plan.string() + "'");
  EXPECT_EQ(capped.exit_code, 1) << capped.all;
  EXPECT_TRUE(contains(capped.all, "no_feasible_sequence")) << capped.all;
  EXPECT_TRUE(contains(capped.all, "(max_removed_links 0)")) << capped.all;
  EXPECT_EQ(nlohmann::json::parse(read_text(plan)).at("settings").at("carry_margin"), 1.0);
  EXPECT_TRUE(fs::exists(dir / "walled.incomplete.json"));
  fs::remove_all(dir);
}

// Without -o the plan goes to plan.json in the current folder, and a failing run's incomplete
// plan to plan.incomplete.json beside it (an impossible task: no motion planning needed).
TEST(PlanCommand, DefaultOutputIsPlanJsonInTheCurrentFolder) {
  const fs::path dir = scratch("default");
  const std::string run = "cd '" + dir.string() + "' && '" + std::string(HOLDFAST_EXE) + "' plan " +
                          kImpossible + " > /dev/null 2>&1";
  const int status = std::system(run.c_str());
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 1);
  EXPECT_TRUE(fs::exists(dir / "plan.incomplete.json"));
  EXPECT_FALSE(fs::exists(dir / "plan.json"));
  fs::remove_all(dir);
}

TEST(PlanCommand, AnImpossibleTaskExitsOneAndLeavesTheOutputUntouched) {
  const fs::path dir = scratch("impossible");
  const fs::path plan = dir / "plan.json";
  std::ofstream(plan) << "previous plan\n";
  const ProgramRun r = run_holdfast("plan " + kImpossible + " -o '" + plan.string() + "'");
  EXPECT_EQ(r.exit_code, 1) << r.all;
  EXPECT_TRUE(contains(r.err, "operation_impossible")) << r.err;
  EXPECT_TRUE(contains(r.err, "operation 2 of 2")) << r.err;
  EXPECT_TRUE(contains(r.err, "'hopeless hole'")) << r.err;
  EXPECT_TRUE(contains(r.err, "margin")) << r.err;
  EXPECT_EQ(read_text(plan), "previous plan\n");
  const fs::path incomplete = dir / "plan.incomplete.json";
  ASSERT_TRUE(fs::exists(incomplete));
  const nlohmann::json doc = nlohmann::json::parse(read_text(incomplete));
  EXPECT_FALSE(doc.at("complete").get<bool>());
  EXPECT_TRUE(contains(doc.at("incomplete_reason").get<std::string>(), "hopeless hole"));
  EXPECT_TRUE(contains(r.out, "incomplete plan written to")) << r.out;
  fs::remove_all(dir);
}

TEST(PlanCommand, ABudgetThatRunsOutExitsOneWithAnIncompletePlan) {
  const fs::path dir = scratch("budget");
  const fs::path plan = dir / "stool.json";
  std::ofstream(plan) << "previous plan\n";
  const ProgramRun r = run_holdfast(
      "plan " + kStool + " --resolution coarse --time-budget 0.001 -o '" + plan.string() + "'");
  EXPECT_EQ(r.exit_code, 1) << r.all;
  EXPECT_TRUE(contains(r.err, "budget_exhausted")) << r.err;
  EXPECT_TRUE(contains(r.err, "total budget")) << r.err;
  EXPECT_EQ(read_text(plan), "previous plan\n");
  EXPECT_TRUE(fs::exists(dir / "stool.incomplete.json"));

  const ProgramRun motion =
      run_holdfast("plan " + kStool + " --resolution coarse --stage-budget motion=0.000001 -o '" +
                   plan.string() + "'");
  EXPECT_EQ(motion.exit_code, 1) << motion.all;
  EXPECT_TRUE(contains(motion.err, "stage motion")) << motion.err;
  EXPECT_EQ(read_text(plan), "previous plan\n");
  fs::remove_all(dir);
}

TEST(PlanCommand, BadFlagsAreBadInputNamingTheFlagAndValue) {
  const std::pair<std::string, std::pair<const char*, const char*>> cases[] = {
      {"--strategy fastest", {"--strategy", "fastest"}},
      {"--resolution huge", {"--resolution", "huge"}},
      {"--threads 0", {"--threads", "0"}},
      {"--time-budget -3", {"--time-budget", "-3"}},
      {"--time-budget soon", {"--time-budget", "soon"}},
      {"--motion-budget 0", {"--motion-budget", "0"}},
      {"--stage-budget sample=abc", {"--stage-budget sample", "abc"}},
      {"--stage-budget search=1", {"--stage-budget", "search=1"}},
      {"--candidates many", {"--candidates", "many"}},
      {"--required-margin 0.9", {"--required-margin", "0.9"}},
      {"--required-margin safe", {"--required-margin", "safe"}},
      {"--carry-margin 0.99", {"--carry-margin", "0.99"}},
      {"--carry-margin inf", {"--carry-margin", "inf"}},
      {"--carry-margin 1.2x", {"--carry-margin", "1.2x"}},
      {"--max-removed-links -1", {"--max-removed-links", "-1"}},
      {"--max-removed-links some", {"--max-removed-links", "some"}},
  };
  for (const auto& [flags, expected] : cases) {
    const ProgramRun r = run_holdfast("plan " + kChair + " " + flags + " -o /tmp/unused.json");
    EXPECT_EQ(r.exit_code, 2) << flags << "\n" << r.all;
    EXPECT_TRUE(contains(r.all, expected.first)) << flags << "\n" << r.all;
    EXPECT_TRUE(contains(r.all, expected.second)) << flags << "\n" << r.all;
  }
}

TEST(PlanCommand, BadPathsAreBadInputNamingThePath) {
  const ProgramRun missing = run_holdfast("plan /no/such/scene.yaml");
  EXPECT_EQ(missing.exit_code, 2) << missing.all;
  EXPECT_TRUE(contains(missing.all, "/no/such/scene.yaml")) << missing.all;

  const ProgramRun folder = run_holdfast("plan " + kChair + " -o /no/such/folder/plan.json");
  EXPECT_EQ(folder.exit_code, 2) << folder.all;
  EXPECT_TRUE(contains(folder.all, "/no/such/folder")) << folder.all;
}

}  // namespace
}  // namespace holdfast::test
