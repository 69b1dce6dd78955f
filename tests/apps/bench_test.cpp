// Runs `holdfast bench` on one small row: the tables, the JSON rows, and bad options.

#include <filesystem>
#include <fstream>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "apps/program.hpp"

namespace holdfast::test {
namespace {

const std::string kScenes = std::string("'") + HOLDFAST_SOURCE_DIR + "/examples/scenes'";

TEST(Bench, PrintsTheThreeTablesAndWritesJsonRows) {
  const std::string json_path =
      (std::filesystem::temp_directory_path() / "holdfast_bench_test.json").string();
  const ProgramRun r = run_holdfast("bench --scenes " + kScenes +
                                    " --tasks chair_assembly --sizes 60 --repeat 1 --json '" +
                                    json_path + "'");
  ASSERT_EQ(r.exit_code, 0) << r.all;
  for (const char* part : {"Table I", "Table II", "Table III", "| chair_assembly | 60 |",
                           "friction model corners"}) {
    EXPECT_TRUE(contains(r.all, part)) << part << "\n" << r.all;
  }
  std::ifstream file(json_path);
  const nlohmann::json json = nlohmann::json::parse(file);
  EXPECT_EQ(json.at("friction_model"), "corners");  // the paper's Eq. 2 unless asked otherwise
  ASSERT_EQ(json.at("rows").size(), 1u);
  const nlohmann::json& row = json["rows"][0];
  EXPECT_EQ(row.at("task"), "chair_assembly");
  EXPECT_EQ(row.at("candidates"), 60);
  EXPECT_EQ(row.at("operations"), 20);
  for (const char* key : {"baseline_changes", "proposed_changes", "total_planning_s"}) {
    EXPECT_TRUE(row.contains(key)) << key;
  }
  // Containment never needs more solves than naive, and both methods agree on the plan.
  EXPECT_LE(row.at("containment").at("solves").get<long long>(),
            row.at("naive").at("solves").get<long long>());
  EXPECT_TRUE(row.at("methods_agree").get<bool>());
  // No pick order beats the oracle's count, and it is measured (> 0 on a non-empty task).
  const long long fewest = row.at("containment").at("fewest_solves").get<long long>();
  EXPECT_GT(fewest, 0);
  EXPECT_LE(fewest, row.at("containment").at("solves").get<long long>());
  if (!row.at("proposed_changes").is_null()) {
    EXPECT_LE(row["proposed_changes"].get<int>(), row.at("baseline_changes").get<int>());
  }
  std::filesystem::remove(json_path);
}

// --friction-model runs the tables under another model: containment then links only equal
// regions (ContainmentSettings::friction_model), and both methods still agree.
TEST(Bench, FrictionModelOptionChangesTheStabilityChecks) {
  const std::string json_path =
      (std::filesystem::temp_directory_path() / "holdfast_bench_pressure_test.json").string();
  const auto solves = [&](const std::string& model) {
    const ProgramRun r = run_holdfast("bench --scenes " + kScenes +
                                      " --tasks chair_assembly --sizes 60 --repeat 1 --json '" +
                                      json_path + "'" + (model.empty() ? "" : " --friction-model " + model));
    EXPECT_EQ(r.exit_code, 0) << r.all;
    std::ifstream file(json_path);
    const nlohmann::json json = nlohmann::json::parse(file);
    EXPECT_EQ(json.at("friction_model"), model.empty() ? "corners" : model);
    EXPECT_TRUE(json.at("rows").at(0).at("methods_agree").get<bool>());
    return json["rows"][0].at("containment").at("solves").get<long long>();
  };
  const long long corners = solves("");
  EXPECT_EQ(solves("corners"), corners);
  EXPECT_NE(solves("pressure"), corners);
  std::filesystem::remove(json_path);
  const ProgramRun bad = run_holdfast("bench --tasks stool --sizes 10 --friction-model soft");
  EXPECT_EQ(bad.exit_code, 2) << bad.all;
  EXPECT_TRUE(contains(bad.all, "--friction-model")) << bad.all;
  EXPECT_TRUE(contains(bad.all, "soft")) << bad.all;
}

TEST(Bench, BadSizeIsBadInputNamingTheOption) {
  const ProgramRun r = run_holdfast("bench --sizes huge --tasks stool");
  EXPECT_EQ(r.exit_code, 2) << r.all;
  EXPECT_TRUE(contains(r.all, "--sizes")) << r.all;
  EXPECT_TRUE(contains(r.all, "huge")) << r.all;
}

TEST(Bench, UnknownTaskIsBadInputNamingTheFile) {
  const ProgramRun r = run_holdfast("bench --scenes " + kScenes + " --tasks no_such_task --sizes 10");
  EXPECT_EQ(r.exit_code, 2) << r.all;
  EXPECT_TRUE(contains(r.all, "no_such_task.yaml")) << r.all;
}

}  // namespace
}  // namespace holdfast::test
